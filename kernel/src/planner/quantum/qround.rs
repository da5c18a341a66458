//! What the goal-directed quantum planners ([`crate::planner::qgoal`], [`crate::planner::qconnect`],
//! [`crate::planner::qstar`]) share: the lent buffers, the search strategy, per-kind counters, the
//! steered database, and one amplified round whose oracle combines `j` reachability queries
//! (SPEC 6: a Grover iterate of it costs `2j - 1` calls, compute, controlled phase and
//! uncompute; its final check asks the queries in order, stops at the first "no", and costs
//! the queries it asked).

use crate::grid::sample::uniform_point;
use crate::oracle::Reachability;
use crate::planner::adaptive::{AdaptiveConfig, Posterior};
use crate::planner::round::{lent_database, Amplifier, Database};
use crate::planner::steer::Steering;
use crate::planner::PlanStats;
use crate::planner::{ConfigError, RunError, WorkspaceError};
use crate::point::Point;
use crate::quantum::{bbht, counting, Amp, QaaError, MAX_QUBITS};
use crate::rng::Rng;
use crate::theory;

/// How the iterate count `k` of each round is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Search {
    /// The prior-free posterior of [`crate::planner::adaptive`], one per kind of round: it reads only
    /// its own `k`s and the final checks' outcomes.
    Adaptive(AdaptiveConfig),
    /// A bound, not a planner: `k = i_max(N, m)` from the true marked count `m` (which only a
    /// simulator knows), and a database with `m = 0` skipped at no cost.
    Exact,
    /// SPEC 3's `counting` rule: `k = i_max(N, m~)` from a quantum-counting estimate `m~` with
    /// `bits` precision bits (`k = 0` when `m~ < 1/2`), then the measurement and final check.
    /// Counting applies the controlled iterate `2^bits - 1` times, so it costs
    /// `(2^bits - 1)(2j - 1)` calls for a `j`-query oracle (SPEC 6).
    Counting {
        /// Precision bits `t`, 1 to [`counting::MAX_PRECISION`].
        bits: u32,
    },
    /// SPEC 3's `bbht` rule: Boyer-Brassard-Hoyer-Tapp search within the database
    /// ([`crate::quantum::bbht`], `lambda = 6/5`): `j` iterates drawn below a growing bound,
    /// a measurement and its check, until a check passes or the database has spent
    /// `9 sqrt(N)` iterates' calls. Each check costs the queries it asked.
    Bbht,
}

impl Search {
    /// A counting precision outside `1..=MAX_PRECISION` is [`ConfigError::Counting`].
    pub fn check(&self) -> Result<(), ConfigError> {
        match *self {
            Search::Counting { bits } => counting::check_precision(bits).map_err(ConfigError::Counting),
            _ => Ok(()),
        }
    }

    /// The rule's name in reports (`adaptive`, `exact`, `counting`, `bbht`).
    pub fn name(&self) -> &'static str {
        match self {
            Search::Adaptive(_) => "adaptive",
            Search::Exact => "exact",
            Search::Counting { .. } => "counting",
            Search::Bbht => "bbht",
        }
    }
}

impl Default for Search {
    /// [`Search::Adaptive`] with its default drift.
    fn default() -> Self {
        Search::Adaptive(AdaptiveConfig::default())
    }
}

/// One database entry of the goal-directed quantum planners: a candidate point and its
/// nearest node in the start tree and (bridge rounds only) in the goal tree.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct BridgeEntry {
    /// The candidate `t`.
    pub point: Point,
    /// Its parent in the tree a grow round grows, or its nearest start-tree node.
    pub parent: u16,
    /// Its nearest goal-tree node (bridge rounds).
    pub goal_parent: u16,
}

/// Counters of one kind of round.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct KindStats {
    /// Databases built.
    pub rounds: u64,
    /// Entries over those databases (`rounds x N`).
    pub entries: u64,
    /// Marked entries over them; `marked / entries` is the realised share.
    pub marked: u64,
    /// Oracle calls spent (`2j - 1` per iterate, and the queries each final check asked).
    pub calls: u64,
    /// Grover iterates applied over those rounds (each costs `2j - 1` calls).
    pub iterates: u64,
    /// Queries the final checks asked (1 to `j` each: a check stops at its first "no").
    pub check_queries: u64,
    /// Rounds whose measured entry passed its final check.
    pub found: u64,
}

