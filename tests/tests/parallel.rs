//! Pq-RRT and parallel RRT (docs/parallel.md): one worker is q-RRT and RRT bit for bit; every edge of
//! a parallel tree passes the exact oracle; calls and depth follow the accounting (each
//! iterate P calls, each distinct pick's check 1, a round's depth k + 1); the call budget
//! holds; the worker formulas agree with the f64 reference and with a simulation.

use qrrt_harness::io::maps::{self, HostLattice};
use qrrt_harness::jobs::report::workers::simulate;
use qrrt_harness::planning::{self, PlanRequest, Planner, QrrtRule};
use qrrt_harness::reference::quantum::worker_odds as reference_odds;
use qrrt_harness::stats::mean_se;
use qrrt_kernel::oracle::{LtiOracle, LtiSystem, OracleError, Reachability};
use qrrt_kernel::planner::adaptive::AdaptiveConfig;
use qrrt_kernel::planner::pqrrt::{self, PqrrtConfig};
use qrrt_kernel::planner::qrrt::{AdaptiveBuffers64, QrrtConfig};
use qrrt_kernel::planner::rules::{Environment, IterationRule, Strategy};
use qrrt_kernel::planner::{Budget, BuildError, ConfigError, Tree, TreeStore};
use qrrt_kernel::theory::workers::{worker_odds, SharedDatabase};
use qrrt_kernel::{Point, Rng};
use qrrt_tests::fixtures_dir;

fn fixture(name: &str) -> HostLattice {
    maps::load(&fixtures_dir().join(format!("lattices/{name}.map"))).unwrap()
}

fn run(lattice: &HostLattice, req: &PlanRequest) -> planning::PlanReport {
    planning::run(lattice, req, &mut Rng::seed_from_u64(req.seed)).unwrap()
}

fn parallel(mut req: PlanRequest, workers: usize) -> PlanRequest {
    req.planner = req.planner.parallel(workers).unwrap();
    req
}

#[test]
fn one_worker_is_the_serial_planner() {
    let lattice = fixture("gen-48-r45-s3");
    // A goal in the largest component, as the default start is.
    let goal = Some((planning::default_start(&lattice, &mut Rng::seed_from_u64(99)).unwrap(), 4.0));
    for seed in 1..=4 {
        let mut cases = vec![PlanRequest::rrt(30), PlanRequest::rrt(200).with_tree(|t| t.goal = goal)];
        for rule in [QrrtRule::Reference, QrrtRule::Exact, QrrtRule::Adaptive, QrrtRule::Counting { bits: 5 }]
        {
            cases.push(PlanRequest::qrrt(20, 7, rule));
        }
        // Without final checks a round's depth is its k alone (the fuzzer found k + 1).
        cases.push(PlanRequest::qrrt(20, 7, QrrtRule::Exact).with_qrrt(|q| q.final_check = false));
        for base in cases {
            let base = PlanRequest { seed, ..base };
            let serial = run(&lattice, &base);
            let one = run(&lattice, &parallel(base.clone(), 1));
            let what = format!("{:?} seed {seed}", base.planner.algo());
            assert_eq!((&one.nodes, &one.parents), (&serial.nodes, &serial.parents), "{what}");
            assert_eq!(one.oracle_calls, serial.oracle_calls, "{what}");
            assert_eq!(one.status, serial.status, "{what}");
            // One worker's depth is its calls.
            assert_eq!(one.parallel_depth, Some(serial.oracle_calls), "{what}");
        }
    }
}

