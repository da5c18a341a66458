//! Resource limits: every size a run depends on is checked against what the run will need
//! before anything is allocated or looped over. A refusal names the flag, the value, the
//! limit and the reason.

use qrrt_kernel::planner::rules::IterationRule;
use qrrt_kernel::planner::Budget;
use qrrt_kernel::Point;

/// Bytes in a GiB.
const GIB: f64 = (1u64 << 30) as f64;

/// Human size of `bytes`.
pub fn bytes(bytes: f64) -> String {
    if bytes >= GIB {
        format!("{:.1} GiB", bytes / GIB)
    } else {
        format!("{:.1} MiB", bytes / (1u64 << 20) as f64)
    }
}

/// Most bytes one buffer of a run may take.
pub const MAX_BUFFER_BYTES: f64 = GIB;
/// Most amplitude updates one `qrrt grover` preparation may take (`k * 2^n`; about 100 s at
/// the measured 1.4 ns per amplitude).
pub const MAX_GROVER_WORK: u64 = 1 << 36;
/// Most cell visits of one `qrrt map scen` (`--pairs x` the map's cells: one Dijkstra a
/// pair; about 27 ns a cell measured on den520d, so about a minute).
pub const MAX_SCEN_WORK: u64 = 1 << 31;
/// Most shots of one `qrrt grover` run (each is one binary search after one preparation).
pub const MAX_SHOTS: u64 = 1_000_000_000;
/// Most cases per concentration of `qrrt experiment` (and of `figure pstar`, `bench plan`).
pub const MAX_CASES: u64 = 100_000;
/// Most amplitude updates the Grover iterates of one q-RRT plan with a rule that models the
/// map may take, at the least (2^32: 4 to 12 s at the 1 to 3 ns per amplitude measured on
/// 2 cores: `--rule l1 --l1-distance 24` at r = 0.999999 gives k = 320,757 per
/// database of 2^12, and took 12.6 s for its first 4 databases).
pub const MAX_PLAN_WORK: u64 = 1 << 32;
/// Most oracle pairs per lattice of `qrrt validate` and `figure l1`.
pub const MAX_PAIRS: u64 = 10_000_000;

/// A run refused before it starts: what it would need, the flag, and the limit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LimitError {
    /// One buffer over [`MAX_BUFFER_BYTES`].
    #[error("{flag} {value} needs {} of {what}; at most {} per buffer", bytes(*.need), bytes(MAX_BUFFER_BYTES))]
    Buffer {
        /// The flag.
        flag: String,
        /// Its value.
        value: String,
        /// Bytes needed.
        need: f64,
        /// What the buffer holds.
        what: String,
    },
    /// A Grover preparation over [`MAX_GROVER_WORK`].
    #[error(
        "--iterations {iterations} at --qubits {qubits} needs {work} amplitude updates (2^{qubits} + \
         {GROVER_ITERATE_OVERHEAD} per iterate); at most {MAX_GROVER_WORK} (about 100 s), so at most {most} iterations at this size"
    )]
    GroverWork {
        /// Iterates asked for.
        iterations: u32,
        /// Qubits.
        qubits: u32,
        /// Amplitude updates needed.
        work: u64,
        /// Iterates allowed at this size.
        most: u64,
    },
    /// A q-RRT plan whose model rule's iterates alone pass [`MAX_PLAN_WORK`].
    #[error(
        "--rule {rule} gives k = {first} iterates for the first database of 2^{qubits} entries, and \
         {databases} databases need at least {work} amplitude updates; at most {MAX_PLAN_WORK} \
         (about 10 s): lower --qubits, --nodes, --max-oracle-calls or the L1 distance, or use --rule adaptive"
    )]
    PlanWork {
        /// The rule.
        rule: &'static str,
        /// Its `k` for the first database.
        first: u32,
        /// Qubits.
        qubits: u32,
        /// Databases the bound counts (one per node beyond the root, within the budgets).
        databases: u64,
        /// Amplitude updates at the least.
        work: u64,
    },
    /// A `qrrt map scen` over [`MAX_SCEN_WORK`].
    #[error(
        "--pairs {pairs} on a {width} x {height} map needs {work} cell visits (one Dijkstra a pair); \
         at most {MAX_SCEN_WORK} (about a minute), so at most {most} pairs on this map"
    )]
    ScenWork {
        /// Pairs asked for.
        pairs: u64,
        /// Map width.
        width: u32,
        /// Map height.
        height: u32,
        /// Cell visits needed.
        work: u64,
        /// Pairs allowed on this map.
        most: u64,
    },
}