impl KindStats {
    /// The realised share `marked / entries` (`None` before the first round).
    pub fn share(&self) -> Option<f32> {
        (self.entries > 0).then(|| self.marked as f32 / self.entries as f32)
    }
}

/// The posteriors of the kinds of round (one each, about 4 KiB each).
#[derive(Debug, Clone, PartialEq)]
pub struct Posteriors {
    /// Rounds that grow the start tree (all rounds of goal-biased q-RRT).
    pub grow_start: Posterior,
    /// Rounds that grow the goal tree.
    pub grow_goal: Posterior,
    /// Bridge rounds.
    pub bridge: Posterior,
}

impl Posteriors {
    /// Three empty posteriors; the planners initialise them for their database.
    pub const EMPTY: Posteriors =
        Posteriors { grow_start: Posterior::EMPTY, grow_goal: Posterior::EMPTY, bridge: Posterior::EMPTY };
}

/// Caller-lent buffers of one goal-directed quantum plan: `N = 2^n` amplitudes, `N` entries,
/// [`crate::quantum::words_for`]`(N)` mask words and the posteriors.
#[derive(Debug)]
pub struct GoalWorkspace<'a> {
    pub(crate) amps: &'a mut [Amp],
    pub(crate) entries: &'a mut [BridgeEntry],
    pub(crate) mask: &'a mut [u32],
    pub(crate) posteriors: &'a mut Posteriors,
    pub(crate) qubits: u32,
}

impl<'a> GoalWorkspace<'a> {
    /// Lend the buffers: `amps.len()` a power of two up to `2^MAX_QUBITS`, at least as many
    /// entries, enough mask words.
    pub fn new(
        amps: &'a mut [Amp],
        entries: &'a mut [BridgeEntry],
        mask: &'a mut [u32],
        posteriors: &'a mut Posteriors,
    ) -> Result<Self, WorkspaceError> {
        let qubits = lent_database(amps, mask)?;
        let n = amps.len();
        if entries.len() < n {
            return Err(WorkspaceError::TooSmall { need: n, have: entries.len() });
        }
        if qubits > MAX_QUBITS {
            return Err(QaaError::TooManyQubits { qubits, max: MAX_QUBITS }.into());
        }
        Ok(GoalWorkspace { amps, entries, mask, posteriors, qubits })
    }

    /// Database qubits `n`.
    pub fn qubits(&self) -> u32 {
        self.qubits
    }
}

/// A [`GoalWorkspace`] opened for one plan: the register and mask, the `N` entries in use,
/// and the posteriors.
pub(crate) struct Opened<'a> {
    pub(crate) amp: Amplifier<'a>,
    pub(crate) entries: Database<'a, BridgeEntry>,
    pub(crate) posteriors: &'a mut Posteriors,
}

impl<'a> GoalWorkspace<'a> {
    /// Open the buffers for one plan.
    pub(crate) fn open(self) -> Result<Opened<'a>, WorkspaceError> {
        let GoalWorkspace { amps, entries, mask, posteriors, qubits } = self;
        let n = 1usize << qubits;
        let have = entries.len();
        let entries =
            entries.get_mut(..n).and_then(Database::new).ok_or(WorkspaceError::TooSmall { need: n, have })?;
        let amp = Amplifier::new(amps, mask, qubits)?;
        Ok(Opened { amp, entries, posteriors })
    }
}

