//! Planner properties: every edge passes the f64 reference oracle, every node is in the
//! root's component, parents precede children; Theorem 1's P(E) without the final check;
//! Proposition 1 with an imperfect oracle; typed input errors before any work; golden trees.

use qrrt_harness::agreement::ref_grid;
use qrrt_harness::io::fixtures;
use qrrt_harness::io::maps::{self, HostLattice};
use qrrt_harness::planning::{
    self, Algo, L1Request, PlanReport, PlanRequest, Planner, QfpsRequest, QrrtRule,
};
use qrrt_harness::reference::{paper_closed_loop, RefGrid};
use qrrt_kernel::oracle::{LtiOracle, LtiSystem, OracleError, Reachability};
use qrrt_kernel::planner::rrt::{self, RrtConfig};
use qrrt_kernel::planner::ConfigError;
use qrrt_kernel::planner::{Budget, Goal, Metric, PlanError, Sampling, Status, Tree, TreeStore};
use qrrt_kernel::{Point, Rng};
use qrrt_tests::{check_golden, fixtures_dir};

fn fixture(name: &str) -> HostLattice {
    maps::load(&fixtures_dir().join(format!("lattices/{name}.map"))).unwrap()
}

/// Check a finished plan against the reference; returns the number of edges checked.
fn check_tree(what: &str, grid: &RefGrid, report: &PlanReport) -> usize {
    let m = paper_closed_loop();
    let (labels, _) = grid.components();
    let cell = |p: [f32; 2]| (p[1] as usize) * grid.width + p[0] as usize;
    let root = report.nodes[0];
    let root_comp = labels[cell(root)].unwrap_or_else(|| panic!("{what}: root in a blocked cell"));
    assert_eq!(report.parents[0], 0, "{what}");
    let mut edges = 0;
    for (i, (&n, &p)) in report.nodes.iter().zip(&report.parents).enumerate().skip(1) {
        assert!((p as usize) < i, "{what}: parent {p} of node {i}");
        assert_eq!(labels[cell(n)], Some(root_comp), "{what}: node {i} outside the root's component");
        let from = report.nodes[p as usize];
        let (a, b) = ((from[0] as f64, from[1] as f64), (n[0] as f64, n[1] as f64));
        let ok = if report.algorithm == Algo::Qfps {
            grid.segment_free(a, b)
        } else {
            grid.reach(m, a, b).reachable
        };
        assert!(ok, "{what}: edge {p} -> {i} ({from:?} -> {n:?}) fails the reference");
        edges += 1;
    }
    edges
}

fn requests() -> Vec<(String, PlanRequest)> {
    let q = |rule| PlanRequest::qrrt(12, 7, rule);
    let mut v = Vec::new();
    let rules = [
        ("paper", QrrtRule::Paper),
        ("reference", QrrtRule::Reference),
        ("p2", QrrtRule::P2),
        ("exact", QrrtRule::Exact),
        ("counting", QrrtRule::Counting { bits: 6 }),
        ("bbht", QrrtRule::Bbht),
    ];
    for (name, rule) in rules {
        v.push((format!("qrrt-{name}"), q(rule)));
    }
    v.push(("qrrt-l1-metric".into(), q(QrrtRule::Reference).with_tree(|t| t.metric = Metric::L1)));
    v.push(("qrrt-l1-sphere".into(), q(QrrtRule::L1).with_tree(|t| t.l1 = L1Request::Distance(3.0))));
    v.push((
        "qrrt-l1-ball".into(),
        q(QrrtRule::L1).with_tree(|t| {
            t.l1 = L1Request::Distance(2.5);
            t.l1_shape = qrrt_harness::planning::L1Shape::Ball;
        }),
    ));
    v.push(("rrt".into(), PlanRequest::rrt(12)));
    v.push(("rrt-l1".into(), PlanRequest::rrt(12).with_tree(|t| t.metric = Metric::L1)));
    v
}

