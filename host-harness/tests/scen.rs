//! `qrrt scen` end to end: outputs, thread-count independence, shards, errors, and the OMPL
//! round trip through `ompl_benchmark_statistics` (skipped when the wheel cannot install).

mod common;

use common::qrrt;
use std::path::{Path, PathBuf};
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    common::fresh_dir("scen", name)
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn scen_file() -> String {
    root().join("fixtures/scen/gen-72-r55-s7.scen").display().to_string()
}

/// Run the fixture scenarios into `out` with extra arguments.
fn run(out: &Path, extra: &[&str]) -> (i32, String, String) {
    let map_dir = root().join("fixtures/lattices");
    let scen = scen_file();
    let mut args = vec![
        "scen",
        scen.as_str(),
        "--map-dir",
        map_dir.to_str().unwrap(),
        "--max-nodes",
        "1024",
        "--qubits",
        "8",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    qrrt(&args)
}

/// results.csv (it holds no wall time: those are in timings.json).
fn results_csv(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("results.csv")).unwrap()
}

#[test]
fn scen_writes_every_output_and_does_not_depend_on_threads() {
    let (a, b) = (tmp("jobs1"), tmp("jobs2"));
    let (code, out, err) = run(&a, &["--jobs", "1"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("30 of 30 problems") && out.contains("qrrt_adaptive") && out.contains("rrt"),
        "{out}"
    );
    assert!(out.contains("0 infeasible edges"), "{out}");
    for f in [
        "run.json",
        "summary.txt",
        "results.json",
        "results.csv",
        "timings.json",
        "success.svg",
        "oracle_calls.svg",
    ] {
        assert!(a.join(f).is_file(), "{f} missing");
    }
    let (code, _, err) = run(&b, &["--jobs", "2"]);
    assert_eq!(code, 0, "{err}");
    for f in ["results.csv", "results.json", "summary.txt"] {
        let (x, y) = (std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap());
        assert!(x == y, "{f} depends on the thread count");
    }
    // Every run is reported; solved runs end at the goal with a length ratio.
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("results.json")).unwrap()).unwrap();
    let runs = v.as_array().unwrap();
    assert_eq!(runs.len(), 60);
    let solved = runs.iter().filter(|r| r["solved"] == true).count();
    // Measured: 49 of 60 (the run is deterministic; a lattice at r = 0.55 with 1,024 nodes).
    assert!(solved >= 45, "only {solved} of 60 solved");
    for r in runs.iter().filter(|r| r["solved"] == true) {
        assert!(r["path_length"].as_f64().unwrap() > 0.0);
        // q-RRT has no goal bias: it reaches the goal through a goal attempt. RRT with OMPL's
        // goal bias can also draw the goal itself.
        if r["planner"].as_str().unwrap().starts_with("qrrt") {
            assert!(r["goal_attempts"].as_u64().unwrap() >= 1);
        }
        // Simplification is on by default: never longer than the raw path, and the path
        // reported ends at the exact goal.
        assert!(r["simplified_length"].as_f64().unwrap() <= r["path_length"].as_f64().unwrap() + 1e-6);
        let path = r["path"].as_array().unwrap();
        assert_eq!(path.last().unwrap(), &r["goal"], "{r}");
    }
}

#[test]
fn shards_merge_into_the_whole_run_byte_for_byte() {
    let whole = tmp("whole");
    // Two runs per problem: the merge keys each run by problem, planner and run.
    assert_eq!(run(&whole, &["--algo", "rrt,qrrt", "--runs", "2"]).0, 0);
    let mut dirs = Vec::new();
    for k in [3, 1, 2] {
        let dir = tmp(&format!("shard{k}"));
        let shard = format!("{k}/3");
        let (code, out, err) = run(&dir, &["--algo", "rrt,qrrt", "--runs", "2", "--shard", &shard]);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains("10 of 30 problems"), "{out}");
        dirs.push(dir.to_str().unwrap().to_string());
    }
    let merged = tmp("merged");
    let mut args = vec!["merge", "--out", merged.to_str().unwrap()];
    args.extend(dirs.iter().map(String::as_str));
    let (code, out, err) = qrrt(&args);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("merged 3 scenario shards"), "{out}");
    for f in ["run.json", "summary.txt", "results.json", "results.csv", "success.svg", "oracle_calls.svg"] {
        let (x, y) = (std::fs::read(whole.join(f)).unwrap(), std::fs::read(merged.join(f)).unwrap());
        assert!(x == y, "{f} differs between the whole run and the merged shards");
    }
    assert_eq!(results_csv(&whole).lines().count(), 121, "30 problems x 2 planners x 2 runs and a header");
    // Shards of two different runs do not merge.
    let other = tmp("other");
    assert_eq!(run(&other, &["--algo", "rrt,qrrt", "--shard", "1/3", "--seed", "9"]).0, 0);
    let (code, _, err) =
        qrrt(&["merge", "--out", merged.to_str().unwrap(), other.to_str().unwrap(), &dirs[0], &dirs[2]]);
    assert_eq!(code, 2);
    assert!(err.contains("another run") && err.lines().count() == 1, "{err}");
}

