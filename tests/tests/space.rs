//! The space seam (issue 36, SPEC 8): the generic planners of `qrrt_kernel::space::planners`
//! on a lattice build the lattice planners' trees bit for bit, and on the kinematic chain
//! every edge they return passes the harness's `f64` reference in its direction.

use qrrt_harness::agreement::ref_grid;
use qrrt_harness::io::maps::{self, HostLattice};
use qrrt_harness::reference::chain as reference;
use qrrt_kernel::oracle::{LtiOracle, LtiSystem};
use qrrt_kernel::planner::connect::{self, ConnectConfig, Connection};
use qrrt_kernel::planner::qround::{Posteriors, Search};
use qrrt_kernel::planner::rrt::{self, RrtConfig};
use qrrt_kernel::planner::{Budget, ConfigError, Metric, PlanError, Status, Tree, TreeStore, FILL_TREE};
use qrrt_kernel::quantum::{words_for, Amp};
use qrrt_kernel::space::chain::{ChainState, KinematicChain, MAX_LINKS};
use qrrt_kernel::space::planners::qconnect::QconnectRounds;
use qrrt_kernel::space::planners::qrrt::{SpaceEntry, SpaceWorkspace};
use qrrt_kernel::space::planners::{self as sp, SpaceConfig};
use qrrt_kernel::space::{ChainPose, ChainSpace, LatticeSpace, Space, SpaceTree};
use qrrt_kernel::{Point, Rng};
use qrrt_tests::fixtures_dir;

fn fixture(name: &str) -> HostLattice {
    maps::load(&fixtures_dir().join(format!("lattices/{name}.map"))).unwrap()
}

fn cfg<S>(goal: Option<S>, range: f32, calls: u64) -> SpaceConfig<S> {
    SpaceConfig {
        goal,
        nodes: FILL_TREE,
        goal_bias: 0.0,
        range,
        search: Search::default(),
        budget: Budget { oracle_calls: calls, ..Budget::default() },
    }
}

/// The generic RRT on a lattice space is the lattice RRT (the paper's: uniform draws, the
/// Euclidean nearest node, one call per sample), node for node and bit for bit; it pays one
/// call more, the start's check at setup.
#[test]
fn generic_rrt_on_a_lattice_is_the_lattice_rrt_bit_for_bit() {
    for (name, seed) in [("gen-72-r55-s7", 3u64), ("gen-72-r55-s7", 11), ("gen-32-r30-s1", 4)] {
        let lattice = fixture(name);
        let (start, _) = qrrt_tests::endpoints(&ref_grid(&lattice)).unwrap();
        let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
        let mut tree: Tree<64> = Tree::new(start);
        let lat = RrtConfig { nodes: 64, metric: Metric::L2, ..RrtConfig::paper() };
        let want = rrt::plan(&mut oracle, &lat, &mut tree, &mut Rng::seed_from_u64(seed)).unwrap();

        let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
        let mut space = LatticeSpace::new(&mut oracle);
        let (mut states, mut parents) = (vec![Point::new(0.0, 0.0); 64], vec![0u16; 64]);
        let mut gt = SpaceTree::new(&mut states, &mut parents, start).unwrap();
        let c = cfg(None, f32::INFINITY, u64::MAX);
        let got = sp::rrt::plan(&mut space, &c, &mut gt, &mut Rng::seed_from_u64(seed), |_| true).unwrap();
        assert_eq!(got.status, Status::Complete, "{name}");
        assert_eq!(gt.len(), tree.len());
        for (a, b) in gt.states().iter().zip(tree.nodes()) {
            assert_eq!((a.x.to_bits(), a.y.to_bits()), (b.x.to_bits(), b.y.to_bits()), "{name} seed {seed}");
        }
        assert_eq!(gt.parents(), tree.parents());
        assert_eq!((got.samples, got.oracle_calls), (want.samples, want.oracle_calls + 1));
    }
}

