//! `qrrt experiment --shard K/N` and `qrrt merge`: the merged shards are the unsharded run,
//! byte for byte, and folders that do not fit are refused in one line.

mod common;

use common::qrrt;
use std::path::{Path, PathBuf};

fn tmp(name: &str) -> PathBuf {
    common::fresh_dir("merge", name)
}

/// A small experiment with two rules, RRT and two concentrations (11 cases each, so the
/// shards are uneven), seed 77, into `out`.
fn experiment(out: &Path, extra: &[&str]) -> (i32, String, String) {
    experiment_seeded(out, "77", extra)
}

fn experiment_seeded(out: &Path, seed: &str, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec![
        "experiment",
        "--cases",
        "11",
        "--concentrations",
        "0.5,0.65",
        "--rule",
        "reference,adaptive",
        "--seed",
        seed,
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    qrrt(&args)
}

#[test]
fn merged_shards_equal_the_whole_run_byte_for_byte() {
    let base = tmp("bytes");
    let whole = base.join("whole");
    let (code, _, err) = experiment(&whole, &[]);
    assert_eq!(code, 0, "{err}");
    let mut dirs = Vec::new();
    for k in [3, 1, 4, 2] {
        let dir = base.join(format!("shard{k}"));
        let (code, out, err) = experiment(&dir, &["--shard", &format!("{k}/4")]);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains(&format!("shard {k}/4")), "{out}");
        dirs.push(dir.to_str().unwrap().to_string());
    }
    // The shards split the 22 cases (5 + 5 + 6 + 6 runs of 3 planners).
    let runs: usize = dirs
        .iter()
        .map(|d| {
            let v: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(Path::new(d).join("results.json")).unwrap())
                    .unwrap();
            v.as_array().unwrap().len()
        })
        .sum();
    assert_eq!(runs, 22 * 3);
    let merged = base.join("merged");
    let mut args = vec!["merge", "--out", merged.to_str().unwrap()];
    args.extend(dirs.iter().map(String::as_str));
    let (code, out, err) = qrrt(&args);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("merged 4 shards"), "{out}");
    for file in ["run.json", "results.json", "summary.csv", "oracle_calls.svg"] {
        let a = std::fs::read(whole.join(file)).unwrap();
        let b = std::fs::read(merged.join(file)).unwrap();
        assert!(a == b, "{file} differs between the whole run and the merged shards");
    }
    // The wall times are the shards' own, one per run, in the merged order.
    let t: Vec<f64> =
        serde_json::from_str(&std::fs::read_to_string(merged.join("timings.json")).unwrap()).unwrap();
    assert_eq!(t.len(), 66);
    assert!(t.iter().all(|&s| s > 0.0 && s < 10.0));

    // What does not fit is one line and status 2.
    let other = base.join("other-seed");
    assert_eq!(experiment_seeded(&other, "78", &["--shard", "1/4"]).0, 0);
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec![&dirs[0], &dirs[1], &dirs[2]], "is missing"),
        (vec![&dirs[0], &dirs[0], &dirs[1], &dirs[2], &dirs[3]], "given twice"),
        (vec![other.to_str().unwrap(), &dirs[0], &dirs[1], &dirs[3]], "another run"),
        (vec![whole.to_str().unwrap(), &dirs[0]], "does not fit"),
        (vec![base.to_str().unwrap()], "cannot read"),
    ];
    for (dirs, want) in cases {
        let mut args = vec!["merge", "--out", merged.to_str().unwrap()];
        args.extend(dirs);
        let (code, _, err) = qrrt(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(want) && err.lines().count() == 1, "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&base);
}
