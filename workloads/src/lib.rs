//! The workloads that prove the kernel runs the same on a PC and on Cortex-M: a map parse, 64
//! oracle queries, a Grover run, quantum counting, and q-RRT (`reference` and `adaptive`) and
//! RRT plans.
//!
//! The firmware (`firmware/`, under QEMU) and the host (`qrrt digest`) run exactly these
//! functions through the same kernel and print the same text digest: every float as its bit
//! pattern, every counter in decimal. `firmware/check` compares the three digests byte for
//! byte. The digest is written without `core::fmt` (its formatting machinery carries panic
//! branches, which the firmware's panic-never link forbids).
#![no_std]

pub mod goal;
#[cfg(feature = "voxel")]
pub mod voxel;

use qrrt_kernel::grid::sample::{clamp_half_open, point_in_cell, uniform_point};
use qrrt_kernel::prelude::*;
use qrrt_kernel::quantum::{counting, Amp, MarkedSet, QaaError, StateVector};
use qrrt_kernel::theory;

/// Where digest bytes go (semihosting on the firmware, stdout on the host), and the board's
/// clock.
pub trait Sink {
    /// Write bytes.
    fn put(&mut self, bytes: &[u8]);

    /// A monotone tick count, if the board has a clock to offer. The firmware returns its
    /// SysTick count (under QEMU's `-icount`, ticks are a fixed number of instructions); the
    /// host returns `None`. With a clock, [`run`] adds `fw cost` lines after the digest: lines
    /// that start with `fw ` are board facts, never part of the compared digest.
    fn ticks(&mut self) -> Option<u64> {
        None
    }
}

/// Ticks spent in one measured segment of a run.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
struct Cost {
    /// Units of work (queries, rounds, calls).
    units: u64,
    /// Ticks of the whole segment.
    ticks: u64,
    /// Ticks of its longest [`Incremental::step`] (planner segments only).
    worst_step: u64,
    /// Steps taken (planner segments only).
    steps: u64,
}

/// Ticks spent in the measured segments of a run.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
struct Costs {
    /// The 64 oracle queries.
    oracle: Cost,
    /// The `reference` q-RRT plan (units: databases built, that is rounds).
    qrrt_reference: Cost,
    /// The `adaptive` q-RRT plan (rounds).
    qrrt_adaptive: Cost,
    /// The RRT plan (oracle calls).
    rrt: Cost,
}

/// What a stepped run took: the ticks of its longest step, and its steps.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct Steps {
    /// Ticks of the longest step (0 without a clock).
    pub worst: u64,
    /// Steps taken.
    pub steps: u64,
}

/// Drive `planner` to its end one [`Incremental::step`] at a time, as a firmware's background
/// task does (the blocking `plan` functions are the same loop), timing each step through the
/// sink's clock. At most [`Incremental::max_steps`] steps.
pub fn stepped<S: Sink, P: Incremental>(
    d: &mut Digest<'_, S>,
    mut planner: P,
    rng: &mut Rng,
) -> Result<(P::Output, Steps), Error> {
    let mut steps = Steps::default();
    for _ in 0..planner.max_steps() {
        let t0 = d.sink.ticks();
        let progress = planner.step(rng)?;
        if let (Some(a), Some(b)) = (t0, d.sink.ticks()) {
            steps.worst = steps.worst.max(b.saturating_sub(a));
        }
        steps.steps += 1;
        if let Progress::Done(out) = progress {
            return Ok((out, steps));
        }
    }
    Ok((planner.stop(), steps))
}

/// Ticks of `f`, measured through the sink's clock (0 without one).
fn timed<S: Sink, T>(d: &mut Digest<'_, S>, f: impl FnOnce(&mut Digest<'_, S>) -> T) -> (T, u64) {
    let t0 = d.sink.ticks();
    let out = f(d);
    let t1 = d.sink.ticks();
    let ticks = match (t0, t1) {
        (Some(a), Some(b)) => b.saturating_sub(a),
        _ => 0,
    };
    (out, ticks)
}

/// A digest writer: strings, hex words, decimals, newlines.
pub struct Digest<'a, S: Sink> {
    sink: &'a mut S,
}

impl<S: Sink> Digest<'_, S> {
    /// Whether the sink has a clock (the firmware's `icount` build).
    pub fn has_clock(&mut self) -> bool {
        self.sink.ticks().is_some()
    }
}

impl<'a, S: Sink> Digest<'a, S> {
    /// Write into `sink`.
    pub fn new(sink: &'a mut S) -> Self {
        Digest { sink }
    }

    /// A literal.
    pub fn s(&mut self, text: &str) -> &mut Self {
        self.sink.put(text.as_bytes());
        self
    }

