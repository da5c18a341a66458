//! `qrrt scen` on a 3-D scenario end to end: the same results on any thread count, and its
//! OMPL logs through `ompl_benchmark_statistics` into one database whose runs match
//! results.json (skipped when the `ompl` wheel cannot install).

mod common;

use common::qrrt;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Run the 3-D fixture scenario into `out` with extra arguments.
fn run(out: &Path, extra: &[&str]) -> (i32, String, String) {
    let scen = root().join("fixtures/voxels/building-16.3dscen");
    let mut args = vec!["scen", scen.to_str().unwrap(), "--algo", "rrt,rrt-connect,qrrt-goal,qrrt-connect"];
    args.extend_from_slice(&["--runs", "2", "--out", out.to_str().unwrap()]);
    args.extend_from_slice(extra);
    qrrt(&args)
}

#[test]
fn three_d_scen_does_not_depend_on_threads() {
    let (a, b) = (common::fresh_dir("scen-voxel", "one"), common::fresh_dir("scen-voxel", "two"));
    let (c1, o1, e1) = run(&a, &["--jobs", "1"]);
    let (c2, _, e2) = run(&b, &["--jobs", "2"]);
    assert_eq!((c1, c2), (0, 0), "{e1}{e2}");
    assert!(o1.contains("0 infeasible edges"), "{o1}");
    let csv = |d: &Path| std::fs::read_to_string(d.join("results.csv")).unwrap();
    assert_eq!(csv(&a), csv(&b));
    assert_eq!(csv(&a).lines().count(), 1 + 8 * 4 * 2, "8 problems, 4 planners, 2 runs");
}

#[test]
fn three_d_ompl_logs_go_through_ompl_benchmark_statistics() {
    let venv = root().join("target/venv/ompl");
    let made = Command::new(root().join("tools/python-venv")).arg(&venv).arg("ompl==2.0.1").output();
    let python = match made {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).trim().to_string(),
        Ok(o) => {
            let why = String::from_utf8_lossy(&o.stderr).lines().last().unwrap_or("").to_string();
            eprintln!("SKIP three_d_ompl_logs_go_through_ompl_benchmark_statistics: cannot install the ompl wheel: {why}");
            return;
        }
        Err(e) => {
            eprintln!("SKIP three_d_ompl_logs_go_through_ompl_benchmark_statistics: cannot run tools/python-venv: {e}");
            return;
        }
    };
    let dir = common::fresh_dir("scen-voxel", "ompl");
    let logs = dir.join("logs");
    let (code, out, err) = run(&dir, &["--ompl-log", logs.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("wrote 8 OMPL benchmark logs"), "{out}");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&logs).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    let db = dir.join("benchmark.db");
    let stats = Path::new(&python).with_file_name("ompl_benchmark_statistics");
    let st =
        Command::new(&stats).arg("-d").arg(&db).args(&files).output().expect("run ompl_benchmark_statistics");
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let query = "import sqlite3, json, sys\n\
        c = sqlite3.connect(sys.argv[1])\n\
        q = lambda s: c.execute(s).fetchall()\n\
        print(json.dumps({\n\
          'experiments': q('select count(*), sum(start_z is not null and goal_z is not null) from experiments'),\n\
          'best': q('select count(*), count(avg_total_time) from bestPlannerConfigs'),\n\
          'runs': q('select p.name, count(*), sum(r.solved), sum(r.oracle_calls), sum(r.graph_states) \\\n\
              from runs r join plannerConfigs p on p.id = r.plannerid group by p.name order by p.name'),\n\
        }))\n";
    let q = Command::new(&python).arg("-c").arg(query).arg(&db).output().unwrap();
    assert!(q.status.success(), "{}", String::from_utf8_lossy(&q.stderr));
    let got: serde_json::Value = serde_json::from_slice(&q.stdout).unwrap();
    assert_eq!(got["experiments"][0], serde_json::json!([8, 8]), "{got}");
    assert_eq!(got["best"][0], serde_json::json!([4, 4]), "every planner has a time: {got}");
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap();
    let rows = got["runs"].as_array().unwrap();
    assert_eq!(rows.len(), 4, "{rows:?}");
    for row in rows {
        let name = row[0].as_str().unwrap();
        let mine: Vec<&serde_json::Value> =
            results.as_array().unwrap().iter().filter(|r| r["planner"] == name).collect();
        let sum = |k: &str| mine.iter().map(|r| r[k].as_u64().unwrap()).sum::<u64>();
        assert_eq!(row[1].as_u64().unwrap(), 16, "{name}: 8 problems x 2 runs");
        assert_eq!(row[2].as_u64().unwrap(), mine.iter().filter(|r| r["solved"] == true).count() as u64);
        assert_eq!(row[3].as_u64().unwrap(), sum("oracle_calls"), "{name} oracle calls");
        assert_eq!(row[4].as_u64().unwrap(), sum("nodes"), "{name} graph states");
    }
}
