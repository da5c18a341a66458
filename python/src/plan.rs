//! `qrrt.plan`, `qrrt.reach`, `qrrt.theory` and `qrrt.cli`'s native half: the CLI's own
//! option parser and code paths, so that a result equals `qrrt plan --json`'s for the same
//! inputs and seed.

use crate::errors::{catching, guarded, raise, Kind};
use crate::map::{Lattice, NativeMap};
use crate::workers;
use pyo3::prelude::*;
use qrrt_harness::cli::clap_line;
use qrrt_harness::cli::plan::{self, Outcome};
use qrrt_harness::planning::StopFlag;
use qrrt_kernel::oracle::LtiOracle;
use std::sync::mpsc;
use std::time::Duration;

/// How often a plan's waiting thread looks for Ctrl-C (the plan itself then ends at its next
/// round).
const SIGNAL_POLL: Duration = Duration::from_millis(20);

/// What a plan thread hands back: the outcome, or the failure's message and its kind.
type PlanResult = Result<Outcome, (Kind, String)>;

/// Run `qrrt plan` with `words` (its options, without `qrrt plan`) on `map` (or on the
/// `--map`/`--random` the words name when `map` is `None`). The GIL is released while the
/// plan runs on a pooled thread ([`workers`]); Ctrl-C raises the plan's stop flag and re-raises
/// `KeyboardInterrupt` once the plan has ended. Returns `(json, summary, complete,
/// warnings)`.
#[pyfunction]
#[pyo3(signature = (map, words))]
pub fn plan_words(
    py: Python<'_>,
    map: Option<Bound<'_, NativeMap>>,
    words: Vec<String>,
) -> PyResult<(String, String, bool, Vec<String>)> {
    guarded(py, || {
        let args = plan::parse(&words).map_err(|e| raise(py, Kind::Input, clap_line(&e)))?;
        let map: Option<Py<NativeMap>> = map.map(Bound::unbind);
        let stop = StopFlag::new();
        let worker_stop = stop.clone();
        let job = move || {
            let result = catching(|| {
                let given = map.as_ref().map(|m| m.get().given());
                plan::outcome(&args, given, Some(worker_stop))
            });
            let sent: PlanResult = match result {
                Ok(Ok(out)) => Ok(out),
                Ok(Err(e)) => Err((Kind::Input, e.to_string())),
                Err(message) => Err((Kind::Internal, message)),
            };
            // The map goes back to be released where the interpreter is attached.
            (sent, map)
        };
        let mut rx = workers::run(job)
            .ok_or_else(|| raise(py, Kind::Internal, "no thread could be started for the plan"))?;
        let mut interrupted: Option<PyErr> = None;
        let outcome = loop {
            // The receiver goes into the GIL-free wait and comes back (it is `Send`, not
            // `Sync`).
            let (got, back) = py.detach(move || (rx.recv_timeout(SIGNAL_POLL), rx));
            rx = back;
            match got {
                Ok((result, map)) => {
                    drop(map);
                    break Some(result);
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => break None,
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if interrupted.is_none() {
                        if let Err(e) = py.check_signals() {
                            stop.raise();
                            interrupted = Some(e);
                        }
                    }
                }
            }
        };
        let warnings = qrrt_harness::cli::take_warnings();
        if let Some(e) = interrupted {
            return Err(e);
        }
        match outcome {
            Some(Ok(out)) => {
                if let Some(after) = out.after {
                    return Err(raise(py, Kind::Plan, after));
                }
                Ok((out.json, out.summary, out.complete, warnings))
            }
            Some(Err((kind, message))) => Err(raise(py, kind, message)),
            None => Err(raise(py, Kind::Internal, "the plan thread ended without an answer")),
        }
    })
}

/// The LTI oracle's answer for each query of `coords` (4 numbers a query on a plane map,
/// `px, py, tx, ty`; 6 on a 3-D map with SPEC 7's closed loop), as `qrrt reach` answers.
#[pyfunction]
pub fn reach_many(py: Python<'_>, map: Bound<'_, NativeMap>, coords: Vec<f32>) -> PyResult<Vec<bool>> {
    guarded(py, || {
        let m = map.get();
        let outside = |i: usize, q: &[f32]| {
            raise(
                py,
                Kind::Input,
                format!("query {i}: a point lies outside the map {:?} (or is not finite): {q:?}", m.dims()),
            )
        };
        match &m.lattice {
            Lattice::Plane(l) => {
                if coords.len() % 4 != 0 {
                    return Err(raise(py, Kind::Input, "a plane map's queries are px, py, tx, ty"));
                }
                let mut oracle = LtiOracle::new(l, &qrrt_kernel::oracle::LtiSystem::PAPER)
                    .map_err(|e| raise(py, Kind::Input, e.to_string()))?;
                coords
                    .chunks_exact(4)
                    .enumerate()
                    .map(|(i, q)| match q {
                        &[px, py_, tx, ty] => oracle
                            .query(qrrt_kernel::Point::new(px, py_), qrrt_kernel::Point::new(tx, ty))
                            .map_err(|_| outside(i, q)),
                        _ => Err(outside(i, q)),
                    })
                    .collect()
            }
            Lattice::Voxel(g) => {
                use qrrt_kernel::voxel::sums::VolumeSums;
                use qrrt_kernel::voxel::{Rates, VoxelOracle};
                if coords.len() % 6 != 0 {
                    return Err(raise(py, Kind::Input, "a 3-D map's queries are px, py, pz, tx, ty, tz"));
                }
                let table = match m.sums.get() {
                    Some(t) => t,
                    None => {
                        let t = qrrt_harness::jobs::voxel::table(g)
                            .map_err(|e| raise(py, Kind::Input, e.to_string()))?;
                        m.sums.get_or_init(|| t)
                    }
                };
                let sums = VolumeSums::from_table(&g.dims(), table)
                    .map_err(|e| raise(py, Kind::Input, e.to_string()))?;
                let mut oracle = VoxelOracle::with_table(g, Rates::spec(), sums)
                    .map_err(|e| raise(py, Kind::Input, e.to_string()))?;
                coords
                    .chunks_exact(6)
                    .enumerate()
                    .map(|(i, q)| match q {
                        &[a, b, c, d, e, f] => {
                            oracle.query(&[a, b, c], &[d, e, f]).map_err(|_| outside(i, q))
                        }
                        _ => Err(outside(i, q)),
                    })
                    .collect()
            }
        }
    })
}

