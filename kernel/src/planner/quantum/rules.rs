//! How many Grover iterates one q-RRT database gets (SPEC section 3; Algorithm 2 line 11).
//!
//! A [`IterationRule`] picks a fixed `k` per database from what it is told (an estimate of
//! the reachable share `p`, the true `m`, or a quantum-counting estimate), then the database
//! gets one amplification, one measurement and one final check. A search [`Strategy`] such as
//! BBHT instead chooses its own sequence of iterate counts and checks inside one database.
//! Rules that model the environment carry what they assume about it ([`Environment`]), so a
//! rule that needs no knowledge cannot read any.

use crate::math;
use crate::planner::{ConfigError, RunError};
use crate::quantum::counting;
use crate::rng::Rng;
use crate::theory::{self, iterations_for_share, PStarCoefficients, TheoryError};

const PI_4: f32 = core::f32::consts::FRAC_PI_4;

/// What the `p*` rules assume about the map: the concentration `r` of blocked cells of a
/// random lattice and its characteristic length `L` (Eq. pstar).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Environment {
    /// Concentration `r` in `[0, 1]`.
    pub concentration: f32,
    /// Characteristic length `L > 0` (`sqrt(W H)` for a `W x H` map).
    pub length: f32,
}

impl Environment {
    /// The paper's random lattices: `L = 72` at concentration `r`.
    pub const fn paper(concentration: f32) -> Self {
        Environment { concentration, length: 72.0 }
    }

    /// The environment of a map, as the host computes it for `--map` (SPEC 3): `r` the share
    /// of blocked cells and `L = sqrt(W H)`. An empty grid gives `r = 0`, `L = 0`.
    pub fn of<G: crate::grid::Grid + ?Sized>(grid: &G) -> Self {
        let cells = grid.cells();
        let blocked = (0..cells).filter(|&i| !grid.is_free_index(i)).count();
        let concentration = if cells == 0 { 0.0 } else { blocked as f32 / cells as f32 };
        let length = math::sqrt(grid.width() as f32 * grid.height() as f32);
        Environment { concentration, length }
    }
}

/// A fixed-`k` iteration rule (SPEC 3).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum IterationRule {
    /// `floor(pi/4 sqrt(1 / p*(r, L)))`, the paper's printed Eq. (pstar) coefficients.
    Paper(Environment),
    /// The authors' code: `floor((k1 + k2) / 2)`, `k1 = pi/4 sqrt(1/p*(r, L))`,
    /// `k2 = pi/4 sqrt(1/p*(r, L/sqrt(c)))`, `c` = databases built so far (from 1), with the
    /// code's coefficients.
    Reference(Environment),
    /// Algorithm 2 line 10 as printed: the code's averaging, `floor((k1 + k2) / 2)`, but with
    /// `k2 = pi/4 sqrt(1/p*(r, L/sqrt(size(T))))`, `size(T)` the current tree size (the code
    /// divides by the databases built instead), with the code's coefficients.
    PrintedLine10(Environment),
    /// Theorem 2: `p*` at `L* = 3 L / sqrt(M)`, `M` the current tree size.
    P2(Environment),
    /// The code's averaging of [`IterationRule::Reference`] (`p*` at `L` and at
    /// `L/sqrt(c)`), with Eq. (pstar) refitted to what the LTI oracle reaches instead of
    /// connectivity (`qrrt report`, Fig. infillsigmoid): the built-in
    /// [`PStarCoefficients::LTI_FIT`] or coefficients of the caller's own fit.
    Fitted(Environment, PStarCoefficients),
    /// Section V-D: `floor(pi/4 sqrt(1/p))` with `p` from Eq. (L1) at concentration `r` and
    /// the L1 sampling distance (needs L1 sampling).
    L1 {
        /// Concentration `r`.
        concentration: f32,
    },
    /// From the true number of marked entries (a simulator-only baseline).
    Exact,
    /// From a quantum-counting estimate with `bits` precision bits (its `2^bits - 1` oracle
    /// calls are counted).
    Counting {
        /// Precision bits `t`.
        bits: u32,
    },
}