/// The generic RRT-Connect on a lattice space is the lattice RRT-Connect (OMPL's), both trees
/// bit for bit and the same connection; it pays two calls more (the start's and the goal's
/// checks at setup).
#[test]
fn generic_connect_on_a_lattice_is_the_lattice_connect_bit_for_bit() {
    for (name, seed, range) in [("gen-72-r55-s7", 5u64, 6.0f32), ("gen-72-r55-s7", 9, 20.0)] {
        let lattice = fixture(name);
        let (start, goal) = qrrt_tests::endpoints(&ref_grid(&lattice)).unwrap();
        let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
        let lat = ConnectConfig { nodes: 2000, metric: Metric::L2, range, budget: Budget::default() };
        let (mut a, mut b): (Tree<2000>, Tree<2000>) = (Tree::new(start), Tree::new(goal));
        let (want, wj) =
            connect::plan(&mut oracle, &lat, &mut a, &mut b, &mut Rng::seed_from_u64(seed), |_| true)
                .unwrap();
        assert!(wj.is_some(), "{name}: the lattice connect solves");

        let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
        let mut space = LatticeSpace::new(&mut oracle);
        let (mut s1, mut p1, mut s2, mut p2) =
            (vec![start; 2000], vec![0u16; 2000], vec![goal; 2000], vec![0u16; 2000]);
        let mut ga = SpaceTree::new(&mut s1, &mut p1, start).unwrap();
        let mut gb = SpaceTree::new(&mut s2, &mut p2, goal).unwrap();
        let c = SpaceConfig { nodes: 2000, ..cfg(Some(goal), range, u64::MAX) };
        let (got, gj) =
            sp::connect::plan(&mut space, &c, &mut ga, &mut gb, &mut Rng::seed_from_u64(seed), |_| true)
                .unwrap();
        assert_eq!(gj, wj);
        assert_eq!(got.status, want.status);
        assert_eq!((got.samples, got.oracle_calls), (want.samples, want.oracle_calls + 2));
        for (g, t) in [(&ga, &a), (&gb, &b)] {
            let bits = |p: &Point| (p.x.to_bits(), p.y.to_bits());
            assert_eq!(
                g.states().iter().map(bits).collect::<Vec<_>>(),
                t.nodes().iter().map(bits).collect::<Vec<_>>()
            );
            assert_eq!(g.parents(), t.parents());
        }
    }
}

