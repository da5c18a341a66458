//! What every planner grows and draws: the tree and its nearest-parent search, the bucket
//! index, candidate draws, SPEC 6's steering, RRT*'s tree with costs and child lists, and
//! OMPL's path simplification.

pub mod candidate;
pub mod rewire;
pub mod simplify;
pub mod spatial;
pub mod star_tree;
pub mod steer;
pub mod tree;