/// How one database is searched.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Strategy {
    /// One amplification with the rule's `k`, one measurement, then the final check.
    Fixed(IterationRule),
    /// Boyer-Brassard-Hoyer-Tapp search for an unknown number of marked entries
    /// (`lambda = 6/5`). Its measurements are checked classically as part of the algorithm
    /// (one call each), so there is no separate final check; one database gets at most
    /// `9 sqrt(N)` calls before a fresh one is built.
    Bbht,
    /// The adaptive rule: `k` from a posterior over the marked share, learnt from the final
    /// checks ([`crate::planner::adaptive`]). Needs no knowledge of the map and the final check on.
    Adaptive(crate::planner::adaptive::AdaptiveConfig),
}

/// What a rule may look at when it picks `k` for one database.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RoundView {
    /// Databases built so far, this one included.
    pub databases: u64,
    /// Current tree size.
    pub tree_len: usize,
    /// Entries `N`.
    pub entries: usize,
    /// Marked entries `m` (only [`IterationRule::Exact`] and the counting simulation read it).
    pub marked: usize,
    /// The L1 sampling distance, if any.
    pub l1_distance: Option<f32>,
}

/// The authors' averaging: `floor((k1 + k2) / 2)` with `k1` from `p*(r, L)` and `k2` from
/// `p*(r, L / sqrt(divisor))`, Eq. (pstar) with coefficients `c`.
fn averaged_k(env: Environment, divisor: f32, c: PStarCoefficients) -> Result<u32, TheoryError> {
    let p1 = theory::p_star(env.concentration, env.length, c)?;
    let p2 = theory::p_star(env.concentration, env.length / math::sqrt(divisor), c)?;
    let k1 = PI_4 * math::sqrt(1.0 / p1);
    let k2 = PI_4 * math::sqrt(1.0 / p2);
    Ok(math::to_u32_sat(math::floor((k1 + k2) / 2.0)))
}

impl IterationRule {
    /// Check the rule's parameters before any work: `r` and `L` in their domains, the L1
    /// rule with L1 sampling, a counting precision the simulator accepts.
    pub(crate) fn check(&self, l1_distance: Option<f32>) -> Result<(), ConfigError> {
        match *self {
            IterationRule::Paper(env)
            | IterationRule::Reference(env)
            | IterationRule::PrintedLine10(env)
            | IterationRule::P2(env) => {
                theory::p_star(env.concentration, env.length, PStarCoefficients::PAPER)?;
            }
            IterationRule::Fitted(env, c) => {
                theory::p_star(env.concentration, env.length, c)?;
            }
            IterationRule::L1 { concentration } => {
                let d = l1_distance.ok_or(ConfigError::RuleNeedsL1Sampling)?;
                theory::l1_connectivity(concentration, d)?;
            }
            IterationRule::Counting { bits } => {
                counting::check_precision(bits).map_err(ConfigError::Counting)?
            }
            IterationRule::Exact => {}
        }
        Ok(())
    }

    /// Line 11's iterate count for one database, and the oracle calls the rule itself spent
    /// (quantum counting's `2^t - 1`; zero otherwise).
    pub(crate) fn iterations(&self, view: &RoundView, rng: &mut Rng) -> Result<(u32, u64), RunError> {
        let (n, m) = (view.entries, view.marked);
        if let Some(k) = self.model_iterations(view.databases, view.tree_len, view.l1_distance)? {
            return Ok((k, 0));
        }
        let k = match *self {
            IterationRule::Counting { bits } => {
                let est = counting::count(n as u64, m as u64, bits, rng)?;
                let k = if est.estimate < 0.5 { 0 } else { theory::i_max(n as f32, est.estimate as f32)? };
                return Ok((k, est.oracle_calls));
            }
            IterationRule::Exact if m > 0 => theory::i_max(n as f32, m as f32)?,
            _ => 0,
        };
        Ok((k, 0))
    }

