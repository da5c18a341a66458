//! The README's headline experiment (paper sections V-B and V-C), pinned: the mean and median
//! oracle calls of every (r, series) row of `qrrt experiment --qubits 8,9` on its defaults.
//! Oracle calls are deterministic (timings are not, and are left out). `BLESS=1` rewrites the
//! golden summary; the README's table must then be updated by hand, and this test checks that
//! its bold headline numbers match.

use qrrt_harness::experiment::{run, summarize, ExperimentConfig};
use qrrt_tests::{check_golden, fixtures_dir};
use std::fmt::Write;

#[test]
fn headline_experiment_numbers_are_pinned() {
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
    // The README's bold headline numbers are the `all` rows of this summary.
    let readme = std::fs::read_to_string(fixtures_dir().join("../README.md")).unwrap();
    for series in ["qrrt n=9", "rrt"] {
        let all = rows.iter().find(|r| r.r.is_nan() && r.series == series).unwrap();
        let bold = format!("**{:.1}**", all.mean_oracle_calls);
        assert!(readme.contains(&bold), "README lacks the headline {series} mean {bold}");
    }
}
