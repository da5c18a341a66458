//! q-RRT, the paper's Algorithm 2: per round a database of `2^n` (point, nearest parent)
//! pairs (lines 3-7), a phase mask from the oracle, `k` Grover iterates chosen by a
//! [`Strategy`] (lines 8-14), a Born-rule measurement (line 15) and, by default, a final
//! classical check before the entry joins the tree (line 16).

use crate::grid::sample::uniform_point;
use crate::grid::Grid;
use crate::math;
use crate::oracle::Reachability;
use crate::planner::adaptive::Posterior;
use crate::planner::candidate::{candidate_counted, Sampling};
use crate::planner::round::{lent_database, Amplifier, Database};
use crate::planner::rules::{Environment, IterationRule, RoundView, Strategy};
use crate::planner::tree::{Metric, TreeStore};
use crate::planner::{
    admit, check_tree_plan, drive, resolve_nodes, Budget, BuildError, ConfigError, Goal, Incremental,
    PlanError, PlanStats, Progress, Run, RunError, Status, WorkspaceError, FILL_TREE,
};
use crate::point::Point;
use crate::quantum::{words_for, Amp, MAX_QUBITS};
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
        QrrtConfig {
            nodes: 11,
            strategy: Strategy::Fixed(IterationRule::Reference(env)),
            ..QrrtConfig::default()
        }
    }
}

