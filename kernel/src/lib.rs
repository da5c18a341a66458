//! # qrrt-kernel
//!
//! The `#![no_std]`, allocation-free kernel of qrrt, an implementation of Lathrop, Boardman and
//! Martinez, "Quantum Search Approaches to Sampling-Based Motion Planning" (IEEE Access 2023).
//! The conventions the paper leaves open are fixed by the project's SPEC (map format, oracle,
//! oracle-call accounting, determinism); the module docs cite the SPEC section or the paper's
//! equation they implement.
//!
//! ## Layers
//!
//! ```text
//!   planner   rrt, qrrt (Algorithm 2), qfps (Algorithm 1), tree, rules, adaptive, the shared round
//!      |  uses  oracle (through Reachability / PathOracle), quantum, theory
//!   oracle    LTI system, exact walk, conservative method, counted and imperfect oracles
//!      |  uses  grid (through the Grid trait)
//!   quantum   state vector, marked set, two-amplitude model, counting, BBHT
//!   theory    the paper's closed forms
//!   grid      lattice, .map parser, random lattices, components, sampling, cell walks
//!   ---------------------------------------------------------------------------------
//!   point, rng, math: shared by every layer
//! ```
//!
//! Each layer has its own small `Copy` error enum ([`grid::GridError`], [`grid::map::MapError`],
//! [`grid::scen::ScenError`],
//! [`oracle::SystemError`], [`oracle::OracleError`], [`quantum::QaaError`],
//! [`theory::TheoryError`], [`rng::RngError`]; the planners' per operation: [`planner::ConfigError`]
//! and [`planner::WorkspaceError`] from `new`, [`planner::RunError`] from `step`,
//! [`planner::PlanError`] from the blocking `plan`s), with `From` conversions
//! upward. Nothing in the kernel panics, allocates, or loops without a budget. All float math
//! goes through [`math`] (libm by default); all randomness through [`rng::Rng`].
//!
//! ## Embedding: one buffer type, one config, one call (or one step at a time)
//!
//! ```
//! use qrrt_kernel::prelude::*;
//!
//! static MAP: &[u8] = include_bytes!("../../fixtures/lattices/gen-32-r30-s1.map");
//!
//! let mut lattice = Lattice32::new(1, 1)?; // 136 bytes, up to 32 x 32 cells
//! parse_map(MAP, &mut lattice)?;
//! let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER)?;
//! assert!(oracle.query(Point::new(18.5, 25.5), Point::new(18.5, 24.5))?);
//!
//! // q-RRT with the paper's rule, a 2^8 database and a 32-node tree, all on the stack.
//! let mut buffers = QrrtBuffers256::new();
//! let env = Environment::of(&lattice); // r = blocked share, L = sqrt(W H)
//! let cfg = QrrtConfig { nodes: FILL_TREE, ..QrrtConfig::paper(env) }; // as many as the tree holds
//! let mut tree = Tree::<32>::new(Point::new(18.5, 25.5));
//! let stats = qrrt::plan(&mut oracle, &cfg, buffers.workspace(), &mut tree, &mut Rng::seed_from_u64(1))?;
//! assert_eq!((stats.status, tree.len()), (Status::Complete, 32));
//!
//! // The same plan a slice at a time (a firmware's background task): one database round per
//! // step, the same tree bit for bit.
//! let mut stepped = Tree::<32>::new(Point::new(18.5, 25.5));
//! let mut rng = Rng::seed_from_u64(1);
//! let mut planner = Qrrt::new(&mut oracle, &cfg, buffers.workspace(), &mut stepped)?;
//! let mut rounds = 0;
//! while let Progress::Running = planner.step(&mut rng)? {
//!     rounds += 1; // ... the control loop runs here ...
//! #   if rounds > planner.max_steps() { break; }
//! }
//! let done = *planner.stats();
//! assert_eq!((done, stepped.nodes()), (stats, tree.nodes()));
//! # Ok::<(), qrrt_kernel::Error>(())
//! ```
//!
//! Every planner is an [`planner::Incremental`]: `new` checks the inputs once, before any
//! work; each `step` does one bounded unit (one sample, one iteration or one database
//! round); the blocking `plan` functions are [`planner::drive`] over the steps.
#![no_std]
#![deny(missing_docs)]

pub mod grid;
pub mod math;
pub mod oracle;
pub mod planner;
pub mod point;
pub mod quantum;
pub mod rng;
pub mod space;
pub mod theory;
pub mod voxel;

