//! q-FPS, the paper's Algorithm 1: a database of `2^n` random paths from start to goal
//! (lines 2-4), quantum counting of the feasible ones (line 5), `floor(pi/4 sqrt(2^n / m))`
//! Grover iterates (lines 6-11), a measurement and a final check (lines 12-13); a fresh
//! database when the check fails.
//!
//! Each path is a polyline `start, w_1, ..., w_K, goal` whose waypoints start evenly spaced on
//! the straight line (`w_j` at fraction `j / (K + 1)`) and are perturbed uniformly by up to
//! `deviation` on each axis, clamped into the map. Feasibility is the [`PathOracle`]'s
//! (for [`crate::oracle::SegmentPaths`]: every straight leg passes the exact,
//! corner-conservative walk). Checking one path is one oracle evaluation (mask building) or
//! one oracle call (final check).

use crate::grid::sample::clamp_half_open;
use crate::grid::Grid;
use crate::oracle::PathOracle;
use crate::planner::round::{lent_database, Amplifier};
use crate::planner::{
    check_goal, check_start, drive, Budget, BuildError, ConfigError, Goal, Incremental, PlanError, PlanStats,
    Progress, Run, RunError, Status, WorkspaceError,
};
use crate::point::Point;
use crate::quantum::{counting, Amp};
use crate::rng::Rng;
use crate::theory;

/// How q-FPS learns the number of feasible paths `m` (Algorithm 1 line 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum PathCount {
    /// Quantum counting with `bits` precision bits (`2^bits - 1` calls).
    Counting {
        /// Precision bits `t`.
        bits: u32,
    },
    /// The true `m` (a simulator-only baseline).
    Exact,
}

/// q-FPS settings. The database size comes from the workspace.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct QfpsConfig {
    /// Intermediate waypoints `K` per path.
    pub waypoints: usize,
    /// Largest perturbation of a waypoint on each axis (cells).
    pub deviation: f32,
    /// How `m` is found.
    pub count: PathCount,
    /// Check the measured path before returning it (on by default).
    pub final_check: bool,
    /// Budget (databases and oracle calls).
    pub budget: Budget,
}

impl Default for QfpsConfig {
    /// 3 waypoints perturbed by up to 8 cells, quantum counting with 7 bits, the final check.
    fn default() -> Self {
        QfpsConfig {
            waypoints: 3,
            deviation: 8.0,
            count: PathCount::Counting { bits: 7 },
            final_check: true,
            budget: Budget::default(),
        }
    }
}

/// q-FPS's inputs: a deviation that is negative or not finite is
/// [`ConfigError::DeviationInvalid`], a counting precision outside `1..=MAX_PRECISION`
/// [`ConfigError::Counting`] (shared with [`crate::space::planners::qfps`]).
pub(crate) fn check_paths(deviation: f32, count: PathCount) -> Result<(), ConfigError> {
    if deviation.is_nan() || deviation < 0.0 || deviation.is_infinite() {
        return Err(ConfigError::DeviationInvalid);
    }
    if let PathCount::Counting { bits } = count {
        counting::check_precision(bits).map_err(ConfigError::Counting)?;
    }
    Ok(())
}

/// The first `n K` waypoints of `waypoints` (`n` paths of `K = k_pts`) and the first `K + 2`
/// states of `out` (start, waypoints, goal), or the buffer that is too short.
pub(crate) fn lend_paths<'w, 'o, T>(
    waypoints: &'w mut [T],
    out: &'o mut [T],
    n: usize,
    k_pts: usize,
) -> Result<(&'w mut [T], &'o mut [T]), WorkspaceError> {
    let have = waypoints.len();
    let need = n.checked_mul(k_pts).ok_or(WorkspaceError::TooSmall { need: usize::MAX, have })?;
    let waypoints = waypoints.get_mut(..need).ok_or(WorkspaceError::TooSmall { need, have })?;
    let len = k_pts.saturating_add(2);
    let have = out.len();
    let out = out.get_mut(..len).ok_or(WorkspaceError::TooSmall { need: len, have })?;
    Ok((waypoints, out))
}

