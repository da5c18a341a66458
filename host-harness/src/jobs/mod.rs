//! The jobs: each runs many plans and writes a folder of results.
//!
//! * [`experiment`]: the paper's q-RRT against RRT sweep, and the rules on real maps;
//! * [`scen`]: Moving AI scenario files with every planner;
//! * [`report`]: every figure group of the paper (`qrrt report`);
//! * [`growth`]: how cost grows with n, L, M and N (`qrrt bench growth`);
//! * [`advantage`]: the quantum advantage figure;
//! * [`goal_advantage`]: the same for the goal-directed quantum planners against RRT-Connect;
//! * [`scengen`]: scenario files for any map (octile Dijkstra);
//! * [`voxel`], [`voxel_scen`]: the space planners on `D`-dimensional lattices, and 3-D scenarios;
//! * [`run_table`]: the per-planner summary `chain` and 3-D `scen` print;
//! * [`voxel_experiment`]: the paper's experiment on 3-D and 4-D random lattices;
//! * [`voxelgen`]: 3-D buildings and their `.3dscen` scenarios.

pub mod advantage;
pub mod chain;
pub mod experiment;
pub mod goal_advantage;
pub mod growth;
pub mod parallel;
pub mod report;
pub mod run_table;
pub mod scen;
pub mod scengen;
pub mod voxel;
pub mod voxel_experiment;
pub mod voxel_scen;
pub mod voxelgen;