#[test]
fn every_edge_passes_the_reference() {
    let mut lattices: Vec<(String, HostLattice)> =
        ["gen-32-r30-s1", "gen-72-r55-s7", "gen-48-r45-s3", "maze", "empty", "corridor"]
            .iter()
            .map(|n| (n.to_string(), fixture(n)))
            .collect();
    let mut rng = Rng::seed_from_u64(4);
    for &(l, r) in &[(40u32, 0.5f32), (64, 0.35), (72, 0.6)] {
        lattices.push((
            format!("random-{l}-{r}"),
            planning::random_lattice(l, r, Default::default(), &mut rng).unwrap(),
        ));
    }
    let (mut edges, mut plans, mut qfps_complete) = (0, 0, 0);
    for (name, lattice) in &lattices {
        let grid = ref_grid(lattice);
        for (label, req) in requests() {
            for seed in 0..3u64 {
                let req = PlanRequest {
                    seed,
                    budget: Budget { databases: 3000, ..Budget::default() },
                    ..req.clone()
                };
                let report = planning::run(lattice, &req, &mut Rng::seed_from_u64(seed)).unwrap();
                edges += check_tree(&format!("{label} on {name} seed {seed}"), &grid, &report);
                plans += 1;
            }
        }
        // q-FPS between two free cells of the largest component.
        let mut r = Rng::seed_from_u64(9);
        let start = planning::default_start(lattice, &mut r).unwrap();
        let goal = planning::default_start(lattice, &mut r).unwrap();
        let q = QfpsRequest { qubits: 8, deviation: 4.0, ..QfpsRequest::to(goal) };
        let req = PlanRequest {
            start: Some(start),
            budget: Budget { databases: 200, ..Budget::default() },
            ..PlanRequest::new(Planner::Qfps(q))
        };
        let report = planning::run(lattice, &req, &mut Rng::seed_from_u64(1)).unwrap();
        if report.is_complete() {
            assert_eq!(report.nodes.first(), Some(&[start.x, start.y]));
            assert_eq!(report.nodes.last(), Some(&[goal.x, goal.y]));
            edges += check_tree(&format!("qfps on {name}"), &grid, &report);
            qfps_complete += 1;
        }
        plans += 1;
    }
    eprintln!(
        "{plans} plans, {edges} edges, every one reachable under the f64 reference; q-FPS found a path on {qfps_complete} of {} lattices",
        lattices.len()
    );
    assert!(edges > 2000);
    // The q-FPS part checks something only if q-FPS finds paths.
    assert!(qfps_complete >= QFPS_MIN_COMPLETE, "q-FPS completed on only {qfps_complete} lattices");
}

/// Lattices (of 9) on which the q-FPS run of [`every_edge_passes_the_reference`] must find a
/// path, so that its edges get checked at all. Measured 5 of 9; as a binomial count its SE is
/// sqrt(9 p (1 - p)) = 1.5 at p = 5/9, and 3 SE below 5 is 0.5, so the guard asks for 1 (a
/// rate is not what this test checks; the edges are).
const QFPS_MIN_COMPLETE: usize = 1;

#[test]
fn goal_runs_return_a_path_to_the_goal() {
    let lattice = fixture("empty");
    for algo in [Algo::Qrrt, Algo::Rrt] {
        let req = match algo {
            Algo::Qrrt => PlanRequest::qrrt(500, 9, QrrtRule::Reference),
            _ => PlanRequest::rrt(500),
        }
        .with_tree(|t| {
            t.goal = Some((Point::new(14.5, 14.5), 1.5));
            // This test is about SPEC 1's goal attempt: RRT without OMPL's goal bias, which
            // could draw the goal itself (tests/tests/goal_planners.rs covers that).
            t.goal_bias = Some(0.0);
            t.range = Some(f32::INFINITY);
        });
        let req = PlanRequest { start: Some(Point::new(1.5, 1.5)), ..req };
        let report = planning::run(&lattice, &req, &mut Rng::seed_from_u64(2)).unwrap();
        assert!(report.is_complete(), "{algo:?}: {:?}", report.status);
        let path = report.path.expect("path");
        assert_eq!(path.first(), Some(&[1.5, 1.5]));
        // The path ends at the exact goal (SPEC 1), joined by the oracle to a node within
        // the radius, after at least one goal attempt.
        assert_eq!(path.last(), Some(&[14.5, 14.5]), "{algo:?}");
        let before = path[path.len() - 2];
        assert!(((before[0] - 14.5).powi(2) + (before[1] - 14.5).powi(2)).sqrt() <= 1.5);
        assert!(report.goal_attempts >= 1, "{algo:?}");
    }
}

