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
    let mut checks = 0;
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
            checks += 1;
            let (paper, ours, tol) =
                (c["paper"].as_f64().unwrap(), c["ours"].as_f64().unwrap(), c["tolerance"].as_f64().unwrap());
            assert!(!c["basis"].as_str().unwrap().is_empty(), "{c}: no stated basis for the tolerance");
            assert!((ours - paper).abs() <= tol, "{c}");
            assert_eq!(c["pass"], true, "{c}");
        }
    }
    assert!(checks >= 5, "{checks} checks");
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
