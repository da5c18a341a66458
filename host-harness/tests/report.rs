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

/// A check's value computed apart from the report, with the slack it is allowed: `i_max`
/// and P(marked) from the closed forms (section II: N = 1,024, m = 5, 11 iterates), the two
/// means from the `all` rows of the `experiment_summary.csv` the report wrote. `None` for a
/// check without an independent value.
fn independent_value(dir: &Path, what: &str) -> Option<(f64, f64)> {
    let (n, m) = (1024.0f64, 5.0f64);
    let theta = (m / n).sqrt().asin();
    let summary_mean = |series: &str| -> f64 {
        let csv = std::fs::read_to_string(dir.join("experiment_summary.csv")).unwrap();
        let line = csv
            .lines()
            .find(|l| l.starts_with(&format!("all,{series},")))
            .unwrap_or_else(|| panic!("no all row of {series}"));
        line.split(',').nth(4).unwrap().parse().unwrap()
    };
    match what {
        "i_max" => Some(((std::f64::consts::FRAC_PI_4 * (n / m).sqrt()).floor(), 0.0)),
        // The f32 state vector against sin^2((2k + 1) theta): within 1e-5 (tests/tests/qaa.rs).
        "P(marked) after 11 iterates" => Some((((2.0 * 11.0 + 1.0) * theta).sin().powi(2), 1e-5)),
        // The CSV prints 3 decimals.
        "q-RRT mean oracle calls, n = 9" => Some((summary_mean("qrrt n=9 reference"), 5e-4)),
        "RRT mean oracle calls" => Some((summary_mean("rrt"), 5e-4)),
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
    assert_eq!(entries.len(), 8, "one entry per figure group");
    let readme = std::fs::read_to_string(whole.join("README.md")).unwrap();
    let (mut checks, mut recomputed_checks) = (0, 0);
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
            let recomputed = independent_value(&whole, what);
            if let Some((value, slack)) = recomputed {
                assert!((ours - value).abs() <= slack, "{what}: the report says {ours}, recomputed {value}");
                recomputed_checks += 1;
            }
            assert_eq!(
                c["pass"].as_bool(),
                Some((ours - paper).abs() <= tol),
                "{c}: pass disagrees with its numbers"
            );
            assert_eq!(c["pass"], true, "{c}");
            checks += 1;
        }
    }
    assert!(checks >= 5, "{checks} checks");
    // Every check but the R² of a Levenberg-Marquardt fit (no closed form) is recomputed.
    assert!(recomputed_checks >= checks - 1, "only {recomputed_checks} of {checks} checks recomputed");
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
