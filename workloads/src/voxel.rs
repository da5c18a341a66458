//! The 3-D workload (feature `voxel`): q-RRT over the kernel's voxel lattice (SPEC 7)
//! growing an 11-node tree on a random `12 x 12 x 12` lattice (`r = 0.3`, the exact
//! generator), with a `2^6` database and the prior-free posterior. The firmware
//! (`firmware/check`'s voxel variant, on the M4F) and the host (`qrrt digest --board m4f
//! --voxel`) print the same digest: the plan's counters and every node's coordinates as bits.

use super::{Digest, Error, Sink};
use qrrt_kernel::grid::generate::Generator;
use qrrt_kernel::planner::quantum::qround::{Posteriors, Search};
use qrrt_kernel::prelude::*;
use qrrt_kernel::quantum::{words_for, Amp};
use qrrt_kernel::space::planners::qrrt::{self, SpaceEntry, SpaceWorkspace};
use qrrt_kernel::space::planners::SpaceConfig;
use qrrt_kernel::space::SpaceTree;
use qrrt_kernel::voxel::generate::random_voxels;
use qrrt_kernel::voxel::{Rates, VoxelGrid, VoxelOracle, VoxelPoint, VoxelSpace};

/// The lattice side.
const L: u32 = 12;
/// Its words: `12^3 = 1,728` bits.
const WORDS: usize = 54;
/// Tree size.
const M: usize = 11;
/// Database entries (6 qubits).
const N: usize = 64;

/// The first free voxel from the lattice's middle index on, as a point at its centre.
fn start<S: AsRef<[u32]>>(grid: &VoxelGrid<S, 3>) -> Option<VoxelPoint<3>> {
    let n = grid.cells();
    let i = (n / 2..n).chain(0..n / 2).find(|&i| !grid.is_blocked_index(i))?;
    grid.cell_at(i).map(|c| c.map(|x| x as f32 + 0.5))
}

/// Run the workload and digest it.
pub fn run_m4f_voxel<S: Sink>(sink: &mut S) -> Result<(), Error> {
    let mut d = Digest::new(sink);
    d.s("profile m4f-voxel").nl();
    let mut grid = VoxelGrid::blank([0u32; WORDS], [L; 3])?;
    random_voxels(&mut grid, [L; 3], 0.3, Generator::Exact, &mut Rng::seed_from_u64(35))?;
    d.s("voxel lattice blocked").dec(grid.blocked_count() as u64).nl();
    let root =
        start(&grid).ok_or(Error::Grid(qrrt_kernel::grid::GridError::BufferTooSmall { need: 1, have: 0 }))?;
    let mut oracle = VoxelOracle::new(&grid, Rates::spec());
    let mut space = VoxelSpace::new(&mut oracle);
    let defaults = SpaceConfig::ompl(&space, None);
    // Algorithm 2: a sample joins its nearest node directly (no range).
    let cfg = SpaceConfig {
        nodes: M,
        goal_bias: 0.0,
        range: f32::INFINITY,
        search: Search::default(),
        budget: Budget { databases: 5_000, samples: 1_000_000, oracle_calls: 1_000_000 },
        ..defaults
    };
    let (mut states, mut parents) = ([root; M], [0u16; M]);
    let mut tree = SpaceTree::new(&mut states, &mut parents, root)?;
    let mut amps = [Amp::new(0.0, 0.0); N];
    let mut mask = [0u32; words_for(N)];
    let mut entries = [SpaceEntry { state: root, parent: 0 }; N];
    let mut posteriors = Posteriors::EMPTY;
    let ws = SpaceWorkspace::new(&mut amps, &mut mask, &mut entries, &mut posteriors)?;
    let mut rng = Rng::seed_from_u64(1010);
    let (stats, _) = qrrt::plan(&mut space, &cfg, &mut tree, ws, &mut rng, |_| true)?;
    d.s("voxel-qrrt status ").s(stats.status.as_str()).s(" nodes").dec(tree.len() as u64);
    d.s(" calls").dec(stats.oracle_calls).s(" evaluations").dec(stats.oracle_evaluations);
    d.s(" databases").dec(stats.databases).s(" failed").dec(stats.failed_final_checks);
    d.s(" marked").dec(stats.marked_total).nl();
    for (i, (s, p)) in tree.states().iter().zip(tree.parents()).enumerate() {
        d.s(" ").dec(i as u64).s(" <-").dec(u64::from(*p));
        for x in s {
            d.f32(*x);
        }
        d.nl();
    }
    d.s("end").nl();
    Ok(())
}