#[test]
fn a_failed_goal_attempt_goes_on() {
    // A wall with one gap between start and goal: nodes within the radius on the wrong side
    // fail the attempt (counted), and the plan still ends at the goal.
    let mut text = String::from("type octile\nheight 16\nwidth 16\nmap\n");
    for y in 0..16 {
        for x in 0..16 {
            text.push(if x == 8 && y != 1 { '@' } else { '.' });
        }
        text.push('\n');
    }
    let mut lattice = qrrt_harness::io::maps::lattice(16, 16).unwrap();
    qrrt_kernel::grid::map::parse_map(text.as_bytes(), &mut lattice).unwrap();
    let mut attempts_over_one = 0;
    for seed in 0..20 {
        let req = PlanRequest::rrt(4000).with_tree(|t| t.goal = Some((Point::new(9.5, 8.5), 3.0)));
        let req = PlanRequest { start: Some(Point::new(2.5, 8.5)), ..req };
        let report = planning::run(&lattice, &req, &mut Rng::seed_from_u64(seed)).unwrap();
        assert!(report.is_complete(), "seed {seed}: {:?}", report.status);
        assert_eq!(report.path.as_ref().and_then(|p| p.last()), Some(&[9.5, 8.5]));
        attempts_over_one += usize::from(report.goal_attempts > 1);
    }
    assert!(attempts_over_one > 0, "no run ever failed a goal attempt; the test shows nothing");
}

#[test]
fn unchecked_admissions_follow_integer_k_and_eq_thmpe_overstates_them() {
    // One database per run (M = 2), exact rule, no final check: each admission is unmarked
    // with probability 1 - sin^2((2k + 1) theta), k = floor(pi/4 sqrt(N/m)) (Theorem 1 with
    // the footnote's integer k). k is computed here from m alone, in f64, and must be the k
    // the planner used; the predicted count is summed over runs and compared with the count
    // observed. Eq. ThmPE (the real-valued i_max) predicts far more: the test asserts that it
    // lies more than 4 SD above the observed count, as docs/reproducing.md reports.
    let n_qubits = 6u32;
    let big = f64::from(1u32 << n_qubits);
    let mut rng = Rng::seed_from_u64(31);
    let (mut observed, mut expected, mut variance, mut thm_pe, mut thm_variance, mut runs) =
        (0u64, 0.0f64, 0.0f64, 0.0f64, 0.0f64, 0u64);
    let req = PlanRequest::qrrt(2, n_qubits, QrrtRule::Exact).with_qrrt(|q| q.final_check = false);
    for &r in &[0.3f32, 0.45, 0.55, 0.65] {
        for _ in 0..8 {
            let lattice = planning::random_lattice(24, r, Default::default(), &mut rng).unwrap();
            for _ in 0..200 {
                let report = planning::run(&lattice, &req, &mut rng).unwrap();
                assert_eq!(report.databases, 1);
                let m = report.marked_total as f64;
                if m == 0.0 {
                    // Nothing marked: the admission is unreachable for sure; not informative.
                    assert_eq!(report.unmarked_admissions, 1);
                    continue;
                }
                let k = (std::f64::consts::FRAC_PI_4 * (big / m).sqrt()).floor();
                assert_eq!(report.grover_iterations as f64, k, "the exact rule's k at N = {big}, m = {m}");
                let theta = (m / big).sqrt().asin();
                let p_bad = 1.0 - ((2.0 * k + 1.0) * theta).sin().powi(2);
                let p_thm = qrrt_harness::reference::quantum::p_e(big, m);
                thm_pe += p_thm;
                thm_variance += p_thm * (1.0 - p_thm);
                expected += p_bad;
                variance += p_bad * (1.0 - p_bad);
                observed += report.unmarked_admissions;
                runs += 1;
            }
        }
    }
    let sigma = variance.sqrt();
    eprintln!(
        "Theorem 1 without final check: {runs} rounds with m > 0, {observed} unreachable admissions \
         (share {:.4}); integer-k P(E) predicts {:.1} +- {:.1} (share {:.4}); Eq. ThmPE's minimum gives share {:.4}",
        observed as f64 / runs as f64,
        expected,
        sigma,
        expected / runs as f64,
        thm_pe / runs as f64
    );
    // Tolerance: four standard deviations of the sum of independent Bernoulli draws.
    assert!(
        (observed as f64 - expected).abs() <= 4.0 * sigma,
        "observed {observed}, expected {expected} +- {sigma}"
    );
    // Eq. ThmPE (real-valued i_max) is not what integer k gives: floor(i_max) lands closer to
    // the peak than i_max itself, so the observed count lies far below Eq. ThmPE's. Were
    // Eq. ThmPE right, the observed count would lie within a few SD of it and this would fail.
    let thm_sigma = thm_variance.sqrt();
    assert!(
        thm_pe - observed as f64 > 4.0 * thm_sigma,
        "Eq. ThmPE predicts {thm_pe:.1} +- {thm_sigma:.1}, observed {observed}: it no longer overstates"
    );
}

