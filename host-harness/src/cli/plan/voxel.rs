//! `qrrt plan` on a 3-D voxel map (`--map X.3dmap`, or `--random L --dim 3`): the space
//! planners over the kernel's voxel lattice (SPEC 7). Options that only the plane
//! has are refused in one line.

use super::{Algo, Outcome, PlanArgs};
use crate::cli::{write_file, Failure};
use qrrt_harness::io::voxel_svg::{self, Overlay};
use qrrt_harness::io::voxels::{self, HostVoxels};
use qrrt_harness::jobs::voxel::{plan_once, reference_of, runs, table, VoxelPlanConfig, VoxelRun};
use qrrt_harness::jobs::voxel_experiment::start_in_largest;
use qrrt_harness::planning::registry::{self, Surface};
use qrrt_kernel::planner::qfps::PathCount;
use qrrt_kernel::planner::{Budget, FILL_TREE};
use qrrt_kernel::space::planners::qconnect::QconnectRounds;
use qrrt_kernel::space::planners::qfps::SpaceQfpsConfig;
use qrrt_kernel::voxel::generate::random_voxels;
use qrrt_kernel::Rng;
use serde::Serialize;

/// Each goal run's tree cap when `--nodes` is not given (`qrrt scen`'s default).
const GOAL_TREE_CAP: usize = 16_384;

/// The first plane-only option given, named.
fn plane_only(a: &PlanArgs) -> Option<&'static str> {
    let given = [
        (
            a.rule.is_some_and(|r| !r.is_model_free()),
            "--rule (D-dimensional maps take adaptive, exact, counting or bbht: the others are 2-D fits)",
        ),
        (a.metric.is_some(), "--metric"),
        (a.goal_radius.is_some(), "--goal-radius (a 3-D goal is reached exactly)"),
        (
            a.l1_distance.is_some() || a.oracle_budget.is_some() || a.l1_ball || a.l1_near.is_some(),
            "L1 sampling",
        ),
        (a.coefficients.is_some(), "--coefficients"),
        (a.no_final_check, "--no-final-check"),
        (
            a.max_databases.is_some() || a.max_samples.is_some(),
            "--max-databases and --max-samples (use --max-oracle-calls)",
        ),
        (a.bias_design.is_some(), "--bias-design"),
        (a.amplified_insert, "--amplified-insert"),
        (a.simplify || a.no_simplify || a.max_simplify_calls.is_some(), "--simplify"),
        (a.workers.is_some(), "--workers"),
        (a.false_positive != 0.0 || a.false_negative != 0.0, "--false-positive and --false-negative"),
        (a.system.given(), "--a, --b and --k (SPEC 7's closed loop is diag(-2.7, -4, -2.7))"),
    ];
    given.iter().find(|(on, _)| *on).map(|(_, name)| *name)
}

/// Where a `D`-dimensional point fails: outside the box or in a blocked voxel.
fn check_point<const D: usize>(grid: &HostVoxels<D>, flag: &str, p: &[f32; D]) -> Result<(), Failure> {
    let inside = p.iter().zip(grid.dims()).all(|(&c, l)| c >= 0.0 && c < l as f32);
    let coords = p.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(",");
    if !inside {
        return Err(format!("{flag} {coords} lies outside the {} map", sides(&grid.dims(), " x ")).into());
    }
    if !grid.point_is_free(p) {
        return Err(format!("{flag} {coords} lies in a blocked voxel").into());
    }
    Ok(())
}

/// A box's sides joined by `sep`.
fn sides(dims: &[u32], sep: &str) -> String {
    dims.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(sep)
}

/// The JSON of a 3-D (or 4-D) plan.
#[derive(Serialize)]
struct VoxelPlanReport<'a> {
    map: Vec<u32>,
    start: Vec<f32>,
    goal: Option<Vec<f32>>,
    #[serde(flatten)]
    run: &'a qrrt_harness::jobs::voxel::VoxelRun,
}

/// The largest side of a `--random L --dim D` lattice: at most the plane's 4096^2 cells.
fn max_random_side(dim: usize) -> u32 {
    if dim == 3 {
        voxels::MAX_RANDOM_SIDE_3D
    } else {
        voxels::MAX_RANDOM_SIDE_4D
    }
}