pub use grid::{Grid, Lattice};
pub use point::Point;
pub use rng::Rng;

use core::fmt;

/// Any kernel error, for callers that want one `?` type across layers (the doctest above,
/// host tools). Every kernel function returns its own layer's error; this only wraps them.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Error {
    /// [`grid::GridError`].
    Grid(grid::GridError),
    /// [`grid::map::MapError`].
    Map(grid::map::MapError),
    /// [`grid::scen::ScenError`].
    Scen(grid::scen::ScenError),
    /// [`oracle::SystemError`].
    System(oracle::SystemError),
    /// [`oracle::OracleError`].
    Oracle(oracle::OracleError),
    /// [`quantum::QaaError`].
    Qaa(quantum::QaaError),
    /// [`theory::TheoryError`].
    Theory(theory::TheoryError),
    /// [`planner::PlanError`].
    Plan(planner::PlanError),
    /// [`planner::TreeError`].
    Tree(planner::TreeError),
    /// [`rng::RngError`].
    Rng(rng::RngError),
}

macro_rules! wrap {
    ($($t:ty => $v:ident),*) => {$(
        impl From<$t> for Error {
            fn from(e: $t) -> Self {
                Error::$v(e)
            }
        }
    )*};
}
wrap!(grid::GridError => Grid, grid::map::MapError => Map, grid::scen::ScenError => Scen, oracle::SystemError => System,
      oracle::OracleError => Oracle, quantum::QaaError => Qaa, theory::TheoryError => Theory,
      planner::PlanError => Plan, planner::TreeError => Tree, rng::RngError => Rng);

macro_rules! via_plan {
    ($($t:ty),*) => {$(
        impl From<$t> for Error {
            fn from(e: $t) -> Self {
                Error::Plan(planner::PlanError::from(e))
            }
        }
    )*};
}
via_plan!(planner::BuildError, planner::ConfigError, planner::WorkspaceError, planner::RunError);

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Grid(e) => fmt::Display::fmt(e, f),
            Error::Map(e) => fmt::Display::fmt(e, f),
            Error::Scen(e) => fmt::Display::fmt(e, f),
            Error::System(e) => fmt::Display::fmt(e, f),
            Error::Oracle(e) => fmt::Display::fmt(e, f),
            Error::Qaa(e) => fmt::Display::fmt(e, f),
            Error::Theory(e) => fmt::Display::fmt(e, f),
            Error::Plan(e) => fmt::Display::fmt(e, f),
            Error::Tree(e) => fmt::Display::fmt(e, f),
            Error::Rng(e) => fmt::Display::fmt(e, f),
        }
    }
}

impl core::error::Error for Error {}

/// The types and functions one planning run needs: `use qrrt_kernel::prelude::*;`.
pub mod prelude {
    pub use crate::grid::map::parse_map;
    pub use crate::grid::{BitGrid, Grid, Lattice, Lattice256, Lattice32, Lattice72};
    pub use crate::oracle::{ImperfectOracle, LtiOracle, LtiSystem, PathOracle, Reachability, SegmentPaths};
    pub use crate::planner::adaptive::AdaptiveConfig;
    pub use crate::planner::qfps::{self, PathCount, Qfps, QfpsConfig, QfpsWorkspace};
    pub use crate::planner::qrrt::{
        self, AdaptiveBuffers, AdaptiveBuffers1024, AdaptiveBuffers128, AdaptiveBuffers256,
        AdaptiveBuffers32, AdaptiveBuffers512, AdaptiveBuffers64, Qrrt, QrrtBuffers, QrrtBuffers1024,
        QrrtBuffers128, QrrtBuffers256, QrrtBuffers32, QrrtBuffers512, QrrtBuffers64, QrrtConfig,
        QrrtWorkspace,
    };
    pub use crate::planner::rrt::{self, Rrt, RrtConfig};
    pub use crate::planner::rules::{Environment, IterationRule, Strategy};
    pub use crate::planner::{
        drive, Budget, BuildError, ConfigError, Goal, Incremental, LentTree, Metric, PlanError, PlanStats,
        Progress, RunError, Sampling, Status, Steering, Tree, TreeStore, WorkspaceError, FILL_TREE,
    };
    pub use crate::quantum::words_for;
    pub use crate::{Error, Point, Rng};
}
