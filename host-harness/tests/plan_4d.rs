//! `qrrt plan --random L --dim 4` (issue 35): 4-D lattices through the same voxel planners as
//! 3-D maps, every edge checked by the f64 reference inside the run; the same seed gives the
//! same JSON.

#[allow(dead_code)] // fresh_dir: the other suites use it
mod common;

fn plan(args: &[&str]) -> serde_json::Value {
    let words: Vec<&str> = ["plan"].iter().chain(args).chain(&["--json"]).copied().collect();
    let (code, out, err) = common::qrrt(&words);
    assert!(code == 0 || code == 3, "{err}");
    serde_json::from_str(&out).expect("one JSON object")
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