    /// A `u32` as eight hex digits, preceded by a space.
    pub fn hex(&mut self, v: u32) -> &mut Self {
        let mut buf = [b' '; 9];
        for (i, slot) in buf.iter_mut().skip(1).enumerate() {
            let nibble = (v >> (28 - 4 * i as u32)) & 0xf;
            *slot = b"0123456789abcdef".get(nibble as usize).copied().unwrap_or(b'?');
        }
        self.sink.put(&buf);
        self
    }

    /// An `f32` as its bits.
    pub fn f32(&mut self, v: f32) -> &mut Self {
        self.hex(v.to_bits())
    }

    /// An `f64` as its bits (two hex words, high first).
    pub fn f64(&mut self, v: f64) -> &mut Self {
        let b = v.to_bits();
        self.hex((b >> 32) as u32).hex(b as u32)
    }

    /// A `u64` in decimal, preceded by a space.
    pub fn dec(&mut self, mut v: u64) -> &mut Self {
        let mut buf = [0u8; 21];
        let mut i = buf.len();
        for _ in 0..20 {
            i -= 1;
            if let Some(slot) = buf.get_mut(i) {
                *slot = b'0' + (v % 10) as u8;
            }
            v /= 10;
            if v == 0 {
                break;
            }
        }
        i -= 1;
        if let Some(slot) = buf.get_mut(i) {
            *slot = b' ';
        }
        self.sink.put(buf.get(i..).unwrap_or(&[]));
        self
    }

    /// End a line.
    pub fn nl(&mut self) -> &mut Self {
        self.sink.put(b"\n");
        self
    }
}

/// The Cortex-M4F profile's lattice (the 72 x 72, r = 0.55 fixture).
pub const MAP_72: &[u8] = include_bytes!("../../fixtures/lattices/gen-72-r55-s7.map");
/// The Cortex-M0 profile's lattice (the 32 x 32, r = 0.3 fixture).
pub const MAP_32: &[u8] = include_bytes!("../../fixtures/lattices/gen-32-r30-s1.map");

/// One board's workload sizes.
#[derive(Debug, Clone, Copy)]
pub struct Profile {
    /// Name printed in the digest.
    pub name: &'static str,
    /// Map file bytes.
    pub map: &'static [u8],
    /// Tree size.
    pub nodes: usize,
    /// Start point (a free cell of the largest component).
    pub start: Point,
    /// Which q-RRT rules to run.
    pub rules: Rules,
    /// Whether to run quantum counting (its outcome distribution is `f64` trigonometry: on the
    /// M0, whose planners never count, it would take about 6 KiB of its 40).
    pub counting: bool,
}

/// The q-RRT rules a profile runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rules {
    /// The authors' `reference` rule, then the `adaptive` one.
    ReferenceAndAdaptive,
    /// The `adaptive` rule alone (the M0: one q-RRT call keeps its strategy a constant, so
    /// the other strategies' code is not linked into its 40 KiB).
    Adaptive,
}

/// Cortex-M4F: L = 72 lattice, n = 9 database, M = 64 tree.
pub const M4F: Profile = Profile {
    name: "m4f",
    map: MAP_72,
    nodes: 64,
    start: Point::new(48.5, 44.5),
    rules: Rules::ReferenceAndAdaptive,
    counting: true,
};
/// Cortex-M0: L = 32 lattice, n = 8 database, M = 32 tree.
pub const M0: Profile = Profile {
    name: "m0",
    map: MAP_32,
    nodes: 32,
    start: Point::new(18.5, 25.5),
    rules: Rules::Adaptive,
    counting: false,
};

/// Run the M4F profile: an L = 72 lattice, a 2^9 database, a 64-node tree (about 13 KiB of
/// stack).
pub fn run_m4f<S: Sink>(sink: &mut S) -> Result<(), Error> {
    run::<S, { words_for(72 * 72) }, 512, { words_for(512) }, 64>(&M4F, sink)
}

/// Run the M0 profile: an L = 32 lattice, a 2^8 database, a 32-node tree (about 8 KiB of
/// stack).
pub fn run_m0<S: Sink>(sink: &mut S) -> Result<(), Error> {
    run::<S, { words_for(32 * 32) }, 256, { words_for(256) }, 32>(&M0, sink)
}

/// All workloads of one profile: `WORDS` lattice words, a database of `N` entries (`MW`
/// mask words; [`QrrtBuffers`] checks both at compile time and derives the qubits), `M` tree
/// nodes. A failed step stops the run and returns its error, so the digest then ends without
/// its `end` line.
pub fn run<S: Sink, const WORDS: usize, const N: usize, const MW: usize, const M: usize>(
    p: &Profile,
    sink: &mut S,
) -> Result<(), Error> {
    let mut d = Digest::new(sink);
    d.s("profile ").s(p.name).nl();
    let mut lattice = Lattice::<WORDS>::new(1, 1)?;
    parse_map(p.map, &mut lattice)?;
    d.s("map").dec(u64::from(lattice.width())).dec(u64::from(lattice.height()));
    d.dec(lattice.blocked_count() as u64).nl();
    let mut costs = Costs::default();
    let (queries, ticks) = timed(&mut d, |d| oracle_pairs(&lattice, d));
    costs.oracle = Cost { units: queries?, ticks, ..Cost::default() };
    grover::<S, N, MW>(p, &mut d)?;
    plans::<S, WORDS, N, MW, M>(p, &lattice, &mut d, &mut costs)?;
    d.s("end").nl();
    cost_lines(&mut d, &costs);
    Ok(())
}