#[test]
fn parallel_trees_pass_the_exact_oracle_and_add_several_nodes_a_round() {
    let lattice = fixture("gen-72-r55-s7");
    for workers in [2, 8, 16] {
        for (name, base) in [
            ("pqrrt", PlanRequest::qrrt(40, 8, QrrtRule::Exact)),
            ("pqrrt-adaptive", PlanRequest::qrrt(40, 8, QrrtRule::Adaptive)),
            ("parallel-rrt", PlanRequest::rrt(40)),
        ] {
            let r = run(&lattice, &parallel(PlanRequest { seed: 5, ..base.clone() }, workers));
            let serial = run(&lattice, &PlanRequest { seed: 5, ..base });
            let what = format!("{name} P = {workers}");
            assert!(r.is_complete(), "{what}: {:?}", r.status);
            assert_eq!(r.infeasible_edges, 0, "{what}");
            for (i, &p) in r.parents.iter().enumerate().skip(1) {
                assert!((p as usize) < i, "{what}: parent {p} of node {i}");
            }
            let depth = r.parallel_depth.unwrap();
            assert!(depth < r.oracle_calls, "{what}: depth {depth} not below calls {}", r.oracle_calls);
            if name.starts_with("pqrrt") && workers >= 8 {
                // Databases with several marked entries give several nodes: fewer databases.
                assert!(r.databases < serial.databases, "{what}: {} vs {}", r.databases, serial.databases);
            }
        }
    }
}

/// Counts the truthful checks (final checks and goal attempts) apart from mask evaluations.
struct Counting<'a> {
    inner: LtiOracle<'a, HostLattice>,
    checks: u64,
}

impl Reachability for Counting<'_> {
    type Grid = HostLattice;
    fn grid(&self) -> &HostLattice {
        self.inner.grid()
    }
    fn reachable(&mut self, p: Point, t: Point, rng: &mut Rng) -> Result<bool, OracleError> {
        self.inner.reachable(p, t, rng)
    }
    fn evaluations(&self) -> u64 {
        self.inner.evaluations()
    }
    fn check(&mut self, p: Point, t: Point, rng: &mut Rng) -> Result<bool, OracleError> {
        self.checks += 1;
        self.inner.reachable(p, t, rng)
    }
}

#[test]
fn calls_and_depth_follow_the_accounting() {
    let lattice = fixture("gen-48-r45-s3");
    let start = Point::new(24.5, 24.5);
    let env = Environment::of(&lattice);
    for (workers, strategy) in [
        (4, Strategy::Fixed(IterationRule::Exact)),
        (8, Strategy::Fixed(IterationRule::Reference(env))),
        (8, Strategy::Adaptive(AdaptiveConfig::default())),
        (16, Strategy::Fixed(IterationRule::Exact)),
    ] {
        let mut oracle = Counting { inner: LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap(), checks: 0 };
        let mut buffers = AdaptiveBuffers64::new();
        let mut tree: Tree<48> = Tree::new(start);
        let cfg = PqrrtConfig { qrrt: QrrtConfig { nodes: 48, strategy, ..QrrtConfig::default() }, workers };
        let out = pqrrt::plan(
            &mut oracle,
            &cfg,
            buffers.workspace(),
            &mut tree,
            &mut Rng::seed_from_u64(3),
            |_| true,
        )
        .unwrap();
        let s = out.plan;
        let what = format!("P = {workers}, {strategy:?}");
        assert_eq!(tree.len(), 48, "{what}");
        // Every iterate is paid once per worker.
        assert_eq!(s.grover_iterations % workers as u64, 0, "{what}");
        // Calls: the workers' iterates, plus one check per distinct pick, plus goal attempts.
        assert_eq!(out.picks, workers as u64 * s.databases, "{what}");
        assert_eq!(oracle.checks, out.picks - out.duplicate_picks + s.goal_attempts, "{what}");
        assert_eq!(s.oracle_calls, s.grover_iterations + oracle.checks, "{what}");
        // Depth: per database its k (the iterates over P) and one round of checks.
        assert_eq!(out.parallel_depth, s.grover_iterations / workers as u64 + s.databases, "{what}");
    }
}

