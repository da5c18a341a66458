//! RRT* and q-RRT* over a space (issue 35): the `D`-dimensional curve length is the plane's bit
//! for bit at `D = 2` and the `f64` reference's in 3-D; the space RRT* on the plane (a voxel
//! lattice of `D = 2`, or the lattice space) builds the plane RRT*'s tree bit for bit; in 3-D
//! every edge of RRT*'s and q-RRT*'s trees passes the reference, every node's cost is its
//! parent's plus its edge's, and rewiring shortens the path.

use qrrt_harness::reference::voxel::{curve_length as ref_length, RefVoxels};
use qrrt_kernel::grid::generate::Generator;
use qrrt_kernel::grid::Lattice256;
use qrrt_kernel::oracle::{LtiOracle, LtiSystem, Reachability};
use qrrt_kernel::planner::qround::{Posteriors, Search};
use qrrt_kernel::planner::star::{self, StarBuffers, StarConfig, StarTree, REWIRE_FACTOR};
use qrrt_kernel::planner::{Budget, Goal, Status, Steering, FILL_TREE};
use qrrt_kernel::quantum::{words_for, Amp};
use qrrt_kernel::space::order::KeyOrder;
use qrrt_kernel::space::planners::qrrt::{SpaceEntry, SpaceWorkspace};
use qrrt_kernel::space::planners::star::{plan, plan_quantum, SpaceStarConfig};
use qrrt_kernel::space::planners::SpaceConfig;
use qrrt_kernel::space::LatticeSpace;
use qrrt_kernel::voxel::generate::random_voxels;
use qrrt_kernel::voxel::length::curve_length;
use qrrt_kernel::voxel::{Rates, VoxelOracle, VoxelSpace};
use qrrt_kernel::{Point, Rng};

use qrrt_tests::{free_voxel as free_point, plane_and_voxels, voxel_host as host};

/// A star tree's host buffers.
struct Bufs<S> {
    nodes: Vec<S>,
    parents: Vec<u16>,
    cost: Vec<f32>,
    inc: Vec<f32>,
    fc: Vec<u16>,
    ns: Vec<u16>,
    order: Vec<u16>,
}

impl<S: Copy> Bufs<S> {
    fn new(root: S, m: usize) -> Self {
        Bufs {
            nodes: vec![root; m],
            parents: vec![0; m],
            cost: vec![0.0; m],
            inc: vec![0.0; m],
            fc: vec![0; m],
            ns: vec![0; m],
            order: vec![0; m],
        }
    }

    fn tree(&mut self, root: S) -> (StarTree<'_, S>, &mut [u16]) {
        let b = StarBuffers {
            nodes: &mut self.nodes,
            parents: &mut self.parents,
            cost: &mut self.cost,
            inc: &mut self.inc,
            first_child: &mut self.fc,
            next_sibling: &mut self.ns,
        };
        (StarTree::new(root, b).unwrap(), &mut self.order)
    }
}

