//! `qrrt report --quick` end to end (what CI runs): every figure file parses as SVG, every
//! number the paper prints lies within its stated tolerance, README.md names every figure,
//! and three shards merged with `qrrt merge` equal the whole report byte for byte (all but
//! the wall-time files).

mod common;

use common::qrrt;
use std::path::{Path, PathBuf};
use std::time::Instant;

fn tmp(name: &str) -> PathBuf {
    common::fresh_dir("report", name)
}

/// The wall-time files: the only ones that differ from run to run.
const TIMED: [&str; 3] = ["resultTime.svg", "databasesizetime.svg", "experiment_timing.csv"];

/// A recomputed number and the slack it is allowed.
type Slack = (f64, f64);

/// A check's value and tolerance computed apart from the report, with the slack each is
/// allowed: `i_max` and P(marked) from the closed forms (section II: N = 1,024, m = 5, 11
/// iterates); the two means from the `all` rows of the `experiment_summary.csv` the report
/// wrote, and their tolerances, 3 combined SE stratified by r (ours from the per-r SE, the
/// paper's from our per-r SD over its 50, or 50 x 50, cases per r), from its per-r rows.
/// `None` for a check without an independent value.
fn independent_value(dir: &Path, what: &str) -> Option<(Slack, Option<Slack>)> {
    let (n, m) = (1024.0f64, 5.0f64);
    let theta = (m / n).sqrt().asin();
    let csv = std::fs::read_to_string(dir.join("experiment_summary.csv")).unwrap();
    let fields = |l: &str| -> Vec<String> { l.split(',').map(str::to_string).collect() };
    let mean_and_tolerance = |series: &str, paper_per_r: f64| {
        let all = csv.lines().map(fields).find(|f| f[0] == "all" && f[1] == series).unwrap();
        let per_r: Vec<Vec<String>> =
            csv.lines().skip(1).map(fields).filter(|f| f[0] != "all" && f[1] == series).collect();
        let k = per_r.len() as f64;
        let (mut ours, mut theirs) = (0.0, 0.0);
        for f in &per_r {
            let (runs, se): (f64, f64) = (f[2].parse().unwrap(), f[5].parse().unwrap());
            ours += se * se;
            theirs += se * se * runs / paper_per_r;
        }
        let tol = 3.0 * (ours / (k * k) + theirs / (k * k)).sqrt();
        // The CSV prints 3 decimals: the mean within 5e-4, the tolerance within 1 % (its SE
        // are rounded).
        ((all[4].parse().unwrap(), 5e-4), Some((tol, 0.01 * tol)))
    };
    match what {
        "i_max" => Some((((std::f64::consts::FRAC_PI_4 * (n / m).sqrt()).floor(), 0.0), None)),
        // The f32 state vector against sin^2((2k + 1) theta): within 1e-5 (tests/tests/qaa.rs).
        "P(marked) after 11 iterates" => Some(((((2.0 * 11.0 + 1.0) * theta).sin().powi(2), 1e-5), None)),
        "q-RRT mean oracle calls, n = 9" => Some(mean_and_tolerance("qrrt n=9 reference", 50.0)),
        "q-RRT mean oracle calls, n = 9, the paper's 50 x 50 cases per r" => {
            Some(mean_and_tolerance("qrrt n=9 reference", 2500.0))
        }
        "RRT mean oracle calls" => Some(mean_and_tolerance("rrt", 50.0)),
        _ => None,
    }
}