/// `qrrt theory --qubits N --marked M` as JSON text.
#[pyfunction]
pub fn theory_database(py: Python<'_>, qubits: u32, marked: u64) -> PyResult<String> {
    guarded(py, || {
        qrrt_harness::quantum::theory_database(qubits, marked)
            .map(|v| v.to_string())
            .map_err(|e| raise(py, Kind::Input, e.to_string()))
    })
}

/// `qrrt theory --concentration R --size L [--nodes M] [--q Q] [--v V] [--oracle-budget NX]`
/// as JSON text.
#[pyfunction]
#[pyo3(signature = (concentration, size, nodes=None, q=0.0, v=0.0, oracle_budget=None))]
pub fn theory_lattice(
    py: Python<'_>,
    concentration: f32,
    size: f32,
    nodes: Option<u32>,
    q: f32,
    v: f32,
    oracle_budget: Option<f32>,
) -> PyResult<String> {
    guarded(py, || {
        qrrt_harness::quantum::theory_lattice(concentration, size, nodes, q, v, oracle_budget)
            .map(|v| v.to_string())
            .map_err(|e| raise(py, Kind::Input, e.to_string()))
    })
}

/// Run the `qrrt` command line on `words` (the first is the program's name) in this process,
/// its output on this process's standard output and error; returns its exit status. The
/// package's `python -m qrrt` calls it.
#[pyfunction]
pub fn cli_main(py: Python<'_>, words: Vec<String>) -> PyResult<u8> {
    guarded(py, || {
        let code = py.detach(|| qrrt_harness::cli::main_from(words));
        Ok((0..=255u8).find(|&k| std::process::ExitCode::from(k) == code).unwrap_or(1))
    })
}

/// `qrrt plan`'s options (without `--`), each with whether it takes a value.
#[pyfunction]
pub fn plan_options() -> Vec<(String, bool)> {
    plan::option_names()
}

/// The baseline of `bench/python`: `qrrt plan`'s library path (`cli::plan::outcome` on the
/// given map, in Rust, no Python layer, no thread, no stop flag) timed `reps` times; seconds
/// per run.
#[pyfunction]
pub fn bench_library_plan(
    py: Python<'_>,
    map: Bound<'_, NativeMap>,
    words: Vec<String>,
    reps: u32,
) -> PyResult<Vec<f64>> {
    guarded(py, || {
        let args = plan::parse(&words).map_err(|e| raise(py, Kind::Input, clap_line(&e)))?;
        let given = map.get().given();
        let mut times = Vec::new();
        for _ in 0..reps {
            let t = std::time::Instant::now();
            let out = py.detach(|| plan::outcome(&args, Some(given), None));
            times.push(t.elapsed().as_secs_f64());
            out.map_err(|e| raise(py, Kind::Input, e.to_string()))?;
        }
        let _ = qrrt_harness::cli::take_warnings();
        Ok(times)
    })
}

/// The closed-loop curve from `p` to `t` on a plane map with the paper's system (SPEC 2), as
/// `qrrt plan --svg` draws a tree edge: points of `x(s) = t + exp((A - BK) s)(p - t)`. An end
/// that is not finite as an `f32` (the kernel's states), or a curve that overflows, is refused
/// with `qrrt.InputError`.
#[pyfunction]
pub fn lti_curve(py: Python<'_>, p: (f64, f64), t: (f64, f64)) -> PyResult<Vec<(f64, f64)>> {
    guarded(py, || {
        let ends = [("p", p), ("t", t)];
        for (name, (x, y)) in ends {
            if !((x as f32).is_finite() && (y as f32).is_finite()) {
                return Err(raise(
                    py,
                    Kind::Input,
                    format!("{name} = ({x:?}, {y:?}) is not finite as the kernel's f32 coordinates"),
                ));
            }
        }
        let m = qrrt_harness::agreement::closed_loop_f64(&qrrt_kernel::oracle::LtiSystem::PAPER);
        let (a, b) = ([p.0 as f32, p.1 as f32], [t.0 as f32, t.1 as f32]);
        let points = qrrt_harness::io::svg::curve(a, b, qrrt_harness::io::svg::Edges::Lti(m));
        if points.iter().any(|(x, y)| !(x.is_finite() && y.is_finite())) {
            return Err(raise(py, Kind::Input, format!("the curve from {p:?} to {t:?} is not finite")));
        }
        Ok(points)
    })
}
