//! q-FPS over a [`Space`] (the paper's Algorithm 1 with SPEC 8's oracle): a database of `2^n`
//! random paths from start to goal (lines 2-4), a count of the feasible ones (line 5), `k =
//! floor(pi/4 sqrt(2^n / m))` Grover iterates (lines 6-11), a measurement and its final check
//! (lines 12-13); a fresh database when the count finds none or the check fails.
//!
//! A path is the polyline `start, w_1, ..., w_K, goal`. Waypoint `w_j` starts on the
//! interpolation from start to goal at fraction `j / (K + 1)` and is perturbed by
//! [`Space::sample_near`] (on a lattice: up to `deviation` on each axis, clamped into it), as
//! the plane's [`crate::planner::qfps`] draws its waypoints (at `D = 2`, draw for draw). A
//! path is feasible when all of its `K + 1` motions are valid: on a lattice, SPEC 7's LTI
//! reach from each waypoint to the next, where the plane's q-FPS checks straight segments.
//!
//! **Pricing (SPEC 6 and 8).** One motion check is one oracle call, so a path's oracle
//! combines `j = K + 1` queries: one Grover iterate of it costs `2j - 1` calls, quantum
//! counting with `t` bits `(2^t - 1)(2j - 1)`, and the final check asks the legs in order and
//! stops at the first invalid one (1 to `j` calls). The plane's q-FPS prices a path oracle
//! application at one call, as SPEC 3 prices the paper's path oracle; at `K = 3` this planner
//! pays 7 calls where that one pays 1.

use crate::planner::qfps::{check_paths, lend_paths, PathCount};
use crate::planner::qround::{pay_count, KindStats};
use crate::planner::quantum::round::{lent_database, Amplifier};
use crate::planner::{Budget, ConfigError, PlanError, PlanStats, Run, RunError, Status, WorkspaceError};
use crate::quantum::Amp;
use crate::rng::Rng;
use crate::space::planners::check_ends;
use crate::space::Space;
use crate::theory;

/// q-FPS settings over a space. The database size comes from the workspace.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpaceQfpsConfig {
    /// Intermediate waypoints `K` per path.
    pub waypoints: usize,
    /// How far [`Space::sample_near`] moves a waypoint (a lattice: cells on each axis).
    pub deviation: f32,
    /// How `m` is found.
    pub count: PathCount,
    /// Budget (databases and oracle calls).
    pub budget: Budget,
}

impl Default for SpaceQfpsConfig {
    /// The plane's defaults: 3 waypoints moved by up to 8, counting with 7 bits.
    fn default() -> Self {
        let plane = crate::planner::qfps::QfpsConfig::default();
        SpaceQfpsConfig {
            waypoints: plane.waypoints,
            deviation: plane.deviation,
            count: plane.count,
            budget: plane.budget,
        }
    }
}

/// Caller-lent buffers: `N = 2^n` amplitudes, [`crate::quantum::words_for`]`(N)` mask words
/// and `N K` waypoints.
#[derive(Debug)]
pub struct SpaceQfpsWorkspace<'a, S> {
    amps: &'a mut [Amp],
    mask: &'a mut [u32],
    waypoints: &'a mut [S],
}

impl<'a, S> SpaceQfpsWorkspace<'a, S> {
    /// Lend the buffers (`amps.len()` a power of two; the waypoints are checked against `K`
    /// when planning).
    pub fn new(
        amps: &'a mut [Amp],
        mask: &'a mut [u32],
        waypoints: &'a mut [S],
    ) -> Result<Self, WorkspaceError> {
        lent_database(amps, mask)?;
        Ok(SpaceQfpsWorkspace { amps, mask, waypoints })
    }
}

/// Whether every leg of `start, path..., goal` is valid, asking the legs in order and
/// stopping at the first invalid one; the answer and the legs asked.
fn legs_valid<Sp: Space + ?Sized>(
    space: &mut Sp,
    start: &Sp::State,
    path: &[Sp::State],
    goal: &Sp::State,
    rng: &mut Rng,
) -> Result<(bool, u64), crate::oracle::OracleError> {
    let mut from = *start;
    let mut asked = 0u64;
    for to in path.iter().chain(core::iter::once(goal)) {
        asked += 1;
        if !space.check_motion(&from, to, rng)? {
            return Ok((false, asked));
        }
        from = *to;
    }
    Ok((true, asked))
}

