//! q-RRT, the paper's Algorithm 2: per round a database of `2^n` (point, nearest parent)
//! pairs (lines 3-7), a phase mask from the oracle, `k` Grover iterates chosen by a
//! [`Strategy`] (lines 8-14), a Born-rule measurement (line 15) and, by default, a final
//! classical check before the entry joins the tree (line 16).

use super::adaptive::Posterior;
use super::candidate::{candidate, Sampling};
use super::round::{lent_database, Amplifier};
use super::rules::{Environment, IterationRule, RoundView, Strategy};
use super::tree::{Metric, TreeStore};
use super::{
    admit, check_tree_plan, drive, Budget, Goal, Incremental, PlanError, PlanStats, Progress, Status,
};
use crate::grid::sample::uniform_point;
use crate::grid::Grid;
use crate::math;
use crate::oracle::{OracleError, Reachability};
use crate::point::Point;
use crate::quantum::{words_for, Amp, QaaError, MAX_QUBITS};
use crate::rng::Rng;

/// q-RRT settings. The database size comes from the workspace.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct QrrtConfig {
    /// Stop when the tree has this many nodes (the paper's `M`).
    pub nodes: usize,
    /// How each database is searched.
    pub strategy: Strategy,
    /// Nearest-parent metric.
    pub metric: Metric,
    /// Candidate sampling.
    pub sampling: Sampling,
    /// Check the measured entry classically before admitting it (the paper's final check;
    /// on by default). Off admits the measured entry unchecked (Theorem 1). BBHT always
    /// checks.
    pub final_check: bool,
    /// Optional goal.
    pub goal: Option<Goal>,
    /// Budget (databases and oracle calls).
    pub budget: Budget,
}

impl QrrtConfig {
    /// The paper's experiment (sections V-B, V-C): an 11-node tree with the authors'
    /// `reference` rule on a random lattice of concentration `r` and length `L`.
    pub fn paper(env: Environment) -> Self {
        QrrtConfig { strategy: Strategy::Fixed(IterationRule::Reference(env)), ..QrrtConfig::default() }
    }
}

impl Default for QrrtConfig {
    /// An 11-node tree searched with BBHT (which needs no knowledge of the map), Euclidean
    /// parent, uniform samples, the default budget.
    fn default() -> Self {
        QrrtConfig {
            nodes: 11,
            strategy: Strategy::Bbht,
            metric: Metric::L2,
            sampling: Sampling::Uniform,
            final_check: true,
            goal: None,
            budget: Budget::default(),
        }
    }
}

/// One database entry: a candidate point and its nearest tree node.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Entry {
    /// Candidate point `t`.
    pub point: Point,
    /// Index of its nearest node `P`.
    pub parent: u16,
}

const EMPTY: Entry = Entry { point: Point::new(0.0, 0.0), parent: 0 };

/// Caller-lent buffers for one q-RRT run: `N = 2^n` amplitudes, `N` entries and
/// `ceil(N / 32)` mask words. The database size `N` is the amplitude buffer's length.
#[derive(Debug)]
pub struct QrrtWorkspace<'a> {
    amps: &'a mut [Amp],
    entries: &'a mut [Entry],
    mask: &'a mut [u32],
    posterior: Option<&'a mut Posterior>,
    qubits: u32,
}

impl<'a> QrrtWorkspace<'a> {
    /// Lend the three buffers. `amps.len()` must be a power of two up to `2^MAX_QUBITS`;
    /// `entries` needs as many entries and `mask` [`words_for`] that many words.
    pub fn new(
        amps: &'a mut [Amp],
        entries: &'a mut [Entry],
        mask: &'a mut [u32],
    ) -> Result<Self, PlanError> {
        let qubits = lent_database(amps, mask)?;
        let n = amps.len();
        if entries.len() < n {
            return Err(PlanError::WorkspaceTooSmall { need: n, have: entries.len() });
        }
        Ok(QrrtWorkspace { amps, entries, mask, posterior: None, qubits })
    }

    /// Lend the adaptive strategy's posterior too (about 4.5 KiB; [`Strategy::Adaptive`] needs
    /// it, the other strategies never touch it, so only their callers that run adaptive pay
    /// for it).
    pub fn with_posterior(self, posterior: &'a mut Posterior) -> Self {
        QrrtWorkspace { posterior: Some(posterior), ..self }
    }

