//! qrrt host harness: drives the `no_std` kernel from std code.
//!
//! * [`mod@reference`]: the independent `f64` reference implementation (the judge);
//! * [`io`]: maps, pairs, plots, output files, run manifests, golden text;
//! * [`jobs`]: experiment, scen, report, growth, advantage;
//! * [`stats`]: mean, SE, median, quartiles;
//! * [`planning`]: one plan request, its dispatch to the kernel's planners, its SPEC 5 report.

pub mod agreement;
pub mod io;
pub mod jobs;
pub mod limits;
pub mod planning;
pub mod quantum;
pub mod reference;
pub mod stats;
pub mod trees;