/// The generic q-RRT-Connect on a lattice space is the lattice q-RRT-Connect: grow rounds,
/// bridge rounds and direct connections, both trees bit for bit and the same connection, under
/// both interleaving rules, with and without direct connections; it pays two calls more (the
/// start's and the goal's checks at setup), and its rounds by kind are the lattice's.
#[test]
fn generic_qconnect_on_a_lattice_is_the_lattice_qconnect_bit_for_bit() {
    use qrrt_kernel::planner::qconnect::{self as lq, Interleave, QconnectConfig};
    use qrrt_kernel::planner::qround::{BridgeEntry, GoalWorkspace};
    let cases = [
        ("gen-72-r55-s7", 5u64, Interleave::default(), true),
        ("gen-72-r55-s7", 9, Interleave::Every { grows: 2 }, true),
        ("gen-48-r45-s3", 3, Interleave::default(), false),
        ("maze", 2, Interleave::Balanced { percent: 50 }, true),
    ];
    let mut bridged = 0;
    for (name, seed, interleave, direct) in cases {
        let lattice = fixture(name);
        let (start, goal) = qrrt_tests::endpoints(&ref_grid(&lattice)).unwrap();
        let n = 1usize << 7;
        let range = 6.0f32;
        let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
        let lat = QconnectConfig {
            nodes: 2000,
            metric: Metric::L2,
            range,
            search: Search::default(),
            interleave,
            direct,
            budget: Budget::default(),
        };
        let (mut amps, mut bentries, mut mask, mut post) = (
            vec![Amp::new(0.0, 0.0); n],
            vec![BridgeEntry::default(); n],
            vec![0u32; words_for(n)],
            Box::new(Posteriors::EMPTY),
        );
        let ws = GoalWorkspace::new(&mut amps, &mut bentries, &mut mask, &mut post).unwrap();
        let (mut a, mut b): (Tree<2000>, Tree<2000>) = (Tree::new(start), Tree::new(goal));
        let (want, wk, wj) =
            lq::plan(&mut oracle, &lat, ws, &mut a, &mut b, &mut Rng::seed_from_u64(seed), |_| true).unwrap();
        assert!(wj.is_some(), "{name}: the lattice q-RRT-Connect solves");

        let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
        let mut space = LatticeSpace::new(&mut oracle);
        let (mut amps, mut mask, mut entries, mut post) = (
            vec![Amp::new(0.0, 0.0); n],
            vec![0u32; words_for(n)],
            vec![SpaceEntry::default(); n],
            Box::new(Posteriors::EMPTY),
        );
        let ws = SpaceWorkspace::new(&mut amps, &mut mask, &mut entries, &mut post).unwrap();
        let (mut s1, mut p1, mut s2, mut p2) =
            (vec![start; 2000], vec![0u16; 2000], vec![goal; 2000], vec![0u16; 2000]);
        let mut ga = SpaceTree::new(&mut s1, &mut p1, start).unwrap();
        let mut gb = SpaceTree::new(&mut s2, &mut p2, goal).unwrap();
        let c = SpaceConfig { nodes: 2000, ..cfg(Some(goal), range, u64::MAX) };
        let rounds = QconnectRounds { interleave, direct, greedy: false };
        let (got, gj, gk) = sp::qconnect::plan(
            &mut space,
            &c,
            rounds,
            &mut ga,
            &mut gb,
            ws,
            &mut Rng::seed_from_u64(seed),
            |_| true,
        )
        .unwrap();
        assert_eq!(gj, wj, "{name} seed {seed}");
        assert_eq!(got.status, want.status);
        assert_eq!((got.samples, got.databases), (want.samples, want.databases));
        assert_eq!(got.oracle_calls, want.oracle_calls + 2, "{name} seed {seed}");
        assert_eq!(got.oracle_evaluations, want.oracle_evaluations);
        assert_eq!((gk.grow_start, gk.grow_goal, gk.bridge), (wk.grow_start, wk.grow_goal, wk.bridge));
        assert_eq!(gk.direct, wk.direct);
        bridged += wk.bridge.found;
        for (g, t) in [(&ga, &a), (&gb, &b)] {
            let bits = |p: &Point| (p.x.to_bits(), p.y.to_bits());
            assert_eq!(
                g.states().iter().map(bits).collect::<Vec<_>>(),
                t.nodes().iter().map(bits).collect::<Vec<_>>(),
                "{name} seed {seed}"
            );
            assert_eq!(g.parents(), t.parents());
        }
    }
    assert!(bridged > 0, "a bridge round joined the trees in at least one case");
}

fn f64s(s: &ChainState, d: usize) -> Vec<f64> {
    s.iter().take(d).map(|&v| f64::from(v)).collect()
}

/// Every edge of both trees in its direction (start tree parent to child, goal tree child to
/// parent after the child's own check) and the joined path, against the f64 reference.
fn check_chain(d: usize, a: &SpaceTree<'_, ChainPose>, b: &SpaceTree<'_, ChainPose>, joint: Connection) {
    let env = reference::horn(d);
    for (i, (s, &p)) in a.states().iter().zip(a.parents()).enumerate().skip(1) {
        assert!((p as usize) < i);
        let parent = f64s(&a.node(p).angles, d);
        assert!(reference::check_motion(&parent, &f64s(&s.angles, d), &env), "d = {d}: start-tree edge {i}");
    }
    for (i, (s, &p)) in b.states().iter().zip(b.parents()).enumerate().skip(1) {
        assert!((p as usize) < i);
        let child = f64s(&s.angles, d);
        assert!(reference::is_valid(&child, &env), "d = {d}: goal-tree node {i}");
        assert!(
            reference::check_motion(&child, &f64s(&b.node(p).angles, d), &env),
            "d = {d}: goal-tree edge {i}"
        );
    }
    let (sa, sb) = (a.node(joint.start_node), b.node(joint.goal_node));
    assert_eq!(f64s(&sa.angles, d), f64s(&sb.angles, d), "the trees meet in one state");
}

fn chain_trees(space: &ChainSpace, cap: usize) -> (Vec<ChainPose>, Vec<u16>, Vec<ChainPose>, Vec<u16>) {
    (vec![space.start(); cap], vec![0; cap], vec![space.goal(); cap], vec![0; cap])
}