/// Fill a database (Algorithm 2 lines 3-7 with SPEC 6's steering): each entry a uniform draw
/// of the `width x height` map or, with `goal_entries = Some((goal, b))` and probability `b`,
/// the goal; then steered to at most `steering.range` from its nearest node of `nodes`
/// (`nearest`), which becomes its parent.
pub(crate) fn fill<N: Fn(Point) -> u16>(
    entries: &mut Database<'_, BridgeEntry>,
    nodes: &[Point],
    nearest: N,
    steering: Steering,
    goal_entries: Option<(Point, f32)>,
    (width, height): (u32, u32),
    rng: &mut Rng,
) -> Result<(), RunError> {
    for e in entries.iter_mut() {
        let u = match goal_entries {
            Some((goal, bias)) if bias > 0.0 && rng.chance(bias) => goal,
            _ => uniform_point(width, height, rng),
        };
        let parent = nearest(u);
        // `nearest` answers with a node of the tree; the root stands in for none.
        let from = nodes.get(usize::from(parent)).or(nodes.first()).copied().unwrap_or_default();
        *e = BridgeEntry { point: steering.steer(from, u, width, height), parent, goal_parent: 0 };
    }
    Ok(())
}

/// The phase mask of a one-query database: entry `e`, the move `edge(e) = (from, to)`, is
/// marked when it moves and the oracle allows it (one classical evaluation each). Counts the
/// entries as samples; returns `m`.
#[inline(always)]
pub(crate) fn mark_moves<O, E>(
    oracle: &mut O,
    amp: &mut Amplifier<'_>,
    stats: &mut PlanStats,
    rng: &mut Rng,
    entries: &Database<'_, BridgeEntry>,
    edge: &E,
) -> Result<usize, RunError>
where
    O: Reachability + ?Sized,
    E: Fn(&BridgeEntry) -> (Point, Point),
{
    stats.samples += amp.len() as u64;
    amp.mark_each(stats, entries.iter(), |e| {
        let (from, to) = edge(e);
        Ok(from != to && oracle.reachable(from, to, rng)?)
    })
}

/// A [`round`] with a one-query oracle: entry `e` is the move `edge(e) = (from, to)`, marked
/// (and checked, 1 call) when it moves (`from != to`) and the oracle allows it.
#[allow(clippy::too_many_arguments)]
pub(crate) fn single_query_round<O, E>(
    oracle: &mut O,
    amp: &mut Amplifier<'_>,
    search: Search,
    posterior: &mut Posterior,
    budget: u64,
    stats: &mut PlanStats,
    kind: &mut KindStats,
    rng: &mut Rng,
    entries: &Database<'_, BridgeEntry>,
    edge: E,
) -> Result<Outcome, RunError>
where
    O: Reachability + ?Sized,
    E: Fn(&BridgeEntry) -> (Point, Point),
{
    let n = amp.len();
    let m = mark_moves(oracle, amp, stats, rng, entries, &edge)?;
    round(amp, n, m, search, posterior, 1, budget, stats, kind, rng, |i, rng| {
        let (from, to) = edge(entries.get(i));
        Ok((from != to && oracle.check(from, to, rng)?, 1))
    })
}

/// How one round ended.
pub(crate) enum Outcome {
    /// The measured entry passed its final check.
    Found(usize),
    /// It failed, or (`Search::Exact`) the database held no marked entry.
    Missed,
    /// Its iterates and check would cross the call budget: not started.
    OverBudget,
}

