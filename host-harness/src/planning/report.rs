//! What a plan answers: the SPEC 5 report, with SPEC 6's paths and the rounds by kind.

use super::*;

use qrrt_kernel::planner::qround::KindStats;
use qrrt_kernel::planner::Status;
use qrrt_kernel::space::planners::qconnect::SpaceQconnectStats;
use serde::{Serialize, Serializer};
use std::collections::BTreeMap;

/// `{"width", "height"}` of SPEC 5.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct MapSize {
    /// `W`.
    pub width: u32,
    /// `H`.
    pub height: u32,
}

pub(super) fn is_zero(v: &u64) -> bool {
    *v == 0
}

/// Serialize a kernel [`Status`] as its SPEC 5 spelling (serde `serialize_with`).
pub fn status_name<S: Serializer>(s: &Status, ser: S) -> Result<S::Ok, S::Error> {
    ser.serialize_str(s.as_str())
}

/// Read a status back from its SPEC 5 spelling.
pub fn status_from_name<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Status, D::Error> {
    let name = <String as serde::Deserialize>::deserialize(d)?;
    [Status::Complete, Status::TreeFull, Status::BudgetExhausted, Status::GoalUnreachable]
        .into_iter()
        .find(|s| s.as_str() == name)
        .ok_or_else(|| serde::de::Error::custom(format!("unknown status {name:?}")))
}

/// SPEC 5's object plus extras.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PlanReport {
    /// `qrrt`, `rrt` or `qfps`.
    pub algorithm: Algo,
    /// Map size.
    pub map: MapSize,
    /// Seed of the run.
    pub seed: u64,
    /// Tree nodes (root first); for q-FPS the measured path's waypoints.
    pub nodes: Vec<[f32; 2]>,
    /// Parent of each node (`parents[0] = 0`, `parents[i] < i`).
    pub parents: Vec<u16>,
    /// Oracle calls (SPEC 3).
    pub oracle_calls: u64,
    /// Classical evaluations for phase masks.
    pub oracle_evaluations: u64,
    /// Databases built.
    pub databases: u64,
    /// Final checks that failed.
    pub failed_final_checks: u64,
    /// `complete`, `tree_full` or `budget_exhausted`.
    #[serde(serialize_with = "status_name")]
    pub status: Status,
    /// Path root -> goal node (SPEC 6: start to the exact goal, every leg
    /// `reach(x_i, x_i+1)`): present whenever a goal was given, empty when it was not reached.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub path: Option<Vec<[f32; 2]>>,
    /// The sum of the path legs' curve lengths (SPEC 6; q-FPS's legs are straight). Absent
    /// without a path, and when the closed loop has no curve length.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub path_length: Option<f64>,
    /// The path after simplification, when it ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub simplified_path: Option<Vec<[f32; 2]>>,
    /// Its length.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub simplified_path_length: Option<f64>,
    /// Oracle calls the simplification spent (included in `oracle_calls`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub simplify_oracle_calls: Option<u64>,
    /// Planning calls beyond `--max-oracle-calls`: at most one unit that cannot be priced
    /// before it starts (RRT's last goal attempt, a `counting` rule's count; see
    /// `qrrt_kernel::planner::Budget`). Absent when 0.
    #[serde(skip_serializing_if = "is_zero")]
    pub budget_overrun: u64,
    /// Wall time the simplification took, in seconds (not serialised: outputs depend on the
    /// inputs and seed alone).
    #[serde(skip)]
    pub simplify_seconds: f64,
    /// The goal tree of a bidirectional planner (`goal_nodes[0]` = the goal).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal_nodes: Option<Vec<[f32; 2]>>,
    /// Its parents (`goal_parents[i] < i`; the edge is `reach(child, parent)`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal_parents: Option<Vec<u16>>,
    /// The goal-directed quantum planners' rounds by kind (`grow_start`, `grow_goal`,
    /// `bridge`), each with its realised reachable share.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rounds: Option<BTreeMap<&'static str, RoundKind>>,
    /// q-RRT-Connect's direct classical connection attempts (one oracle call each, included
    /// in `oracle_calls`); absent when they are off.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direct_attempts: Option<u64>,
    /// Workers of a parallel planner (Pq-RRT, parallel RRT).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub workers: Option<usize>,
    /// A parallel planner's depth: the calls on the longest worker's path, summed over
    /// rounds (`oracle_calls` is the total over all workers).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parallel_depth: Option<u64>,
    /// Pq-RRT's picks that repeated an earlier pick of their round (dropped before checks).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub duplicate_picks: Option<u64>,
    /// Goal bias in use (classical planners with a goal).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal_bias: Option<f32>,
    /// Range in use (classical planners; absent when unlimited).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<f32>,
    /// Iteration rule (q-RRT).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rule: Option<&'static str>,
    /// Database qubits (q-RRT, q-FPS).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub qubits: Option<u32>,
    /// Candidate points drawn.
    pub samples: u64,
    /// Grover iterates applied.
    pub grover_iterations: u64,
    /// Admissions the oracle had tagged unreachable (only without the final check).
    pub unmarked_admissions: u64,
    /// Attempts to join the goal point to a node within the goal radius (one oracle call
    /// each, included in `oracle_calls`).
    pub goal_attempts: u64,
    /// Sum of marked entries over databases.
    pub marked_total: u64,
    /// Concentration given to the rules that model the map (the blocked share unless given).
    pub concentration: f32,
    /// The paper's characteristic length `sqrt(W H)` of the map (the `L` of Eq. pstar), not a
    /// path length: that is `path_length`.
    pub characteristic_length: f32,
    /// L1 distance `D` in use (section V-D).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub l1_distance: Option<f32>,
    /// Goal point.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal: Option<[f32; 2]>,
    /// The realised reachable share: marked entries over all database entries, over all
    /// databases (q-RRT and q-FPS; absent without a database).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reachable_share: Option<f64>,
    /// Oracle calls per admitted node (`oracle_calls / (nodes - 1)`; absent with no node
    /// admitted).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub calls_per_node: Option<f64>,
    /// Tree edges (both trees', each in its direction) and simplified-path legs (path legs
    /// for q-FPS) that the exact oracle rejects, checked after planning (outside
    /// `oracle_calls`). Always 0 with a perfect oracle; with an imperfect one, edges
    /// admitted without a final check can be infeasible.
    pub infeasible_edges: u64,
}