/// RRT-Connect and q-RRT-Connect over the chain solve `d = 5` with OMPL's range, and every
/// edge passes the reference; q-RRT-Connect's calls are its rounds', its direct connections'
/// and the two setup checks, exactly.
#[test]
fn chain_plans_are_valid_edge_by_edge() {
    let d = 5;
    let chain = KinematicChain::horn(d).unwrap();
    let mut goal_rounds = 0;
    for seed in [1u64, 2, 3, 4] {
        let mut space = ChainSpace::new(chain.clone());
        let c = SpaceConfig::ompl(&space, Some(space.goal()));
        let c = SpaceConfig { budget: Budget { oracle_calls: 200_000, ..Budget::default() }, ..c };
        let (mut s1, mut p1, mut s2, mut p2) = chain_trees(&space, 20_000);
        let mut a = SpaceTree::new(&mut s1, &mut p1, space.start()).unwrap();
        let mut b = SpaceTree::new(&mut s2, &mut p2, space.goal()).unwrap();
        let (stats, joint) =
            sp::connect::plan(&mut space, &c, &mut a, &mut b, &mut Rng::seed_from_u64(seed), |_| true)
                .unwrap();
        assert_eq!(stats.status, Status::Complete, "rrt-connect seed {seed}");
        check_chain(d, &a, &b, joint.unwrap());
        assert_eq!(stats.oracle_calls, space.motion_checks() + space.state_checks());

        let mut space = ChainSpace::new(chain.clone());
        let (mut amps, mut mask, mut entries) =
            (vec![Amp::new(0.0, 0.0); 64], vec![0u32; words_for(64)], vec![SpaceEntry::default(); 64]);
        let mut post = Box::new(Posteriors::EMPTY);
        let ws = SpaceWorkspace::new(&mut amps, &mut mask, &mut entries, &mut post).unwrap();
        let (mut s1, mut p1, mut s2, mut p2) = chain_trees(&space, 20_000);
        let mut a = SpaceTree::new(&mut s1, &mut p1, space.start()).unwrap();
        let mut b = SpaceTree::new(&mut s2, &mut p2, space.goal()).unwrap();
        // Seeds 3 and 4 without direct connections: at d = 5 the start sees the goal, and
        // the first direct attempt ends the plan.
        let rounds = match seed {
            1 | 2 => QconnectRounds::default(),
            _ => QconnectRounds { direct: false, ..QconnectRounds::default() },
        };
        let (stats, joint, q) = sp::qconnect::plan(
            &mut space,
            &c,
            rounds,
            &mut a,
            &mut b,
            ws,
            &mut Rng::seed_from_u64(seed),
            |_| true,
        )
        .unwrap();
        assert_eq!(stats.status, Status::Complete, "qrrt-connect seed {seed}");
        check_chain(d, &a, &b, joint.unwrap());
        let kinds = q.grow_start.calls + q.grow_goal.calls + q.bridge.calls;
        assert_eq!(stats.oracle_calls, 2 + kinds + q.direct.attempts + q.greedy_calls);
        assert_eq!(q.bridge.calls, 3 * q.bridge.iterates + q.bridge.check_queries);
        // A goal-tree entry asks two queries (the child's state, then the motion): 3 calls
        // an iterate, and the queries its check asked (SPEC 6).
        goal_rounds += q.grow_goal.rounds;
        assert_eq!(q.grow_goal.calls, 3 * q.grow_goal.iterates + q.grow_goal.check_queries);
        assert_eq!(q.grow_start.calls, q.grow_start.iterates + q.grow_start.check_queries);
        assert!(stats.oracle_calls <= c.budget.oracle_calls);
    }
    assert!(goal_rounds > 0, "some goal-tree rounds ran");
}