/// One amplified round over a database of `n` entries whose phase mask holds `m` marked
/// entries (built by the caller with [`Amplifier::mark`]), for an oracle of `queries`
/// reachability queries (`j`, at least 1): `k` from `search`, `Q^k` at `2j - 1` calls per
/// iterate (SPEC 6), one measurement, and the final check `check`, which answers whether the
/// entry passed and how many queries it asked (1 to `j`; each is a call). Nothing starts
/// whose iterates and a check asking all `j` queries would cross `budget` (with
/// [`Search::Counting`], nor a count whose calls and a check would). [`Search::Bbht`] runs
/// [`bbht_round`] instead.
#[allow(clippy::too_many_arguments)]
pub(crate) fn round<C>(
    amp: &mut Amplifier<'_>,
    n: usize,
    m: usize,
    search: Search,
    posterior: &mut Posterior,
    queries: u64,
    budget: u64,
    stats: &mut PlanStats,
    kind: &mut KindStats,
    rng: &mut Rng,
    mut check: C,
) -> Result<Outcome, RunError>
where
    C: FnMut(usize, &mut Rng) -> Result<(bool, u64), RunError>,
{
    let queries = queries.max(1);
    let per_iterate = 2 * queries - 1;
    stats.databases += 1;
    kind.rounds += 1;
    kind.entries += n as u64;
    kind.marked += m as u64;
    let k = match search {
        Search::Adaptive(a) => posterior.choose_priced(a.optimism, per_iterate as f32, queries as f32),
        Search::Exact if m == 0 => return Ok(Outcome::Missed),
        Search::Exact => theory::i_max(n as f32, m as f32)?,
        Search::Counting { bits } => {
            let Some(estimate) = pay_count(n, m, bits, per_iterate, queries, budget, stats, kind, rng)?
            else {
                return Ok(Outcome::OverBudget);
            };
            k_for_estimate(n, estimate)?
        }
        Search::Bbht => return bbht_round(amp, n, (per_iterate, queries), budget, stats, kind, rng, check),
    };
    let iterates = per_iterate.saturating_mul(u64::from(k));
    if stats.oracle_calls.saturating_add(iterates).saturating_add(queries) > budget {
        return Ok(Outcome::OverBudget);
    }
    let i = amp.amplify_and_measure(k, stats, rng)?;
    // amplify_and_measure counted one call per iterate; a j-query iterate costs 2j - 1.
    stats.oracle_calls += (per_iterate - 1) * u64::from(k);
    let (ok, asked) = check(i, rng)?;
    let asked = asked.clamp(1, queries);
    stats.oracle_calls += asked;
    kind.calls += iterates + asked;
    kind.iterates += u64::from(k);
    kind.check_queries += asked;
    if let Search::Adaptive(a) = search {
        posterior.update(k, ok, a.drift);
    }
    if ok {
        kind.found += 1;
        Ok(Outcome::Found(i))
    } else {
        stats.failed_final_checks += 1;
        Ok(Outcome::Missed)
    }
}

/// One quantum count of the `m` marked entries of `n` with `bits` bits, paid: its
/// `2^bits - 1` controlled iterates at `per_iterate` calls each go to `stats` and `kind`.
/// Returns the estimate `m~`; `None`, with nothing spent and nothing drawn, when the count
/// and `reserve` more calls (the check that must follow it) would cross `budget`. The goal
/// rounds, Pq-RRT-Connect's shared rounds and the space q-FPS count through it.
#[allow(clippy::too_many_arguments)]
pub(crate) fn pay_count(
    n: usize,
    m: usize,
    bits: u32,
    per_iterate: u64,
    reserve: u64,
    budget: u64,
    stats: &mut PlanStats,
    kind: &mut KindStats,
    rng: &mut Rng,
) -> Result<Option<f64>, RunError> {
    let calls = counting::applications(bits).saturating_mul(per_iterate);
    if stats.oracle_calls.saturating_add(calls).saturating_add(reserve) > budget {
        return Ok(None);
    }
    let est = counting::count(n as u64, m as u64, bits, rng)?;
    stats.oracle_calls += calls;
    kind.calls += calls;
    Ok(Some(est.estimate))
}

/// [`Search::Counting`]'s `k` for an estimate `m~`: `i_max(N, m~)`, 0 when `m~ < 1/2`.
pub(crate) fn k_for_estimate(n: usize, estimate: f64) -> Result<u32, RunError> {
    Ok(if estimate < 0.5 { 0 } else { theory::i_max(n as f32, estimate as f32)? })
}