#[test]
fn scen_errors_are_one_line() {
    let out = tmp("errors");
    let dir = out.to_str().unwrap();
    let bad = out.join("bad.scen");
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec!["--shard".into(), "4/3".into()], "shard"),
        (vec!["--shard".into(), "0/3".into()], "shard"),
        (vec!["--algo".into(), "astar".into()], "astar"),
        (vec!["--max-nodes".into(), "70000".into()], "max-nodes"),
        (vec!["--goal-radius".into(), "0".into()], "goal-radius"),
    ];
    for (extra, needle) in cases {
        let extra: Vec<&str> = extra.iter().map(String::as_str).collect();
        let (code, _, err) = run(&out, &extra);
        assert_eq!(code, 2, "{extra:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{extra:?}: {err}");
    }
    // A map of another size, a missing map, a blocked start: named with the line.
    let map_dir = root().join("fixtures/lattices");
    for (text, needle) in [
        ("version 1\n0\tgen-72-r55-s7.map\t70\t72\t1\t1\t2\t2\t1.0\n", "line 2"),
        ("version 1\n0\tnowhere.map\t72\t72\t1\t1\t2\t2\t1.0\n", "nowhere.map"),
        ("version 1\n0\tblocked.map\t8\t8\t1\t1\t2\t2\t1.0\n", "blocked"),
        ("version 2\n", "version"),
    ] {
        std::fs::write(&bad, text).unwrap();
        let (code, _, err) =
            qrrt(&["scen", bad.to_str().unwrap(), "--map-dir", map_dir.to_str().unwrap(), "--out", dir]);
        assert_eq!(code, 2, "{text:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{text:?}: {err}");
    }
}