/// Caller-lent buffers: `N = 2^n` amplitudes, `N * K` waypoints, `ceil(N / 32)` mask words.
/// The database size `N` is the amplitude buffer's length.
#[derive(Debug)]
pub struct QfpsWorkspace<'a> {
    amps: &'a mut [Amp],
    waypoints: &'a mut [Point],
    mask: &'a mut [u32],
    qubits: u32,
}

impl<'a> QfpsWorkspace<'a> {
    /// Lend the buffers (`amps.len()` a power of two; the waypoint count is checked against
    /// the config's `K` when planning).
    pub fn new(
        amps: &'a mut [Amp],
        waypoints: &'a mut [Point],
        mask: &'a mut [u32],
    ) -> Result<Self, WorkspaceError> {
        let qubits = lent_database(amps, mask)?;
        Ok(QfpsWorkspace { amps, waypoints, mask, qubits })
    }

    /// Database qubits `n`.
    pub fn qubits(&self) -> u32 {
        self.qubits
    }
}

/// q-FPS as an [`Incremental`] planner: one step is one database round (Algorithm 1 lines
/// 2-13: the paths, their mask, the count, the search and the final check).
#[derive(Debug)]
pub struct Qfps<'a, P: ?Sized> {
    paths: &'a mut P,
    start: Point,
    goal: Point,
    cfg: QfpsConfig,
    amp: Amplifier<'a>,
    waypoints: &'a mut [Point],
    out: &'a mut [Point],
    run: Run,
    /// The path's length in `out` once found (0 before, and when the run ends without one).
    len: usize,
}

impl<'a, P: PathOracle + ?Sized> Qfps<'a, P> {
    /// Check the inputs (start, goal, deviation, counting precision, the workspace against
    /// `K`, and `out` against `K + 2`) and set up the run; no oracle call and no draw yet.
    pub fn new(
        paths: &'a mut P,
        start: Point,
        goal: &Goal,
        cfg: &QfpsConfig,
        ws: QfpsWorkspace<'a>,
        out: &'a mut [Point],
    ) -> Result<Self, BuildError> {
        check_start(paths.grid(), start)?;
        check_goal(paths.grid(), goal)?;
        check_paths(cfg.deviation, cfg.count)?;
        let QfpsWorkspace { amps, waypoints, mask, qubits } = ws;
        let (waypoints, out) = lend_paths(waypoints, out, 1usize << qubits, cfg.waypoints)?;
        let amp = Amplifier::new(amps, mask, qubits)?;
        Ok(Qfps {
            paths,
            start,
            goal: goal.point,
            cfg: *cfg,
            amp,
            waypoints,
            out,
            run: Run::new(cfg.budget.databases, cfg.budget.oracle_calls),
            len: 0,
        })
    }

    /// The run's result so far.
    fn output(&self) -> (PlanStats, usize) {
        (self.run.stats, self.len)
    }

    /// End the run with `status`; its result.
    fn end(&mut self, status: Status) -> Progress<(PlanStats, usize)> {
        self.run.end(status);
        Progress::Done(self.output())
    }
}