    /// The iterate count a rule that models the map (every rule but [`IterationRule::Exact`]
    /// and [`IterationRule::Counting`], which read the database: `None`) gives database
    /// number `databases` (from 1) when the tree holds `tree_len` nodes, with L1 sampling at
    /// `l1_distance`. A host can price a run from it before the run starts.
    pub fn model_iterations(
        &self,
        databases: u64,
        tree_len: usize,
        l1_distance: Option<f32>,
    ) -> Result<Option<u32>, TheoryError> {
        Ok(Some(match *self {
            IterationRule::Paper(env) => {
                iterations_for_share(theory::p_star(env.concentration, env.length, PStarCoefficients::PAPER)?)
            }
            IterationRule::Reference(env) => averaged_k(env, databases as f32, PStarCoefficients::REFERENCE)?,
            IterationRule::PrintedLine10(env) => {
                averaged_k(env, tree_len as f32, PStarCoefficients::REFERENCE)?
            }
            IterationRule::Fitted(env, c) => averaged_k(env, databases as f32, c)?,
            IterationRule::P2(env) => iterations_for_share(theory::p2_star(
                env.concentration,
                env.length,
                tree_len as u32,
                PStarCoefficients::PAPER,
            )?),
            IterationRule::L1 { concentration } => iterations_for_share(theory::l1_connectivity(
                concentration,
                // `check` required the distance; NaN is outside the equation's domain.
                l1_distance.unwrap_or(f32::NAN),
            )?),
            IterationRule::Exact | IterationRule::Counting { .. } => return Ok(None),
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn environment_of_a_map_is_its_blocked_share_and_side() {
        let mut g = crate::grid::lattice::Lattice32::new(8, 2).unwrap();
        for x in 0..4 {
            g.set_blocked(x, 1, true).unwrap();
        }
        let e = Environment::of(&g);
        assert_eq!(e.concentration, 0.25);
        assert_eq!(e.length, 4.0);
        assert_eq!(e, Environment { concentration: 4.0 / 16.0, length: 16f32.sqrt() });
    }

    fn k(rule: IterationRule, databases: u64, tree_len: usize) -> u32 {
        let view = RoundView { databases, tree_len, entries: 512, marked: 0, l1_distance: None };
        rule.iterations(&view, &mut Rng::seed_from_u64(1)).unwrap().0
    }

    /// `line10` divides by the tree size where `reference` divides by the databases built:
    /// equal when the two counts are equal, different when they part.
    #[test]
    fn line10_reads_size_t_where_the_code_reads_databases() {
        let env = Environment::paper(0.7);
        let (reference, line10) = (IterationRule::Reference(env), IterationRule::PrintedLine10(env));
        for c in [1u64, 2, 5, 11] {
            assert_eq!(k(reference, c, c as usize), k(line10, c, c as usize));
        }
        // After 40 databases and 5 nodes the code's L/sqrt(40) is far shorter than L/sqrt(5)
        // (at r = 0.7: k = 16 against 19).
        assert_eq!((k(reference, 40, 5), k(line10, 40, 5)), (16, 19));
        assert_eq!(k(line10, 40, 5), k(line10, 1, 5));
    }

    /// `fitted` is the code's averaging with other coefficients: with the code's own it is
    /// `reference`, with the LTI fit it asks for more iterates (the LTI-reachable share from
    /// one point is below the connected share).
    #[test]
    fn fitted_is_reference_with_its_own_coefficients() {
        let env = Environment::paper(0.6);
        for c in [1u64, 3, 11, 40] {
            let same = IterationRule::Fitted(env, PStarCoefficients::REFERENCE);
            assert_eq!(k(same, c, 5), k(IterationRule::Reference(env), c, 5));
            assert!(k(IterationRule::Fitted(env, PStarCoefficients::LTI_FIT), c, 5) > k(same, c, 5));
        }
        let bad = PStarCoefficients { a: f32::NAN, ..PStarCoefficients::LTI_FIT };
        assert!(IterationRule::Fitted(Environment { concentration: 0.6, length: -1.0 }, bad)
            .check(None)
            .is_err());
    }
}
