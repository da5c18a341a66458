//! The registry against the surfaces: every planner the registry lists runs on each surface it
//! names (the plane, a 3-D map, the kinematic chain; the Python callback space is walked by
//! `python/tests/test_space.py`), keeps its call budget, returns only edges the `f64`
//! reference accepts, and accounts for its calls by kind where it reports kinds; every
//! planner it does not list there is refused in one line.

use qrrt_harness::jobs::chain::{self, ChainConfig};
use qrrt_harness::planning::registry::{self, Surface, PLANNERS};
use std::process::Command;

fn qrrt(args: &[String]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_qrrt")).args(args).output().expect("run qrrt");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn fixtures() -> String {
    format!("{}/../fixtures", env!("CARGO_MANIFEST_DIR"))
}

/// The calls a plan may spend: the anytime planners spend all of it.
fn budget(p: &registry::Planner) -> u64 {
    if p.name.ends_with("star") {
        3_000
    } else {
        200_000
    }
}

/// `qrrt plan` with `p` on `map` from `start` (to `goal` when it needs one), as JSON.
fn plan(p: &registry::Planner, map: &str, start: &str, goal: &str) -> (i32, String, String) {
    let mut args: Vec<String> =
        ["plan", "--map", map, "--algo", p.name, "--start", start, "--json", "--seed", "3"]
            .iter()
            .map(|s| s.to_string())
            .collect();
    args.extend(["--max-oracle-calls".to_string(), budget(p).to_string()]);
    if p.needs_goal {
        args.extend(["--goal".to_string(), goal.to_string()]);
    } else {
        args.extend(["--nodes".to_string(), "20".to_string()]);
    }
    if p.quantum {
        args.extend(["--qubits".to_string(), "6".to_string()]);
    }
    qrrt(&args)
}

/// SPEC 6's accounting by kind, for the planners whose every call is a round's, a direct
/// attempt's, a goal attempt's or a setup check's (`setup`: 2 over a space, 0 on the plane):
/// they add up to the plan's calls.
fn check_kinds(name: &str, json: &serde_json::Value, setup: u64) {
    let Some(rounds) = json["rounds"].as_object() else { return };
    if !matches!(name, "qrrt-connect" | "qrrt-goal") {
        return;
    }
    let kinds: u64 = rounds.values().map(|k| k["oracle_calls"].as_u64().unwrap_or(0)).sum();
    let direct = json["direct_attempts"].as_u64().unwrap_or(0);
    let goal = json["goal_attempts"].as_u64().unwrap_or(0);
    let greedy = json["greedy_calls"].as_u64().unwrap_or(0);
    assert_eq!(json["oracle_calls"].as_u64(), Some(setup + kinds + direct + goal + greedy), "{name}: {json}");
    if let Some(b) = rounds.get("bridge") {
        let (calls, it, q) =
            (b["oracle_calls"].as_u64(), b["iterates"].as_u64(), b["check_queries"].as_u64());
        assert_eq!(calls, Some(3 * it.unwrap_or(0) + q.unwrap_or(0)), "{name}: a bridge iterate is 3 calls");
    }
}

#[test]
fn every_planner_runs_on_every_surface_the_registry_names_and_nowhere_else() {
    let lattice = format!("{}/lattices/empty.map", fixtures());
    let voxels = format!("{}/voxels/building-16.3dmap", fixtures());
    for p in &PLANNERS {
        for (surface, map, start, goal, setup) in [
            (Surface::Plane, &lattice, "1.5,1.5", "13.5,13.5", 0),
            (Surface::Space, &voxels, "1.5,1.5,1.5", "6.5,6.5,1.5", 2),
        ] {
            let (code, out, err) = plan(p, map, start, goal);
            if !p.surfaces.contains(&surface) {
                assert_eq!(code, 2, "{} on {surface:?} is refused: {err}", p.name);
                assert_eq!(err.lines().count(), 1, "{}: one line: {err}", p.name);
                continue;
            }
            assert!(code == 0 || code == 3, "{} on {surface:?}: exit {code}: {err}", p.name);
            let json: serde_json::Value = serde_json::from_str(out.trim()).expect("plan --json");
            let calls = json["oracle_calls"].as_u64().expect("oracle_calls");
            let overrun = json["budget_overrun"].as_u64().unwrap_or(0);
            assert!(calls <= budget(p) + overrun, "{} on {surface:?}: {calls} calls", p.name);
            assert_eq!(json["infeasible_edges"].as_u64(), Some(0), "{} on {surface:?}", p.name);
            assert_eq!(json["status"], "complete", "{} on {surface:?} solves the fixture", p.name);
            check_kinds(p.name, &json, setup);
        }
    }
}

#[test]
fn every_goal_planner_over_a_space_runs_on_the_chain() {
    let algos: Vec<_> = registry::goal_planners(Surface::Space).map(|p| p.algo).collect();
    assert!(algos.len() >= 7, "{algos:?}");
    let cfg = ChainConfig {
        links: 6,
        algos,
        runs: 1,
        seed: 4,
        max_oracle_calls: 3_000,
        max_nodes: 4096,
        qubits: 5,
        time_limit: None,
        goal_bias: None,
        range: None,
        linear: false,
        greedy: false,
    };
    let runs = chain::run_all(&cfg, &|| {}).expect("the chain runs every goal planner");
    assert_eq!(runs.len(), cfg.algos.len());
    for r in &runs {
        assert_eq!(r.infeasible_edges, 0, "{}", r.planner);
        assert!(r.oracle_calls <= cfg.max_oracle_calls, "{}: {} calls", r.planner, r.oracle_calls);
    }
    for p in PLANNERS.iter().filter(|p| !p.surfaces.contains(&Surface::Space)) {
        assert!(!chain::runs(p.algo), "{} is lattice-only", p.name);
    }
}
