//! SPEC 6's goal-directed planners (RRT with goal bias and range, RRT-Connect, RRT*, path
//! simplification) against the f64 reference: every edge of every tree and every path leg
//! reachable in its direction, paths from the start to the exact goal, curve lengths, budgets.

use qrrt_harness::agreement::ref_grid;
use qrrt_harness::io::maps::{self, HostLattice};
use qrrt_harness::planning::{self, Algo, PlanReport, PlanRequest, Planner, QuantumGoalRequest, TreeRequest};
use qrrt_harness::reference::{curve_length, paper_closed_loop, RefGrid};
use qrrt_kernel::oracle::{LtiOracle, LtiSystem, Reachability};
use qrrt_kernel::planner::connect::{self, ConnectConfig};
use qrrt_kernel::planner::rrt::{self, RrtConfig};
use qrrt_kernel::planner::ConfigError;
use qrrt_kernel::planner::{Budget, Goal, Metric, PlanError, Status, Steering, Tree};
use qrrt_kernel::{Point, Rng};
use qrrt_tests::fixtures_dir;

fn fixture(name: &str) -> HostLattice {
    maps::load(&fixtures_dir().join(format!("lattices/{name}.map"))).unwrap()
}

fn reach(grid: &RefGrid, a: [f32; 2], b: [f32; 2]) -> bool {
    let m = paper_closed_loop();
    grid.reach(m, (a[0] as f64, a[1] as f64), (b[0] as f64, b[1] as f64)).reachable
}

/// Every edge in its direction, and every path leg; returns the edges checked.
fn check(what: &str, grid: &RefGrid, r: &PlanReport, start: [f32; 2], goal: [f32; 2]) -> usize {
    let mut n = 0;
    for (i, (&node, &p)) in r.nodes.iter().zip(&r.parents).enumerate().skip(1) {
        assert!((p as usize) < i, "{what}: parent {p} of node {i}");
        assert!(reach(grid, r.nodes[p as usize], node), "{what}: start-tree edge {p} -> {i}");
        n += 1;
    }
    if let (Some(gn), Some(gp)) = (&r.goal_nodes, &r.goal_parents) {
        assert_eq!(gn[0], goal, "{what}: the goal tree's root");
        for (i, (&node, &p)) in gn.iter().zip(gp).enumerate().skip(1) {
            assert!((p as usize) < i, "{what}: goal parent {p} of node {i}");
            assert!(reach(grid, node, gn[p as usize]), "{what}: goal-tree edge {i} -> {p} (child to parent)");
            n += 1;
        }
    }
    for (name, path) in [("path", &r.path), ("simplified path", &r.simplified_path)] {
        let Some(path) = path else { continue };
        if r.status == Status::Complete {
            assert_eq!(path.first(), Some(&start), "{what}: {name} starts at the start");
            assert_eq!(path.last(), Some(&goal), "{what}: {name} ends at the exact goal");
        }
        for w in path.windows(2) {
            assert!(reach(grid, w[0], w[1]), "{what}: {name} leg {:?} -> {:?}", w[0], w[1]);
            n += 1;
        }
    }
    assert_eq!(r.infeasible_edges, 0, "{what}");
    n
}

fn request(algo: Algo, start: Point, goal: Point, seed: u64) -> PlanRequest {
    let tree = TreeRequest { nodes: 3000, goal: Some((goal, 2.0)), ..TreeRequest::default() };
    let planner = match algo {
        Algo::Rrt => Planner::Rrt(tree),
        Algo::RrtConnect => Planner::RrtConnect(tree),
        Algo::RrtStar => Planner::RrtStar(TreeRequest { nodes: 600, ..tree }),
        Algo::QrrtGoal => {
            Planner::QrrtGoal(QuantumGoalRequest { qubits: 7, ..QuantumGoalRequest::new(tree) })
        }
        Algo::QrrtConnect => {
            Planner::QrrtConnect(QuantumGoalRequest { qubits: 7, ..QuantumGoalRequest::new(tree) })
        }
        Algo::QrrtStar => Planner::QrrtStar(QuantumGoalRequest {
            qubits: 6,
            ..QuantumGoalRequest::new(TreeRequest { nodes: 600, ..tree })
        }),
        _ => unreachable!(),
    };
    let mut req = PlanRequest::new(planner);
    req.start = Some(start);
    req.seed = seed;
    req.simplify = true;
    req
}

