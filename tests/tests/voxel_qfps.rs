//! q-FPS over a space (issue 35): on the plane, the voxel space's q-FPS draws the plane
//! q-FPS's paths and finds its path, with SPEC 6's pricing of a `K + 1`-motion path oracle in
//! place of the plane's one call; in 3-D every path it returns passes the plain `f64`
//! reference leg by leg, and its calls add up.

use qrrt_harness::reference::voxel::RefVoxels;
use qrrt_kernel::grid::generate::Generator;
use qrrt_kernel::oracle::SegmentPaths;
use qrrt_kernel::planner::qfps::{self, PathCount, QfpsConfig, QfpsWorkspace};
use qrrt_kernel::planner::{Budget, Goal, Status};
use qrrt_kernel::quantum::{words_for, Amp};
use qrrt_kernel::space::planners::qfps::{plan, SpaceQfpsConfig, SpaceQfpsWorkspace};
use qrrt_kernel::voxel::generate::random_voxels;
use qrrt_kernel::voxel::{Rates, VoxelOracle, VoxelSpace};
use qrrt_kernel::{Point, Rng};

use qrrt_tests::{free_voxel as free_point, plane_and_voxels, voxel_host as host};

/// At `D = 2` the voxel space's q-FPS builds the plane q-FPS's database of paths, draw for
/// draw (its legs are then checked as LTI motions, SPEC 7, where the plane's
/// `SegmentPaths` checks straight segments, so the marks may differ).
#[test]
fn on_the_plane_it_draws_the_plane_qfps_paths() {
    for (seed, r) in [(1u64, 0.1f32), (2, 0.2), (3, 0.25), (4, 0.15)] {
        let l = 32u32;
        let (plane, vox) = plane_and_voxels(l, r, seed);
        let mut pick = Rng::seed_from_u64(seed + 100);
        let (s, g) = (free_point(&vox, &mut pick), free_point(&vox, &mut pick));
        let one = Budget { databases: 1, ..Budget::default() };
        let cfg =
            QfpsConfig { deviation: 4.0, count: PathCount::Exact, budget: one, ..QfpsConfig::default() };
        let n = 256usize;
        let (mut amps, mut wps, mut mask, mut out) = (
            vec![Amp::new(0.0, 0.0); n],
            vec![Point::default(); n * 3],
            vec![0u32; words_for(n)],
            [Point::default(); 5],
        );
        let ws = QfpsWorkspace::new(&mut amps, &mut wps, &mut mask).unwrap();
        let mut paths = SegmentPaths::new(&plane);
        let goal = Goal { point: Point::new(g[0], g[1]), radius: 1.0 };
        let mut rng = Rng::seed_from_u64(seed);
        qfps::plan(&mut paths, Point::new(s[0], s[1]), &goal, &cfg, ws, &mut out, &mut rng).unwrap();
        let mut oracle = VoxelOracle::new(&vox, Rates::spec());
        let mut space = VoxelSpace::new(&mut oracle);
        let scfg = SpaceQfpsConfig { deviation: 4.0, count: PathCount::Exact, budget: one, waypoints: 3 };
        let (mut amps, mut mask, mut swps, mut sout) = (
            vec![Amp::new(0.0, 0.0); n],
            vec![0u32; words_for(n)],
            vec![[0.0f32; 2]; n * 3],
            [[0.0f32; 2]; 5],
        );
        let ws = SpaceQfpsWorkspace::new(&mut amps, &mut mask, &mut swps).unwrap();
        let mut rng = Rng::seed_from_u64(seed);
        let (stats, _, _) = plan(&mut space, &s, &g, &scfg, ws, &mut sout, &mut rng, |_| true).unwrap();
        assert_eq!(stats.databases, 1);
        let plane_wps: Vec<[f32; 2]> = wps.iter().map(|p| [p.x, p.y]).collect();
        assert_eq!(swps, plane_wps, "seed {seed}: the same 256 paths, bit for bit");
    }
}

/// Runs on random 16^3 lattices, with exact and counted `m`: every returned path starts and
/// ends at the problem's ends and passes the reference leg by leg, and the calls add up as
/// SPEC 6 prices a path of `K + 1` motions (`2K + 1` per iterate).
#[test]
fn in_three_dimensions_its_paths_pass_the_reference() {
    let rates: Vec<f64> = Rates::<3>::spec().get().iter().map(|&x| f64::from(x)).collect();
    let mut solved = 0;
    for seed in 0..8u64 {
        let dims = [16u32, 16, 16];
        let mut vox = host(dims);
        random_voxels(&mut vox, dims, 0.15, Generator::Exact, &mut Rng::seed_from_u64(seed)).unwrap();
        let refv = RefVoxels {
            dims: dims.iter().map(|&l| l as usize).collect(),
            blocked: (0..vox.cells()).map(|i| vox.is_blocked_index(i)).collect(),
        };
        let mut pick = Rng::seed_from_u64(seed + 50);
        let (s, g) = (free_point(&vox, &mut pick), free_point(&vox, &mut pick));
        let mut oracle = VoxelOracle::new(&vox, Rates::spec());
        let mut space = VoxelSpace::new(&mut oracle);
        let count = if seed % 2 == 0 { PathCount::Exact } else { PathCount::Counting { bits: 6 } };
        let cfg = SpaceQfpsConfig {
            waypoints: 2,
            deviation: 3.0,
            count,
            budget: Budget { databases: 40, ..Budget::default() },
        };
        let n = 128usize;
        let (mut amps, mut mask, mut wps, mut out) = (
            vec![Amp::new(0.0, 0.0); n],
            vec![0u32; words_for(n)],
            vec![[0.0f32; 3]; n * 2],
            [[0.0f32; 3]; 4],
        );
        let ws = SpaceQfpsWorkspace::new(&mut amps, &mut mask, &mut wps).unwrap();
        let (stats, kind, len) =
            plan(&mut space, &s, &g, &cfg, ws, &mut out, &mut Rng::seed_from_u64(seed), |_| true).unwrap();
        let count_calls = match count {
            PathCount::Exact => 0,
            PathCount::Counting { bits } => stats.databases * ((1 << bits) - 1) * 5,
        };
        assert_eq!(stats.oracle_calls, 2 + count_calls + 5 * kind.iterates + kind.check_queries);
        if len > 0 {
            assert_eq!((len, stats.status), (4, Status::Complete));
            assert_eq!((out[0], out[3]), (s, g));
            for w in out[..len].windows(2) {
                let (a, b): (Vec<f64>, Vec<f64>) = (
                    w[0].iter().map(|&x| f64::from(x)).collect(),
                    w[1].iter().map(|&x| f64::from(x)).collect(),
                );
                assert!(refv.reach(&rates, &a, &b).reachable, "seed {seed}: leg {a:?} -> {b:?}");
            }
            solved += 1;
        }
    }
    assert!(solved >= 3, "q-FPS solved {solved} of 8 3-D problems");
}