#[test]
fn input_errors_come_before_any_work() {
    let lattice = fixture("walled-start");
    let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
    let cfg = RrtConfig { nodes: 5, ..RrtConfig::paper() };
    let fresh = Rng::seed_from_u64(5).next_u64();
    let goal = |x: f32, y: f32| Some(Goal { point: Point::new(x, y), radius: 1.0 });
    let cases: Vec<(Point, RrtConfig, PlanError)> = vec![
        (Point::new(3.5, 3.5), cfg, PlanError::Config(ConfigError::StartBlocked)),
        (
            Point::new(0.5, 0.5),
            RrtConfig { nodes: 9, ..cfg },
            PlanError::Config(ConfigError::NodesOutOfRange { nodes: 9, capacity: 8 }),
        ),
        (
            Point::new(0.5, 0.5),
            RrtConfig { goal: goal(9.5, 1.0), ..cfg },
            PlanError::Config(ConfigError::GoalOutside),
        ),
        (
            Point::new(0.5, 0.5),
            RrtConfig { goal: goal(3.5, 3.5), ..cfg },
            PlanError::Config(ConfigError::GoalBlocked),
        ),
        (
            Point::new(0.5, 0.5),
            RrtConfig { goal: Some(Goal { point: Point::new(1.5, 1.5), radius: f32::NAN }), ..cfg },
            PlanError::Config(ConfigError::GoalRadiusInvalid),
        ),
        (
            Point::new(0.5, 0.5),
            RrtConfig { sampling: Sampling::L1Sphere { distance: -1.0 }, ..cfg },
            PlanError::Config(ConfigError::SamplingDistanceInvalid),
        ),
        (Point::new(-0.5, 0.5), cfg, PlanError::Config(ConfigError::StartOutside)),
    ];
    for (start, cfg, want) in cases {
        let mut tree: Tree<8> = Tree::new(start);
        let mut rng = Rng::seed_from_u64(5);
        assert_eq!(rrt::plan(&mut oracle, &cfg, &mut tree, &mut rng).unwrap_err(), want);
        assert_eq!(rng.next_u64(), fresh, "the generator was used before the error");
        assert_eq!(tree.len(), 1);
    }
    // A tree that already holds more than its root.
    let mut tree: Tree<8> = Tree::new(Point::new(0.5, 0.5));
    tree.push(Point::new(1.5, 0.5), 0).unwrap();
    assert_eq!(
        rrt::plan(&mut oracle, &cfg, &mut tree, &mut Rng::seed_from_u64(5)).unwrap_err(),
        PlanError::Config(ConfigError::TreeNotFresh)
    );
    assert_eq!(oracle.evaluations(), 0);
    // The walled-in start is legal, but the tree can only grow inside its own cell, and the
    // budget bounds the work.
    let mut tree: Tree<8> = Tree::new(Point::new(4.5, 3.5));
    let cfg = RrtConfig { nodes: 8, budget: Budget { samples: 200, ..Budget::default() }, ..cfg };
    let stats = rrt::plan(&mut oracle, &cfg, &mut tree, &mut Rng::seed_from_u64(1)).unwrap();
    assert_eq!(stats.status, Status::BudgetExhausted);
    assert_eq!((stats.samples, stats.oracle_calls), (200, 200));
    assert!(tree.nodes().iter().all(|p| p.x.floor() == 4.0 && p.y.floor() == 3.0), "{:?}", tree.nodes());
}