#[test]
fn every_edge_and_path_leg_passes_the_reference_in_its_direction() {
    let mut edges = 0;
    let mut solved = std::collections::BTreeMap::new();
    for name in ["maze", "gen-72-r55-s7", "gen-48-r45-s3"] {
        let lattice = fixture(name);
        let grid = ref_grid(&lattice);
        let (start, goal) = qrrt_tests::endpoints(&grid).unwrap();
        for algo in
            [Algo::Rrt, Algo::RrtConnect, Algo::RrtStar, Algo::QrrtGoal, Algo::QrrtConnect, Algo::QrrtStar]
        {
            for seed in 1..=3 {
                let req = request(algo, start, goal, seed);
                let mut rng = Rng::seed_from_u64(seed);
                let r = planning::run(&lattice, &req, &mut rng).unwrap();
                let what = format!("{name} {} seed {seed}", algo.name());
                edges += check(&what, &grid, &r, [start.x, start.y], [goal.x, goal.y]);
                if r.status == Status::Complete {
                    *solved.entry((algo.name(), name == "maze")).or_insert(0) += 1;
                }
                eprintln!("{what}: {} {} calls, {} nodes", r.status, r.oracle_calls, r.nodes.len());
                if let (Some(raw), Some(simple)) = (r.path_length, r.simplified_path_length) {
                    assert!(simple <= raw + 1e-3, "{what}: simplification lengthened {raw} to {simple}");
                }
            }
        }
    }
    // The maze (one corridor) is solved by every planner on every seed but q-RRT* (2 of 3:
    // its 600-node tree filled once). On the two random lattices (thin, winding components)
    // RRT-Connect and q-RRT-Connect solve all 6 runs with at most 3,000 nodes a tree; RRT and
    // the 600-node RRT* and q-RRT* fail some with tree_full (measured: RRT 4 of 6, goal-biased
    // q-RRT 3 of 6, RRT* and q-RRT* 0 of 6), which is allowed, but every edge they made was
    // checked above.
    for algo in ["rrt", "rrt-connect", "rrt-star", "qrrt-goal", "qrrt-connect"] {
        assert_eq!(solved.get(&(algo, true)), Some(&3), "{algo} on the maze: {solved:?}");
    }
    assert!(solved.get(&("qrrt-star", true)) >= Some(&2), "{solved:?}");
    assert_eq!(solved.get(&("rrt-connect", false)), Some(&6), "{solved:?}");
    assert_eq!(solved.get(&("qrrt-connect", false)), Some(&6), "{solved:?}");
    assert!(edges > 1000, "{edges} edges checked");
}

#[test]
fn curve_lengths_match_the_reference() {
    let lattice = fixture("gen-72-r55-s7");
    let oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
    let m = paper_closed_loop();
    let mut rng = Rng::seed_from_u64(5);
    let mut worst = 0.0f64;
    for _ in 0..2000 {
        let p = Point::new(rng.unit_f32() * 72.0, rng.unit_f32() * 72.0);
        let t = Point::new(rng.unit_f32() * 72.0, rng.unit_f32() * 72.0);
        let kernel = f64::from(oracle.curve_length(p, t).unwrap());
        let reference = curve_length(m, (p.x as f64, p.y as f64), (t.x as f64, t.y as f64));
        worst = worst.max((kernel - reference).abs() / reference.max(1e-3));
    }
    eprintln!("curve length, worst relative error against the reference: {worst:.2e}");
    // Stated tolerance: 1e-4 relative (16-point Gauss-Legendre in f32 against dense f64
    // sampling whose own error is about SAMPLE_STEP^2 per step).
    assert!(worst < 1e-4, "{worst}");
}