/// `--random L --dim D`'s lattice, drawn with the run's generator.
fn random_grid<const D: usize>(a: &PlanArgs, l: u32, rng: &mut Rng) -> Result<HostVoxels<D>, Failure> {
    let r = a.concentration.ok_or("--random needs --concentration r")?;
    let max = max_random_side(D);
    if l == 0 || l > max {
        return Err(format!("--random {l} --dim {D}: the side must be in [1, {max}]").into());
    }
    let mut g = voxels::voxels([l; D]).map_err(|e| format!("--random {l} --dim {D}: {e}"))?;
    let generator = a.generator.unwrap_or(crate::cli::args::GeneratorArg::Exact).into();
    random_voxels(&mut g, [l; D], r, generator, rng).map_err(|e| format!("--random {l}: {e}"))?;
    Ok(g)
}

/// Run one 3-D plan on `given` (else on `--map` or `--random L --dim 3`), or one 4-D plan on
/// `--random L --dim 4`.
pub fn outcome(
    a: &PlanArgs,
    given: Option<&HostVoxels<3>>,
    stop: Option<qrrt_harness::planning::StopFlag>,
) -> Result<Outcome, Failure> {
    let dim = if given.is_none() && a.dim == Some(4) { 4 } else { 3 };
    if let Some(name) = plane_only(a) {
        return Err(format!("{name}: not on a {dim}-D map").into());
    }
    if !runs(a.algo, true) {
        let names = registry::names(Surface::Space);
        return Err(format!("--algo {}: {dim}-D maps run {names}", a.algo.name()).into());
    }
    let mut rng = Rng::seed_from_u64(a.seed);
    if dim == 4 {
        if a.svg.is_some() {
            return Err("--svg draws 2-D and 3-D runs (three projections); a 4-D run has no picture".into());
        }
        let l = a.random.ok_or("--dim 4 needs --random L")?;
        let grid = random_grid::<4>(a, l, &mut rng)?;
        let (run, start, goal) = plan_on(a, &grid, &mut rng, stop)?;
        return finish(&grid.dims(), &run, &start, goal.as_ref().map(|g| g.as_slice()));
    }
    if let Some(path) = &a.svg {
        crate::cli::out_file(path)?;
    }
    let loaded;
    let grid = match (given, &a.map, a.random) {
        (Some(g), _, _) => g,
        (None, Some(path), _) => {
            loaded = voxels::load_3dmap(path)?;
            &loaded
        }
        (None, None, Some(l)) => {
            loaded = random_grid::<3>(a, l, &mut rng)?;
            &loaded
        }
        (None, None, None) => return Err("give --map FILE or --random L".into()),
    };
    let (run, start, goal) = plan_on(a, grid, &mut rng, stop)?;
    if let Some(path) = &a.svg {
        draw(path, grid, &run, start, goal)?;
    }
    finish(&grid.dims(), &run, &start, goal.as_ref().map(|g| g.as_slice()))
}

/// A run with its start and goal.
type Planned<const D: usize> = (VoxelRun, [f32; D], Option<[f32; D]>);