/// q-RRT-Connect with RRT-Connect's greedy connection on a chain where the start does not see
/// the goal: valid paths, and every call is a round's, a direct attempt's, a greedy step's or
/// a setup check's.
#[test]
fn chain_qconnect_with_greedy_connections_is_valid_and_accounted() {
    let d = 10;
    let chain = KinematicChain::horn(d).unwrap();
    let mut greedy = 0;
    for seed in [1u64, 2, 3] {
        let mut space = ChainSpace::new(chain.clone());
        let c = SpaceConfig::ompl(&space, Some(space.goal()));
        let c = SpaceConfig { budget: Budget { oracle_calls: 200_000, ..Budget::default() }, ..c };
        let (mut amps, mut mask, mut entries) =
            (vec![Amp::new(0.0, 0.0); 64], vec![0u32; words_for(64)], vec![SpaceEntry::default(); 64]);
        let mut post = Box::new(Posteriors::EMPTY);
        let ws = SpaceWorkspace::new(&mut amps, &mut mask, &mut entries, &mut post).unwrap();
        let (mut s1, mut p1, mut s2, mut p2) = chain_trees(&space, 20_000);
        let mut a = SpaceTree::new(&mut s1, &mut p1, space.start()).unwrap();
        let mut b = SpaceTree::new(&mut s2, &mut p2, space.goal()).unwrap();
        let rounds = QconnectRounds { greedy: true, ..QconnectRounds::default() };
        let mut rng = Rng::seed_from_u64(seed);
        let (stats, joint, q) =
            sp::qconnect::plan(&mut space, &c, rounds, &mut a, &mut b, ws, &mut rng, |_| true).unwrap();
        assert_eq!(stats.status, Status::Complete, "seed {seed}");
        check_chain(d, &a, &b, joint.unwrap());
        let kinds = q.grow_start.calls + q.grow_goal.calls + q.bridge.calls;
        assert_eq!(stats.oracle_calls, 2 + kinds + q.direct.attempts + q.greedy_calls);
        // Only the start-to-goal attempt is a single one; the rest are greedy.
        assert!(q.direct.attempts <= 1);
        greedy += q.greedy_calls;
    }
    assert!(greedy > 0, "greedy connection steps ran");
}

/// q-RRT over the chain with a goal: every edge passes the reference, and a small budget is
/// never crossed.
#[test]
fn chain_qrrt_keeps_edges_valid_and_its_budget() {
    let d = 5;
    let chain = KinematicChain::horn(d).unwrap();
    let env = reference::horn(d);
    for calls in [50u64, 400, 3000] {
        let mut space = ChainSpace::new(chain.clone());
        let c = SpaceConfig::ompl(&space, Some(space.goal()));
        let c = SpaceConfig { budget: Budget { oracle_calls: calls, ..Budget::default() }, ..c };
        let (mut amps, mut mask, mut entries) =
            (vec![Amp::new(0.0, 0.0); 32], vec![0u32; 1], vec![SpaceEntry::default(); 32]);
        let mut post = Box::new(Posteriors::EMPTY);
        let ws = SpaceWorkspace::new(&mut amps, &mut mask, &mut entries, &mut post).unwrap();
        let (mut s1, mut p1) = (vec![space.start(); 4096], vec![0u16; 4096]);
        let mut t = SpaceTree::new(&mut s1, &mut p1, space.start()).unwrap();
        let (stats, _) =
            sp::qrrt::plan(&mut space, &c, &mut t, ws, &mut Rng::seed_from_u64(calls), |_| true).unwrap();
        assert!(stats.oracle_calls <= calls, "{} calls on {calls}", stats.oracle_calls);
        assert!(t.len() > 1, "the tree grew");
        for (i, (s, &p)) in t.states().iter().zip(t.parents()).enumerate().skip(1) {
            assert!(
                reference::check_motion(&f64s(&t.node(p).angles, d), &f64s(&s.angles, d), &env),
                "edge {i}"
            );
        }
    }
}