/// [`Search::Bbht`] on one database of `n` entries (Boyer, Brassard, Hoyer, Tapp, section 4,
/// as [`crate::quantum::bbht::search`] runs it, priced for a `j`-query oracle): from
/// `m = 1`, draw `j` below `ceil(m)`, apply `Q^j` (`per_iterate` calls each), measure, and
/// check (the queries asked); on a failed check `m = min(6/5 m, sqrt(N))`. The database gets
/// at most `9 sqrt(N)` iterates' calls and a check; nothing starts that would cross it or
/// `budget`. `OverBudget` only when not even the first attempt fits `budget`.
#[allow(clippy::too_many_arguments)]
fn bbht_round<C>(
    amp: &mut Amplifier<'_>,
    n: usize,
    (per_iterate, queries): (u64, u64),
    budget: u64,
    stats: &mut PlanStats,
    kind: &mut KindStats,
    rng: &mut Rng,
    mut check: C,
) -> Result<Outcome, RunError>
where
    C: FnMut(usize, &mut Rng) -> Result<(bool, u64), RunError>,
{
    let mut schedule = bbht::Schedule::new(n);
    let cap = ((9.0 * schedule.sqrt_n()) as u64 + 1).saturating_mul(per_iterate).saturating_add(queries);
    let limit = stats.oracle_calls.saturating_add(cap).min(budget);
    // Every attempt costs at least one call, so `cap` attempts bound the loop.
    for attempt in 0..cap {
        let j = schedule.draw(rng)?;
        let cost = per_iterate.saturating_mul(j).saturating_add(queries);
        if stats.oracle_calls.saturating_add(cost) > limit {
            return Ok(if attempt == 0 && stats.oracle_calls.saturating_add(cost) > budget {
                Outcome::OverBudget
            } else {
                Outcome::Missed
            });
        }
        let k = u32::try_from(j).unwrap_or(u32::MAX);
        let i = amp.amplify_and_measure(k, stats, rng)?;
        stats.oracle_calls += (per_iterate - 1) * j;
        let (ok, asked) = check(i, rng)?;
        let asked = asked.clamp(1, queries);
        stats.oracle_calls += asked;
        kind.calls += per_iterate * j + asked;
        kind.iterates += j;
        kind.check_queries += asked;
        if ok {
            kind.found += 1;
            return Ok(Outcome::Found(i));
        }
        schedule.failed();
    }
    Ok(Outcome::Missed)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One round on a 2^5 database with entries 3 and 17 marked, told `told_m` marked
    /// entries; returns the outcome's index (or none), the stats and the kind's counters.
    fn one_round(search: Search, queries: u64, told_m: usize) -> (Option<usize>, PlanStats, KindStats) {
        let (mut amps, mut mask) = ([Amp::new(0.0, 0.0); 32], [0u32; 1]);
        let mut amp = Amplifier::new(&mut amps, &mut mask, 5).unwrap();
        let mut stats = PlanStats::new();
        amp.mark(&mut stats, |i| Ok(i == 3 || i == 17)).unwrap();
        let mut post = Posterior::new(32);
        // A posterior that has seen small shares, so that it amplifies (k > 0).
        for _ in 0..20 {
            post.update(0, false, 0.0);
        }
        let mut kind = KindStats::default();
        let mut rng = Rng::seed_from_u64(9);
        let out = round(
            &mut amp,
            32,
            told_m,
            search,
            &mut post,
            queries,
            1000,
            &mut stats,
            &mut kind,
            &mut rng,
            |i, _| {
                // A check that asks one query when the entry fails the first, else all.
                let ok = i == 3 || i == 17;
                Ok((ok, if ok { queries } else { 1 }))
            },
        )
        .unwrap();
        let found = match out {
            Outcome::Found(i) => Some(i),
            Outcome::Missed | Outcome::OverBudget => None,
        };
        (found, stats, kind)
    }

    /// The adaptive search never reads the marked count it is handed (only the simulator
    /// knows it): told 0, 2 or 30 marked entries, the round is the same round, and it pays
    /// for its iterates and check even when told none. The exact bound does read it.
    #[test]
    fn adaptive_search_never_reads_m_and_pays_for_empty_rounds() {
        let adaptive = Search::default();
        let (found, stats, kind) = one_round(adaptive, 1, 2);
        assert!(kind.iterates > 0, "the posterior amplifies");
        for told in [0usize, 30] {
            let (f, s, k) = one_round(adaptive, 1, told);
            assert_eq!(
                (f, s.oracle_calls, s.grover_iterations),
                (found, stats.oracle_calls, stats.grover_iterations)
            );
            assert_eq!((k.iterates, k.calls, k.found), (kind.iterates, kind.calls, kind.found));
            assert_eq!(k.marked, told as u64, "only the bookkeeping sees m");
        }
        // Told none, the round still costs its k iterates and a check.
        let (_, s, k) = one_round(adaptive, 1, 0);
        assert_eq!(s.oracle_calls, k.iterates + 1);
        // The exact bound skips a database it is told is empty, at no cost.
        let (f, s, k) = one_round(Search::Exact, 1, 0);
        assert_eq!((f, s.oracle_calls, k.calls), (None, 0, 0));
    }

    /// SPEC 6: a two-query iterate costs 3 calls, and the check the queries it asked.
    #[test]
    fn two_query_rounds_cost_three_per_iterate_and_the_queries_asked() {
        for search in [Search::default(), Search::Exact] {
            let (found, s, k) = one_round(search, 2, 2);
            let asked = if found.is_some() { 2 } else { 1 };
            assert!(k.iterates > 0);
            assert_eq!(s.grover_iterations, k.iterates);
            assert_eq!(s.oracle_calls, 3 * k.iterates + asked);
            assert_eq!((k.calls, k.check_queries), (s.oracle_calls, asked));
        }
    }

    /// Counting pays `(2^t - 1)(2j - 1)` calls before its iterates and check (SPEC 3, 6), and
    /// with 2 of 32 marked its estimate leads to an amplified round.
    #[test]
    fn counting_pays_its_count_at_the_iterate_price() {
        for queries in [1u64, 2] {
            let per = 2 * queries - 1;
            let (found, s, k) = one_round(Search::Counting { bits: 5 }, queries, 2);
            let asked = if found.is_some() { queries } else { 1 };
            assert_eq!(s.oracle_calls, 31 * per + per * k.iterates + asked);
            assert_eq!((k.calls, k.check_queries), (s.oracle_calls, asked));
        }
        // Told of no marked entry, the estimate is 0: no iterates, a uniform draw checked.
        let (_, s, k) = one_round(Search::Counting { bits: 4 }, 1, 0);
        assert_eq!((k.iterates, s.oracle_calls), (0, 15 + 1));
        for bits in [0u32, counting::MAX_PRECISION + 1] {
            assert!(matches!(Search::Counting { bits }.check(), Err(ConfigError::Counting(_))));
        }
        assert_eq!(Search::Counting { bits: 7 }.check(), Ok(()));
    }

    /// BBHT checks every measurement (the queries each asked) and stops at the first pass; a
    /// database without a marked entry spends at most its cap (9 sqrt(N) iterates' calls and
    /// a check) and is missed, never over budget.
    #[test]
    fn bbht_checks_each_measurement_and_caps_a_database() {
        for queries in [1u64, 2] {
            let per = 2 * queries - 1;
            let (found, s, k) = one_round(Search::Bbht, queries, 2);
            assert!(matches!(found, Some(3) | Some(17)), "BBHT finds a marked entry of 2 in 32");
            assert_eq!(k.found, 1);
            assert_eq!(s.oracle_calls, per * k.iterates + k.check_queries);
            assert_eq!(k.calls, s.oracle_calls);
        }
        let (mut amps, mut mask) = ([Amp::new(0.0, 0.0); 32], [0u32; 1]);
        let mut amp = Amplifier::new(&mut amps, &mut mask, 5).unwrap();
        let (mut stats, mut kind, mut post) = (PlanStats::new(), KindStats::default(), Posterior::new(32));
        amp.mark(&mut stats, |_| Ok(false)).unwrap();
        let mut rng = Rng::seed_from_u64(4);
        let out = round(
            &mut amp,
            32,
            0,
            Search::Bbht,
            &mut post,
            2,
            10_000,
            &mut stats,
            &mut kind,
            &mut rng,
            |_, _| Ok((false, 1)),
        )
        .unwrap();
        assert!(matches!(out, Outcome::Missed));
        let cap = (9.0 * 32f64.sqrt()) as u64 + 1;
        assert!(stats.oracle_calls > 0 && stats.oracle_calls <= 3 * cap + 2, "{}", stats.oracle_calls);
        // With no room for even a check, nothing starts.
        let mut s2 = PlanStats::new();
        let out =
            round(&mut amp, 32, 0, Search::Bbht, &mut post, 1, 0, &mut s2, &mut kind, &mut rng, |_, _| {
                Ok((false, 1))
            })
            .unwrap();
        assert!(matches!(out, Outcome::OverBudget));
        assert_eq!(s2.oracle_calls, 0);
    }
}
