//! One amplified database shared by `P` workers (Pq-RRT and Pq-RRT-Connect): the
//! workers' distinct picks, and the round of the goal-directed planners with SPEC 6's
//! accounting multiplied out over the workers (each iterate `P (2j - 1)` calls, each distinct
//! pick's check the queries it asked) and its parallel depth (`(2j - 1) k` plus the longest
//! check).

use crate::planner::adaptive::Posterior;
use crate::planner::qround::{KindStats, Search};
use crate::planner::round::Amplifier;
use crate::planner::{PlanStats, RunError};
use crate::rng::Rng;
use crate::theory::{self, workers::best_iterates, workers::MAX_WORKERS};

/// The distinct entries `P` workers measured in one round, in the workers' order, and which
/// worker measured which (`owner[w]` is worker `w`'s slot).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Picks {
    /// The distinct measured indices; `count` of them are used.
    pub(crate) index: [usize; MAX_WORKERS],
    /// Whether each passed its final check.
    pub(crate) passed: [bool; MAX_WORKERS],
    /// Distinct picks.
    pub(crate) count: usize,
    /// Each worker's slot in `index`.
    pub(crate) owner: [usize; MAX_WORKERS],
    /// Workers that measured.
    pub(crate) workers: usize,
}

impl Picks {
    /// No pick yet.
    pub(crate) const fn none() -> Self {
        Picks {
            index: [0; MAX_WORKERS],
            passed: [false; MAX_WORKERS],
            count: 0,
            owner: [0; MAX_WORKERS],
            workers: 0,
        }
    }

    /// `workers` Born-rule shots of the register (each worker's own copy of it), repeats
    /// folded into one slot. Returns the repeats.
    pub(crate) fn measure(
        amp: &Amplifier<'_>,
        workers: usize,
        rng: &mut Rng,
    ) -> Result<(Self, u64), RunError> {
        let mut picks = Picks::none();
        let mut repeats = 0u64;
        for w in 0..workers.min(MAX_WORKERS) {
            let i = amp.measure(rng)?;
            let seen = picks.index.iter().take(picks.count).position(|&q| q == i);
            let slot = match seen {
                Some(slot) => {
                    repeats += 1;
                    slot
                }
                None => {
                    if let Some(s) = picks.index.get_mut(picks.count) {
                        *s = i;
                    }
                    picks.count += 1;
                    picks.count - 1
                }
            };
            if let Some(o) = picks.owner.get_mut(w) {
                *o = slot;
            }
            picks.workers = w + 1;
        }
        Ok((picks, repeats))
    }

    /// The distinct picks that passed, in the workers' order.
    pub(crate) fn passing(&self) -> impl Iterator<Item = usize> + '_ {
        self.index.iter().zip(&self.passed).take(self.count).filter(|(_, &ok)| ok).map(|(&i, _)| i)
    }

    /// Each worker's outcome, in order (a repeat shares its slot's).
    pub(crate) fn outcomes(&self) -> impl Iterator<Item = bool> + '_ {
        self.owner.iter().take(self.workers).map(|&s| self.passed.get(s).copied().unwrap_or(false))
    }
}

/// [`crate::planner::qround::round`] for `workers` workers on one database of `n` entries
/// with `m` marked, for an oracle of `queries` reachability queries. `k` is chosen for the
/// workers: a single-query round minimises the expected depth per distinct node, a bridge
/// (which needs one success) the adaptive posterior's depth per success
/// ([`Posterior::choose_for_any`]; `exact` keeps Eq. (imax)). Nothing starts unless every worker's
/// iterates and a full check fit `budget`: then it returns `None`. Else the picks (they may
/// all have failed, or, with [`Search::Exact`], the database held nothing and no worker
/// ran). Adds the round's depth to `depth`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn shared_round<C>(
    amp: &mut Amplifier<'_>,
    (n, m): (usize, usize),
    search: Search,
    posterior: &mut Posterior,
    (queries, workers): (u64, usize),
    budget: u64,
    stats: &mut PlanStats,
    kind: &mut KindStats,
    depth: &mut u64,
    rng: &mut Rng,
    mut check: C,
) -> Result<Option<Picks>, RunError>
where
    C: FnMut(usize, &mut Rng) -> Result<(bool, u64), RunError>,
{
    let queries = queries.max(1);
    let per_iterate = 2 * queries - 1;
    let p = workers as u64;
    stats.databases += 1;
    kind.rounds += 1;
    kind.entries += n as u64;
    kind.marked += m as u64;
    let k = match search {
        Search::Adaptive(a) if queries == 1 => posterior.choose_for_workers(a.optimism, workers as u32, n),
        Search::Adaptive(a) => {
            posterior.choose_for_any(a.optimism, per_iterate as f32, queries as f32, workers as u32)
        }
        Search::Exact if m == 0 => return Ok(Some(Picks::none())),
        Search::Exact => {
            let k_max = theory::i_max(n as f32, m as f32)?;
            if queries == 1 {
                best_iterates(n as f32, m as f32, k_max, workers as u32)
            } else {
                k_max
            }
        }
        // One count serves every worker: they share the database and its k.
        Search::Counting { bits } => {
            use crate::planner::qround::{k_for_estimate, pay_count};
            match pay_count(n, m, bits, per_iterate, p * queries, budget, stats, kind, rng)? {
                Some(estimate) => k_for_estimate(n, estimate)?,
                None => return Ok(None),
            }
        }
        // `Qconnect::with_workers` refuses BBHT (its `k` grows per attempt, it cannot be
        // shared); were it asked, the workers would measure the uniform state, BBHT's first try.
        Search::Bbht => 0,
    };
    let iterates = per_iterate.saturating_mul(u64::from(k));
    if stats.oracle_calls.saturating_add(p.saturating_mul(iterates + queries)) > budget {
        return Ok(None);
    }
    amp.amplify(k)?;
    stats.oracle_calls += p * iterates;
    stats.grover_iterations += p * u64::from(k);
    kind.calls += p * iterates;
    kind.iterates += p * u64::from(k);
    *depth += iterates;
    let (mut picks, _) = Picks::measure(amp, workers, rng)?;
    let mut longest = 0u64;
    for (&i, ok) in picks.index.iter().zip(picks.passed.iter_mut()).take(picks.count) {
        let (passed, asked) = check(i, rng)?;
        let asked = asked.clamp(1, queries);
        stats.oracle_calls += asked;
        kind.calls += asked;
        kind.check_queries += asked;
        longest = longest.max(asked);
        *ok = passed;
        if passed {
            kind.found += 1;
        } else {
            stats.failed_final_checks += 1;
        }
    }
    *depth += longest;
    if let Search::Adaptive(a) = search {
        for (w, ok) in picks.outcomes().enumerate() {
            posterior.update(k, ok, if w == 0 { a.drift } else { 0.0 });
        }
    }
    Ok(Some(picks))
}