#[test]
fn quick_report_parses_and_meets_the_papers_numbers_and_shards_merge() {
    let base = tmp("quick");
    let whole = base.join("whole");
    let t = Instant::now();
    let (code, out, err) = qrrt(&["report", "--quick", "--out", whole.to_str().unwrap()]);
    eprintln!("qrrt report --quick: {:.1} s", t.elapsed().as_secs_f64());
    assert_eq!(code, 0, "a check failed or the run broke:\n{out}\n{err}");
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(whole.join("report.json")).unwrap()).unwrap();
    let entries = manifest["entries"].as_array().unwrap();
    assert_eq!(entries.len(), 10, "one entry per figure group");
    let readme = std::fs::read_to_string(whole.join("README.md")).unwrap();
    let (mut checks, mut recomputed_checks, mut refutations) = (0, 0, 0);
    for e in entries {
        for f in e["files"].as_array().unwrap() {
            let f = f.as_str().unwrap();
            let text = std::fs::read_to_string(whole.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
            let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{f} is not XML: {e}"));
            assert_eq!(doc.root_element().tag_name().name(), "svg", "{f}");
            assert!(doc.descendants().count() > 20, "{f} draws almost nothing");
            assert!(readme.contains(&format!("]({f})")), "README.md does not show {f}");
        }
        for c in e["checks"].as_array().unwrap() {
            let (paper, ours, tol) =
                (c["paper"].as_f64().unwrap(), c["ours"].as_f64().unwrap(), c["tolerance"].as_f64().unwrap());
            assert!(!c["basis"].as_str().unwrap().is_empty(), "{c}: no stated basis for the tolerance");
            // Each check's value, recomputed here from something the report did not compute it
            // with: a closed form, or the summary CSV it wrote beside the figures.
            let what = c["what"].as_str().unwrap();
            if let Some(((value, slack), tolerance)) = independent_value(&whole, what) {
                assert!((ours - value).abs() <= slack, "{what}: the report says {ours}, recomputed {value}");
                if let Some((t, t_slack)) = tolerance {
                    assert!((tol - t).abs() <= t_slack, "{what}: tolerance {tol}, recomputed {t}");
                }
                recomputed_checks += 1;
            }
            // What the report says about the paper's value, and whether the numbers bear it out.
            let within = (ours - paper).abs() <= tol;
            let claim = c["claim"].as_str().unwrap();
            assert!(claim == "within" || claim == "outside", "{c}");
            assert_eq!(
                c["pass"].as_bool(),
                Some(within == (claim == "within")),
                "{c}: pass disagrees with its numbers"
            );
            assert_eq!(c["pass"], true, "{c}");
            refutations += usize::from(claim == "outside");
            checks += 1;
        }
    }
    assert!(checks >= 10, "{checks} checks");
    // The closed forms and the two means are recomputed; the fits' R², the z of Proposition 1
    // and the count above p2* have no independent value here (their data stay in the run).
    assert_eq!(recomputed_checks, 4, "{recomputed_checks} of {checks} checks recomputed");
    // The `outside` claims are checks too: the refutations (Proposition 1 as worded, p2* as a
    // bound, Eq. L1's printed coefficients; reading B of the headline only at full scale) and
    // the database-size ordering (the excess of 2^8 over 2^9 lies outside 3 SE of none).
    assert_eq!(refutations, 4, "{refutations} outside claims");
    // The 99.86 % of section II's example, to the printed digits.
    assert!(readme.contains("99.8580 %"), "{readme}");

    // Shards: 3 folders merged equal the whole report, but for the wall times.
    let mut dirs = Vec::new();
    for k in [2, 3, 1] {
        let dir = base.join(format!("shard{k}"));
        let (code, _, err) =
            qrrt(&["report", "--quick", "--shard", &format!("{k}/3"), "--out", dir.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
        dirs.push(dir.to_str().unwrap().to_string());
    }
    let merged = base.join("merged");
    let mut args = vec!["merge", "--out", merged.to_str().unwrap()];
    args.extend(dirs.iter().map(String::as_str));
    let (code, _, err) = qrrt(&args);
    assert_eq!(code, 0, "{err}");
    let names = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    assert_eq!(names(&whole), names(&merged));
    for name in names(&whole) {
        if TIMED.contains(&name.as_str()) {
            continue;
        }
        let (a, b) = (std::fs::read(whole.join(&name)).unwrap(), std::fs::read(merged.join(&name)).unwrap());
        assert!(a == b, "{name} differs between the whole report and the merged shards");
    }
    // A missing shard is refused in one line.
    let (code, _, err) = qrrt(&["merge", "--out", merged.to_str().unwrap(), &dirs[0], &dirs[1]]);
    assert_eq!(code, 2);
    assert!(err.contains("missing") && err.lines().count() == 1, "{err}");
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn report_refuses_unknown_figures_and_empty_shards() {
    let out = tmp("refuse");
    let dir = out.to_str().unwrap();
    for (args, want) in [
        (vec!["report", "--quick", "--only", "nosuch", "--out", dir], "no such figure group"),
        (
            vec!["report", "--quick", "--only", "amplitudes", "--shard", "2/2", "--out", dir],
            "no figure group in this shard",
        ),
        (vec!["report", "--quick", "--shard", "3/2", "--out", dir], "shard"),
    ] {
        let (code, _, err) = qrrt(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(want) && err.lines().count() == 1, "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// A rule that does not reproduce the paper (Eq. pstar as printed, without the code's
/// averaging: about 500 calls against the paper's 308) must fail the report's check of the
/// q-RRT mean, and `qrrt report` must say so with exit status 4; RRT's check still passes.
#[test]
fn the_papers_printed_rule_fails_the_reports_check() {
    let dir = tmp("rule-paper");
    let (code, out, err) =
        qrrt(&["report", "--quick", "--only", "results", "--rule", "paper", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 4, "exit status\n{out}\n{err}");
    assert!(out.contains("FAIL q-RRT mean oracle calls, n = 9"), "{out}");
    assert!(out.contains("pass RRT mean oracle calls"), "{out}");
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    assert_eq!(manifest["rule"], "paper");
    let checks = manifest["entries"][0]["checks"].as_array().unwrap();
    let q = checks.iter().find(|c| c["what"] == "q-RRT mean oracle calls, n = 9").unwrap();
    assert_eq!(q["pass"], false, "{q}");
    // The failure is in the numbers: the mean lies beyond its stated tolerance of 308.
    let (ours, tol) = (q["ours"].as_f64().unwrap(), q["tolerance"].as_f64().unwrap());
    assert!(ours - 308.0 > tol, "{q}");
    let readme = std::fs::read_to_string(dir.join("README.md")).unwrap();
    assert!(readme.contains("this rule does not reproduce the paper's mean"), "{readme}");
}

/// Fig. infillsigmoid on periodic lattices (`--periodic`): the paper's coefficients explain
/// our torus points much worse than our open ones (R² about 0.95 against 0.98), so the check
/// that they explain our points fails and the report exits 4; on open lattices it passes (the
/// quick test above).
#[test]
fn periodic_lattices_fail_the_papers_coefficients_check() {
    let dir = tmp("periodic");
    let (code, out, err) =
        qrrt(&["report", "--quick", "--only", "infillsigmoid", "--periodic", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 4, "exit status\n{out}\n{err}");
    assert!(
        out.contains("FAIL R² of Eq. pstar with the paper's coefficients on our connectivity points"),
        "{out}"
    );
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    assert_eq!(manifest["periodic"], true);
    let readme = std::fs::read_to_string(dir.join("README.md")).unwrap();
    assert!(readme.contains("connectivity on periodic lattices"), "{readme}");
    // Both lattices are measured: the CSV has both shares, and the torus is better connected.
    let csv = std::fs::read_to_string(dir.join("infill_points.csv")).unwrap();
    assert!(csv.starts_with("r,L,tests,connected,connected_periodic,reachable\n"), "{csv}");
    for line in csv.lines().skip(1) {
        let f: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert!(
            f[4] + 1e-9 >= f[3],
            "{line}: a torus has every edge of the open lattice, so never less connectivity"
        );
    }
}