/// The plan itself on a `D`-dimensional lattice: its start (given, or a random voxel of the
/// largest component) and goal, checked, and the run.
fn plan_on<const D: usize>(
    a: &PlanArgs,
    grid: &HostVoxels<D>,
    rng: &mut Rng,
    stop: Option<qrrt_harness::planning::StopFlag>,
) -> Result<Planned<D>, Failure> {
    let start = match &a.start {
        Some(c) => c.voxel::<D>("--start")?,
        None => start_in_largest(grid, rng).map_err(|e| e.to_string())?.0,
    };
    check_point(grid, "--start", &start)?;
    let goal = a.goal.as_ref().map(|c| c.voxel::<D>("--goal")).transpose()?;
    if let Some(g) = &goal {
        check_point(grid, "--goal", g)?;
    }
    // Of the voxel planners (checked by the caller), only rrt and qrrt grow a tree without a goal.
    let goal_directed = !matches!(a.algo, Algo::Rrt | Algo::Qrrt);
    if goal_directed && goal.is_none() {
        let names = ["x", "y", "z", "w"];
        return Err(format!("--algo {} needs --goal {}", a.algo.name(), names[..D.min(4)].join(",")).into());
    }
    let qubits = a.qubits.unwrap_or(9);
    if qubits > qrrt_harness::planning::MAX_PLAN_QUBITS {
        return Err(format!("--qubits {qubits} is over {}", qrrt_harness::planning::MAX_PLAN_QUBITS).into());
    }
    let (nodes, max_nodes) = match (goal, a.nodes) {
        (Some(_), cap) => (FILL_TREE, cap.unwrap_or(GOAL_TREE_CAP)),
        (None, m) => (m.unwrap_or(11), m.unwrap_or(11)),
    };
    if max_nodes == 0 || max_nodes > usize::from(u16::MAX) {
        return Err(format!("--nodes {max_nodes}: must be in [1, {}]", u16::MAX).into());
    }
    let bits = a.counting_bits.unwrap_or(7);
    let cfg = VoxelPlanConfig {
        max_oracle_calls: a.max_oracle_calls.unwrap_or(Budget::default().oracle_calls),
        nodes,
        max_nodes,
        qubits,
        time_limit: a.time_limit.map(f64::from),
        goal_bias: a.goal_bias,
        range: if a.no_range { Some(f32::INFINITY) } else { a.range },
        search: super::quantum_goal_search(a.rule, bits)?,
        qfps: {
            let d = SpaceQfpsConfig::default();
            SpaceQfpsConfig {
                waypoints: a.waypoints.unwrap_or(d.waypoints),
                deviation: a.deviation.unwrap_or(d.deviation),
                count: if a.exact_count { PathCount::Exact } else { PathCount::Counting { bits } },
                ..d
            }
        },
        stop,
        rounds: QconnectRounds {
            interleave: super::interleave(a.bridge_percent, a.bridge_every),
            direct: !a.no_direct,
            greedy: a.greedy_connect,
        },
    };
    let t = table(grid)?;
    let run = plan_once(grid, &t, &reference_of(grid), start, goal, a.algo, &cfg, a.seed)?;
    Ok((run, start, goal))
}

/// `--svg` of a 3-D run: three projections.
fn draw(
    path: &std::path::Path,
    grid: &HostVoxels<3>,
    run: &VoxelRun,
    start: [f32; 3],
    goal: Option<[f32; 3]>,
) -> Result<(), Failure> {
    let point = |v: &Vec<f32>| [v.first(), v.get(1), v.get(2)].map(|c| c.copied().unwrap_or(0.0));
    let nodes: Vec<[f32; 3]> = run.path.iter().map(point).collect();
    let overlay = if run.parents.is_empty() {
        Overlay { path: nodes, start: Some(start), goal, ..Overlay::default() }
    } else {
        let edges = run
            .parents
            .iter()
            .zip(&nodes)
            .skip(1)
            .filter_map(|(&p, &c)| nodes.get(usize::from(p)).map(|&q| (q, c)))
            .collect();
        Overlay { edges, start: Some(start), goal, ..Overlay::default() }
    };
    let title = format!(
        "{} on {}: {} oracle calls, status {}",
        run.planner,
        sides(&grid.dims(), " x "),
        run.oracle_calls,
        run.status.as_str()
    );
    write_file(path, voxel_svg::render(grid, &overlay, &title).as_bytes())
}

/// The JSON, the summary line and the verdict of a run.
fn finish(dims: &[u32], run: &VoxelRun, start: &[f32], goal: Option<&[f32]>) -> Result<Outcome, Failure> {
    let report =
        VoxelPlanReport { map: dims.to_vec(), start: start.to_vec(), goal: goal.map(<[f32]>::to_vec), run };
    let json = serde_json::to_string(&report)?;
    let summary = format!(
        "{} on {}: {} nodes, {} oracle calls ({} mask evaluations), status {}{}{}",
        run.planner,
        sides(dims, "x"),
        run.nodes,
        run.oracle_calls,
        run.oracle_evaluations,
        run.status.as_str(),
        run.path_length
            .map(|l| format!(", path of {} nodes, length {l:.3}", run.path.len()))
            .unwrap_or_default(),
        run.reachable_share.map(|p| format!(", reachable share {p:.4}")).unwrap_or_default()
    );
    let after = (run.infeasible_edges > 0).then(|| {
        format!("{} edges fail the f64 reference: a kernel bug, please report it", run.infeasible_edges)
    });
    Ok(Outcome { json, summary, complete: run.solved, after })
}
