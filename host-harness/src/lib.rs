//! qrrt host harness: drives the `no_std` kernel from std code.
//!
//! * [`mod@reference`]: the independent `f64` reference implementation (the judge);
//! * [`io`]: maps, pairs, plots, output files, run manifests, golden text;
//! * [`jobs`]: experiment, scen, report, growth, advantage;
//! * [`stats`]: mean, SE, median, quartiles;
//! * [`planning`]: one plan request, its dispatch to the kernel's planners, its SPEC 5 report.

//!
//! Errors: each module of the library has its own error type (`thiserror`), whose messages are
//! the one-line messages the CLI prints. Kernel errors come in through
//! `qrrt_kernel::Error` with their own messages ([`from_kernel!`]); context (which flag, which
//! file) is added where it is known, and the CLI (`src/cli/`) prints the message as it is.

/// `From` every kernel error type for a harness error type that has a
/// `Kernel(qrrt_kernel::Error)` variant, so `?` works on kernel results.
#[macro_export]
macro_rules! from_kernel {
    ($t:ty) => {
        $crate::from_kernel!(@each $t;
            qrrt_kernel::grid::GridError, qrrt_kernel::grid::map::MapError,
            qrrt_kernel::grid::scen::ScenError, qrrt_kernel::oracle::SystemError,
            qrrt_kernel::oracle::OracleError, qrrt_kernel::quantum::QaaError,
            qrrt_kernel::theory::TheoryError, qrrt_kernel::planner::PlanError,
            qrrt_kernel::planner::BuildError, qrrt_kernel::planner::ConfigError,
            qrrt_kernel::planner::WorkspaceError, qrrt_kernel::planner::RunError,
            qrrt_kernel::planner::TreeError, qrrt_kernel::rng::RngError);
    };
    (@each $t:ty; $($k:ty),*) => {$(
        impl From<$k> for $t {
            fn from(e: $k) -> Self {
                <$t>::from(qrrt_kernel::Error::from(e))
            }
        }
    )*};
}

// The command line lives in the library so that other front ends (the Python package,
// `python/`) parse the same options and reach the same code paths; its modules name the
// library as `qrrt_harness`, as the binary did.
extern crate self as qrrt_harness;

pub mod agreement;
#[doc(hidden)]
pub mod cli;
pub mod io;
pub mod jobs;
pub mod limits;
pub mod planning;
pub mod quantum;
pub mod reference;
pub mod stats;
pub mod trees;