/// Search for a path from `start` to `goal` over `space`. On success the path (start, the
/// `K` waypoints, goal) is written to `out` (at least `K + 2` states) and its length returned,
/// with [`Status::Complete`]; otherwise length 0 with the status that ended the run.
/// `keep_going` is asked before each database. Returns the run's counters, the rounds' ones
/// (`calls` includes the counts'), and the path's length in `out`.
#[allow(clippy::too_many_arguments)]
pub fn plan<Sp, F>(
    space: &mut Sp,
    start: &Sp::State,
    goal: &Sp::State,
    cfg: &SpaceQfpsConfig,
    ws: SpaceQfpsWorkspace<'_, Sp::State>,
    out: &mut [Sp::State],
    rng: &mut Rng,
    mut keep_going: F,
) -> Result<(PlanStats, KindStats, usize), PlanError>
where
    Sp: Space + ?Sized,
    F: FnMut(&PlanStats) -> bool,
{
    check_paths(cfg.deviation, cfg.count)?;
    // Asked with a generator of its own: the run's draws stay the plane q-FPS's.
    if space.sample_near(start, 0.0, &mut Rng::seed_from_u64(0)).is_none() {
        return Err(ConfigError::NearSamplingMissing.into());
    }
    let k_pts = cfg.waypoints;
    let SpaceQfpsWorkspace { amps, mask, waypoints } = ws;
    let n = amps.len();
    let (waypoints, out) = lend_paths(waypoints, out, n, k_pts)?;
    let qubits = n.trailing_zeros();
    let mut amp = Amplifier::new(amps, mask, qubits)?;
    let mut run = Run::new(cfg.budget.databases, cfg.budget.oracle_calls);
    let mut kind = KindStats::default();
    check_ends(space, start, Some(goal), &mut run.stats, rng)?;
    let queries = k_pts as u64 + 1;
    let per_iterate = 2 * queries - 1;
    let budget = cfg.budget.oracle_calls;
    for _ in 0..run.max_steps() {
        if !run.spent() && !keep_going(&run.stats) {
            break;
        }
        if !run.begin() {
            return Ok((run.stats, kind, 0));
        }
        let stats = &mut run.stats;
        stats.databases += 1;
        kind.rounds += 1;
        kind.entries += n as u64;
        // Lines 2-4: 2^n random paths (the buffer holds exactly n K states).
        for path in waypoints.chunks_exact_mut(k_pts.max(1)) {
            for (j, wp) in path.iter_mut().enumerate() {
                let base = space.interpolate(start, goal, (j + 1) as f32 / (k_pts + 1) as f32);
                *wp = space.sample_near(&base, cfg.deviation, rng).unwrap_or(base);
            }
        }
        stats.samples += n as u64;
        let paths = &*waypoints;
        let m =
            if k_pts == 0 {
                amp.mark(stats, |_| Ok(legs_valid(space, start, &[], goal, rng)?.0))?
            } else {
                amp.mark_each(stats, paths.chunks_exact(k_pts), |p| {
                    Ok(legs_valid(space, start, p, goal, rng)?.0)
                })?
            };
        kind.marked += m as u64;
        // Line 5: quantum counting (or the true m).
        let m_est = match cfg.count {
            PathCount::Exact => m as f64,
            PathCount::Counting { bits } => {
                match pay_count(n, m, bits, per_iterate, 0, budget, stats, &mut kind, rng)? {
                    Some(estimate) => estimate,
                    None => {
                        run.end(Status::BudgetExhausted);
                        return Ok((run.stats, kind, 0));
                    }
                }
            }
        };
        if m_est < 0.5 {
            continue;
        }
        // Lines 6-12: never start iterates whose calls and a full check would cross the budget.
        let k = theory::i_max(n as f32, (m_est as f32).min(n as f32)).map_err(RunError::from)?;
        let iterates = per_iterate.saturating_mul(u64::from(k));
        if stats.oracle_calls.saturating_add(iterates).saturating_add(queries) > budget {
            run.end(Status::BudgetExhausted);
            return Ok((run.stats, kind, 0));
        }
        let i = amp.amplify_and_measure(k, stats, rng)?;
        stats.oracle_calls += (per_iterate - 1) * u64::from(k);
        kind.iterates += u64::from(k);
        // The measured path: `i < N`, and the buffer holds exactly N paths of K states.
        let path = paths.get(i * k_pts..(i + 1) * k_pts).unwrap_or(&[]);
        // Line 13: the final check.
        let (ok, asked) = legs_valid(space, start, path, goal, rng).map_err(RunError::from)?;
        stats.oracle_calls += asked;
        kind.calls += iterates + asked;
        kind.check_queries += asked;
        if !ok {
            stats.failed_final_checks += 1;
            continue;
        }
        kind.found += 1;
        let mut written = 0;
        let states = core::iter::once(start).chain(path).chain(core::iter::once(goal));
        for (slot, s) in out.iter_mut().zip(states) {
            *slot = *s;
            written += 1;
        }
        run.end(Status::Complete);
        return Ok((run.stats, kind, written));
    }
    run.stop();
    Ok((run.stats, kind, 0))
}