#[test]
fn steering_and_connect_refuse_bad_input_and_keep_their_budgets() {
    let lattice = fixture("gen-72-r55-s7");
    let grid = ref_grid(&lattice);
    let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
    let (start, goal) = qrrt_tests::endpoints(&grid).unwrap();
    let mut rng = Rng::seed_from_u64(1);
    for (steering, want) in [
        (Steering { goal_bias: -0.1, range: 5.0 }, PlanError::Config(ConfigError::GoalBiasInvalid)),
        (Steering { goal_bias: 0.1, range: -1.0 }, PlanError::Config(ConfigError::RangeInvalid)),
    ] {
        let cfg = RrtConfig { steering, goal: Some(Goal { point: goal, radius: 1.0 }), ..RrtConfig::paper() };
        let mut tree: Tree<16> = Tree::new(start);
        assert_eq!(rrt::plan(&mut oracle, &cfg, &mut tree, &mut rng), Err(want));
    }
    // A tiny budget ends the run at or under it, with the partial trees.
    for calls in [1u64, 7, 40] {
        let cfg = ConnectConfig {
            nodes: 64,
            metric: Metric::L2,
            range: 3.0,
            budget: Budget { oracle_calls: calls, ..Budget::default() },
        };
        let (mut a, mut b): (Tree<64>, Tree<64>) = (Tree::new(start), Tree::new(goal));
        let (stats, joint) = connect::plan(&mut oracle, &cfg, &mut a, &mut b, &mut rng, |_| true).unwrap();
        assert!(stats.oracle_calls <= calls, "{} calls on a budget of {calls}", stats.oracle_calls);
        assert!(joint.is_none() && stats.status == Status::BudgetExhausted);
    }
}

/// q-RRT and q-FPS price each round before they start it (issue 26): whatever the budget,
/// their oracle calls stay at or under it, and the JSON reports no overrun.
#[test]
fn quantum_planners_never_cross_the_call_budget() {
    use qrrt_harness::planning::{QfpsRequest, QrrtRule};
    let lattice = fixture("gen-72-r55-s7");
    let grid = ref_grid(&lattice);
    let (start, goal) = qrrt_tests::endpoints(&grid).unwrap();
    for budget in [1u64, 40, 700, 5_000] {
        let mut reqs = vec![
            PlanRequest::qrrt(400, 8, QrrtRule::Adaptive),
            PlanRequest::qrrt(400, 8, QrrtRule::Reference),
            PlanRequest::new(Planner::Qfps(QfpsRequest::to(goal))),
            request(Algo::QrrtGoal, start, goal, 9),
            request(Algo::QrrtConnect, start, goal, 9),
            request(Algo::QrrtStar, start, goal, 9),
        ];
        for req in &mut reqs {
            req.start = Some(start);
            req.simplify = false;
            req.budget = Budget { oracle_calls: budget, ..Budget::default() };
            if let Some(t) = req.tree_mut() {
                t.goal = Some((goal, 2.0));
            }
            let r = planning::run(&lattice, req, &mut Rng::seed_from_u64(9)).unwrap();
            assert!(r.oracle_calls <= budget, "{:?}: {} calls on {budget}", r.algorithm, r.oracle_calls);
            assert_eq!(r.budget_overrun, 0);
        }
    }
}

/// q-RRT* with amplified choose-parent and rewiring (issue 34 part 4): every edge and path
/// leg passes the reference (so every parent it chose and every rewire it made was valid),
/// the goal joins on the maze, and the run is not plain q-RRT*'s (its insertions search).
#[test]
fn amplified_insertion_keeps_the_tree_valid() {
    for name in ["maze", "gen-48-r45-s3"] {
        let lattice = fixture(name);
        let grid = ref_grid(&lattice);
        let (start, goal) = qrrt_tests::endpoints(&grid).unwrap();
        for seed in 1..=2 {
            let mut req = request(Algo::QrrtStar, start, goal, seed);
            let plain = planning::run(&lattice, &req, &mut Rng::seed_from_u64(seed)).unwrap();
            if let Planner::QrrtStar(q) = &mut req.planner {
                q.amplified = true;
            }
            let r = planning::run(&lattice, &req, &mut Rng::seed_from_u64(seed)).unwrap();
            let what = format!("{name} qrrt-star amplified seed {seed}");
            check(&what, &grid, &r, [start.x, start.y], [goal.x, goal.y]);
            if name == "maze" {
                assert_eq!(r.status, Status::Complete, "{what}");
            }
            assert!(
                r.grover_iterations > plain.grover_iterations / 2,
                "{what}: {} vs {}",
                r.grover_iterations,
                plain.grover_iterations
            );
            assert_ne!(
                (&r.nodes, r.oracle_calls),
                (&plain.nodes, plain.oracle_calls),
                "{what}: the same run as plain q-RRT*"
            );
        }
    }
}
