//! q-RRT over a [`Space`] (Algorithm 2 with SPEC 8's oracle): per round a database of `2^n`
//! entries, each a draw (the goal with probability `goal_bias`, else uniform) steered to at
//! most `range` from its nearest node; an entry is marked when its motion is valid; `k`
//! Grover iterates from the [`Search`], one measurement, and the final classical check. With
//! a goal the plan is complete when the exact goal joins the tree; without one when the tree
//! holds `nodes` nodes. Its `grow_round` is also q-RRT-Connect's grow round.

use crate::planner::adaptive::Posterior;
use crate::planner::qround::{round, KindStats, Outcome, Posteriors, Search};
use crate::planner::quantum::round::{lent_database, Amplifier, Database};
use crate::planner::{resolve_nodes, PlanError, PlanStats, Run, RunError, Status, WorkspaceError};
use crate::quantum::Amp;
use crate::rng::Rng;
use crate::space::planners::{check_ends, edge_valid, queries, SpaceConfig};
use crate::space::{Space, SpaceTree};

/// One database entry: a candidate state and its nearest tree node.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpaceEntry<S> {
    /// The candidate.
    pub state: S,
    /// Index of its nearest node, the edge's other end.
    pub parent: u16,
}

/// Caller-lent buffers for one quantum plan over a space: `N = 2^n` amplitudes, `N` entries,
/// [`crate::quantum::words_for`]`(N)` mask words, and the posteriors of [`Search::Adaptive`]
/// (q-RRT uses `grow_start`, q-RRT-Connect `grow_start` and `grow_goal`).
#[derive(Debug)]
pub struct SpaceWorkspace<'a, S> {
    amps: &'a mut [Amp],
    mask: &'a mut [u32],
    entries: &'a mut [SpaceEntry<S>],
    posteriors: &'a mut Posteriors,
    qubits: u32,
}

impl<'a, S> SpaceWorkspace<'a, S> {
    /// Lend the buffers; `amps.len()` must be a power of two and the others long enough.
    pub fn new(
        amps: &'a mut [Amp],
        mask: &'a mut [u32],
        entries: &'a mut [SpaceEntry<S>],
        posteriors: &'a mut Posteriors,
    ) -> Result<Self, WorkspaceError> {
        let qubits = lent_database(amps, mask)?;
        if entries.len() < amps.len() {
            return Err(WorkspaceError::TooSmall { need: amps.len(), have: entries.len() });
        }
        Ok(SpaceWorkspace { amps, mask, entries, posteriors, qubits })
    }

    /// Database qubits `n`.
    pub fn qubits(&self) -> u32 {
        self.qubits
    }

    /// The register and the entries, ready for rounds, and the posteriors.
    pub(crate) fn open(self) -> Result<(Opened<'a, S>, &'a mut Posteriors), WorkspaceError> {
        let n = self.amps.len();
        let amp = Amplifier::new(self.amps, self.mask, self.qubits)?;
        let entries = self.entries.get_mut(..n).ok_or(WorkspaceError::TooSmall { need: n, have: 0 })?;
        let db = Database::new(entries).ok_or(WorkspaceError::TooSmall { need: n, have: 0 })?;
        self.posteriors.grow_start.init(n);
        self.posteriors.grow_goal.init(n);
        self.posteriors.bridge.init(n);
        Ok((Opened { amp, db, n }, self.posteriors))
    }
}

/// An opened [`SpaceWorkspace`]'s register and entries.
pub(crate) struct Opened<'a, S> {
    pub(crate) amp: Amplifier<'a>,
    pub(crate) db: Database<'a, SpaceEntry<S>>,
    pub(crate) n: usize,
}

/// How one grow round ended.
pub(crate) enum RoundEnd {
    /// The measured entry passed its check and joined as this node.
    Added(u16),
    /// It failed (or `Search::Exact` skipped an empty database).
    Missed,
    /// Its iterates and check would cross the call budget: not started.
    OverBudget,
    /// The measured entry passed, but the tree is full.
    Full,
}

/// Where a round draws its entries: the tree's nodes (`node(i)`), the nearest of them to a
/// state (`nearest`), whether its edges are checked in the start tree's direction, and the
/// goal with its bias (entries that are the goal).
pub(crate) struct Draws<'s, Sp: Space + ?Sized, N, G> {
    /// The nearest node to a state.
    pub(crate) nearest: N,
    /// Node `i`'s state.
    pub(crate) node: G,
    /// A start tree (edges `node -> entry`).
    pub(crate) forward: bool,
    /// The goal and its bias.
    pub(crate) goal: Option<(&'s Sp::State, f32)>,
    /// Longest step.
    pub(crate) range: f32,
}

/// How a round searches and what it may spend.
pub(crate) struct Searching<'p> {
    /// How `k` is chosen.
    pub(crate) search: Search,
    /// The adaptive rule's posterior.
    pub(crate) posterior: &'p mut Posterior,
    /// No round starts whose iterates and check would cross this many calls.
    pub(crate) max_calls: u64,
}

