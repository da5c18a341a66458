//! Pq-RRT, the authors' follow-up (Lathrop, Boardman and Martinez, "Parallel Quantum
//! Rapidly-Exploring Random Trees", IEEE Access 12, 2024; their `QRRTpar.m`): a manager
//! builds one q-RRT database per round (Algorithm 2 lines 3-7), `P` quantum workers each
//! amplify it with the same `k` iterates (lines 8-14) and measure it (line 15), and every
//! distinct pick that passes its final check joins the tree (line 16). A measurement
//! collapses one worker's register only, so a round can add up to `P` nodes.
//!
//! Accounting: each iterate costs `P` calls (one per worker) and each final check
//! 1; the round's parallel depth is `k + 1` (the workers' iterates run side by side, then
//! their checks; `k` without final checks), plus the manager's quantum count when the rule
//! counts, plus the goal attempts of the nodes it admits. The manager drops a repeated pick before the checks (the
//! authors' code checks all `P` picks, then drops repeats): the same nodes, fewer calls.
//! With `P = 1` it is q-RRT, bit for bit.
//!
//! **The manager's `k`.** One worker's best `k` (about Eq. (imax)) is depth every round pays
//! in full, while the workers' distinct picks saturate at the database's `m`. So with `P > 1`
//! the adaptive strategy minimises the expected depth per node `(k + 1) / E(distinct)` over
//! its posterior ([`crate::planner::adaptive::Posterior::choose_for_workers`]), and the
//! `exact` rule the same with the true `m` ([`crate::theory::workers::best_iterates`]);
//! the rules that model the map keep their own `k`. The same `k` minimises the calls per
//! node, `P (k + 1) / E(distinct)`.

use crate::oracle::Reachability;
use crate::planner::pround::Picks;
use crate::planner::qrrt::{edge, fill_database, redraws_spent, Qrrt, QrrtConfig, QrrtWorkspace};
use crate::planner::rules::{IterationRule, RoundView, Strategy};
use crate::planner::tree::TreeStore;
use crate::planner::{
    admit, drive, BuildError, ConfigError, Incremental, PlanError, PlanStats, Progress, RunError, Status,
};
use crate::rng::Rng;
use crate::theory;
use crate::theory::workers::{best_iterates, MAX_WORKERS};

/// Pq-RRT settings: q-RRT's, and the workers.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PqrrtConfig {
    /// The database, search, tree and budget, as q-RRT takes them. The strategy is a fixed
    /// rule or the adaptive posterior (BBHT's `k` changes within one search).
    pub qrrt: QrrtConfig,
    /// Workers `P`, 1 to [`MAX_WORKERS`] (the authors' code uses 8).
    pub workers: usize,
}

/// What a parallel run reports beside the shared counters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ParallelStats {
    /// The counters (oracle calls are the total over all workers).
    pub plan: PlanStats,
    /// Parallel depth: the calls on the longest worker's path, summed over rounds.
    pub parallel_depth: u64,
    /// Picks the workers made (measurements or samples).
    pub picks: u64,
    /// Picks that repeated an earlier pick of the same round, dropped before any check.
    pub duplicate_picks: u64,
}

/// Check a worker count.
pub(crate) fn check_workers(workers: usize) -> Result<(), ConfigError> {
    if workers == 0 || workers > MAX_WORKERS {
        return Err(ConfigError::WorkersOutOfRange { workers, max: MAX_WORKERS });
    }
    Ok(())
}

/// Pq-RRT as an [`Incremental`] planner: one step is one shared database round.
#[derive(Debug)]
pub struct Pqrrt<'a, O: ?Sized, T: ?Sized> {
    inner: Qrrt<'a, O, T>,
    workers: usize,
    depth: u64,
    picks: u64,
    duplicates: u64,
}

impl<'a, O: Reachability + ?Sized, T: TreeStore + ?Sized> Pqrrt<'a, O, T> {
    /// q-RRT's checks ([`Qrrt::new`]), then the workers' (1 to [`MAX_WORKERS`], and a
    /// strategy that gives all of them one `k`); no oracle call and no draw yet.
    pub fn new(
        oracle: &'a mut O,
        cfg: &PqrrtConfig,
        ws: QrrtWorkspace<'a>,
        tree: &'a mut T,
    ) -> Result<Self, BuildError> {
        check_workers(cfg.workers)?;
        if matches!(cfg.qrrt.strategy, Strategy::Bbht) {
            return Err(ConfigError::StrategyNotParallel.into());
        }
        let inner = Qrrt::new(oracle, &cfg.qrrt, ws, tree)?;
        Ok(Pqrrt { inner, workers: cfg.workers, depth: 0, picks: 0, duplicates: 0 })
    }

    fn output(&self) -> ParallelStats {
        ParallelStats {
            plan: self.inner.run.stats,
            parallel_depth: self.depth,
            picks: self.picks,
            duplicate_picks: self.duplicates,
        }
    }

    fn end(&mut self, status: Status) -> Progress<ParallelStats> {
        self.inner.run.end(status);
        Progress::Done(self.output())
    }
}