#[test]
fn golden_trees() {
    let mut text = String::from(
        "# golden trees of every planner; regenerate: BLESS=1 cargo test -p qrrt-tests --test planners\n",
    );
    for (label, lattice_name, req) in fixtures::golden_plans() {
        let lattice = fixture(lattice_name);
        let report = planning::run(&lattice, &req, &mut Rng::seed_from_u64(req.seed)).unwrap();
        assert!(report.is_complete(), "{label} on {lattice_name}: {}", report.status);
        check_tree(&format!("golden {label} on {lattice_name}"), &ref_grid(&lattice), &report);
        text.push_str(&fixtures::plan_golden_text(label, lattice_name, &report));
    }
    check_golden(&fixtures_dir().join("golden/plans.txt"), &text);
}

#[test]
fn experiment_is_deterministic_across_threads() {
    use qrrt_harness::jobs::experiment::{run, summarize, ExperimentConfig};
    let cfg = ExperimentConfig {
        size: 40,
        concentrations: vec![0.45, 0.6],
        cases: 4,
        qubits: vec![7],
        ..Default::default()
    };
    let key = |v: &[qrrt_harness::jobs::experiment::CaseResult]| {
        v.iter()
            .map(|c| (c.r.to_bits(), c.case, c.algorithm.clone(), c.oracle_calls, c.databases, c.status))
            .collect::<Vec<_>>()
    };
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| run(&cfg, &|| ()).unwrap())
    };
    let one = on(1);
    let three = on(3);
    assert_eq!(key(&one), key(&three), "results depend on the thread count");
    assert!(one.iter().any(|c| c.oracle_calls > 0));
    let rows = summarize(&one, &cfg.concentrations);
    assert_eq!(rows.len(), 6);
    assert!(rows.iter().all(|r| r.runs == 4 || r.r.is_nan()));
}

#[test]
fn oracle_calls_follow_spec_3() {
    // SPEC 3: one Q = 1 call, one final check = 1 call, counting with t bits = 2^t - 1 calls,
    // one RRT sample = 1 call; the mask evaluations are counted apart.
    let lattice = fixture("gen-48-r45-s3");
    let run = |req: PlanRequest| {
        let req = PlanRequest { seed: 5, ..req };
        planning::run(&lattice, &req, &mut Rng::seed_from_u64(5)).unwrap()
    };
    let n = 1u64 << 7;
    for rule in [QrrtRule::Paper, QrrtRule::Reference, QrrtRule::P2, QrrtRule::Exact] {
        let r = run(PlanRequest::qrrt(10, 7, rule));
        assert!(r.is_complete());
        assert_eq!(
            r.oracle_calls,
            r.grover_iterations + r.databases,
            "{rule:?}: iterates + one final check each"
        );
        assert_eq!(r.oracle_evaluations, n * r.databases);
        assert_eq!(r.databases, r.failed_final_checks + 9);
    }
    let t = 5u32;
    let r = run(PlanRequest::qrrt(10, 7, QrrtRule::Counting { bits: t }));
    assert_eq!(r.oracle_calls, r.grover_iterations + r.databases + r.databases * ((1 << t) - 1));
    // Without the final check: only the iterates.
    let r = run(PlanRequest::qrrt(10, 7, QrrtRule::Exact).with_qrrt(|q| q.final_check = false));
    assert_eq!(r.oracle_calls, r.grover_iterations);
    assert_eq!(r.databases, 9);
    // BBHT: every measurement is checked (inside the search, so `failed_final_checks` does
    // not count them), calls exceed iterates by at least one per database, and no entry is
    // admitted without its check.
    let r = run(PlanRequest::qrrt(10, 7, QrrtRule::Bbht));
    assert!(r.oracle_calls >= r.grover_iterations + r.databases);
    assert_eq!(r.unmarked_admissions, 0);
    assert_eq!(r.nodes.len(), 10);
    // Classical RRT: one call per sample, no mask.
    let r = run(PlanRequest::rrt(10));
    assert_eq!((r.oracle_calls, r.oracle_evaluations, r.databases), (r.samples, 0, 0));
}

