//! Ending a plan from outside: a flag another thread raises (the Python package's Ctrl-C).

/// A flag another thread raises to end a plan early. The tree planners look at it between
/// rounds (where they look at [`super::PlanRequest::time_limit`]) and end `budget_exhausted`.
#[derive(Debug, Clone, Default)]
pub struct StopFlag(std::sync::Arc<std::sync::atomic::AtomicBool>);

impl StopFlag {
    /// A flag not raised.
    pub fn new() -> Self {
        StopFlag::default()
    }

    /// Ask every plan that holds this flag to end.
    pub fn raise(&self) {
        self.0.store(true, std::sync::atomic::Ordering::Relaxed);
    }

    /// Whether [`StopFlag::raise`] was called.
    pub fn is_raised(&self) -> bool {
        self.0.load(std::sync::atomic::Ordering::Relaxed)
    }
}

/// Two flags are equal when they are one flag.
impl PartialEq for StopFlag {
    fn eq(&self, other: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.0, &other.0)
    }
}