/// The logs the project writes (one experiment per problem, `--runs 2`) and a log OMPL itself
/// writes (`ompl_own_log.py`, OMPL's `Benchmark`) go through OMPL's own
/// `ompl_benchmark_statistics` (the `ompl` wheel from PyPI, in a virtual environment
/// `tools/python-venv` makes) into one SQLite database: the views Planner Arena reads have a
/// time for every planner, both logs carry OMPL's status labels, and the runs read back match
/// results.json.
#[test]
fn ompl_benchmark_statistics_reads_the_log() {
    let venv = root().join("target/venv/ompl");
    let made = Command::new(root().join("tools/python-venv")).arg(&venv).arg("ompl==2.0.1").output();
    let python = match made {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).trim().to_string(),
        Ok(o) => {
            eprintln!(
                "SKIP ompl_benchmark_statistics_reads_the_log: cannot install the ompl wheel: {}",
                String::from_utf8_lossy(&o.stderr).lines().last().unwrap_or("")
            );
            return;
        }
        Err(e) => {
            eprintln!("SKIP ompl_benchmark_statistics_reads_the_log: cannot run tools/python-venv: {e}");
            return;
        }
    };
    let dir = tmp("ompl");
    let logs = dir.join("ompl");
    let (code, out, err) = run(&dir, &["--runs", "2", "--ompl-log", logs.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("wrote 30 OMPL benchmark logs"), "{out}");
    let own = dir.join("ompl-own.log");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/ompl_own_log.py");
    // OMPL's Benchmark writes a console log into its working folder: the test's own.
    let o = Command::new(&python).arg(&script).arg(&own).current_dir(&dir).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let db = dir.join("benchmark.db");
    let _ = std::fs::remove_file(&db);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&logs).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    files.push(own);
    let stats = Path::new(&python).with_file_name("ompl_benchmark_statistics");
    let st =
        Command::new(&stats).arg("-d").arg(&db).args(&files).output().expect("run ompl_benchmark_statistics");
    assert!(
        st.status.success(),
        "{}{}",
        String::from_utf8_lossy(&st.stdout),
        String::from_utf8_lossy(&st.stderr)
    );
    let query = "import sqlite3, json, sys\n\
        c = sqlite3.connect(sys.argv[1])\n\
        q = lambda s: c.execute(s).fetchall()\n\
        print(json.dumps({\n\
          'experiments': q(\"select name, runcount, max_nodes, datetime(date) is not null, version from experiments order by id\"),\n\
          'best': q('select count(*), count(avg_total_time) from bestPlannerConfigs'),\n\
          'per_experiment': q('select count(*), count(avg_total_time) from bestPlannerConfigsPerExperiment'),\n\
          'labels': q(\"select p.name, e.description, count(*) from runs r join plannerConfigs p on p.id = r.plannerid \\\n\
              join enums e on e.name = 'status' and e.value = r.status group by 1, 2 order by 1, 2\"),\n\
          'runs': q('select p.name, count(*), sum(r.solved), sum(r.oracle_calls), sum(r.graph_states), \\\n\
              sum(r.qrrt_status = \\'complete\\') from runs r join plannerConfigs p on p.id = r.plannerid \\\n\
              where r.oracle_calls is not null group by p.name order by p.name'),\n\
        }))\n";
    let q = Command::new(&python).arg("-c").arg(query).arg(&db).output().unwrap();
    assert!(q.status.success(), "{}", String::from_utf8_lossy(&q.stderr));
    let got: serde_json::Value = serde_json::from_slice(&q.stdout).unwrap();
    let experiments = got["experiments"].as_array().unwrap();
    assert_eq!(experiments.len(), 31, "30 problems and OMPL's own experiment");
    for e in &experiments[..30] {
        assert!(e[0].as_str().unwrap().starts_with("gen-72-r55-s7-"), "{e}");
        assert_eq!((e[1].as_u64(), e[2].as_u64(), e[3].as_u64()), (Some(2), Some(1024), Some(1)), "{e}");
    }
    assert_eq!(experiments[30][0], "ompl-own-log");
    assert_eq!(experiments[30][3], 1, "SQLite parses OMPL's date too");
    // Every planner, and every planner in every experiment, has a time.
    assert_eq!(got["best"][0][0], got["best"][0][1], "{}", got["best"]);
    assert_eq!(got["best"][0][0], 4, "rrt, qrrt_adaptive, geometric_RRT, geometric_RRTConnect");
    assert_eq!(got["per_experiment"][0][0], got["per_experiment"][0][1], "{}", got["per_experiment"]);
    // OMPL's labels, from both logs: qrrt's runs are exact solutions or timeouts.
    let labels: Vec<(String, String)> = got["labels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| (l[0].as_str().unwrap().to_string(), l[1].as_str().unwrap().to_string()))
        .collect();
    assert!(labels.iter().any(|(p, l)| p.starts_with("geometric_") && l == "Exact solution"), "{labels:?}");
    for (p, l) in labels.iter().filter(|(p, _)| !p.starts_with("geometric_")) {
        assert!(l == "Exact solution" || l == "Timeout", "{p}: {l}");
    }
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap();
    let rows = got["runs"].as_array().unwrap();
    assert_eq!(rows.len(), 2, "{rows:?}");
    for row in rows {
        let name = row[0].as_str().unwrap();
        let mine: Vec<&serde_json::Value> =
            results.as_array().unwrap().iter().filter(|r| r["planner"] == name).collect();
        let sum = |k: &str| mine.iter().map(|r| r[k].as_u64().unwrap()).sum::<u64>();
        assert_eq!(row[1].as_u64().unwrap(), mine.len() as u64, "{name} runs");
        assert_eq!(mine.len(), 60, "{name}: 30 problems x 2 runs");
        assert_eq!(row[2].as_u64().unwrap(), mine.iter().filter(|r| r["solved"] == true).count() as u64);
        assert_eq!(row[3].as_u64().unwrap(), sum("oracle_calls"), "{name} oracle calls");
        assert_eq!(row[4].as_u64().unwrap(), sum("nodes"), "{name} graph states");
        assert_eq!(
            row[5].as_u64().unwrap(),
            mine.iter().filter(|r| r["status"] == "complete").count() as u64
        );
    }
}