/// A synthetic ground truth on a grid: `t` is reachable iff a hash of its bits falls below
/// `GOOD`.
struct Truth<'a>(&'a HostLattice);
const GOOD: f64 = 0.3;

fn truth(t: Point) -> bool {
    let h = (u64::from(t.x.to_bits()) << 32 | u64::from(t.y.to_bits())).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    ((h >> 11) as f64 / (1u64 << 53) as f64) < GOOD
}

impl Reachability for Truth<'_> {
    type Grid = HostLattice;
    fn grid(&self) -> &HostLattice {
        self.0
    }
    fn reachable(&mut self, _p: Point, t: Point, _rng: &mut Rng) -> Result<bool, OracleError> {
        Ok(truth(t))
    }
    fn evaluations(&self) -> u64 {
        0
    }
}

#[test]
fn imperfect_oracle_admissions_match_proposition_1() {
    // One database per run (M = 2), exact rule on the oracle's tags, no final check. Replaying
    // the run's generator gives every entry's truth and tag, so the chance that the admitted
    // entry is truly unreachable is known exactly per round:
    //   P = S FP / m + (1 - S) TN / (N - m),  S = sin^2((2k + 1) theta_m).
    // Proposition 1 predicts it from two constant rates and P(E) = 1 - S alone:
    //   P(not G) = 1 - [(-1 + q + v) P(E) + 1 - q].
    // With q and v the tag-conditional rates it must match what is observed; with the nominal
    // rates (conditional on the truth, as ImperfectOracle draws them) it must not. The
    // tag-conditional rates are not estimated from these runs: Bayes' rule gives them from
    // the nominal rates and the truth's good share g = GOOD alone,
    //   q' = (1 - g) q / ((1 - g) q + g (1 - v)),  v' = g v / (g v + (1 - g) (1 - q)).
    // The rates pooled over the runs are printed beside them.
    use qrrt_kernel::oracle::ImperfectOracle;
    use qrrt_kernel::planner::candidate;
    use qrrt_kernel::planner::qrrt::{self as kq, Entry, QrrtConfig, QrrtWorkspace};
    use qrrt_kernel::planner::rules::{IterationRule, Strategy};
    use qrrt_kernel::quantum::Amp;
    let lattice = fixture("empty");
    let (q, v) = (0.1f32, 0.2f32);
    let n_qubits = 8u32;
    let n = 1usize << n_qubits;
    let cfg = QrrtConfig {
        nodes: 2,
        strategy: Strategy::Fixed(IterationRule::Exact),
        final_check: false,
        ..QrrtConfig::default()
    };
    let root = Point::new(8.5, 8.5);
    let runs = 3000u64;
    let (mut observed, mut expected, mut variance) = (0u64, 0.0f64, 0.0f64);
    // Per round: S, and the pooled counts.
    let mut rounds: Vec<f64> = Vec::new();
    let (mut fp_all, mut m_all, mut fn_all, mut unmarked_all) = (0usize, 0usize, 0usize, 0usize);
    for seed in 0..runs {
        let mut amps = vec![Amp::new(0.0, 0.0); n];
        let mut entries = vec![Entry::default(); n];
        let mut mask = vec![0u32; n / 32];
        let mut tree: Tree<2> = Tree::new(root);
        let mut oracle = ImperfectOracle::new(Truth(&lattice), q, v).unwrap();
        let ws = QrrtWorkspace::new(&mut amps, &mut entries, &mut mask).unwrap();
        let stats = kq::plan(&mut oracle, &cfg, ws, &mut tree, &mut Rng::seed_from_u64(seed)).unwrap();
        // Replay: the same draws in the same order (candidates, then one flip per entry).
        let mut rng = Rng::seed_from_u64(seed);
        let one: Tree<2> = Tree::new(root);
        let points: Vec<Point> = (0..n)
            .map(|_| candidate(&one, Metric::L2, Sampling::Uniform, 16, 16, &mut rng).unwrap().0)
            .collect();
        let (mut m, mut fp, mut tn, mut fnn) = (0usize, 0usize, 0usize, 0usize);
        for &t in &points {
            let good = truth(t);
            let tag = good != rng.chance(if good { v } else { q });
            m += usize::from(tag);
            fp += usize::from(tag && !good);
            tn += usize::from(!tag && !good);
            fnn += usize::from(!tag && good);
        }
        assert_eq!(m as u64, stats.marked_total, "replay diverged from the planner at seed {seed}");
        let admitted = tree.nodes()[1];
        observed += u64::from(!truth(admitted));
        let theta = (m as f64 / n as f64).sqrt().asin();
        let s = ((2.0 * stats.grover_iterations as f64 + 1.0) * theta).sin().powi(2);
        let p = s * fp as f64 / m.max(1) as f64 + (1.0 - s) * tn as f64 / (n - m).max(1) as f64;
        expected += p;
        variance += p * (1.0 - p);
        rounds.push(s);
        (fp_all, m_all, fn_all, unmarked_all) = (fp_all + fp, m_all + m, fn_all + fnn, unmarked_all + n - m);
    }
    let sigma = variance.sqrt();
    let prop1 = |q: f64, v: f64| -> f64 {
        rounds.iter().map(|&s| 1.0 - ((-1.0 + q + v) * (1.0 - s) + 1.0 - q)).sum()
    };
    let (q_tag, v_tag) = (fp_all as f64 / m_all as f64, fn_all as f64 / unmarked_all as f64);
    let (qn, vn, g) = (f64::from(q), f64::from(v), GOOD);
    let q_bayes = (1.0 - g) * qn / ((1.0 - g) * qn + g * (1.0 - vn));
    let v_bayes = g * vn / (g * vn + (1.0 - g) * (1.0 - qn));
    let bayes = prop1(q_bayes, v_bayes);
    let nominal = prop1(qn, vn);
    eprintln!(
        "imperfect oracle q = {q}, v = {v}: {runs} rounds, {observed} truly unreachable admissions; \
         exact per-round prediction {expected:.1} +- {sigma:.1}; Proposition 1 with the tag-conditional \
         rates from Bayes' rule q' = {q_bayes:.4}, v' = {v_bayes:.4} (pooled over the runs: {q_tag:.4}, {v_tag:.4}) \
         gives {bayes:.1}; with the nominal q, v (conditional on the truth) {nominal:.1}"
    );
    assert!((observed as f64 - expected).abs() <= 4.0 * sigma, "the planner's admissions are off");
    assert!((observed as f64 - bayes).abs() <= 4.0 * sigma, "Proposition 1 (tag-conditional rates) fails");
    assert!((observed as f64 - nominal).abs() > 4.0 * sigma, "the nominal reading of Proposition 1 fits too");
}