#[test]
fn the_call_budget_holds_and_bad_workers_are_refused() {
    let lattice = fixture("gen-48-r45-s3");
    let start = Point::new(24.5, 24.5);
    let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
    for budget in [1u64, 10, 57, 300] {
        let mut buffers = AdaptiveBuffers64::new();
        let mut tree: Tree<400> = Tree::new(start);
        let qrrt = QrrtConfig {
            nodes: 400,
            strategy: Strategy::Fixed(IterationRule::Exact),
            budget: Budget { oracle_calls: budget, ..Budget::default() },
            ..QrrtConfig::default()
        };
        let out = pqrrt::plan(
            &mut oracle,
            &PqrrtConfig { qrrt, workers: 8 },
            buffers.workspace(),
            &mut tree,
            &mut Rng::seed_from_u64(1),
            |_| true,
        )
        .unwrap();
        assert!(out.plan.oracle_calls <= budget, "budget {budget}: {} calls", out.plan.oracle_calls);
    }
    for (workers, strategy, want) in [
        (0, Strategy::Fixed(IterationRule::Exact), ConfigError::WorkersOutOfRange { workers: 0, max: 64 }),
        (65, Strategy::Fixed(IterationRule::Exact), ConfigError::WorkersOutOfRange { workers: 65, max: 64 }),
        (8, Strategy::Bbht, ConfigError::StrategyNotParallel),
    ] {
        let mut buffers = AdaptiveBuffers64::new();
        let mut tree: Tree<8> = Tree::new(start);
        let cfg = PqrrtConfig { qrrt: QrrtConfig { nodes: 8, strategy, ..QrrtConfig::default() }, workers };
        let got = pqrrt::Pqrrt::new(&mut oracle, &cfg, buffers.workspace(), &mut tree).map(|_| ());
        assert_eq!(got, Err(BuildError::Config(want)));
    }
    // The harness refuses them before any work too.
    let req = PlanRequest::new(Planner::ParallelRrt { tree: Default::default(), workers: 0 });
    let err = planning::run(&lattice, &req, &mut Rng::seed_from_u64(1)).unwrap_err().to_string();
    assert!(err.contains("0 workers: must be between 1 and 64"), "{err}");
}

#[test]
fn worker_formulas_match_the_reference_and_the_simulation() {
    let dbs = [(512, 1, 0, 0), (512, 4, 0, 0), (256, 5, 3, 0), (512, 6, 0, 2), (128, 3, 2, 1), (64, 0, 0, 3)];
    for &(n, t, f, g) in &dbs {
        let db = SharedDatabase { entries: n, tagged_solutions: t, false_positives: f, false_negatives: g };
        for k in [0u32, 1, 3, 7] {
            for p in [1u32, 2, 5, 8, 16] {
                let o = worker_odds(&db, k, p).unwrap();
                let (any, all, e) = reference_odds(n.into(), t.into(), f.into(), g.into(), k, p);
                let what = format!("{db:?} k = {k} P = {p}");
                assert!((f64::from(o.any) - any).abs() < 2e-5, "{what}: any {} vs {any}", o.any);
                assert!((f64::from(o.all) - all).abs() < 2e-5, "{what}: all {} vs {all}", o.all);
                assert!((f64::from(o.expected_distinct) - e).abs() < 1e-4 * e.max(1.0), "{what}");
            }
        }
        // The simulation, at one (k, P): within 4 SE (or a binomial SE at the formula).
        let (k, p, trials) = (2, 8, 20_000);
        let sim = simulate(&db, k, p, trials, &mut Rng::seed_from_u64(u64::from(n + t))).unwrap();
        let o = worker_odds(&db, k, p).unwrap();
        for (q, want) in [o.any, o.all, o.expected_distinct].into_iter().enumerate() {
            let (m, se) = mean_se(&sim[q]);
            let want = f64::from(want);
            let binomial = if q < 2 { (want * (1.0 - want) / trials as f64).sqrt() } else { 0.0 };
            assert!((m - want).abs() <= 4.0 * se.max(binomial) + 1e-6, "{db:?} quantity {q}: {m} vs {want}");
        }
    }
}

/// The manager's k for P workers: fewer iterates per database than one worker's, since the
/// workers' distinct picks saturate at the database's m (exact and adaptive).
#[test]
fn more_workers_take_fewer_iterates() {
    let lattice = fixture("gen-72-r55-s7");
    for rule in [QrrtRule::Exact, QrrtRule::Adaptive] {
        let base = PlanRequest { seed: 2, ..PlanRequest::qrrt(60, 9, rule) };
        let one = run(&lattice, &parallel(base.clone(), 1));
        let many = run(&lattice, &parallel(base.clone(), 16));
        let per_db =
            |r: &planning::PlanReport, p: u64| r.grover_iterations as f64 / p as f64 / r.databases as f64;
        assert!(
            per_db(&many, 16) < per_db(&one, 1),
            "{rule:?}: {} vs {}",
            per_db(&many, 16),
            per_db(&one, 1)
        );
        assert!(many.parallel_depth < one.parallel_depth, "{rule:?}");
    }
}