#[test]
fn curve_lengths_are_the_planes_at_d2_and_the_references_in_3d() {
    let plane = Lattice256::new(64, 64).unwrap();
    let oracle = LtiOracle::new(&plane, &LtiSystem::PAPER).unwrap();
    let mut rng = Rng::seed_from_u64(8);
    for n in 0..3000 {
        let mut p = Point::new(rng.unit_f32() * 64.0, rng.unit_f32() * 64.0);
        let t = Point::new(rng.unit_f32() * 64.0, rng.unit_f32() * 64.0);
        if n % 10 == 0 {
            p.y = t.y; // a straight curve
        }
        let want = oracle.curve_length(p, t).unwrap();
        let got = curve_length(&Rates::<2>::spec(), &[p.x, p.y], &[t.x, t.y]).unwrap();
        assert_eq!(got.to_bits(), want.to_bits(), "{p:?} -> {t:?}");
    }
    let rates = Rates::<3>::spec();
    let r64: Vec<f64> = rates.get().iter().map(|&x| f64::from(x)).collect();
    let mut worst = 0.0f64;
    for n in 0..400 {
        let mut p: [f32; 3] = core::array::from_fn(|_| rng.unit_f32() * 24.0);
        let t: [f32; 3] = core::array::from_fn(|_| rng.unit_f32() * 24.0);
        if n % 8 == 0 {
            p[1] = t[1]; // two axes at the slowest rate, one at rest
        }
        let kernel = f64::from(curve_length(&rates, &p, &t).unwrap());
        let f = |q: &[f32; 3]| q.map(f64::from);
        let reference = ref_length(&r64, &f(&p), &f(&t));
        worst = worst.max((kernel - reference).abs() / reference.max(1e-3));
    }
    eprintln!("3-D curve length, worst relative error against the reference: {worst:.2e}");
    // Stated tolerance: 1e-4 relative, as on the plane (f32 Gauss-Legendre against dense f64
    // sampling).
    assert!(worst < 1e-4, "{worst}");
    assert!(curve_length(&rates, &[f32::NAN, 0.0, 0.0], &[1.0, 1.0, 1.0]).is_err());
}

/// The space RRT* on the plane is the plane's RRT* (an exact goal, OMPL's bias and range),
/// node, parent and cost bit for bit, on a voxel lattice of `D = 2` and on the lattice space;
/// it pays two calls more, the start's and the goal's checks at setup.
#[test]
fn space_rrt_star_on_the_plane_is_the_planes_rrt_star_bit_for_bit() {
    for (seed, r) in [(1u64, 0.1f32), (2, 0.2), (3, 0.25)] {
        let l = 48u32;
        let (plane, vox) = plane_and_voxels(l, r, seed);
        let mut pick = Rng::seed_from_u64(seed + 50);
        let (s, g) = (free_point(&vox, &mut pick), free_point(&vox, &mut pick));
        let (sp, gp) = (Point::new(s[0], s[1]), Point::new(g[0], g[1]));
        let m = 700usize;
        let steering = Steering::ompl(l, l);
        let budget = Budget { oracle_calls: 40_000, ..Budget::default() };
        // A goal radius that squares to 0: only the exact goal joins, as in the space planners.
        let goal = Goal { point: gp, radius: f32::MIN_POSITIVE };
        let cfg = StarConfig { nodes: m, steering, rewire_factor: REWIRE_FACTOR, goal, budget };
        let mut oracle = LtiOracle::new(&plane, &LtiSystem::PAPER).unwrap();
        let mut pb = Bufs::new(sp, m);
        let (mut want_tree, _) = pb.tree(sp);
        let want =
            star::plan(&mut oracle, &cfg, &mut want_tree, &mut Rng::seed_from_u64(seed), |_| true).unwrap();
        let want_nodes: Vec<[u32; 2]> =
            want_tree.nodes().iter().map(|p| [p.x.to_bits(), p.y.to_bits()]).collect();
        let want_parents = want_tree.parents().to_vec();
        let want_costs: Vec<u32> = want_tree.costs().iter().map(|c| c.to_bits()).collect();
        assert!(want_nodes.len() > 100, "seed {seed}: {} nodes", want_nodes.len());

        let check = |what: &str, got: qrrt_kernel::planner::PlanStats, t: &StarTree<'_, [f32; 2]>| {
            let nodes: Vec<[u32; 2]> = t.nodes().iter().map(|p| p.map(f32::to_bits)).collect();
            assert_eq!(nodes, want_nodes, "{what} seed {seed}: nodes");
            assert_eq!(t.parents(), &want_parents[..], "{what} seed {seed}: parents");
            let costs: Vec<u32> = t.costs().iter().map(|c| c.to_bits()).collect();
            assert_eq!(costs, want_costs, "{what} seed {seed}: costs");
            assert_eq!((got.status, got.goal_node, got.samples), (want.status, want.goal_node, want.samples));
            assert_eq!(got.oracle_calls, want.oracle_calls + 2, "{what} seed {seed}: calls");
        };
        let base = SpaceConfig {
            goal: Some(g),
            nodes: m,
            goal_bias: steering.goal_bias,
            range: steering.range,
            search: Search::default(),
            budget,
        };
        let c = SpaceStarConfig { base, rewire_factor: REWIRE_FACTOR };
        let mut vo = VoxelOracle::new(&vox, Rates::spec());
        let mut space = VoxelSpace::new(&mut vo);
        let mut vb = Bufs::new(s, m);
        let (mut t, order) = vb.tree(s);
        let order = KeyOrder::new(&space, order, &s);
        let got = plan(&mut space, &c, &mut t, order, &mut Rng::seed_from_u64(seed), |_| true).unwrap();
        check("voxel D = 2", got, &t);

        let mut oracle = LtiOracle::new(&plane, &LtiSystem::PAPER).unwrap();
        let mut space = LatticeSpace::new(&mut oracle);
        let lbase = SpaceConfig {
            goal: Some(gp),
            nodes: m,
            goal_bias: steering.goal_bias,
            range: steering.range,
            search: Search::default(),
            budget,
        };
        let lc = SpaceStarConfig { base: lbase, rewire_factor: REWIRE_FACTOR };
        let mut lb = Bufs::new(sp, m);
        let (mut t, _) = lb.tree(sp);
        let got =
            plan(&mut space, &lc, &mut t, KeyOrder::none(), &mut Rng::seed_from_u64(seed), |_| true).unwrap();
        let nodes: Vec<[u32; 2]> = t.nodes().iter().map(|p| [p.x.to_bits(), p.y.to_bits()]).collect();
        assert_eq!(nodes, want_nodes, "lattice space seed {seed}");
        assert_eq!(t.parents(), &want_parents[..]);
        assert_eq!(got.oracle_calls, want.oracle_calls + 2);
    }
}

