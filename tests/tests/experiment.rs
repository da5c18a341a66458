//! The paper's experiment (sections V-B and V-C) in its own configuration, 50 cases per r,
//! pinned: the mean and median oracle calls of every (r, series) row of `qrrt experiment
//! --qubits 8,9 --cases 50`. Oracle calls are deterministic (timings are not, and are left
//! out). `BLESS=1` rewrites the golden summary; docs/reproducing.md quotes this run's q-RRT mean and SE,
//! and its bold headline numbers (the CLI's default of 2,000 cases per r, too slow for a test)
//! must be those of the committed `docs/figures/summary.csv` its command wrote.

use qrrt_harness::jobs::experiment::{run, summarize, ExperimentConfig};
use qrrt_tests::{check_golden, fixtures_dir};
use std::fmt::Write;

#[test]
fn the_50_case_run_is_pinned_and_the_book_quotes_it_and_the_committed_headline_run() {
    let cfg = ExperimentConfig { qubits: vec![8, 9], ..ExperimentConfig::default() };
    let results = run(&cfg, &|| ()).unwrap();
    let rows = summarize(&results, &cfg.concentrations);
    let mut text = String::from(
        "# qrrt experiment --qubits 8,9 (L = 72, M = 11, rule reference, 50 cases per r, seed 2023)\n\
         # regenerate: BLESS=1 cargo test -p qrrt-tests --test experiment\n\
         # r series runs complete mean_oracle_calls median_oracle_calls\n",
    );
    for r in &rows {
        let rl = if r.r.is_nan() { "all".to_string() } else { format!("{:.2}", r.r) };
        let _ = writeln!(
            text,
            "{rl} {} {} {} {:.1} {:.1}",
            r.series.replace(' ', "_"),
            r.runs,
            r.complete,
            r.mean_oracle_calls,
            r.median_oracle_calls
        );
    }
    check_golden(&fixtures_dir().join("golden/experiment-summary.txt"), &text);
    let readme = std::fs::read_to_string(fixtures_dir().join("../docs/reproducing.md")).unwrap();
    // The book's "Reproducing the paper" quotes this 50-case run's q-RRT mean and SE.
    let all = rows.iter().find(|r| r.r.is_nan() && r.series == "qrrt n=9").unwrap();
    let quoted = format!("{:.1} +- {:.1}", all.mean_oracle_calls, all.se_oracle_calls);
    assert!(readme.contains(&quoted), "docs/reproducing.md lacks the 50-case q-RRT mean {quoted}");
    // Its bold headline numbers are the `all` rows of docs/figures/summary.csv. They are not
    // recomputed here (2,000 cases per r take 18 s in a release build): this checks that the
    // book quotes the committed run that `qrrt experiment --qubits 8,9 --out docs/figures` wrote.
    let csv = std::fs::read_to_string(fixtures_dir().join("../docs/figures/summary.csv")).unwrap();
    for series in ["qrrt n=9", "rrt"] {
        let line = csv.lines().find(|l| l.starts_with(&format!("all,{series},"))).unwrap();
        let f: Vec<&str> = line.split(',').collect();
        let (mean, se): (f64, f64) = (f[4].parse().unwrap(), f[5].parse().unwrap());
        let bold = format!("**{mean:.1} +- {se:.1}**");
        assert!(readme.contains(&bold), "docs/reproducing.md lacks the headline {series} mean {bold}");
    }
}