    /// Database qubits `n`.
    pub fn qubits(&self) -> u32 {
        self.qubits
    }
}

macro_rules! sized_buffers {
    ($($n:literal: $plain:ident, $adaptive:ident;)*) => {$(
        #[doc = concat!("[`QrrtBuffers`] for a ", stringify!($n), "-entry database (`MW` written for you).")]
        pub type $plain = QrrtBuffers<$n, { words_for($n) }>;
        #[doc = concat!("[`AdaptiveBuffers`] for a ", stringify!($n), "-entry database (`MW` written for you).")]
        pub type $adaptive = AdaptiveBuffers<$n, { words_for($n) }>;
    )*};
}
sized_buffers! {
    32: QrrtBuffers32, AdaptiveBuffers32;
    64: QrrtBuffers64, AdaptiveBuffers64;
    128: QrrtBuffers128, AdaptiveBuffers128;
    256: QrrtBuffers256, AdaptiveBuffers256;
    512: QrrtBuffers512, AdaptiveBuffers512;
    1024: QrrtBuffers1024, AdaptiveBuffers1024;
}

/// Owned q-RRT buffers for a database of `N` entries (`N` a power of two, `MW =
/// words_for(N)` mask words; both checked at compile time). For firmware: one value on the
/// stack or in a `static`, no slices to line up. `QrrtBuffers<512, { words_for(512) }>` is
/// the paper's `n = 9` database (about 10 KiB).
#[derive(Debug, Clone)]
pub struct QrrtBuffers<const N: usize, const MW: usize> {
    amps: [Amp; N],
    entries: [Entry; N],
    mask: [u32; MW],
}

impl<const N: usize, const MW: usize> QrrtBuffers<N, MW> {
    const SIZES_OK: () = assert!(
        N.is_power_of_two() && N <= 1 << MAX_QUBITS && MW == words_for(N),
        "QrrtBuffers<N, MW>: N must be a power of two up to 2^26 and MW == words_for(N)"
    );
    /// Database qubits `n = log2 N`.
    pub const QUBITS: u32 = {
        let () = Self::SIZES_OK;
        N.trailing_zeros()
    };

    /// Zeroed buffers.
    pub const fn new() -> Self {
        let () = Self::SIZES_OK;
        QrrtBuffers { amps: [Amp::new(0.0, 0.0); N], entries: [EMPTY; N], mask: [0; MW] }
    }

    /// Lend the buffers to one plan.
    pub fn workspace(&mut self) -> QrrtWorkspace<'_> {
        QrrtWorkspace {
            amps: &mut self.amps,
            entries: &mut self.entries,
            mask: &mut self.mask,
            posterior: None,
            qubits: Self::QUBITS,
        }
    }
}

/// [`QrrtBuffers`] and the posterior of [`Strategy::Adaptive`] (about 4.5 KiB more): the
/// buffers of an adaptive run, and of any other (the others leave the posterior alone).
#[derive(Debug, Clone)]
pub struct AdaptiveBuffers<const N: usize, const MW: usize> {
    buffers: QrrtBuffers<N, MW>,
    posterior: Posterior,
}

impl<const N: usize, const MW: usize> AdaptiveBuffers<N, MW> {
    /// Zeroed buffers and an empty posterior (each plan initialises it for its database).
    pub const fn new() -> Self {
        AdaptiveBuffers { buffers: QrrtBuffers::new(), posterior: Posterior::EMPTY }
    }

    /// Lend the buffers and the posterior to one plan.
    pub fn workspace(&mut self) -> QrrtWorkspace<'_> {
        let AdaptiveBuffers { buffers, posterior } = self;
        buffers.workspace().with_posterior(posterior)
    }
}

impl<const N: usize, const MW: usize> Default for AdaptiveBuffers<N, MW> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize, const MW: usize> Default for QrrtBuffers<N, MW> {
    fn default() -> Self {
        Self::new()
    }
}

/// q-RRT as an [`Incremental`] planner: one step is one database round (Algorithm 2 lines
/// 3-16: the database, its mask, the search, the final check and the admission).
#[derive(Debug)]
pub struct Qrrt<'a, O: ?Sized, T: ?Sized> {
    oracle: &'a mut O,
    tree: &'a mut T,
    cfg: QrrtConfig,
    amp: Amplifier<'a>,
    entries: &'a mut [Entry],
    posterior: Option<&'a mut Posterior>,
    stats: PlanStats,
    /// Set once the run has ended.
    ended: bool,
}