/// Refuse a buffer of `count` items of `size` bytes over [`MAX_BUFFER_BYTES`].
pub fn buffer(
    flag: &str,
    value: impl std::fmt::Display,
    count: f64,
    size: usize,
    what: &str,
) -> Result<(), LimitError> {
    let need = count * size as f64;
    if need > MAX_BUFFER_BYTES {
        return Err(LimitError::Buffer {
            flag: flag.into(),
            value: value.to_string(),
            need,
            what: what.into(),
        });
    }
    Ok(())
}

/// Refuse q-FPS waypoint storage over the limit: `2^qubits * waypoints` plane points.
pub fn waypoints(waypoints: usize, qubits: u32) -> Result<(), LimitError> {
    waypoints_of(waypoints, qubits, std::mem::size_of::<Point>())
}

/// [`waypoints`] for states of `size` bytes (a `D`-dimensional point: `4 D`).
pub fn waypoints_of(waypoints: usize, qubits: u32, size: usize) -> Result<(), LimitError> {
    let count = (1u64 << qubits.min(63)) as f64 * waypoints as f64;
    buffer(
        "--waypoints",
        waypoints,
        count,
        size,
        &format!("waypoints at --qubits {qubits} (2^{qubits} paths x {waypoints})"),
    )
}

/// The fixed cost of one Grover iterate, in amplitude updates: at `--qubits 1`, 2^32
/// iterates took about 10 minutes, 140 ns each, about 100 updates.
pub const GROVER_ITERATE_OVERHEAD: u64 = 128;

/// Refuse a Grover run whose preparation would take more than [`MAX_GROVER_WORK`] updates,
/// each iterate costing `2^n` updates plus its fixed [`GROVER_ITERATE_OVERHEAD`].
pub fn grover_work(iterations: u32, qubits: u32) -> Result<(), LimitError> {
    let per_iterate = (1u64 << qubits.min(62)).saturating_add(GROVER_ITERATE_OVERHEAD);
    let work = u64::from(iterations).saturating_mul(per_iterate);
    if work > MAX_GROVER_WORK {
        return Err(LimitError::GroverWork { iterations, qubits, work, most: MAX_GROVER_WORK / per_iterate });
    }
    Ok(())
}

/// Refuse a q-RRT plan whose rule `rule` (named `name`) needs more than [`MAX_PLAN_WORK`]
/// amplitude updates at the least: each of the `nodes - 1` databases a tree needs (fewer
/// under `max_databases`) applies its `k` iterates (the rule's own, the tree at most one node
/// larger per database) to `2^qubits` amplitudes, and the oracle-call budget caps the
/// iterates. Rules that read the database ([`IterationRule::model_iterations`] is `None`)
/// are not priced here: their `k` is bounded by the database itself.
pub fn plan_work(
    rule: &IterationRule,
    name: &'static str,
    qubits: u32,
    nodes: usize,
    l1_distance: Option<f32>,
    budget: &Budget,
) -> Result<(), LimitError> {
    let per = 1u64 << qubits.min(62);
    let databases = (nodes.saturating_sub(1) as u64).min(budget.databases);
    let (mut iterates, mut first) = (0u64, None);
    for c in 1..=databases {
        // A rule outside its domain is refused, with its reason, when the plan starts.
        let Ok(Some(k)) = rule.model_iterations(c, c as usize, l1_distance) else { return Ok(()) };
        first.get_or_insert(k);
        iterates = iterates.saturating_add(u64::from(k)).min(budget.oracle_calls);
        let work = iterates.saturating_mul(per);
        if work > MAX_PLAN_WORK {
            let first = first.unwrap_or(k);
            return Err(LimitError::PlanWork { rule: name, first, qubits, databases, work });
        }
    }
    Ok(())
}

/// Refuse a `qrrt map scen` whose Dijkstra searches would visit more than [`MAX_SCEN_WORK`]
/// cells (`pairs x cells`).
pub fn scen_work(pairs: u64, width: u32, height: u32) -> Result<(), LimitError> {
    let cells = u64::from(width) * u64::from(height);
    let work = pairs.saturating_mul(cells);
    if work > MAX_SCEN_WORK {
        return Err(LimitError::ScenWork { pairs, width, height, work, most: MAX_SCEN_WORK / cells.max(1) });
    }
    Ok(())
}
