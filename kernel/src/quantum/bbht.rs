//! Exponential search for an unknown number of marked entries (Boyer, Brassard, Hoyer,
//! Tapp 1998, section 4; SPEC 3's `bbht` rule).
//!
//! Start with `m = 1` and `lambda = 6/5`. Each round: pick `j` uniformly among the integers
//! `0 <= j < ceil(m)`, prepare the uniform state, apply `j` Grover iterates, measure, and check
//! the measured entry classically. Stop when the check succeeds; otherwise set
//! `m = min(lambda m, sqrt(N))` and repeat. Oracle calls: `j` per round plus one per check.
//! When no entry is marked the search never succeeds, so every run has a budget of oracle
//! calls and reports [`SearchStatus::BudgetExhausted`] when it runs out.

use super::{MarkedSet, QaaError, StateVector};
use crate::math::f64m;
use crate::rng::{Rng, RngError};

/// BBHT's growth factor `lambda` (any value in `(1, 4/3)` works; the paper and SPEC use 6/5).
pub const LAMBDA: f64 = 6.0 / 5.0;

/// How a search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum SearchStatus {
    /// A marked entry was measured and passed the classical check.
    Found(usize),
    /// The oracle-call budget ran out first.
    BudgetExhausted,
}

/// BBHT's iterate counts (section 4): from `m = 1`, each try draws `j` uniformly among the
/// integers `0 <= j < ceil(m)`; after a failed try `m = min(lambda m, sqrt(N))`. [`search`]
/// and the goal planners' BBHT rounds (`planner::qround`, priced for `j`-query oracles)
/// draw from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule {
    m: f64,
    sqrt_n: f64,
}

impl Schedule {
    /// The schedule of a database of `entries` entries, at `m = 1`.
    pub fn new(entries: usize) -> Self {
        Schedule { m: 1.0, sqrt_n: f64m::sqrt(entries as f64) }
    }

    /// This try's iterate count `j`, one draw from `rng`.
    pub fn draw(&self, rng: &mut Rng) -> Result<u64, RngError> {
        let whole = f64m::floor(self.m) as u64;
        rng.below((whole + u64::from((whole as f64) < self.m)).max(1))
    }

    /// The try failed: grow `m`, at most to `sqrt(N)`.
    pub fn failed(&mut self) {
        self.m = (LAMBDA * self.m).min(self.sqrt_n);
    }

    /// `sqrt(N)`.
    pub fn sqrt_n(&self) -> f64 {
        self.sqrt_n
    }
}

/// Result and cost of one BBHT search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SearchOutcome {
    /// Found entry or budget exhaustion.
    pub status: SearchStatus,
    /// Oracle calls: Grover iterates plus one classical check per measurement.
    pub oracle_calls: u64,
    /// Grover iterates alone.
    pub grover_iterations: u64,
    /// Measurements (rounds).
    pub measurements: u64,
}

/// Run BBHT on `state` (re-prepared each round) against `marked`, spending at most
/// `budget` oracle calls. A round that would exceed the budget is not started.
pub fn search(
    state: &mut StateVector<'_>,
    marked: &MarkedSet<'_>,
    budget: u64,
    rng: &mut Rng,
) -> Result<SearchOutcome, QaaError> {
    if marked.len() != state.len() {
        return Err(QaaError::SizeMismatch { state: state.len(), marked: marked.len() });
    }
    let mut schedule = Schedule::new(state.len());
    let mut out = SearchOutcome {
        status: SearchStatus::BudgetExhausted,
        oracle_calls: 0,
        grover_iterations: 0,
        measurements: 0,
    };
    // Each round costs at least one call, so `budget` rounds bound the loop.
    for _ in 0..budget {
        let j = schedule.draw(rng)?;
        if out.oracle_calls + j + 1 > budget {
            break;
        }
        state.uniform();
        state.grover(marked, j as u32)?;
        let i = state.measure(rng)?;
        out.grover_iterations += j;
        out.measurements += 1;
        out.oracle_calls += j + 1;
        if marked.contains(i) {
            out.status = SearchStatus::Found(i);
            return Ok(out);
        }
        schedule.failed();
    }
    Ok(out)
}
