//! Kernel-versus-reference agreement: the cross-checks the tests and `qrrt validate` run.

use crate::io::fixtures::{fixed_pairs, near_pairs};
use crate::reference::{self, paper_closed_loop, RefGrid};
use qrrt_kernel::grid::sums::BlockedSums;
use qrrt_kernel::grid::Grid;
use qrrt_kernel::oracle::{ClosedLoop, FastLtiOracle, FastPaths, LtiSystem, OracleError};
use qrrt_kernel::Point;
use rayon::prelude::*;

/// A curve passing within this many cells of a grid corner is a near-tie.
pub const NEAR_TIE: f64 = 1e-3;

/// The kernel's closed loop for the paper's system and the reference's `f64` one.
pub fn paper() -> Option<(ClosedLoop, [[f64; 2]; 2])> {
    ClosedLoop::new(&LtiSystem::PAPER).ok().map(|c| (c, paper_closed_loop()))
}

/// The reference's view of a kernel grid (a plain copy of the cells).
pub fn ref_grid<G: Grid + ?Sized>(lattice: &G) -> RefGrid {
    RefGrid {
        width: lattice.width() as usize,
        height: lattice.height() as usize,
        blocked: (0..lattice.cells()).map(|i| !lattice.is_free_index(i)).collect(),
    }
}

/// One pair on which kernel and reference disagreed.
#[derive(Debug, Clone, Copy)]
pub struct Disagreement {
    /// Parent.
    pub p: Point,
    /// Target.
    pub t: Point,
    /// The kernel's answer.
    pub kernel: bool,
    /// Closest approach of the curve to a grid corner (reference).
    pub corner_margin: f64,
}

/// Totals of one comparison.
#[derive(Debug, Clone, Default)]
pub struct Agreement {
    /// Pairs compared.
    pub pairs: usize,
    /// Pairs the reference calls reachable.
    pub reachable: usize,
    /// Disagreements that are near-ties.
    pub near_ties: usize,
    /// Disagreements that are not near-ties (each one is a bug).
    pub real: Vec<Disagreement>,
    /// Pairs the kernel answered with an error instead of a decision (each one is a bug
    /// for the exact method; the conservative one may be undecided).
    pub kernel_errors: usize,
}

impl Agreement {
    /// Add another comparison's totals.
    pub fn merge(&mut self, o: Agreement) {
        self.pairs += o.pairs;
        self.reachable += o.reachable;
        self.near_ties += o.near_ties;
        self.real.extend(o.real);
        self.kernel_errors += o.kernel_errors;
    }
}

/// Compare the kernel oracle `closed` with the reference under closed loop `m64` (use
/// [`paper`] for the paper's system) on `count` pairs drawn from `seed`: half with uniform
/// targets ([`fixed_pairs`]), half with targets within 8 cells of the parent ([`near_pairs`]).
/// A conservative kernel may reject what the reference accepts; that is not counted.
/// A kernel error counts in [`Agreement::kernel_errors`], never as an answer.
pub fn compare_oracle<G: Grid + Sync + ?Sized>(
    lattice: &G,
    closed: ClosedLoop,
    m64: [[f64; 2]; 2],
    seed: u64,
    count: usize,
) -> Agreement {
    let grid = ref_grid(lattice);
    let conservative = closed.method() == qrrt_kernel::oracle::Method::Conservative;
    let pairs = comparison_pairs(lattice, seed, count);
    pairs
        .par_iter()
        .map(|&(p, t)| grade(&grid, m64, conservative, p, t, closed.reachable(lattice, p, t)))
        .reduce(Agreement::default, |mut a, b| {
            a.merge(b);
            a
        })
}

/// The pairs a comparison draws from `seed`: half with uniform targets ([`fixed_pairs`]),
/// half with targets within 8 cells of the parent ([`near_pairs`]).
fn comparison_pairs<G: Grid + ?Sized>(lattice: &G, seed: u64, count: usize) -> Vec<(Point, Point)> {
    let mut pairs = fixed_pairs(lattice, seed, count / 2);
    pairs.extend(near_pairs(lattice, seed.wrapping_add(1), count - count / 2, 8.0));
    pairs
}