impl<'a, O: Reachability + ?Sized, T: TreeStore + ?Sized> Qrrt<'a, O, T> {
    /// Check the inputs (the tree, the goal, the sampling, the rule's domain, the strategy's
    /// needs, the workspace) and set up the run; no oracle call and no draw yet.
    pub fn new(
        oracle: &'a mut O,
        cfg: &QrrtConfig,
        ws: QrrtWorkspace<'a>,
        tree: &'a mut T,
    ) -> Result<Self, PlanError> {
        check_tree_plan(oracle.grid(), cfg.nodes, cfg.goal.as_ref(), cfg.sampling, &*tree)?;
        let l1_distance = cfg.sampling.l1_distance();
        match cfg.strategy {
            Strategy::Fixed(rule) => rule.check(l1_distance)?,
            Strategy::Adaptive(_) if !cfg.final_check => return Err(PlanError::StrategyNeedsFinalCheck),
            Strategy::Adaptive(_) if ws.posterior.is_none() => return Err(PlanError::PosteriorMissing),
            Strategy::Adaptive(_) | Strategy::Bbht => {}
        }
        let QrrtWorkspace { amps, entries, mask, mut posterior, qubits } = ws;
        let n = 1usize << qubits;
        let have = entries.len();
        let entries = entries.get_mut(..n).ok_or(PlanError::WorkspaceTooSmall { need: n, have })?;
        let amp = Amplifier::new(amps, mask, qubits)?;
        if let (Strategy::Adaptive(_), Some(p)) = (cfg.strategy, posterior.as_deref_mut()) {
            p.init(n);
        }
        let mut stats = PlanStats::new();
        let ended = tree.len() >= cfg.nodes && cfg.goal.is_none();
        if ended {
            stats.status = Status::Complete;
        }
        Ok(Qrrt { oracle, tree, cfg: *cfg, amp, entries, posterior, stats, ended })
    }

    fn end(&mut self, status: Status) -> Progress<PlanStats> {
        self.stats.status = status;
        self.ended = true;
        Progress::Done(self.stats)
    }
}