/// Pq-RRT-Connect and parallel RRT-Connect: one worker is q-RRT-Connect and RRT-Connect bit
/// for bit; with more, both trees pass the exact oracle, the path joins start and goal, and
/// the depth falls below the calls.
#[test]
fn the_connect_planners_share_their_rounds() {
    use qrrt_harness::planning::{QuantumGoalRequest, TreeRequest};
    let lattice = fixture("gen-72-r55-s7");
    let mut rng = Rng::seed_from_u64(41);
    let start = planning::default_start(&lattice, &mut rng).unwrap();
    let goal = planning::default_start(&lattice, &mut rng).unwrap();
    let tree = TreeRequest { nodes: 2000, goal: Some((goal, 4.0)), ..TreeRequest::default() };
    for seed in 1..=3 {
        let quantum = Planner::QrrtConnect(QuantumGoalRequest::new(tree.clone()));
        for serial in [quantum, Planner::RrtConnect(tree.clone())] {
            let base = PlanRequest { seed, start: Some(start), ..PlanRequest::new(serial) };
            let s = run(&lattice, &base);
            let what = format!("{:?} seed {seed}", base.planner.algo());
            let one = run(&lattice, &parallel(base.clone(), 1));
            assert_eq!(
                (&one.nodes, &one.goal_nodes, &one.path),
                (&s.nodes, &s.goal_nodes, &s.path),
                "{what}"
            );
            assert_eq!((one.oracle_calls, one.status), (s.oracle_calls, s.status), "{what}");
            assert_eq!(one.parallel_depth, Some(s.oracle_calls), "{what}");
            let many = run(&lattice, &parallel(base, 8));
            assert!(many.is_complete(), "{what}: {:?}", many.status);
            assert_eq!(many.infeasible_edges, 0, "{what}");
            let path = many.path.as_ref().unwrap();
            assert_eq!(
                (path.first(), path.last()),
                (Some(&[start.x, start.y]), Some(&[goal.x, goal.y])),
                "{what}"
            );
            assert!(many.parallel_depth.unwrap() < many.oracle_calls, "{what}");
        }
    }
}

/// `qrrt experiment --workers`: one worker gives the serial experiment's calls, with the
/// depth equal to them; eight give a depth below their calls.
#[test]
fn the_experiment_runs_with_workers() {
    use qrrt_harness::jobs::experiment::{self, ExperimentConfig};
    let base = ExperimentConfig {
        size: 32,
        concentrations: vec![0.4],
        cases: 4,
        rules: vec![QrrtRule::Adaptive],
        ..ExperimentConfig::default()
    };
    let serial = experiment::run(&base, &|| ()).unwrap();
    let one = experiment::run(&ExperimentConfig { workers: Some(1), ..base.clone() }, &|| ()).unwrap();
    for (s, o) in serial.iter().zip(&one) {
        assert_eq!(s.oracle_calls, o.oracle_calls, "{} case {}", s.algorithm, s.case);
        assert_eq!(o.parallel_depth, Some(o.oracle_calls));
    }
    let eight = experiment::run(&ExperimentConfig { workers: Some(8), ..base }, &|| ()).unwrap();
    assert!(
        eight.iter().any(|c| c.algorithm == "pqrrt") && eight.iter().any(|c| c.algorithm == "parallel-rrt")
    );
    for c in &eight {
        assert!(c.parallel_depth.unwrap() < c.oracle_calls, "{} case {}", c.algorithm, c.case);
    }
    let rows = experiment::summarize(&eight, &[0.4]);
    assert!(rows.iter().all(|r| r.mean_depth.is_finite()));
    assert!(experiment::csv(&rows)
        .lines()
        .next()
        .unwrap()
        .ends_with("mean_parallel_depth,se_parallel_depth"));
}
