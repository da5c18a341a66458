//! The quantum planners: q-RRT (Algorithm 2) with its iteration rules and the adaptive
//! search, q-FPS (Algorithm 1), and the goal-directed forms (goal-biased q-RRT,
//! q-RRT-Connect, q-RRT*) over one amplified round with SPEC 6's accounting, and Pq-RRT
//! (parallel workers on one shared database).

pub mod adaptive;
pub mod pqrrt;
pub(crate) mod pround;
pub mod qconnect;
pub mod qfps;
pub mod qgoal;
pub(crate) mod qinsert;
pub mod qround;
pub mod qrrt;
pub mod qstar;
pub(crate) mod round;
pub mod rules;