impl<O: Reachability + ?Sized, T: TreeStore + ?Sized> Incremental for Pqrrt<'_, O, T> {
    type Output = ParallelStats;

    fn step(&mut self, rng: &mut Rng) -> Result<Progress<ParallelStats>, RunError> {
        if !self.inner.run.begin() {
            return Ok(Progress::Done(self.output()));
        }
        if redraws_spent(&self.inner.cfg, &self.inner.run.stats) {
            return Ok(self.end(Status::BudgetExhausted));
        }
        let workers = self.workers;
        let Qrrt { oracle, tree, cfg, amp, entries, posterior, run, .. } = &mut self.inner;
        let stats = &mut run.stats;
        let (oracle, tree) = (&mut **oracle, &mut **tree);
        stats.databases += 1;
        let (screen, marked) = fill_database(oracle, &*tree, cfg, entries, amp, stats, rng)?;
        let entries = &*entries;
        // Line 11: one k for every worker, from the manager.
        let n = amp.len();
        let (k, counting_calls) = match cfg.strategy {
            // The simulator's true m: the k best for P workers (fewer iterates once the
            // picks would saturate at m); one worker keeps the rule's Eq. (imax).
            Strategy::Fixed(IterationRule::Exact) if workers > 1 => {
                let k_max = theory::i_max(n as f32, (marked as f32).max(1.0)).unwrap_or(0);
                (best_iterates(n as f32, marked as f32, k_max, workers as u32), 0)
            }
            Strategy::Fixed(rule) => {
                let view = RoundView {
                    databases: stats.databases,
                    tree_len: tree.len(),
                    entries: n,
                    marked,
                    l1_distance: cfg.sampling.l1_distance(),
                };
                rule.iterations(&view, rng)?
            }
            Strategy::Adaptive(a) => {
                (posterior.as_deref().map_or(0, |p| p.choose_for_workers(a.optimism, workers as u32, n)), 0)
            }
            Strategy::Bbht => (0, 0),
        };
        stats.oracle_calls += counting_calls;
        self.depth += counting_calls;
        // Never start iterates whose calls and checks would cross the budget.
        let p = workers as u64;
        let cost = p.saturating_mul(u64::from(k) + 1);
        if stats.oracle_calls.saturating_add(cost) > cfg.budget.oracle_calls {
            return Ok(self.end(Status::BudgetExhausted));
        }
        // Lines 12-15 on each worker's register: P copies of Q^k W|0>, one measurement each.
        amp.amplify(k)?;
        stats.oracle_calls += p * u64::from(k);
        stats.grover_iterations += p * u64::from(k);
        // The checks run side by side: one more unit of depth, when there are checks.
        self.depth += u64::from(k) + u64::from(cfg.final_check);
        let (mut picks, repeats) = Picks::measure(amp, workers, rng)?;
        self.picks += picks.workers as u64;
        self.duplicates += repeats;
        // Line 16's final checks, one per distinct pick, side by side.
        for (&i, ok) in picks.index.iter().zip(picks.passed.iter_mut()).take(picks.count) {
            let (from, to) = edge(&*tree, entries.get(i));
            let o = &mut *oracle;
            *ok = amp.check(i, cfg.final_check, stats, || o.check(from, to, rng))?;
        }
        if let (Strategy::Adaptive(a), Some(post)) = (cfg.strategy, posterior.as_deref_mut()) {
            // Each worker's measurement is one draw at this k; the drift once per database.
            for (n, ok) in picks.outcomes().enumerate() {
                post.update(k, ok, if n == 0 { a.drift } else { 0.0 });
            }
        }
        // Line 16: the distinct picks that passed join the tree, in the workers' order.
        let attempts = stats.goal_attempts;
        let mut done = false;
        for i in picks.passing() {
            let mut e = *entries.get(i);
            // Only a run without final checks admits a lazy entry: its parent is the nearest
            // node now.
            if screen && oracle.unreachable_target(e.point) {
                e.parent = tree.nearest(e.point, cfg.metric);
            }
            if admit(tree, (e.point, e.parent), cfg.nodes, cfg.goal.as_ref(), stats, oracle, rng)? {
                done = true;
                break;
            }
        }
        self.depth += stats.goal_attempts - attempts;
        if done {
            self.inner.run.finish();
            return Ok(Progress::Done(self.output()));
        }
        Ok(Progress::Running)
    }

    fn stats(&self) -> &PlanStats {
        self.inner.stats()
    }

    fn spent(&self) -> bool {
        self.inner.spent()
    }

    fn stop(&mut self) -> ParallelStats {
        self.inner.run.stop();
        self.output()
    }

    fn max_steps(&self) -> u64 {
        self.inner.max_steps()
    }
}

/// Grow `tree` (holding only the root) with Pq-RRT: [`drive`] over [`Pqrrt`].
pub fn plan<O: Reachability + ?Sized, T: TreeStore + ?Sized>(
    oracle: &mut O,
    cfg: &PqrrtConfig,
    ws: QrrtWorkspace<'_>,
    tree: &mut T,
    rng: &mut Rng,
    keep_going: impl FnMut(&PlanStats) -> bool,
) -> Result<ParallelStats, PlanError> {
    Ok(drive(Pqrrt::new(oracle, cfg, ws, tree)?, rng, keep_going)?)
}