/// Every edge `parent -> child` of a 3-D star tree passes the `f64` reference, and every
/// node's cost is its parent's plus its edge's curve length, bit for bit. Returns the goal's
/// cost.
fn check_3d(what: &str, refv: &RefVoxels, t: &StarTree<'_, [f32; 3]>, goal: Option<u16>) -> Option<f32> {
    let rates = Rates::<3>::spec();
    let r64: Vec<f64> = rates.get().iter().map(|&x| f64::from(x)).collect();
    let f = |q: &[f32; 3]| q.map(f64::from);
    for i in 1..t.len() {
        let (p, c) = (t.nodes()[usize::from(t.parents()[i])], t.nodes()[i]);
        assert!(refv.reach(&r64, &f(&p), &f(&c)).reachable, "{what}: edge {p:?} -> {c:?}");
        let inc = curve_length(&rates, &p, &c).unwrap();
        let want = t.costs()[usize::from(t.parents()[i])] + inc;
        assert_eq!(t.costs()[i].to_bits(), want.to_bits(), "{what}: node {i}'s cost");
    }
    goal.map(|g| t.costs()[usize::from(g)])
}

#[test]
fn rrt_star_and_qrrt_star_in_3d_keep_valid_edges_and_true_costs() {
    let mut solved = 0;
    for seed in 1..=4u64 {
        let dims = [16u32, 16, 12];
        let mut vox = host(dims);
        random_voxels(&mut vox, dims, 0.2, Generator::Exact, &mut Rng::seed_from_u64(seed)).unwrap();
        let refv = qrrt_harness::jobs::voxel::reference_of(&vox);
        let mut pick = Rng::seed_from_u64(seed + 9);
        let (s, g) = (free_point(&vox, &mut pick), free_point(&vox, &mut pick));
        let mut oracle = VoxelOracle::new(&vox, Rates::spec());
        let mut space = VoxelSpace::new(&mut oracle);
        let mut c = SpaceStarConfig::ompl(&space, Some(g));
        c.base.budget = Budget { oracle_calls: 30_000, ..Budget::default() };
        c.base.nodes = FILL_TREE;
        let m = 1500;
        let mut b = Bufs::new(s, m);
        let (mut t, order) = b.tree(s);
        let order = KeyOrder::new(&space, order, &s);
        let stats = plan(&mut space, &c, &mut t, order, &mut Rng::seed_from_u64(seed), |_| true).unwrap();
        assert!(stats.oracle_calls <= 30_000 + 64, "{}", stats.oracle_calls);
        let classical = check_3d("rrt*", &refv, &t, stats.goal_node);

        let n = 128usize;
        let (mut amps, mut mask, mut entries) = (
            vec![Amp::new(0.0, 0.0); n],
            vec![0u32; words_for(n)],
            vec![SpaceEntry { state: s, parent: 0 }; n],
        );
        let mut post = Box::new(Posteriors::EMPTY);
        let ws = SpaceWorkspace::new(&mut amps, &mut mask, &mut entries, &mut post).unwrap();
        let mut qb = Bufs::new(s, m);
        let (mut qt, order) = qb.tree(s);
        let order = KeyOrder::new(&space, order, &s);
        let (q, kind) =
            plan_quantum(&mut space, &c, &mut qt, order, ws, &mut Rng::seed_from_u64(seed), |_| true)
                .unwrap();
        assert!(q.databases > 0 && kind.rounds == q.databases, "{q:?}");
        assert!(q.oracle_calls <= 30_000 + 64, "{}", q.oracle_calls);
        let quantum = check_3d("q-rrt*", &refv, &qt, q.goal_node);
        eprintln!("seed {seed}: rrt* {:?} {classical:?}, q-rrt* {:?} {quantum:?}", stats.status, q.status);
        solved += usize::from(classical.is_some()) + usize::from(quantum.is_some());
        for st in [stats.status, q.status] {
            assert!(matches!(st, Status::Complete | Status::TreeFull | Status::BudgetExhausted));
        }
    }
    assert!(solved >= 4, "{solved} of 8 runs reached the goal");
}

