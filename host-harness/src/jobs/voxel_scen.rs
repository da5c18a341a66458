//! `qrrt scen FILE.3dscen`: Moving AI 3-D scenarios (SPEC 7) with the voxel planners
//! ([`super::voxel`]), results the way `qrrt scen` writes them (its columns, then `start_z`
//! and `goal_z`), and a summary by planner.

use super::experiment::case_seed;
use super::voxel::{plan_once, runs, VoxelPlanConfig, VoxelRun, VoxelRunError};
use crate::io::voxels::{HostVoxels, VoxelProblem};
use crate::jobs::run_table::{self, Columns, RunRow, RunSample};
use crate::planning::Algo;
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
    if let Some(bad) = cfg.algos.iter().find(|a| !runs(**a, false)) {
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

/// The summary rows, in planner order: calls to the first solution (all calls when unsolved)
/// and the path measure, the final path's length over the optimal cost.
pub fn summarize(algos: &[Algo], results: &[VoxelScenResult]) -> Vec<RunRow> {
    algos
        .iter()
        .map(|a| {
            let runs: Vec<RunSample> = results
                .iter()
                .filter(|r| r.plan.planner == a.name())
                .map(|r| RunSample {
                    // An anytime planner's calls to its first solution, comparable with the
                    // others'; its run goes on to the budget to shorten the path.
                    calls: r.plan.first_solution_calls.unwrap_or(r.plan.oracle_calls),
                    solved: r.plan.solved,
                    time_s: r.plan.time_s,
                    length: r.plan.path_length.filter(|_| r.optimal > 0.0).map(|l| l / r.optimal),
                })
                .collect();
            run_table::row(a.name(), &runs)
        })
        .collect()
}

/// The summary as a text table.
pub fn table(title: &str, rows: &[RunRow]) -> String {
    run_table::table(title, Columns { time_digits: 4, length_header: "length/opt", length_width: 13 }, rows)
}

/// `qrrt scen`'s CSV columns (`path_length` the sum of the legs' curve lengths, SPEC 6), then
/// `start_z`, `goal_z`, `connect_calls` (q-RRT-Connect's classical connection steps) and
/// `euclidean_length` (the path's polyline length).
pub fn csv(results: &[VoxelScenResult]) -> String {
    let mut out = String::from(
        "index,line,bucket,map,start_x,start_y,goal_x,goal_y,optimal,planner,seed,solved,status,oracle_calls,\
         oracle_evaluations,nodes,goal_attempts,path_length,length_ratio,infeasible_edges,simplified_length,\
         simplified_ratio,simplify_oracle_calls,run,start_z,goal_z,connect_calls,euclidean_length\n",
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6}"));
    for r in results {
        let p = &r.plan;
        let ratio = p.path_length.filter(|_| r.optimal > 0.0).map(|l| l / r.optimal);
        out += &format!(
            "{},{},0,{},{},{},{},{},{:.6},{},{},{},{},{},{},{},0,{},{},{},,,0,{},{},{},{},{}\n",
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
            p.connect_calls.map_or(String::new(), |c| c.to_string()),
            opt(p.euclidean_length)
        );
    }
    out
}