impl<P: PathOracle + ?Sized> Incremental for Qfps<'_, P> {
    type Output = (PlanStats, usize);

    fn step(&mut self, rng: &mut Rng) -> Result<Progress<(PlanStats, usize)>, RunError> {
        if !self.run.begin() {
            return Ok(Progress::Done(self.output()));
        }
        let Qfps { paths, start, goal, cfg, amp, waypoints, out, run, .. } = self;
        let stats = &mut run.stats;
        let paths = &mut **paths;
        let (start, g, k_pts, n) = (*start, *goal, cfg.waypoints, amp.len());
        let (w, h) = (paths.grid().width() as f32, paths.grid().height() as f32);
        stats.databases += 1;
        // Lines 2-4: 2^n random paths (the waypoints buffer holds exactly n * K points).
        for path in waypoints.chunks_exact_mut(k_pts.max(1)) {
            for (j, wp) in path.iter_mut().enumerate() {
                let f = (j + 1) as f32 / (k_pts + 1) as f32;
                let bx = start.x + (g.x - start.x) * f;
                let by = start.y + (g.y - start.y) * f;
                let dx = (rng.unit_f32() * 2.0 - 1.0) * cfg.deviation;
                let dy = (rng.unit_f32() * 2.0 - 1.0) * cfg.deviation;
                *wp = Point::new(clamp_half_open(bx + dx, 0.0, w), clamp_half_open(by + dy, 0.0, h));
            }
        }
        stats.samples += n as u64;
        let waypoints = &**waypoints;
        // The measured path: `i < N`, and the buffer holds exactly N paths of K points; past
        // the end (which no measurement gives) the straight line, so the lookup is total and
        // the check below judges whatever path is returned.
        let path_of = |i: usize| waypoints.get(i * k_pts..(i + 1) * k_pts).unwrap_or(&[]);
        let m = if k_pts == 0 {
            amp.mark(stats, |_| paths.path_free(start, &[], g, rng))?
        } else {
            amp.mark_each(stats, waypoints.chunks_exact(k_pts), |path| paths.path_free(start, path, g, rng))?
        };
        // Line 5: QCA (or the true m).
        let m_est = match cfg.count {
            PathCount::Exact => m as f64,
            PathCount::Counting { bits } => {
                // Never start a count whose 2^t - 1 calls would cross the budget.
                let cost = counting::applications(bits);
                if stats.oracle_calls.saturating_add(cost) > cfg.budget.oracle_calls {
                    return Ok(self.end(Status::BudgetExhausted));
                }
                let est = counting::count(n as u64, m as u64, bits, rng)?;
                stats.oracle_calls += est.oracle_calls;
                est.estimate
            }
        };
        if m_est < 0.5 {
            return Ok(Progress::Running);
        }
        // Lines 6-12.
        let k = theory::i_max(n as f32, (m_est as f32).min(n as f32))?;
        // Nor iterates whose calls and final check would.
        if stats.oracle_calls.saturating_add(u64::from(k) + 1) > cfg.budget.oracle_calls {
            return Ok(self.end(Status::BudgetExhausted));
        }
        let i = amp.amplify_and_measure(k, stats, rng)?;
        let path = path_of(i);
        // Line 13: the final check.
        if !amp.check(i, cfg.final_check, stats, || paths.check_path(start, path, g, rng))? {
            return Ok(Progress::Running);
        }
        // `out` holds exactly K + 2 points (checked in `new`): start, the path, the goal.
        let mut len = 0;
        for (slot, &p) in out.iter_mut().zip(core::iter::once(&start).chain(path).chain(core::iter::once(&g)))
        {
            *slot = p;
            len += 1;
        }
        self.len = len;
        Ok(self.end(Status::Complete))
    }

    fn stats(&self) -> &PlanStats {
        &self.run.stats
    }

    fn spent(&self) -> bool {
        self.run.spent()
    }

    fn stop(&mut self) -> (PlanStats, usize) {
        self.run.stop();
        self.output()
    }

    fn max_steps(&self) -> u64 {
        self.run.max_steps()
    }
}

/// Search for a path from `start` to `goal.point` on `paths`' grid: [`drive`] over [`Qfps`].
/// On success the path (start, the `K` waypoints, goal) is written to `out` (length `K + 2`)
/// and the status is [`Status::Complete`]; otherwise [`Status::BudgetExhausted`] with length 0.
pub fn plan<P: PathOracle + ?Sized>(
    paths: &mut P,
    start: Point,
    goal: &Goal,
    cfg: &QfpsConfig,
    ws: QfpsWorkspace<'_>,
    out: &mut [Point],
    rng: &mut Rng,
) -> Result<(PlanStats, usize), PlanError> {
    Ok(drive(Qfps::new(paths, start, goal, cfg, ws, out)?, rng, |_| true)?)
}