/// Bad settings and an invalid start are refused before any planning.
#[test]
fn space_planners_refuse_bad_input() {
    let chain = KinematicChain::horn(5).unwrap();
    let mut space = ChainSpace::new(chain.clone());
    let (mut s1, mut p1) = (vec![space.start(); 8], vec![0u16; 8]);
    let good = SpaceConfig::ompl(&space, Some(space.goal()));
    for (c, want) in [
        (SpaceConfig { goal_bias: 1.5, ..good }, ConfigError::GoalBiasInvalid),
        (SpaceConfig { range: 0.0, ..good }, ConfigError::RangeInvalid),
        (SpaceConfig { range: f32::NAN, ..good }, ConfigError::RangeInvalid),
    ] {
        let mut t = SpaceTree::new(&mut s1, &mut p1, space.start()).unwrap();
        let got = sp::rrt::plan(&mut space, &c, &mut t, &mut Rng::seed_from_u64(1), |_| true);
        assert_eq!(got, Err(PlanError::Config(want)));
    }
    // A start folded through the wall (every joint at pi/2 curls the chain onto itself).
    let mut bad = [0.0f32; MAX_LINKS];
    bad.iter_mut().take(5).for_each(|v| *v = 1.6);
    assert!(!chain.is_valid(&bad));
    let mut t = SpaceTree::new(&mut s1, &mut p1, space.pose(&bad)).unwrap();
    let got = sp::rrt::plan(&mut space, &good, &mut t, &mut Rng::seed_from_u64(1), |_| true);
    assert_eq!(got, Err(PlanError::Config(ConfigError::StartBlocked)));
    assert!(SpaceTree::new(&mut [] as &mut [ChainPose], &mut [], space.start()).is_err());
    assert!(space.max_extent() > 14.0 && space.max_extent() < 14.1);
}

/// `qrrt chain`'s job: the same seed gives the same runs (time aside), every solved path runs
/// from the benchmark's start to its goal with no leg the reference rejects, and the CSV has
/// `qrrt scen`'s columns.
#[test]
fn the_chain_job_is_deterministic_and_its_paths_pass_the_reference() {
    use qrrt_harness::jobs::{chain as job, scen};
    use qrrt_harness::planning::Algo;
    for linear in [false, true] {
        let cfg = job::ChainConfig {
            links: 6,
            algos: vec![
                Algo::Rrt,
                Algo::RrtConnect,
                Algo::RrtStar,
                Algo::QrrtGoal,
                Algo::QrrtConnect,
                Algo::QrrtStar,
                Algo::Qfps,
            ],
            runs: 2,
            seed: 7,
            max_oracle_calls: 3_000,
            max_nodes: 4096,
            qubits: 5,
            time_limit: None,
            goal_bias: None,
            range: None,
            linear,
            greedy: false,
        };
        let a = job::run_all(&cfg, &|| {}).unwrap();
        let b = job::run_all(&cfg, &|| {}).unwrap();
        assert_eq!(serde_json::to_string(&a).unwrap(), serde_json::to_string(&b).unwrap());
        let chain = KinematicChain::horn(6).unwrap();
        let (start, goal) = (chain.start(), chain.goal());
        for r in &a {
            assert_eq!(r.infeasible_edges, 0, "{} run {}", r.planner, r.run);
            assert!(r.oracle_calls <= cfg.max_oracle_calls, "{}", r.planner);
            if r.solved {
                assert_eq!(r.path.first().unwrap().as_slice(), &start[..6]);
                assert_eq!(r.path.last().unwrap().as_slice(), &goal[..6]);
            }
        }
        assert!(a.iter().filter(|r| r.solved).count() >= 6, "most runs solve d = 6");
        let csv = job::csv(&chain, &a);
        assert_eq!(csv.lines().next(), scen::csv(&[]).lines().next(), "qrrt scen's columns");
        assert_eq!(csv.lines().count(), a.len() + 1);
    }
}

/// The chain pose's cached joints give OMPL's chain distance (the sum of the joints'
/// distances is its formula rearranged), to `f32` rounding.
#[test]
fn chain_nearness_from_cached_joints_is_the_chain_distance() {
    for d in [5usize, 20, MAX_LINKS] {
        let space = ChainSpace::new(KinematicChain::horn(d).unwrap());
        let mut rng = Rng::seed_from_u64(d as u64);
        for _ in 0..2000 {
            let (a, b) = (space.sample(&mut rng), space.sample(&mut rng));
            let (fast, ompl) = (space.nearness(&a, &b), space.distance(&a, &b));
            assert!((fast - ompl).abs() <= 1e-4 * ompl.max(1.0), "d = {d}: {fast} against {ompl}");
        }
    }
}
