//! The exception hierarchy at the boundary: every error the extension raises is a
//! `qrrt.QrrtError` (defined in Python, `qrrt/_errors.py`, so that its classes can also be
//! `ValueError` or `TypeError`), and a Rust panic becomes `qrrt.InternalError`, never a crash.

use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Which `qrrt` exception to raise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A bad input value: an option, a point, a map (`qrrt.InputError`, a `ValueError`).
    Input,
    /// A map file or array that cannot be read (`qrrt.MapError`, an `InputError`).
    Map,
    /// A map file that cannot be opened or read (`qrrt.MapIOError`, a `MapError` and an
    /// `OSError`).
    MapIo,
    /// The planner failed while it ran (`qrrt.PlanError`).
    Plan,
    /// A user's callback answered something other than a boolean (`qrrt.CallbackError`).
    Callback,
    /// A Rust panic caught at the boundary (`qrrt.InternalError`): a bug to report.
    Internal,
}

impl Kind {
    fn class(self) -> &'static str {
        match self {
            Kind::Input => "InputError",
            Kind::Map => "MapError",
            Kind::MapIo => "MapIOError",
            Kind::Plan => "PlanError",
            Kind::Callback => "CallbackError",
            Kind::Internal => "InternalError",
        }
    }
}

/// The `qrrt` exception of `kind` with `message`.
pub fn raise(py: Python<'_>, kind: Kind, message: impl Into<String>) -> PyErr {
    let message = qrrt_harness::io::text::one_line(&message.into());
    let made = py
        .import("qrrt._errors")
        .and_then(|m| m.getattr(kind.class()))
        .and_then(|class| class.call1((message.clone(),)));
    match made {
        Ok(value) => PyErr::from_value(value),
        // The package's Python half is missing (the extension imported on its own).
        Err(_) => pyo3::exceptions::PyRuntimeError::new_err(message),
    }
}

/// The text of a caught panic's payload.
pub fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic with no message".to_string())
}

/// The message of [`Kind::Internal`] for a panic.
pub fn internal_message(payload: &(dyn std::any::Any + Send)) -> String {
    format!("internal error in qrrt (a Rust panic; please report it): {}", panic_text(payload))
}

thread_local! {
    /// How many [`catching`] calls this thread is inside: their panics are reported as
    /// exceptions, so the panic hook stays quiet for them.
    static CATCHING: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
}

/// Install a panic hook that is quiet inside [`catching`] (the exception carries the message)
/// and prints as before elsewhere.
pub fn install_quiet_hook() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if CATCHING.with(|c| c.get()) == 0 {
            previous(info);
        }
    }));
}

/// Run `f`, catching a panic inside it as its payload's message.
pub fn catching<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    CATCHING.with(|c| c.set(c.get().saturating_add(1)));
    let result = catch_unwind(AssertUnwindSafe(f));
    CATCHING.with(|c| c.set(c.get().saturating_sub(1)));
    result.map_err(|payload| internal_message(payload.as_ref()))
}

/// Run `f`; a panic inside it becomes `qrrt.InternalError`.
pub fn guarded<T>(py: Python<'_>, f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catching(f) {
        Ok(result) => result,
        Err(message) => Err(raise(py, Kind::Internal, message)),
    }
}