/// One amplified round: `2^n` entries drawn and steered from their nearest nodes, marked
/// when their edge is valid, searched, measured and checked ([`round`]).
pub(crate) fn amplified_round<Sp, N, G>(
    space: &mut Sp,
    draws: &Draws<'_, Sp, N, G>,
    ws: &mut Opened<'_, Sp::State>,
    how: Searching<'_>,
    stats: &mut PlanStats,
    kind: &mut KindStats,
    rng: &mut Rng,
) -> Result<Outcome, RunError>
where
    Sp: Space + ?Sized,
    N: Fn(&Sp, &Sp::State) -> u16,
    G: Fn(u16) -> Sp::State,
{
    let (node, forward) = (&draws.node, draws.forward);
    for e in ws.db.iter_mut() {
        let r = match draws.goal {
            Some((g, bias)) if bias > 0.0 && rng.chance(bias) => *g,
            _ => space.sample(rng),
        };
        let near = (draws.nearest)(&*space, &r);
        *e = SpaceEntry { state: space.steer(&node(near), &r, draws.range), parent: near };
    }
    stats.samples += ws.n as u64;
    let m = ws.amp.mark_each(stats, ws.db.iter(), |e| {
        Ok(edge_valid(space, &node(e.parent), &e.state, forward, rng)?.0)
    })?;
    let j = queries(&*space, forward);
    let db = &ws.db;
    let Searching { search, posterior, max_calls } = how;
    round(&mut ws.amp, ws.n, m, search, posterior, j, max_calls, stats, kind, rng, |i, rng| {
        let e = db.get(i);
        Ok(edge_valid(space, &node(e.parent), &e.state, forward, rng)?)
    })
}

/// One amplified grow round of `tree` (`forward`: a start tree). `goal` is the goal state and
/// its bias, for entries that are the goal.
#[allow(clippy::too_many_arguments)]
pub(crate) fn grow_round<Sp: Space + ?Sized>(
    space: &mut Sp,
    tree: &mut SpaceTree<'_, Sp::State>,
    forward: bool,
    goal: Option<(&Sp::State, f32)>,
    range: f32,
    ws: &mut Opened<'_, Sp::State>,
    search: Search,
    posterior: &mut Posterior,
    max_calls: u64,
    stats: &mut PlanStats,
    kind: &mut KindStats,
    rng: &mut Rng,
) -> Result<RoundEnd, RunError> {
    let t = &*tree;
    let draws = Draws {
        nearest: |sp: &Sp, q: &Sp::State| t.nearest(sp, q),
        node: |i| t.node(i),
        forward,
        goal,
        range,
    };
    let how = Searching { search, posterior, max_calls };
    let out = amplified_round(space, &draws, ws, how, stats, kind, rng)?;
    Ok(match out {
        Outcome::Found(_) if tree.is_full() => RoundEnd::Full,
        Outcome::Found(i) => {
            let e = *ws.db.get(i);
            RoundEnd::Added(tree.push_keyed(&*space, e.state, e.parent)?)
        }
        Outcome::Missed => RoundEnd::Missed,
        Outcome::OverBudget => RoundEnd::OverBudget,
    })
}

/// The counters of q-RRT's rounds.
pub type SpaceQrrtStats = KindStats;

/// Grow `tree` (holding only the start) with q-RRT over `space`. At most `budget.databases`
/// rounds; no round starts whose iterates and check would cross `budget.oracle_calls`.
/// `keep_going` is asked before each round.
pub fn plan<Sp, F>(
    space: &mut Sp,
    cfg: &SpaceConfig<Sp::State>,
    tree: &mut SpaceTree<'_, Sp::State>,
    ws: SpaceWorkspace<'_, Sp::State>,
    rng: &mut Rng,
    mut keep_going: F,
) -> Result<(PlanStats, SpaceQrrtStats), PlanError>
where
    Sp: Space + ?Sized,
    F: FnMut(&PlanStats) -> bool,
{
    cfg.check()?;
    let nodes = resolve_nodes(cfg.nodes, tree.capacity()).min(tree.capacity());
    let (mut ws, posteriors) = ws.open()?;
    let mut run = Run::new(cfg.budget.databases, cfg.budget.oracle_calls);
    let mut kind = KindStats::default();
    let start = tree.node(0);
    check_ends(space, &start, cfg.goal.as_ref(), &mut run.stats, rng)?;
    if cfg.goal.is_none() && tree.len() >= nodes {
        run.end(Status::Complete);
        return Ok((run.stats, kind));
    }
    let goal = cfg.goal;
    for _ in 0..run.max_steps() {
        if !run.spent() && !keep_going(&run.stats) {
            break;
        }
        if !run.begin() {
            return Ok((run.stats, kind));
        }
        let biased = goal.as_ref().map(|g| (g, cfg.goal_bias));
        let end = grow_round(
            space,
            tree,
            true,
            biased,
            cfg.range,
            &mut ws,
            cfg.search,
            &mut posteriors.grow_start,
            cfg.budget.oracle_calls,
            &mut run.stats,
            &mut kind,
            rng,
        )?;
        match end {
            RoundEnd::Added(i) => {
                let done = match &goal {
                    Some(g) => space.same(&tree.node(i), g),
                    None => tree.len() >= nodes,
                };
                if goal.is_some() && done {
                    run.stats.goal_node = Some(i);
                }
                if done {
                    run.end(Status::Complete);
                    return Ok((run.stats, kind));
                }
            }
            RoundEnd::Missed => {}
            RoundEnd::OverBudget => {
                run.end(Status::BudgetExhausted);
                return Ok((run.stats, kind));
            }
            RoundEnd::Full => {
                run.end(Status::TreeFull);
                return Ok((run.stats, kind));
            }
        }
    }
    run.stop();
    Ok((run.stats, kind))
}