/// The `fw cost` lines, when the sink has a clock. Not inlined, to keep it out of the
/// workloads' single hot function on the firmware.
#[inline(never)]
fn cost_lines<S: Sink>(d: &mut Digest<'_, S>, costs: &Costs) {
    if d.sink.ticks().is_some() {
        for (name, unit, c) in [
            ("oracle", "queries", costs.oracle),
            ("qrrt-reference", "rounds", costs.qrrt_reference),
            ("qrrt-adaptive", "rounds", costs.qrrt_adaptive),
            ("rrt", "calls", costs.rrt),
        ] {
            if c.units > 0 {
                d.s("fw cost ").s(name).s(" ").s(unit).dec(c.units).s(" ticks").dec(c.ticks);
                if c.steps > 0 {
                    d.s(" worst_step").dec(c.worst_step).s(" steps").dec(c.steps);
                }
                d.nl();
            }
        }
    }
}

/// 64 oracle queries, half of them near the parent; returns the number of queries.
fn oracle_pairs<S: Sink, G: Grid>(lattice: &G, d: &mut Digest<'_, S>) -> Result<u64, Error> {
    let mut oracle = LtiOracle::new(lattice, &LtiSystem::PAPER)?;
    let mut rng = Rng::seed_from_u64(101);
    let (mut lo, mut hi, mut reachable) = (0u32, 0u32, 0u64);
    for i in 0..64u32 {
        // Parent: a point in a free cell (bounded retries), target: uniform.
        let mut parent = Point::new(0.5, 0.5);
        for _ in 0..1000 {
            let c = rng.below(lattice.cells() as u64)? as usize;
            if lattice.is_free_index(c) {
                let w = lattice.width() as usize;
                let cell = (c.checked_rem(w).unwrap_or(0) as u32, c.checked_div(w).unwrap_or(0) as u32);
                parent = point_in_cell(cell, &mut rng);
                break;
            }
        }
        let Point { x: tx, y: ty } = uniform_point(lattice.width(), lattice.height(), &mut rng);
        // Half the targets near the parent so that some are reachable.
        let t = if i % 2 == 0 {
            Point::new(tx, ty)
        } else {
            let near = |v: f32, hi: f32, u: f32| clamp_half_open(v + (u * 2.0 - 1.0) * 3.0, 0.0, hi);
            Point::new(
                near(parent.x, lattice.width() as f32, tx / lattice.width() as f32),
                near(parent.y, lattice.height() as f32, ty / lattice.height() as f32),
            )
        };
        let ok = oracle.query(parent, t)?;
        if ok {
            reachable += 1;
            if i < 32 {
                lo |= 1 << i;
            } else {
                hi |= 1 << (i - 32);
            }
        }
    }
    d.s("oracle pairs 64 reachable").dec(reachable).s(" mask").hex(hi).hex(lo).nl();
    Ok(64)
}

fn grover<S: Sink, const N: usize, const MW: usize>(
    profile: &Profile,
    d: &mut Digest<'_, S>,
) -> Result<(), Error> {
    let qubits = QrrtBuffers::<N, MW>::QUBITS;
    let n = 1usize << qubits;
    let mut amps = [Amp::new(0.0, 0.0); N];
    let mut words = [0u32; MW];
    if words_for(n) > MW {
        return Err(QaaError::BufferTooSmall { need: words_for(n), have: MW }.into());
    }
    let mut marked = MarkedSet::new(&mut words, n)?;
    for i in 0..5 {
        marked.insert((i * 37) % n)?;
    }
    let k = theory::i_max(n as f32, 5.0)?;
    let mut state = StateVector::new(&mut amps, qubits)?;
    state.grover(&marked, k)?;
    let p = state.probability(&marked)?;
    d.s("grover n").dec(u64::from(qubits)).s(" m 5 k").dec(u64::from(k)).s(" p").f32(p);
    let a = state.amplitudes();
    d.s(" a0").f32(a.first().map_or(0.0, |x| x.re)).s(" a1").f32(a.get(1).map_or(0.0, |x| x.re)).nl();
    let mut rng = Rng::seed_from_u64(202);
    d.s("shots");
    for _ in 0..8 {
        d.dec(state.measure(&mut rng)? as u64);
    }
    d.nl();
    if !profile.counting {
        return Ok(());
    }
    let est = counting::count(n as u64, 5, 6, &mut rng)?;
    d.s("counting t 6 outcome").dec(u64::from(est.outcome)).s(" estimate").f64(est.estimate);
    d.s(" calls").dec(est.oracle_calls).nl();
    Ok(())
}

