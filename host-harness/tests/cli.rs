//! The `qrrt` binary's command-line contract: exact output forms and clean errors.

use std::process::Command;

fn qrrt(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_qrrt")).args(args).output().expect("run qrrt");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn fixture(name: &str) -> String {
    format!("{}/../fixtures/lattices/{name}.map", env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("qrrt-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn map_stats_prints_one_json_object() {
    let (code, out, _) = qrrt(&["map", "stats", &fixture("walled-start")]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(v["width"], 9);
    assert_eq!(v["height"], 9);
    assert_eq!(v["blocked"], 8);
    assert_eq!(v["components"], 2);
    assert_eq!(v["largest_component"], 72);
    assert_eq!(out.trim().lines().count(), 1);
}

#[test]
fn map_random_is_deterministic_and_exact() {
    let a = tmp("a.map");
    let b = tmp("b.map");
    for p in [&a, &b] {
        let (code, _, err) = qrrt(&[
            "map",
            "random",
            "--size",
            "40",
            "--concentration",
            "0.35",
            "--seed",
            "9",
            "--out",
            p.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
    }
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let (_, out, _) = qrrt(&["map", "stats", a.to_str().unwrap()]);
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(v["blocked"], 560); // round(0.35 * 1600)
    let (code, _, err) = qrrt(&[
        "map",
        "random",
        "--size",
        "40",
        "--concentration",
        "1.5",
        "--seed",
        "9",
        "--out",
        a.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("concentration"), "{err}");
}

#[test]
fn reach_answers_in_order_and_rejects_bad_input() {
    let pairs = tmp("pairs.csv");
    std::fs::write(&pairs, "2.5,2.5,10.5,2.5\n# comment\n\n4.5,3.5,4.5,3.6\n0.5,0.5,3.5,2.5\n").unwrap();
    let (code, out, err) =
        qrrt(&["reach", "--map", &fixture("corridor"), "--pairs", pairs.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out, "1\n\n\n0\n0\n", "output line n answers input line n");
    let cases = [
        ("1,1,2\n", "expected 4"),
        ("1,1,2,zz\n", "bad number"),
        ("1,1,2,50\n", "outside the map"),
        ("1,1,2,nan\n", "not finite"),
    ];
    for (text, needle) in cases {
        std::fs::write(&pairs, text).unwrap();
        let (code, out, err) =
            qrrt(&["reach", "--map", &fixture("corridor"), "--pairs", pairs.to_str().unwrap()]);
        assert_eq!(code, 2, "{text:?}");
        assert!(out.is_empty());
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(needle) && err.contains(":1:"), "{text:?}: {err}");
    }
    // A user-given system: K = 0 leaves A's unstable mode, which is a clear error.
    std::fs::write(&pairs, "2.5,2.5,10.5,2.5\n").unwrap();
    let p = pairs.to_str().unwrap();
    let (code, _, err) = qrrt(&["reach", "--map", &fixture("corridor"), "--pairs", p, "--k", "0,0,0,0"]);
    assert_eq!(code, 2);
    assert!(err.contains("not stable"), "{err}");
    let (code, out, _) = qrrt(&[
        "reach",
        "--map",
        &fixture("corridor"),
        "--pairs",
        p,
        "--a",
        "-3,0,0,-3",
        "--b",
        "1,0,0,1",
        "--k",
        "0,0,0,0",
    ]);
    assert_eq!((code, out.as_str()), (0, "1\n"));
    let (code, _, err) = qrrt(&["reach", "--map", "/nonexistent.map", "--pairs", pairs.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("/nonexistent.map"));
}

#[test]
fn grover_json_has_the_documented_fields() {
    let (code, out, err) = qrrt(&[
        "grover",
        "--qubits",
        "10",
        "--marked",
        "5",
        "--iterations",
        "11",
        "--shots",
        "2000",
        "--seed",
        "3",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    let p_theory = v["p_theory"].as_f64().unwrap();
    assert!((p_theory - 0.99858).abs() < 1e-5);
    assert!((v["p_statevector"].as_f64().unwrap() - p_theory).abs() < 1e-5);
    assert!(v["success_frequency"].as_f64().unwrap() > 0.99);
    assert_eq!(v["oracle_calls"], 11 * 2000);
    let (_, opt, _) =
        qrrt(&["grover", "--qubits", "10", "--marked", "5", "--iterations", "optimal", "--json"]);
    let v: serde_json::Value = serde_json::from_str(opt.trim()).unwrap();
    assert_eq!(v["iterations"], 11);
    for bad in [
        vec!["grover", "--qubits", "4", "--marked", "17"],
        vec!["grover", "--qubits", "40", "--marked", "1"],
        vec!["grover", "--qubits", "4", "--marked", "1", "--iterations", "lots"],
    ] {
        let (code, _, err) = qrrt(&bad);
        assert_ne!(code, 0, "{bad:?}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn theory_prints_the_papers_quantities() {
    let (code, out, _) = qrrt(&["theory", "--qubits", "10", "--marked", "5"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(v["i_max"], 11);
    assert!(v["p_e"].as_f64().unwrap() < 0.01);
    let (code, out, _) = qrrt(&["theory", "--concentration", "0.55", "--size", "72", "--nodes", "11"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    for key in ["i_max", "p_e", "p_star", "p_star_reference", "p2_star", "p_e_lim", "p_f_bound"] {
        assert!(v[key].is_number(), "{key} missing in {v}");
    }
    assert!(v["p2_star"].as_f64() > v["p_star"].as_f64());
    for bad in [
        vec!["theory", "--concentration", "1.2", "--size", "72"],
        vec!["theory", "--concentration", "NaN", "--size", "72"],
        vec!["theory", "--qubits", "3", "--marked", "9"],
        vec!["theory", "--concentration", "0.5", "--size=-1"],
    ] {
        let (code, _, err) = qrrt(&bad);
        assert_eq!(code, 2, "{bad:?}: {err}");
        assert!(err.starts_with("qrrt: error:"), "{err}");
    }
}

#[test]
fn plan_json_is_spec_5_and_byte_identical_per_seed() {
    let args =
        ["plan", "--random", "48", "--concentration", "0.5", "--algo", "qrrt", "--seed", "21", "--json"];
    let (code, a, err) = qrrt(&args);
    assert_eq!(code, 0, "{err}");
    let (_, b, _) = qrrt(&args);
    assert_eq!(a, b, "same inputs and seed must print the same bytes");
    let v: serde_json::Value = serde_json::from_str(a.trim()).unwrap();
    for key in [
        "algorithm",
        "map",
        "seed",
        "nodes",
        "parents",
        "oracle_calls",
        "oracle_evaluations",
        "databases",
        "failed_final_checks",
        "status",
    ] {
        assert!(!v[key].is_null(), "{key} missing");
    }
    assert_eq!(v["algorithm"], "qrrt");
    assert_eq!(v["map"]["width"], 48);
    assert_eq!(v["status"], "complete");
    let nodes = v["nodes"].as_array().unwrap();
    let parents = v["parents"].as_array().unwrap();
    assert_eq!(nodes.len(), 11);
    assert_eq!(parents[0], 0);
    for (i, p) in parents.iter().enumerate().skip(1) {
        assert!((p.as_u64().unwrap() as usize) < i);
    }
    // Coordinates are the shortest decimals that round-trip the f32.
    for n in nodes {
        for c in n.as_array().unwrap() {
            let text = c.to_string();
            let x: f32 = text.parse().unwrap();
            assert_eq!(x.to_string(), text);
        }
    }
    let (_, other, _) = qrrt(&["plan", "--random", "48", "--concentration", "0.5", "--seed", "22", "--json"]);
    assert_ne!(a, other);
}

#[test]
fn plan_exit_codes_and_errors() {
    // Budget: one database cannot grow 11 nodes.
    let (code, out, _) =
        qrrt(&["plan", "--random", "32", "--concentration", "0.5", "--max-databases", "1", "--json"]);
    assert_eq!(code, 3);
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(v["status"], "budget_exhausted");
    let map = fixture("walled-start");
    let bad: &[(&[&str], &str)] = &[
        (&["plan", "--map", &map, "--start", "3.5,3.5"], "blocked"),
        (&["plan", "--map", &map, "--nodes", "100000"], "nodes"),
        (&["plan", "--map", &map, "--goal", "20,20"], "outside"),
        (&["plan", "--map", &map, "--start", "1,x"], "bad number"),
        (&["plan", "--map", "/no/such.map"], "cannot read"),
        (&["plan", "--random", "32"], "concentration"),
        (&["plan", "--map", &map, "--algo", "qfps"], "goal"),
    ];
    for (args, needle) in bad {
        let (code, out, err) = qrrt(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"));
    }
    // The L1 variant with an oracle budget: D from Eq. L1inverse (9.263 at r = 0.55, N_X = 4).
    // Under the LTI oracle points that far out are rarely reachable, so the budget may end it.
    let (code, out, err) = qrrt(&[
        "plan",
        "--random",
        "72",
        "--concentration",
        "0.55",
        "--oracle-budget",
        "4",
        "--rule",
        "l1",
        "--max-databases",
        "20",
        "--json",
    ]);
    assert!(code == 0 || code == 3, "{err}");
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert!((v["l1_distance"].as_f64().unwrap() - 9.2635).abs() < 1e-3);
    // An SVG picture of a goal run.
    let svg = tmp("plan.svg");
    let (code, _, err) = qrrt(&[
        "plan",
        "--map",
        &fixture("empty"),
        "--nodes",
        "300",
        "--start",
        "1.5,1.5",
        "--goal",
        "14,14",
        "--goal-radius",
        "1.5",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert!(
        picture.starts_with("<svg") && picture.contains("polyline") && picture.trim_end().ends_with("</svg>")
    );
}

#[test]
fn figures_and_experiment_write_their_files() {
    let out = tmp("figures");
    let o = out.to_str().unwrap();
    let (code, stdout, err) = qrrt(&["figure", "pstar", "--cases", "12", "--qubits", "8", "--out", o]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("p* = 0.0209") && stdout.contains("p2* = 0.0129"), "{stdout}");
    let (code, stdout, err) = qrrt(&[
        "figure",
        "l1",
        "--lattices",
        "2",
        "--pairs",
        "50",
        "--concentrations",
        "0.5,0.6",
        "--distances",
        "1,4",
        "--out",
        o,
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(stdout.lines().filter(|l| l.starts_with(" 0.")).count(), 4, "{stdout}");
    let (code, stdout, err) = qrrt(&[
        "experiment",
        "--size",
        "32",
        "--cases",
        "3",
        "--concentrations",
        "0.45,0.6",
        "--qubits",
        "6",
        "--out",
        o,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("  all  qrrt n=6"), "{stdout}");
    for f in [
        "pstar.svg",
        "l1_connectivity.svg",
        "oracle_calls.svg",
        "run_time.svg",
        "summary.csv",
        "results.json",
    ] {
        let text = std::fs::read_to_string(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(text.len() > 100, "{f} is nearly empty");
    }
}

#[test]
fn options_that_do_not_apply_are_refused_not_ignored() {
    let map = fixture("gen-32-r30-s1");
    let bad: &[(&[&str], &str)] = &[
        (
            &["plan", "--map", &map, "--algo", "rrt", "--rule", "exact"],
            "--rule applies to --algo qrrt or qrrt-goal or qrrt-connect or qrrt-star or pqrrt or pqrrt-connect only, not rrt",
        ),
        (&["plan", "--map", &map, "--algo", "rrt", "--qubits", "7"], "--qubits applies to"),
        (
            &["plan", "--map", &map, "--algo", "qrrt", "--waypoints", "4"],
            "--waypoints applies to --algo qfps",
        ),
        (
            &["plan", "--map", &map, "--algo", "qrrt", "--counting-bits", "5"],
            "--counting-bits applies to quantum counting",
        ),
        (
            &["plan", "--map", &map, "--algo", "qfps", "--goal", "12.5,9.5", "--k", "0,0,0,0"],
            "--a/--b/--k applies to",
        ),
        (
            &["plan", "--map", &map, "--algo", "qfps", "--goal", "12.5,9.5", "--nodes", "5"],
            "--nodes applies to",
        ),
        (&["plan", "--map", &map, "--l1-ball"], "--l1-ball without an L1 distance has no effect"),
        (&["experiment", "--rule", "l1"], "the l1 rule needs an L1 distance"),
        (&["plan", "--map", &map, "--false-positive", "1.5"], "must be in [0, 1]"),
        (&["theory", "--qubits", "3"], "--marked"),
    ];
    for (args, needle) in bad {
        let (code, out, err) = qrrt(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?}");
        assert!(err.starts_with("qrrt: error:"), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: one line, got {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn qfps_honours_the_imperfect_oracle() {
    let map = fixture("gen-32-r30-s1");
    let base = [
        "plan", "--map", &map, "--algo", "qfps", "--start", "2.5,2.5", "--goal", "12.5,9.5", "--qubits", "6",
    ];
    let (code, plain, err) = qrrt(&[&base[..], &["--json"]].concat());
    assert!(code == 0 || code == 3, "{err}");
    let (code, noisy, err) = qrrt(&[&base[..], &["--false-positive", "0.9", "--json"]].concat());
    assert!(code == 0 || code == 3, "{err}");
    let (p, n): (serde_json::Value, serde_json::Value) =
        (serde_json::from_str(plain.trim()).unwrap(), serde_json::from_str(noisy.trim()).unwrap());
    // With 90% of infeasible paths tagged feasible, far more entries are marked.
    assert!(n["marked_total"].as_u64() > p["marked_total"].as_u64(), "{p} vs {n}");
}

#[test]
fn help_is_not_an_error_and_a_closed_pipe_is_not_a_crash() {
    let (code, out, _) = qrrt(&["--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("experiment"));
    // `qrrt ... | head -c 1`: the reader goes away after one byte.
    use std::io::Read;
    let mut child = Command::new(env!("CARGO_BIN_EXE_qrrt"))
        .args(["digest", "--board", "m4f"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut one = [0u8; 1];
    child.stdout.take().unwrap().read_exact(&mut one).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{:?}", out.status);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
}

#[test]
fn reach_reads_pairs_from_standard_input() {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_qrrt"))
        .args(["reach", "--map", &fixture("corridor"), "--pairs", "-"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(b"2.5,2.5,10.5,2.5\n# c\n0.5,0.5,3.5,2.5\n").unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    assert_eq!(String::from_utf8_lossy(&out.stdout), "1\n\n0\n");
}

/// An experiment of one case per r has no standard error, and RRT has no reachable share:
/// the CSVs leave those fields empty and the table prints "-", never NaN or inf (issue 26).
#[test]
fn undefined_statistics_are_empty_never_nan() {
    let out = tmp("one-case");
    let (code, stdout, err) =
        qrrt(&["experiment", "--cases", "1", "--concentrations", "0.5", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    for text in [
        stdout,
        std::fs::read_to_string(out.join("summary.csv")).unwrap(),
        std::fs::read_to_string(out.join("timing.csv")).unwrap(),
    ] {
        assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
    }
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let rrt = csv.lines().find(|l| l.contains(",rrt,")).unwrap();
    // se_oracle_calls (one case) and reachable_share (RRT) are empty fields.
    let fields: Vec<&str> = rrt.split(',').collect();
    assert_eq!((fields[5], fields[10]), ("", ""), "{rrt}");
}