/// One kind of round of a goal-directed quantum planner.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct RoundKind {
    /// Databases built.
    pub rounds: u64,
    /// Marked entries over all their entries.
    pub marked: u64,
    /// Entries (`rounds x 2^n`).
    pub entries: u64,
    /// The realised reachable share `marked / entries`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub share: Option<f64>,
    /// Oracle calls spent: `2j - 1` per iterate of a `j`-query oracle (a bridge's 3) and the
    /// queries each final check asked (a bridge's 1 or 2), SPEC 6.
    pub oracle_calls: u64,
    /// Grover iterates applied in these rounds.
    pub iterates: u64,
    /// Queries the final checks asked.
    pub check_queries: u64,
    /// Rounds whose measured entry passed its check.
    pub found: u64,
}

impl From<KindStats> for RoundKind {
    fn from(k: KindStats) -> Self {
        RoundKind {
            rounds: k.rounds,
            marked: k.marked,
            entries: k.entries,
            share: (k.entries > 0).then(|| k.marked as f64 / k.entries as f64),
            oracle_calls: k.calls,
            iterates: k.iterates,
            check_queries: k.check_queries,
            found: k.found,
        }
    }
}

/// q-RRT-Connect's rounds by kind, as every report spells them: `grow_start`, `grow_goal`
/// and `bridge`, on the lattice (`QconnectStats`) and over any space
/// ([`SpaceQconnectStats`]).
pub fn connect_kinds(
    grow_start: KindStats,
    grow_goal: KindStats,
    bridge: KindStats,
) -> BTreeMap<&'static str, RoundKind> {
    BTreeMap::from([
        ("grow_start", RoundKind::from(grow_start)),
        ("grow_goal", RoundKind::from(grow_goal)),
        ("bridge", RoundKind::from(bridge)),
    ])
}

/// [`connect_kinds`] of a space q-RRT-Connect's counters.
pub fn kinds_of(q: &SpaceQconnectStats) -> BTreeMap<&'static str, RoundKind> {
    connect_kinds(q.grow_start, q.grow_goal, q.bridge)
}

impl PlanReport {
    /// Whether the plan completed.
    pub fn is_complete(&self) -> bool {
        self.status == Status::Complete
    }
}
