//! `qrrt plan --random L --dim 4` (issue 35): 4-D lattices through the same voxel planners as
//! 3-D maps, every edge checked by the f64 reference inside the run; the same seed gives the
//! same JSON.

use std::process::Command;

fn plan(args: &[&str]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_qrrt"))
        .arg("plan")
        .args(args)
        .arg("--json")
        .output()
        .expect("run qrrt");
    assert!(out.status.code().is_some_and(|c| c == 0 || c == 3), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

#[test]
fn four_dimensional_plans_pass_the_reference() {
    let mut solved = 0;
    for seed in ["1", "2", "3", "4", "5", "6"] {
        for algo in ["rrt", "qrrt", "rrt-connect", "qrrt-connect"] {
            let mut args =
                vec!["--random", "9", "--dim", "4", "--concentration", "0.3", "--algo", algo, "--seed", seed];
            if algo.ends_with("connect") {
                args.extend([
                    "--start",
                    "0.5,0.5,0.5,0.5",
                    "--goal",
                    "8.5,8.5,8.5,8.5",
                    "--generator",
                    "authors",
                ]);
            } else {
                args.extend(["--nodes", "30"]);
            }
            let v = plan(&args);
            assert_eq!(v["map"], serde_json::json!([9, 9, 9, 9]));
            assert_eq!(v["infeasible_edges"], 0, "{algo} seed {seed}");
            solved += usize::from(v["solved"] == true);
            assert_eq!(plan(&args), v, "{algo} seed {seed}: the same seed, the same run");
        }
    }
    assert!(solved >= 18, "only {solved} of 24 4-D plans solved");
}