impl Default for QrrtConfig {
    /// A tree grown to its capacity ([`FILL_TREE`]), searched with BBHT (which needs no
    /// knowledge of the map), Euclidean parent, uniform samples, the default budget.
    fn default() -> Self {
        QrrtConfig {
            nodes: FILL_TREE,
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
    ) -> Result<Self, WorkspaceError> {
        let qubits = lent_database(amps, mask)?;
        let n = amps.len();
        if entries.len() < n {
            return Err(WorkspaceError::TooSmall { need: n, have: entries.len() });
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
    pub(crate) oracle: &'a mut O,
    pub(crate) tree: &'a mut T,
    pub(crate) cfg: QrrtConfig,
    pub(crate) amp: Amplifier<'a>,
    pub(crate) entries: Database<'a, Entry>,
    pub(crate) posterior: Option<&'a mut Posterior>,
    /// The strategy's search, chosen once in `new` (see [`SearchFn`]).
    search: SearchFn<O, T>,
    pub(crate) run: Run,
}

/// What one round's search needs: the run's oracle, tree, config, database, register,
/// posterior and counters.
struct Round<'r, 'a, O: ?Sized, T: ?Sized> {
    oracle: &'r mut O,
    tree: &'r T,
    cfg: &'r QrrtConfig,
    entries: &'r Database<'a, Entry>,
    amp: &'r mut Amplifier<'a>,
    posterior: Option<&'r mut Posterior>,
    stats: &'r mut PlanStats,
    /// Marked entries `m`.
    marked: usize,
}

/// What a round's search ended with.
enum Searched {
    /// This entry passed (or, unchecked, was admitted).
    Admit(usize),
    /// Nothing to admit this round.
    Nothing,
    /// The next iterates and check would cross the call budget.
    OverBudget,
}

/// One strategy's search (Algorithm 2 lines 8-16). `Qrrt::new` picks it from the config by
/// a `match` that, for a caller whose config is a constant, folds to one function: firmware
/// that runs one strategy links that strategy's code only (the M0 build's 40 KiB depend on it).
type SearchFn<O, T> = for<'r, 'a> fn(Round<'r, 'a, O, T>, &mut Rng) -> Result<Searched, RunError>;

/// A lazy entry is checked from the root: unreachable from there as from any parent.
pub(crate) fn edge<T: TreeStore + ?Sized>(tree: &T, e: &Entry) -> (Point, Point) {
    (tree.node_or_root(e.parent), e.point)
}

/// BBHT on the database (it always checks what it finds).
fn search_bbht<O: Reachability + ?Sized, T: TreeStore + ?Sized>(
    r: Round<'_, '_, O, T>,
    rng: &mut Rng,
) -> Result<Searched, RunError> {
    let n = r.amp.len();
    let remaining = r.cfg.budget.oracle_calls.saturating_sub(r.stats.oracle_calls);
    // BBHT's expected cost is at most 9/2 sqrt(N/m); give one database twice the m = 1
    // figure before moving on to a fresh one.
    let per_db = (9.0 * math::sqrt(n as f32)) as u64 + 1;
    Ok(match r.amp.search(remaining.min(per_db), r.stats, rng)? {
        Some(i) => Searched::Admit(i),
        None => Searched::Nothing,
    })
}

/// `k` iterates, a measurement and line 16's final check.
fn amplify_and_check<O: Reachability + ?Sized, T: TreeStore + ?Sized>(
    r: &mut Round<'_, '_, O, T>,
    k: u32,
    rng: &mut Rng,
) -> Result<Option<(usize, bool)>, RunError> {
    // Never start iterates whose calls and final check would cross the budget.
    if r.stats.oracle_calls.saturating_add(u64::from(k) + 1) > r.cfg.budget.oracle_calls {
        return Ok(None);
    }
    // Lines 12-15: apply Q^k to W|0>, measure; line 16's final check.
    let i = r.amp.amplify_and_measure(k, r.stats, rng)?;
    let (from, to) = edge(r.tree, r.entries.get(i));
    let oracle = &mut *r.oracle;
    let ok = r.amp.check(i, r.cfg.final_check, r.stats, || oracle.check(from, to, rng))?;
    Ok(Some((i, ok)))
}

/// A fixed rule's `k` (line 11), then [`amplify_and_check`].
fn search_fixed<O: Reachability + ?Sized, T: TreeStore + ?Sized>(
    mut r: Round<'_, '_, O, T>,
    rng: &mut Rng,
) -> Result<Searched, RunError> {
    let Strategy::Fixed(rule) = r.cfg.strategy else { return Ok(Searched::Nothing) };
    let view = RoundView {
        databases: r.stats.databases,
        tree_len: r.tree.len(),
        entries: r.amp.len(),
        marked: r.marked,
        l1_distance: r.cfg.sampling.l1_distance(),
    };
    let (k, counting_calls) = rule.iterations(&view, rng)?;
    r.stats.oracle_calls += counting_calls;
    Ok(match amplify_and_check(&mut r, k, rng)? {
        None => Searched::OverBudget,
        Some((i, true)) => Searched::Admit(i),
        Some((_, false)) => Searched::Nothing,
    })
}

/// The adaptive posterior's `k` (from the run's own `k`s and check outcomes), then
/// [`amplify_and_check`], then the posterior's update.
fn search_adaptive<O: Reachability + ?Sized, T: TreeStore + ?Sized>(
    mut r: Round<'_, '_, O, T>,
    rng: &mut Rng,
) -> Result<Searched, RunError> {
    let Strategy::Adaptive(adaptive) = r.cfg.strategy else { return Ok(Searched::Nothing) };
    // `new` refused an adaptive run without a posterior.
    let k = r.posterior.as_deref().map_or(0, |p| p.choose_with(adaptive.optimism));
    let Some((i, ok)) = amplify_and_check(&mut r, k, rng)? else { return Ok(Searched::OverBudget) };
    if let Some(p) = r.posterior.as_deref_mut() {
        p.update(k, ok, adaptive.drift);
    }
    Ok(if ok { Searched::Admit(i) } else { Searched::Nothing })
}

impl<'a, O: Reachability + ?Sized, T: TreeStore + ?Sized> Qrrt<'a, O, T> {
    /// Check the inputs (the tree, the goal, the sampling, the rule's domain, the strategy's
    /// needs, the workspace) and set up the run; no oracle call and no draw yet.
    pub fn new(
        oracle: &'a mut O,
        cfg: &QrrtConfig,
        ws: QrrtWorkspace<'a>,
        tree: &'a mut T,
    ) -> Result<Self, BuildError> {
        let cfg = &QrrtConfig { nodes: resolve_nodes(cfg.nodes, tree.capacity()), ..*cfg };
        check_tree_plan(oracle.grid(), cfg.nodes, cfg.goal.as_ref(), cfg.sampling, &*tree)?;
        let l1_distance = cfg.sampling.l1_distance();
        match cfg.strategy {
            Strategy::Fixed(rule) => rule.check(l1_distance)?,
            Strategy::Adaptive(_) if !cfg.final_check => {
                return Err(ConfigError::StrategyNeedsFinalCheck.into())
            }
            Strategy::Adaptive(_) if ws.posterior.is_none() => {
                return Err(WorkspaceError::PosteriorMissing.into())
            }
            Strategy::Adaptive(_) | Strategy::Bbht => {}
        }
        let QrrtWorkspace { amps, entries, mask, mut posterior, qubits } = ws;
        let n = 1usize << qubits;
        let have = entries.len();
        let entries =
            entries.get_mut(..n).and_then(Database::new).ok_or(WorkspaceError::TooSmall { need: n, have })?;
        let amp = Amplifier::new(amps, mask, qubits)?;
        if let (Strategy::Adaptive(_), Some(p)) = (cfg.strategy, posterior.as_deref_mut()) {
            p.init(n);
        }
        let mut run = Run::new(cfg.budget.databases, cfg.budget.oracle_calls);
        if tree.len() >= cfg.nodes && cfg.goal.is_none() {
            run = run.ended_as(Status::Complete);
        }
        let search: SearchFn<O, T> = match cfg.strategy {
            Strategy::Bbht => search_bbht::<O, T>,
            Strategy::Fixed(_) => search_fixed::<O, T>,
            Strategy::Adaptive(_) => search_adaptive::<O, T>,
        };
        Ok(Qrrt { oracle, tree, cfg: *cfg, amp, entries, posterior, search, run })
    }

    /// The run's result so far.
    fn output(&self) -> PlanStats {
        self.run.stats
    }

    /// End the run with `status`; its result.
    fn end(&mut self, status: Status) -> Progress<PlanStats> {
        self.run.end(status);
        Progress::Done(self.output())
    }
}

/// Whether a run that redraws its L1 candidates ([`Sampling::L1SphereRedraw`]) has drawn its
/// `budget.samples` draws: its next database does not start. Each candidate's redraws are
/// bounded ([`crate::planner::candidate::REDRAW_BUDGET`]); this bounds a run whose tree stops
/// growing (every database's draws redrawn many times over) as the sample budget bounds RRT.
/// Uniform sampling draws one sample per entry and is bounded by `budget.databases`.
pub(crate) fn redraws_spent(cfg: &QrrtConfig, stats: &PlanStats) -> bool {
    matches!(cfg.sampling, Sampling::L1SphereRedraw { .. }) && stats.samples >= cfg.budget.samples
}

/// Algorithm 2 lines 3-7 and the phase mask, for q-RRT and Pq-RRT: fill the database with
/// (point, nearest parent) entries and mark the reachable ones (one classical evaluation
/// each, `oracle_evaluations`). Returns whether the entries were screened (see below) and
/// the marked count `m`.
///
/// An oracle that screens targets ([`Reachability::unreachable_target`]) spares the
/// nearest-parent search of a uniform draw that no parent reaches: the entry is "lazy", its
/// parent is found only if it is admitted (the same draws, marks and tree; an oracle that
/// does not screen, such as [`crate::oracle::LtiOracle`], compiles to the plain loop).
#[inline(always)]
pub(crate) fn fill_database<O: Reachability + ?Sized, T: TreeStore + ?Sized>(
    oracle: &mut O,
    tree: &T,
    cfg: &QrrtConfig,
    entries: &mut Database<'_, Entry>,
    amp: &mut Amplifier<'_>,
    stats: &mut PlanStats,
    rng: &mut Rng,
) -> Result<(bool, usize), RunError> {
    let (width, height) = (oracle.grid().width(), oracle.grid().height());
    let screen = matches!(cfg.sampling, Sampling::Uniform) && oracle.screens_targets();
    // Every uniform draw is a sample: one per entry, and an L1 redraw's rejected draws too.
    let mut draws = 0u64;
    for e in entries.iter_mut() {
        *e = if screen {
            let point = uniform_point(width, height, rng);
            let parent = if oracle.unreachable_target(point) { 0 } else { tree.nearest(point, cfg.metric) };
            Entry { point, parent }
        } else {
            let (point, parent, d) = candidate_counted(tree, cfg.metric, cfg.sampling, width, height, rng)?;
            draws += u64::from(d);
            Entry { point, parent }
        };
    }
    // A screened database draws uniformly: one draw an entry.
    stats.samples += if screen { amp.len() as u64 } else { draws };
    let entries = &*entries;
    let marked = amp.mark_each(stats, entries.iter(), |e| {
        let (from, to) = edge(tree, e);
        oracle.reachable(from, to, rng)
    })?;
    Ok((screen, marked))
}

impl<O: Reachability + ?Sized, T: TreeStore + ?Sized> Incremental for Qrrt<'_, O, T> {
    type Output = PlanStats;

    #[inline(never)]
    fn step(&mut self, rng: &mut Rng) -> Result<Progress<PlanStats>, RunError> {
        if !self.run.begin() {
            return Ok(Progress::Done(self.output()));
        }
        if redraws_spent(&self.cfg, &self.run.stats) {
            return Ok(self.end(Status::BudgetExhausted));
        }
        let Qrrt { oracle, tree, cfg, amp, entries, posterior, search, run, .. } = self;
        let stats = &mut run.stats;
        let (oracle, tree) = (&mut **oracle, &mut **tree);
        stats.databases += 1;
        let (screen, marked) = fill_database(oracle, &*tree, cfg, entries, amp, stats, rng)?;
        let entries = &*entries;
        let round = Round {
            oracle: &mut *oracle,
            tree: &*tree,
            cfg,
            entries,
            amp,
            posterior: posterior.as_deref_mut(),
            stats,
            marked,
        };
        let measured = match (*search)(round, rng)? {
            Searched::Admit(i) => Some(i),
            Searched::Nothing => None,
            Searched::OverBudget => return Ok(self.end(Status::BudgetExhausted)),
        };
        // Line 16: add to the tree.
        if let Some(i) = measured {
            let mut e = *entries.get(i);
            // Only a run without final checks admits a lazy entry: its parent is the nearest
            // node now, as at the draw (the tree has not changed since).
            if screen && oracle.unreachable_target(e.point) {
                e.parent = tree.nearest(e.point, cfg.metric);
            }
            if admit(tree, (e.point, e.parent), cfg.nodes, cfg.goal.as_ref(), stats, oracle, rng)? {
                self.run.finish();
                return Ok(Progress::Done(self.output()));
            }
        }
        Ok(Progress::Running)
    }

    fn stats(&self) -> &PlanStats {
        &self.run.stats
    }

    fn spent(&self) -> bool {
        self.run.spent()
    }

    fn stop(&mut self) -> PlanStats {
        self.run.stop();
        self.output()
    }

    fn max_steps(&self) -> u64 {
        self.run.max_steps()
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
    Ok(drive(Qrrt::new(oracle, cfg, ws, tree)?, rng, |_| true)?)
}