/// On an empty 3-D lattice RRT*'s rewiring brings the path toward the straight line: at the
/// end of the run its cost is within 10 % of the chord, and below its cost when the goal first
/// joined (the same run, stopped there).
#[test]
fn rewiring_shortens_the_path_in_3d() {
    let dims = [20u32, 20, 20];
    let vox = host(dims);
    let (s, g) = ([1.5f32, 2.5, 1.5], [18.5f32, 17.5, 18.5]);
    let chord = (17.0f32 * 17.0 + 15.0 * 15.0 + 17.0 * 17.0).sqrt();
    let cost_when = |stop_at_goal: bool| {
        let mut oracle = VoxelOracle::new(&vox, Rates::spec());
        let mut space = VoxelSpace::new(&mut oracle);
        let mut c = SpaceStarConfig::ompl(&space, Some(g));
        c.base.range = 4.0;
        let mut b = Bufs::new(s, 3000);
        let (mut t, order) = b.tree(s);
        let order = KeyOrder::new(&space, order, &s);
        let keep_going = |st: &qrrt_kernel::planner::PlanStats| !stop_at_goal || st.goal_node.is_none();
        let stats = plan(&mut space, &c, &mut t, order, &mut Rng::seed_from_u64(3), keep_going).unwrap();
        assert_eq!(stats.status, Status::Complete);
        (t.costs()[usize::from(stats.goal_node.unwrap())], t.len())
    };
    let (first, at) = cost_when(true);
    let (end, nodes) = cost_when(false);
    eprintln!("3-D RRT*: path cost {first:.3} at {at} nodes, {end:.3} at {nodes}; chord {chord:.3}");
    assert!(end >= chord && end < 1.1 * chord, "{end} against the chord {chord}");
    assert!(end < first, "{end} against {first} when the goal joined");
}
