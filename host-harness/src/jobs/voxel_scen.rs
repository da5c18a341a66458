//! `qrrt scen FILE.3dscen`: Moving AI 3-D scenarios (SPEC 7) with the voxel planners
//! ([`super::voxel`]), results the way `qrrt scen` writes them (its columns, then `start_z`
//! and `goal_z`), and a summary by planner.

use super::experiment::case_seed;
use super::voxel::{plan_once, VoxelPlanConfig, VoxelRun, VoxelRunError, VOXEL_ALGOS};
use crate::io::voxels::{HostVoxels, VoxelProblem};
use crate::planning::Algo;
use crate::stats::median;
use rayon::prelude::*;
use serde::Serialize;

/// One scenario job's settings.
#[derive(Debug, Clone)]
pub struct VoxelScenConfig {
    /// Planners, in order (goal planners: rrt, rrt-connect, qrrt-goal, qrrt-connect).
    pub algos: Vec<Algo>,
    /// Runs per problem and planner.
    pub runs: usize,
    /// Master seed.
    pub seed: u64,
    /// Each plan's settings.
    pub plan: VoxelPlanConfig,
}

/// One run of one problem: the problem, then the plan.
#[derive(Debug, Clone, Serialize)]
pub struct VoxelScenResult {
    /// Problem index (0-based, file order).
    pub index: usize,
    /// Its line in the file.
    pub line: usize,
    /// The map's file name.
    pub map: String,
    /// Start voxel.
    pub start: [u32; 3],
    /// Goal voxel.
    pub goal: [u32; 3],
    /// The file's optimal cost.
    pub optimal: f64,
    /// Run (0-based).
    pub run: usize,
    /// The plan.
    #[serde(flatten)]
    pub plan: VoxelRun,
}

fn name_hash(algo: Algo) -> u64 {
    algo.name()
        .bytes()
        .fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3))
}

fn centre(v: [u32; 3]) -> [f32; 3] {
    v.map(|c| c as f32 + 0.5)
}

/// Every (problem, planner, run), in that order whatever the thread count; `tick` once per run.
pub fn run_all(
    grid: &HostVoxels<3>,
    map: &str,
    problems: &[(usize, VoxelProblem)],
    cfg: &VoxelScenConfig,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<VoxelScenResult>, VoxelRunError> {
    if let Some(bad) = cfg.algos.iter().find(|a| !VOXEL_ALGOS.contains(a) || **a == Algo::Qrrt) {
        return Err(VoxelRunError::Algo(bad.name()));
    }
    let table = super::voxel::table(grid)?;
    let refv = super::voxel::reference_of(grid);
    let jobs: Vec<(usize, Algo, usize)> = problems
        .iter()
        .enumerate()
        .flat_map(|(j, _)| cfg.algos.iter().flat_map(move |&a| (0..cfg.runs).map(move |r| (j, a, r))))
        .collect();
    jobs.par_iter()
        .map(|&(j, algo, run)| {
            let (index, p) = &problems[j];
            let seed = case_seed(cfg.seed ^ name_hash(algo), *index, run);
            let plan =
                plan_once(grid, &table, &refv, centre(p.start), Some(centre(p.goal)), algo, &cfg.plan, seed);
            tick();
            Ok(VoxelScenResult {
                index: *index,
                line: p.line,
                map: map.to_string(),
                start: p.start,
                goal: p.goal,
                optimal: p.optimal,
                run,
                plan: plan?,
            })
        })
        .collect()
}

/// One planner's summary row.
#[derive(Debug, Clone, Serialize)]
pub struct VoxelRow {
    /// Planner.
    pub planner: String,
    /// Runs.
    pub runs: usize,
    /// Solved runs.
    pub solved: usize,
    /// Median oracle calls over all runs.
    pub median_calls: f64,
    /// Median oracle calls over the solved runs.
    pub median_calls_solved: f64,
    /// Median wall time per run, seconds.
    pub median_time_s: f64,
    /// Median of path length over the file's optimal cost (solved runs).
    pub median_length_ratio: f64,
}

/// The summary rows, in planner order.
pub fn summarize(algos: &[Algo], results: &[VoxelScenResult]) -> Vec<VoxelRow> {
    algos
        .iter()
        .map(|a| {
            let mine: Vec<&VoxelScenResult> = results.iter().filter(|r| r.plan.planner == a.name()).collect();
            let solved: Vec<&&VoxelScenResult> = mine.iter().filter(|r| r.plan.solved).collect();
            VoxelRow {
                planner: a.name().to_string(),
                runs: mine.len(),
                solved: solved.len(),
                median_calls: median(mine.iter().map(|r| r.plan.oracle_calls as f64).collect()),
                median_calls_solved: median(solved.iter().map(|r| r.plan.oracle_calls as f64).collect()),
                median_time_s: median(mine.iter().map(|r| r.plan.time_s).collect()),
                median_length_ratio: median(
                    solved
                        .iter()
                        .filter(|r| r.optimal > 0.0)
                        .filter_map(|r| r.plan.path_length.map(|l| l / r.optimal))
                        .collect(),
                ),
            }
        })
        .collect()
}

/// The summary as a text table.
pub fn table(title: &str, rows: &[VoxelRow]) -> String {
    let mut out = format!(
        "{title}\n{:<14} {:>5} {:>7} {:>13} {:>16} {:>11} {:>13}\n",
        "planner", "runs", "solved", "median calls", "median (solved)", "median s", "length/opt"
    );
    for r in rows {
        out += &format!(
            "{:<14} {:>5} {:>6.0}% {:>13.0} {:>16.0} {:>11.4} {:>13.3}\n",
            r.planner,
            r.runs,
            100.0 * r.solved as f64 / r.runs.max(1) as f64,
            r.median_calls,
            r.median_calls_solved,
            r.median_time_s,
            r.median_length_ratio
        );
    }
    out
}

/// `qrrt scen`'s CSV columns, then `start_z`, `goal_z` and `connect_calls` (q-RRT-Connect's
/// classical connection steps).
pub fn csv(results: &[VoxelScenResult]) -> String {
    let mut out = String::from(
        "index,line,bucket,map,start_x,start_y,goal_x,goal_y,optimal,planner,seed,solved,status,oracle_calls,\
         oracle_evaluations,nodes,goal_attempts,path_length,length_ratio,infeasible_edges,simplified_length,\
         simplified_ratio,simplify_oracle_calls,run,start_z,goal_z,connect_calls\n",
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6}"));
    for r in results {
        let p = &r.plan;
        let ratio = p.path_length.filter(|_| r.optimal > 0.0).map(|l| l / r.optimal);
        out += &format!(
            "{},{},0,{},{},{},{},{},{:.6},{},{},{},{},{},{},{},0,{},{},{},,,0,{},{},{},{}\n",
            r.index,
            r.line,
            r.map,
            r.start[0],
            r.start[1],
            r.goal[0],
            r.goal[1],
            r.optimal,
            p.planner,
            p.seed,
            p.solved,
            p.status.as_str(),
            p.oracle_calls,
            p.oracle_evaluations,
            p.nodes,
            opt(p.path_length),
            opt(ratio),
            p.infeasible_edges,
            r.run,
            r.start[2],
            r.goal[2],
            p.connect_calls.map_or(String::new(), |c| c.to_string())
        );
    }
    out
}