/// The digest lines of a plan: its counters, then every node with its parent.
pub fn tree_digest<S: Sink, const M: usize>(
    d: &mut Digest<'_, S>,
    name: &str,
    tree: &Tree<M>,
    stats: &PlanStats,
) {
    d.s(name).s(" status ").s(stats.status.as_str()).s(" nodes").dec(tree.len() as u64);
    d.s(" calls").dec(stats.oracle_calls).s(" evaluations").dec(stats.oracle_evaluations);
    d.s(" databases").dec(stats.databases).s(" failed").dec(stats.failed_final_checks).nl();
    for (i, (n, p)) in tree.nodes().iter().zip(tree.parents()).enumerate() {
        d.s(" ").dec(i as u64).s(" <-").dec(u64::from(*p)).f32(n.x).f32(n.y).nl();
    }
}

/// The plans' budget.
const BUDGET: Budget = Budget { databases: 5_000, samples: 1_000_000, oracle_calls: 1_000_000 };

/// The seed of the `reference` q-RRT plan (the digest's `qrrt` lines).
pub const REFERENCE_SEED: u64 = 303;

/// The config of a profile's `reference` q-RRT plan on its lattice: the authors' rule with
/// the lattice's blocked share and `L = sqrt(cells)`, the profile's tree size.
pub fn reference_config<const WORDS: usize>(p: &Profile, lattice: &Lattice<WORDS>) -> QrrtConfig {
    let r = lattice.blocked_count() as f32 / lattice.cells() as f32;
    let length = qrrt_kernel::math::sqrt(lattice.cells() as f32);
    let env = Environment { concentration: r, length };
    QrrtConfig { nodes: p.nodes, budget: BUDGET, ..QrrtConfig::paper(env) }
}

fn plans<S: Sink, const WORDS: usize, const N: usize, const MW: usize, const M: usize>(
    p: &Profile,
    lattice: &Lattice<WORDS>,
    d: &mut Digest<'_, S>,
    costs: &mut Costs,
) -> Result<(), Error> {
    let budget = BUDGET;
    {
        // One set of buffers for both q-RRT runs: the reference rule leaves the posterior alone.
        let mut buffers = AdaptiveBuffers::<N, MW>::new();
        let cfg = reference_config(p, lattice);
        let mut oracle = LtiOracle::new(lattice, &LtiSystem::PAPER)?;
        if p.rules == Rules::ReferenceAndAdaptive {
            let mut tree = Tree::<M>::new(p.start);
            let mut rng = Rng::seed_from_u64(REFERENCE_SEED);
            let planner = Qrrt::new(&mut oracle, &cfg, buffers.workspace(), &mut tree)?;
            let (run, ticks) = timed(d, |d| stepped(d, planner, &mut rng));
            let (stats, steps) = run?;
            costs.qrrt_reference =
                Cost { units: stats.databases, ticks, worst_step: steps.worst, steps: steps.steps };
            tree_digest(d, "qrrt", &tree, &stats);
        }
        // The adaptive rule: no r, no L, no m; it learns k from the final checks.
        let cfg = QrrtConfig { strategy: Strategy::Adaptive(AdaptiveConfig::default()), ..cfg };
        let mut tree = Tree::<M>::new(p.start);
        let mut rng = Rng::seed_from_u64(505);
        let planner = Qrrt::new(&mut oracle, &cfg, buffers.workspace(), &mut tree)?;
        let (run, ticks) = timed(d, |d| stepped(d, planner, &mut rng));
        let (stats, steps) = run?;
        costs.qrrt_adaptive =
            Cost { units: stats.databases, ticks, worst_step: steps.worst, steps: steps.steps };
        tree_digest(d, "qrrt-adaptive", &tree, &stats);
    }
    let cfg = RrtConfig { nodes: p.nodes, budget, ..RrtConfig::paper() };
    let mut oracle = LtiOracle::new(lattice, &LtiSystem::PAPER)?;
    let mut tree = Tree::<M>::new(p.start);
    let mut rng = Rng::seed_from_u64(404);
    let planner = Rrt::new(&mut oracle, &cfg, &mut tree)?;
    let (run, ticks) = timed(d, |d| stepped(d, planner, &mut rng));
    let (stats, steps) = run?;
    costs.rrt = Cost { units: stats.oracle_calls, ticks, worst_step: steps.worst, steps: steps.steps };
    tree_digest(d, "rrt", &tree, &stats);
    Ok(())
}