/// Issue 22: a run stepped by hand, with a caller's early stop, is the blocking run: the
/// same tree and counters (q-RRT with three strategies, RRT), and `stop` ends a run as
/// `budget_exhausted` with its partial tree, after which `step` does no more work.
#[test]
fn stepped_runs_are_the_blocking_runs() {
    use qrrt_kernel::planner::adaptive::AdaptiveConfig;
    use qrrt_kernel::planner::qrrt::{self as kq, AdaptiveBuffers64, Qrrt, QrrtConfig};
    use qrrt_kernel::planner::rrt::Rrt;
    use qrrt_kernel::planner::rules::{Environment, Strategy};
    use qrrt_kernel::planner::{Incremental, Progress};
    let lattice = fixture("gen-32-r30-s1");
    let start = Point::new(18.5, 25.5);
    let env = Environment::of(&lattice);
    for strategy in
        [Strategy::Bbht, QrrtConfig::paper(env).strategy, Strategy::Adaptive(AdaptiveConfig::default())]
    {
        let cfg = QrrtConfig { nodes: 24, strategy, ..QrrtConfig::default() };
        let mut buffers = AdaptiveBuffers64::new();
        let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
        let mut blocking: Tree<24> = Tree::new(start);
        let want =
            kq::plan(&mut oracle, &cfg, buffers.workspace(), &mut blocking, &mut Rng::seed_from_u64(9))
                .unwrap();
        let mut tree: Tree<24> = Tree::new(start);
        let mut rng = Rng::seed_from_u64(9);
        let mut p = Qrrt::new(&mut oracle, &cfg, buffers.workspace(), &mut tree).unwrap();
        let mut steps = 0u64;
        let got = loop {
            steps += 1;
            assert!(steps <= p.max_steps(), "{strategy:?}: more steps than max_steps");
            if let Progress::Done(s) = p.step(&mut rng).unwrap() {
                break s;
            }
        };
        assert_eq!(p.step(&mut rng).unwrap(), Progress::Done(got), "a finished run stays finished");
        assert_eq!(got, want, "{strategy:?}");
        assert_eq!(got.databases, steps, "{strategy:?}: one database round per step");
        assert_eq!((tree.nodes(), tree.parents()), (blocking.nodes(), blocking.parents()), "{strategy:?}");
    }
    // RRT stopped by its caller after 50 samples: the blocking run with keep_going stopping
    // at the same point.
    let cfg = RrtConfig { nodes: 32, ..RrtConfig::paper() };
    let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
    let mut blocking: Tree<32> = Tree::new(start);
    let want =
        rrt::plan_until(&mut oracle, &cfg, &mut blocking, &mut Rng::seed_from_u64(4), |s| s.samples < 50)
            .unwrap();
    assert_eq!((want.status, want.samples), (Status::BudgetExhausted, 50));
    let mut tree: Tree<32> = Tree::new(start);
    let mut rng = Rng::seed_from_u64(4);
    let mut p = Rrt::new(&mut oracle, &cfg, &mut tree).unwrap();
    for _ in 0..50 {
        assert_eq!(p.step(&mut rng).unwrap(), Progress::Running);
    }
    let got = p.stop();
    assert_eq!(p.step(&mut rng).unwrap(), Progress::Done(got), "a stopped run does no more work");
    assert_eq!(got, want);
    assert_eq!(tree.nodes(), blocking.nodes());
}

/// Issue 22: the default configs fit whatever tree they are given (`FILL_TREE`: as many nodes
/// as the tree holds), for RRT and q-RRT alike.
#[test]
fn default_configs_fill_the_tree() {
    use qrrt_kernel::planner::qrrt::{self as kq, QrrtBuffers64, QrrtConfig};
    let lattice = fixture("gen-32-r30-s1");
    let start = Point::new(18.5, 25.5);
    let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
    let mut tree: Tree<7> = Tree::new(start);
    let stats = rrt::plan(&mut oracle, &RrtConfig::default(), &mut tree, &mut Rng::seed_from_u64(3)).unwrap();
    assert_eq!((stats.status, tree.len()), (Status::Complete, 7));
    let mut buffers = QrrtBuffers64::new();
    let mut tree: Tree<5> = Tree::new(start);
    let cfg = QrrtConfig::default();
    let stats =
        kq::plan(&mut oracle, &cfg, buffers.workspace(), &mut tree, &mut Rng::seed_from_u64(3)).unwrap();
    assert_eq!((stats.status, tree.len()), (Status::Complete, 5));
}