/// One pair's kernel answer `k` graded against the reference.
fn grade(
    grid: &RefGrid,
    m64: [[f64; 2]; 2],
    conservative: bool,
    p: Point,
    t: Point,
    k: Result<bool, OracleError>,
) -> Agreement {
    let r = grid.reach(m64, (p.x as f64, p.y as f64), (t.x as f64, t.y as f64));
    let mut a = Agreement { pairs: 1, reachable: usize::from(r.reachable), ..Default::default() };
    let Ok(k) = k else {
        a.kernel_errors = 1;
        return a;
    };
    // A conservative kernel may reject what the reference accepts.
    let allowed = conservative && !k && r.reachable;
    if k != r.reachable && !allowed {
        if r.corner_margin < NEAR_TIE {
            a.near_ties = 1;
        } else {
            a.real.push(Disagreement { p, t, kernel: k, corner_margin: r.corner_margin });
        }
    }
    a
}

/// The fast-path oracle ([`FastLtiOracle`]) on one grid, against the exact oracle and the
/// reference.
#[derive(Debug, Clone, Default)]
pub struct FastAgreement {
    /// The fast oracle's answers graded against the reference, as [`compare_oracle`] grades
    /// the exact one's.
    pub reference: Agreement,
    /// Pairs on which the fast oracle's result (answer or error) differs from
    /// [`ClosedLoop::reachable`]'s: each one is a bug.
    pub exact_mismatches: Vec<(Point, Point)>,
    /// How the fast oracle answered.
    pub paths: FastPaths,
}

/// Compare [`FastLtiOracle`] for `closed` with the exact oracle (result for result) and with
/// the reference (as [`compare_oracle`] does), on the pairs [`compare_oracle`] draws.
pub fn compare_fast_oracle<G: Grid + Sync + ?Sized>(
    lattice: &G,
    closed: ClosedLoop,
    m64: [[f64; 2]; 2],
    seed: u64,
    count: usize,
) -> Result<FastAgreement, qrrt_kernel::Error> {
    let grid = ref_grid(lattice);
    let conservative = closed.method() == qrrt_kernel::oracle::Method::Conservative;
    let pairs = comparison_pairs(lattice, seed, count);
    let mut sums = vec![0u32; BlockedSums::len_for(lattice.width(), lattice.height())];
    let mut fast = FastLtiOracle::new(lattice, closed, &mut sums)?;
    let answers: Vec<_> = pairs.iter().map(|&(p, t)| fast.query(p, t)).collect();
    let exact_mismatches = pairs
        .iter()
        .zip(&answers)
        .filter(|(&(p, t), &k)| closed.reachable(lattice, p, t) != k)
        .map(|(&pt, _)| pt)
        .collect();
    let reference = pairs
        .par_iter()
        .zip(answers.par_iter())
        .map(|(&(p, t), &k)| grade(&grid, m64, conservative, p, t, k))
        .reduce(Agreement::default, |mut a, b| {
            a.merge(b);
            a
        });
    Ok(FastAgreement { reference, exact_mismatches, paths: fast.fast_paths() })
}

/// A kernel system's closed loop `A - B K` for the reference, in `f64` from its `f32` entries:
/// the reference's own [`reference::paper_closed_loop`] when the system is the paper's (its
/// printed matrices, checked against the kernel's in `the_reference_has_the_papers_matrices`).
pub fn closed_loop_f64(system: &LtiSystem) -> [[f64; 2]; 2] {
    if *system == LtiSystem::PAPER {
        return reference::paper_closed_loop();
    }
    let f = |m: [[f32; 2]; 2]| m.map(|r| r.map(f64::from));
    reference::closed_loop(f(system.a), f(system.b), f(system.k))
}

#[cfg(test)]
mod paper_matrices {
    use crate::reference::{PAPER_A, PAPER_B, PAPER_K};
    use qrrt_kernel::oracle::LtiSystem;

    /// The reference keeps its own copy of the paper's matrices; they are the kernel's.
    #[test]
    fn the_reference_has_the_papers_matrices() {
        let f = |m: [[f64; 2]; 2]| m.map(|r| r.map(|v| v as f32));
        let k = LtiSystem::PAPER;
        assert_eq!((f(PAPER_A), f(PAPER_B), f(PAPER_K)), (k.a, k.b, k.k));
    }
}
