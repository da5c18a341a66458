//! The classical planners: RRT (the paper's baseline, section V-B, and OMPL's with goal bias
//! and range), RRT-Connect and RRT* (SPEC 6, as OMPL runs them), and parallel RRT (Pq-RRT's
//! classical peer).

pub mod connect;
pub mod parallel;
pub mod rrt;
pub mod star;
