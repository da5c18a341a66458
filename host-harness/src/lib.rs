//! qrrt host harness: drives the `no_std` kernel from std code.
//!
//! * [`reference`]: the independent `f64` reference implementation (the judge);
//! * [`maps`]: loading and saving map files with clear, one-line errors;
//! * [`fixtures`]: golden-output text formats shared by the CLI and the regression tests.

pub mod advantage;
pub mod agreement;
pub mod experiment;
pub mod fixtures;
pub mod growth;
pub mod limits;
pub mod maps;
pub mod output;
pub mod pairs;
pub mod planning;
pub mod quantum;
pub mod reference;
pub mod report;
pub mod scen;
pub mod scengen;
pub mod shard;
pub mod svg;
pub mod trees;
