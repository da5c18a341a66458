//! qrrt for Python: the extension module `qrrt._qrrt` behind the `qrrt` package.
//!
//! * [`map`]: `qrrt.Map`'s lattice (a `.map` or `.3dmap` file, a numpy array, a random lattice);
//! * [`plan`]: `qrrt.plan` through the CLI's own parser and code paths (so a result equals
//!   `qrrt plan --json`'s), `qrrt.reach`, `qrrt.theory` and the command line itself;
//! * [`space`]: `qrrt.plan_space`, the kernel's space planners on a box of R^d whose motion
//!   checks are a Python callable (the OMPL adapter, `qrrt.ompl`, runs on it);
//! * [`boxspace`]: the box of R^d `plan_space` plans on, its checks the caller's callables;
//! * [`workers`]: the pooled threads plans run on (the GIL free, Ctrl-C polled);
//! * [`errors`]: the exception hierarchy and the guard that turns a panic into
//!   `qrrt.InternalError`.
//!
//! Every function here runs inside [`errors::guarded`]; none can crash the interpreter.

use pyo3::prelude::*;

pub mod boxspace;
pub mod errors;
pub mod map;
pub mod plan;
pub mod space;
pub mod workers;

/// Panic on purpose inside the guard, so that the tests can see a panic become
/// `qrrt.InternalError` rather than a crash.
#[pyfunction]
fn _panic_for_test(py: Python<'_>) -> PyResult<()> {
    errors::guarded(py, || -> PyResult<()> {
        let v: Vec<u8> = Vec::new();
        let i = v.len() + 3;
        // An out-of-bounds index: a real panic, not a simulated one.
        #[allow(clippy::indexing_slicing)]
        let _ = v[i];
        Ok(())
    })
}

/// The extension module.
#[pymodule]
fn _qrrt(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::install_quiet_hook();
    m.add_class::<map::NativeMap>()?;
    m.add_function(wrap_pyfunction!(plan::plan_words, m)?)?;
    m.add_function(wrap_pyfunction!(plan::reach_many, m)?)?;
    m.add_function(wrap_pyfunction!(plan::plan_options, m)?)?;
    m.add_function(wrap_pyfunction!(plan::bench_library_plan, m)?)?;
    m.add_function(wrap_pyfunction!(plan::lti_curve, m)?)?;
    m.add_function(wrap_pyfunction!(plan::theory_database, m)?)?;
    m.add_function(wrap_pyfunction!(plan::theory_lattice, m)?)?;
    m.add_function(wrap_pyfunction!(plan::cli_main, m)?)?;
    m.add_function(wrap_pyfunction!(space::plan_space, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    m.add("MAX_DIM", boxspace::MAX_DIM)?;
    // The registry's planners: the names `qrrt.plan` takes, and those `qrrt.plan_space` runs.
    use qrrt_harness::planning::registry::{self, Surface};
    let names = |s: Surface| registry::on(s).map(|p| p.name).collect::<Vec<_>>();
    m.add("PLANE_ALGOS", pyo3::types::PyTuple::new(m.py(), names(Surface::Plane))?)?;
    m.add("SPACE_ALGOS", pyo3::types::PyTuple::new(m.py(), names(Surface::Space))?)?;
    let quantum: Vec<&str> = registry::on(Surface::Space).filter(|p| p.quantum).map(|p| p.name).collect();
    m.add("SPACE_QUANTUM_ALGOS", pyo3::types::PyTuple::new(m.py(), quantum)?)?;
    m.add("VERSION", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
