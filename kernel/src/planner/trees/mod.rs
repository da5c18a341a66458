//! What every planner grows and draws: the tree and its nearest-parent search, the bucket
//! index, candidate draws, SPEC 6's steering and OMPL's path simplification.

pub mod candidate;
pub mod simplify;
pub mod spatial;
pub mod steer;
pub mod tree;