impl<O: Reachability + ?Sized, T: TreeStore + ?Sized> Incremental for Qrrt<'_, O, T> {
    type Output = PlanStats;

    fn step(&mut self, rng: &mut Rng) -> Result<Progress<PlanStats>, PlanError> {
        if self.ended {
            return Ok(Progress::Done(self.stats));
        }
        if self.spent() {
            return Ok(self.end(Status::BudgetExhausted));
        }
        let Qrrt { oracle, tree, cfg, amp, entries, posterior, stats, .. } = self;
        let (oracle, tree) = (&mut **oracle, &mut **tree);
        let (width, height) = (oracle.grid().width(), oracle.grid().height());
        let n = amp.len();
        let l1_distance = cfg.sampling.l1_distance();
        stats.databases += 1;
        // Algorithm 2 lines 3-7: the database. An oracle that screens targets
        // ([`Reachability::unreachable_target`]) spares the nearest-parent search of a uniform
        // draw that no parent reaches: the entry is "lazy", its parent is found only if it is
        // admitted (the same draws, marks and tree; an oracle that does not screen, such as
        // [`crate::oracle::LtiOracle`], compiles to the plain loop).
        let screen = matches!(cfg.sampling, Sampling::Uniform) && oracle.screens_targets();
        for e in entries.iter_mut() {
            *e = if screen {
                let point = uniform_point(width, height, rng);
                let parent =
                    if oracle.unreachable_target(point) { 0 } else { tree.nearest(point, cfg.metric) };
                Entry { point, parent }
            } else {
                let (point, parent) = candidate(&*tree, cfg.metric, cfg.sampling, width, height, rng)?;
                Entry { point, parent }
            };
        }
        stats.samples += n as u64;
        // A lazy entry is checked from the root: unreachable from there as from any parent.
        let entries = &**entries;
        let entry = |i: usize| -> Result<(Point, Point), OracleError> {
            let e = entries.get(i).ok_or(OracleError::PointOutside)?;
            let from = tree.nodes().get(usize::from(e.parent)).copied().ok_or(OracleError::PointOutside)?;
            Ok((from, e.point))
        };
        // The phase mask: one classical evaluation per entry (oracle_evaluations).
        let m = amp.mark(stats, |i| {
            let (from, to) = entry(i)?;
            oracle.reachable(from, to, rng)
        })?;
        let measured = match cfg.strategy {
            Strategy::Bbht => {
                let remaining = cfg.budget.oracle_calls.saturating_sub(stats.oracle_calls);
                // BBHT's expected cost is at most 9/2 sqrt(N/m); give one database twice the
                // m = 1 figure before moving on to a fresh one.
                let per_db = (9.0 * math::sqrt(n as f32)) as u64 + 1;
                amp.search(remaining.min(per_db), stats, rng)?
            }
            Strategy::Fixed(_) | Strategy::Adaptive(_) => {
                // Line 11: k from the rule, or (adaptive) from what the run has seen: its own k
                // and the check outcomes.
                let k = match (cfg.strategy, posterior.as_deref()) {
                    (Strategy::Fixed(rule), _) => {
                        let view = RoundView {
                            databases: stats.databases,
                            tree_len: tree.len(),
                            entries: n,
                            marked: m,
                            l1_distance,
                        };
                        let (k, counting_calls) = rule.iterations(&view, rng)?;
                        stats.oracle_calls += counting_calls;
                        k
                    }
                    (Strategy::Adaptive(adaptive), Some(p)) => p.choose_with(adaptive.optimism),
                    // `new` refused an adaptive run without a posterior.
                    _ => 0,
                };
                // Never start iterates whose calls and final check would cross the budget.
                if stats.oracle_calls.saturating_add(u64::from(k) + 1) > cfg.budget.oracle_calls {
                    return Ok(self.end(Status::BudgetExhausted));
                }
                // Lines 12-15: apply Q^k to W|0>, measure; line 16's final check (always on
                // for the adaptive rule, which learns from it).
                let i = amp.amplify_and_measure(k, stats, rng)?;
                let ok = amp.check(i, cfg.final_check, stats, || {
                    let (from, to) = entry(i)?;
                    oracle.check(from, to, rng)
                })?;
                if let (Strategy::Adaptive(adaptive), Some(p)) = (cfg.strategy, posterior.as_deref_mut()) {
                    p.update(k, ok, adaptive.drift);
                }
                ok.then_some(i)
            }
        };
        // Line 16: add to the tree.
        if let Some(i) = measured {
            let mut e = *entries.get(i).ok_or(QaaError::EntryOutside)?;
            // Only a run without final checks admits a lazy entry: its parent is the nearest
            // node now, as at the draw (the tree has not changed since).
            if screen && oracle.unreachable_target(e.point) {
                e.parent = tree.nearest(e.point, cfg.metric);
            }
            if admit(tree, (e.point, e.parent), cfg.nodes, cfg.goal.as_ref(), stats, oracle, rng)? {
                self.ended = true;
                return Ok(Progress::Done(self.stats));
            }
        }
        Ok(Progress::Running)
    }

    fn stats(&self) -> &PlanStats {
        &self.stats
    }

    fn spent(&self) -> bool {
        self.ended
            || self.stats.databases >= self.cfg.budget.databases
            || self.stats.oracle_calls >= self.cfg.budget.oracle_calls
    }

    fn stop(&mut self) -> PlanStats {
        if !self.ended {
            self.end(Status::BudgetExhausted);
        }
        self.stats
    }

    fn max_steps(&self) -> u64 {
        self.cfg.budget.databases.saturating_add(1)
    }
}

/// Grow `tree` (holding only the root) with q-RRT on `oracle`'s grid: [`drive`] over
/// [`Qrrt`]. Input errors are reported before any work; running out of budget is
/// [`Status::BudgetExhausted`] with the partial tree.
pub fn plan<O: Reachability + ?Sized, T: TreeStore + ?Sized>(
    oracle: &mut O,
    cfg: &QrrtConfig,
    ws: QrrtWorkspace<'_>,
    tree: &mut T,
    rng: &mut Rng,
) -> Result<PlanStats, PlanError> {
    drive(Qrrt::new(oracle, cfg, ws, tree)?, rng, |_| true)
}
