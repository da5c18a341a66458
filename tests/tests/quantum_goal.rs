//! The goal-directed quantum planners (issue 21): goal-biased q-RRT, q-RRT-Connect and q-RRT*. Their
//! accounting (SPEC 6: a bridge iterate costs 3 calls, its check the queries it asked,
//! counted here by an oracle of the test's own), their bounds (budget,
//! tree cap), their refusals, and their determinism. Edges and paths against the f64
//! reference are in `goal_planners.rs`.

use qrrt_harness::io::maps::{self, HostLattice};
use qrrt_harness::planning::{self, Algo, PlanRequest, QuantumGoalRequest, TreeRequest};
use qrrt_kernel::oracle::{LtiOracle, LtiSystem, OracleError, Reachability};
use qrrt_kernel::planner::qconnect::{self, Interleave, QconnectConfig};
use qrrt_kernel::planner::qgoal::{self, GoalBiasDesign, QgoalConfig};
use qrrt_kernel::planner::qround::{BridgeEntry, GoalWorkspace, Posteriors, Search};
use qrrt_kernel::planner::{Budget, Goal, Metric, PlanError, Status, Steering, Tree, TreeStore};
use qrrt_kernel::planner::{ConfigError, WorkspaceError};
use qrrt_kernel::quantum::{words_for, Amp};
use qrrt_kernel::{Point, Rng};
use qrrt_tests::fixtures_dir;

fn fixture(name: &str) -> HostLattice {
    maps::load(&fixtures_dir().join(format!("lattices/{name}.map"))).unwrap()
}

/// The maze's corridor ends (its first and last free cells).
fn maze_ends(lattice: &HostLattice) -> (Point, Point) {
    use qrrt_kernel::grid::Grid;
    let free: Vec<(u32, u32)> = (0..lattice.height())
        .flat_map(|y| (0..lattice.width()).map(move |x| (x, y)))
        .filter(|&(x, y)| lattice.is_free(i64::from(x), i64::from(y)))
        .collect();
    let at = |c: (u32, u32)| Point::new(c.0 as f32 + 0.5, c.1 as f32 + 0.5);
    (at(free[0]), at(*free.last().unwrap()))
}

fn request(algo: Algo, start: Point, goal: Point, nodes: usize, seed: u64) -> PlanRequest {
    let tree = TreeRequest { nodes, goal: Some((goal, 2.0)), ..TreeRequest::default() };
    let q = QuantumGoalRequest { qubits: 7, ..QuantumGoalRequest::new(tree) };
    let mut req = PlanRequest::new(q.planner(algo).expect("a quantum goal planner"));
    req.start = Some(start);
    req.seed = seed;
    req
}

/// An oracle that counts, on its own, what the planner asks of it: `reachable` (mask
/// evaluations and classical attempts) and `check` (final checks, one per query asked).
struct Counting<'a> {
    inner: LtiOracle<'a, HostLattice>,
    reachable: u64,
    checks: u64,
}

impl Reachability for Counting<'_> {
    type Grid = HostLattice;
    fn grid(&self) -> &HostLattice {
        self.inner.grid()
    }
    fn reachable(&mut self, p: Point, t: Point, rng: &mut Rng) -> Result<bool, OracleError> {
        self.reachable += 1;
        self.inner.reachable(p, t, rng)
    }
    fn evaluations(&self) -> u64 {
        self.reachable
    }
    fn check(&mut self, p: Point, t: Point, rng: &mut Rng) -> Result<bool, OracleError> {
        self.checks += 1;
        self.inner.reachable(p, t, rng)
    }
}

struct Bufs {
    amps: Vec<Amp>,
    entries: Vec<BridgeEntry>,
    mask: Vec<u32>,
    post: Box<Posteriors>,
}

impl Bufs {
    fn new(qubits: u32) -> Self {
        let n = 1 << qubits;
        Bufs {
            amps: vec![Amp::new(0.0, 0.0); n],
            entries: vec![BridgeEntry::default(); n],
            mask: vec![0; words_for(n)],
            post: Box::new(Posteriors::EMPTY),
        }
    }
    fn ws(&mut self) -> GoalWorkspace<'_> {
        GoalWorkspace::new(&mut self.amps, &mut self.entries, &mut self.mask, &mut self.post).unwrap()
    }
}

/// Every call is accounted to a kind of round (and, for goal-biased q-RRT, to its goal steps
/// and goal attempts). SPEC 6 against an oracle that counts for itself: q-RRT-Connect's
/// calls are 3 per bridge iterate, 1 per grow iterate, one per query its final checks asked
/// (the oracle's own count of `check`) and one per direct attempt (the oracle's `reachable`
/// answers beyond the mask evaluations), and, under the `counting` rule, `2^7 - 1` controlled
/// iterates a database at the same prices; shares lie in [0, 1]. All four model-free rules.
#[test]
fn calls_add_up_by_kind_and_bridges_cost_three_per_iterate() {
    let lattice = fixture("gen-72-r55-s7");
    let grid = qrrt_harness::agreement::ref_grid(&lattice);
    let (labels, sizes) = grid.components();
    let big = (0..sizes.len()).max_by_key(|&l| sizes[l]).unwrap() as u32;
    let cells: Vec<usize> = (0..labels.len()).filter(|&i| labels[i] == Some(big)).collect();
    let at = |i: usize| Point::new((i % grid.width) as f32 + 0.5, (i / grid.width) as f32 + 0.5);
    let (start, goal) = (at(cells[0]), at(*cells.last().unwrap()));
    let (mut solved, mut bridged_iterates) = (0, 0);
    for seed in 1..=6u64 {
        for search in [Search::default(), Search::Exact, Search::Counting { bits: 7 }, Search::Bbht] {
            let interleave =
                if seed % 2 == 0 { Interleave::Every { grows: 2 } } else { Interleave::default() };
            let cfg = QconnectConfig {
                nodes: 2000,
                metric: Metric::L2,
                range: 20.0,
                search,
                interleave,
                direct: seed % 3 != 0,
                budget: Budget::default(),
            };
            let inner = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
            let mut oracle = Counting { inner, reachable: 0, checks: 0 };
            let (mut a, mut b): (Tree<2000>, Tree<2000>) = (Tree::new(start), Tree::new(goal));
            let mut bufs = Bufs::new(7);
            let mut rng = Rng::seed_from_u64(seed);
            let (stats, kinds, joint) =
                qconnect::plan(&mut oracle, &cfg, bufs.ws(), &mut a, &mut b, &mut rng, |_| true).unwrap();
            let direct = oracle.reachable - stats.oracle_evaluations;
            assert_eq!(direct, kinds.direct.attempts, "seed {seed}: direct attempts");
            if !cfg.direct {
                assert_eq!(direct, 0);
            }
            let grow_iterates = kinds.grow_start.iterates + kinds.grow_goal.iterates;
            assert_eq!(stats.grover_iterations, grow_iterates + kinds.bridge.iterates);
            // Counting pays 2^7 - 1 controlled iterates a database first: 1 call each in a grow
            // round, 3 in a bridge round (SPEC 6).
            let counts = match search {
                Search::Counting { .. } => {
                    127 * (kinds.grow_start.rounds + kinds.grow_goal.rounds) + 3 * 127 * kinds.bridge.rounds
                }
                _ => 0,
            };
            assert_eq!(
                stats.oracle_calls,
                3 * kinds.bridge.iterates + grow_iterates + oracle.checks + direct + counts,
                "seed {seed}, {search:?}"
            );
            // Each final check asked 1 or 2 queries: a bridge check stops at its first "no".
            // (BBHT checks every try, several a round.)
            let bridge_checks = kinds.bridge.check_queries;
            assert!(bridge_checks >= 2 * kinds.bridge.found);
            if search != Search::Bbht {
                assert!(bridge_checks <= 2 * kinds.bridge.rounds);
            }
            let by_kind = kinds.grow_start.calls + kinds.grow_goal.calls + kinds.bridge.calls;
            assert_eq!(stats.oracle_calls, by_kind + kinds.direct.attempts, "seed {seed}");
            assert_eq!(
                stats.databases,
                kinds.grow_start.rounds + kinds.grow_goal.rounds + kinds.bridge.rounds
            );
            for k in [kinds.grow_start, kinds.grow_goal, kinds.bridge] {
                assert!(k.marked <= k.entries);
                assert!(k.found <= k.rounds);
            }
            // Grow rounds that found an entry added exactly that many nodes; a bridge adds one
            // to each tree, a direct connection one to the start tree.
            let bridges = kinds.bridge.found;
            assert_eq!(a.len() as u64, 1 + kinds.grow_start.found + bridges + kinds.direct.found);
            assert_eq!(b.len() as u64, 1 + kinds.grow_goal.found + bridges);
            assert_eq!(joint.is_some(), bridges + kinds.direct.found == 1);
            bridged_iterates += kinds.bridge.iterates;
            solved += usize::from(stats.status == Status::Complete);
        }
        let steering = Steering { goal_bias: 0.05, range: 20.0 };
        for design in [GoalBiasDesign::Attempt, GoalBiasDesign::Entries] {
            let cfg = QgoalConfig {
                nodes: 2000,
                metric: Metric::L2,
                steering,
                design,
                search: Search::default(),
                goal: Goal { point: goal, radius: 2.0 },
                budget: Budget::default(),
            };
            let mut t: Tree<2000> = Tree::new(start);
            let mut bufs = Bufs::new(7);
            let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
            let (stats, kind) =
                qgoal::plan(&mut oracle, &cfg, bufs.ws(), &mut t, &mut Rng::seed_from_u64(seed), |_| true)
                    .unwrap();
            let steps = stats.samples - kind.rounds * 128;
            assert!(kind.calls + steps + stats.goal_attempts >= stats.oracle_calls, "{design:?}");
            assert!(stats.oracle_calls >= kind.calls + stats.goal_attempts);
            if design == GoalBiasDesign::Entries {
                assert_eq!(steps, 0, "the entries design draws no classical step");
                assert_eq!(stats.oracle_calls, kind.calls + stats.goal_attempts);
            }
            solved += usize::from(stats.status == Status::Complete);
        }
    }
    assert!(solved >= 20, "{solved} of 24 runs solved");
    assert!(bridged_iterates > 0, "some bridge rounds amplified, so the 3-call price was exercised");
}

/// No round starts whose calls would cross the budget: every budget holds exactly.
#[test]
fn budgets_hold_and_full_trees_end_tree_full() {
    let lattice = fixture("maze");
    let (start, goal) = maze_ends(&lattice);
    for algo in [Algo::QrrtGoal, Algo::QrrtConnect, Algo::QrrtStar] {
        for budget in [1u64, 2, 3, 5, 17, 60, 250] {
            let mut req = request(algo, start, goal, 3000, 4);
            req.budget = Budget { oracle_calls: budget, ..Budget::default() };
            let r = planning::run(&lattice, &req, &mut Rng::seed_from_u64(4)).unwrap();
            assert!(r.oracle_calls <= budget, "{}: {} calls on {budget}", algo.name(), r.oracle_calls);
            assert_eq!(r.budget_overrun, 0);
        }
        // The maze's corridor needs many nodes: a cap of 3 fills before the goal is reached.
        let r =
            planning::run(&lattice, &request(algo, start, goal, 3, 4), &mut Rng::seed_from_u64(4)).unwrap();
        assert_eq!(r.status, Status::TreeFull, "{}", algo.name());
        assert_eq!(r.path.as_deref(), Some(&[][..]), "an unsolved run has an empty path");
        // The rounds of each kind are in the JSON, with their shares.
        let json = serde_json::to_value(&r).unwrap();
        let rounds = json["rounds"].as_object().unwrap();
        assert!(rounds.contains_key("grow_start"));
        assert_eq!(rounds.contains_key("bridge"), algo == Algo::QrrtConnect);
    }
}

#[test]
fn bad_input_is_refused_before_any_work() {
    let lattice = fixture("maze");
    let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER).unwrap();
    let (start, goal) = maze_ends(&lattice);
    let blocked = Point::new(0.5, 0.5);
    let cfg = QconnectConfig {
        nodes: 64,
        metric: Metric::L2,
        range: 5.0,
        search: Search::default(),
        interleave: Interleave::default(),
        direct: true,
        budget: Budget::default(),
    };
    let mut bufs = Bufs::new(5);
    let mut rng = Rng::seed_from_u64(1);
    let mut before = rng.clone();
    let mut try_connect = |cfg: &QconnectConfig, s: Point, g: Point| {
        let (mut a, mut b): (Tree<64>, Tree<64>) = (Tree::new(s), Tree::new(g));
        qconnect::plan(&mut oracle, cfg, bufs.ws(), &mut a, &mut b, &mut rng, |_| true).map(|r| r.0.status)
    };
    assert_eq!(try_connect(&cfg, blocked, goal), Err(PlanError::Config(ConfigError::StartBlocked)));
    assert_eq!(try_connect(&cfg, start, blocked), Err(PlanError::Config(ConfigError::GoalBlocked)));
    assert_eq!(
        try_connect(&QconnectConfig { nodes: 0, ..cfg }, start, goal),
        Err(PlanError::Config(ConfigError::NodesOutOfRange { nodes: 0, capacity: 64 }))
    );
    assert_eq!(
        try_connect(&QconnectConfig { nodes: 65, ..cfg }, start, goal),
        Err(PlanError::Config(ConfigError::NodesOutOfRange { nodes: 65, capacity: 64 }))
    );
    assert_eq!(
        try_connect(&QconnectConfig { range: 0.0, ..cfg }, start, goal),
        Err(PlanError::Config(ConfigError::RangeInvalid))
    );
    assert_eq!(try_connect(&cfg, start, start), Ok(Status::Complete));
    // A one-node cap is full at once (as RRT-Connect's).
    assert_eq!(try_connect(&QconnectConfig { nodes: 1, ..cfg }, start, goal), Ok(Status::TreeFull));
    assert_eq!(rng.next_u64(), before.next_u64(), "refusals draw nothing");
    let mut t: Tree<64> = Tree::new(start);
    let qcfg = QgoalConfig {
        nodes: 64,
        metric: Metric::L2,
        steering: Steering { goal_bias: 1.5, range: 5.0 },
        design: GoalBiasDesign::Attempt,
        search: Search::default(),
        goal: Goal { point: goal, radius: 2.0 },
        budget: Budget::default(),
    };
    let r = qgoal::plan(&mut oracle, &qcfg, bufs.ws(), &mut t, &mut Rng::seed_from_u64(1), |_| true);
    assert_eq!(r.map(|x| x.0.status), Err(PlanError::Config(ConfigError::GoalBiasInvalid)));
    let r = qgoal::plan(
        &mut oracle,
        &QgoalConfig { goal: Goal { point: blocked, radius: 2.0 }, ..qcfg },
        bufs.ws(),
        &mut t,
        &mut Rng::seed_from_u64(1),
        |_| true,
    );
    assert_eq!(r.map(|x| x.0.status), Err(PlanError::Config(ConfigError::GoalBlocked)));
    // A workspace that is not a power of two is refused when it is lent.
    let (mut amps, mut entries, mut mask) =
        (vec![Amp::new(0.0, 0.0); 24], vec![BridgeEntry::default(); 24], vec![0; 1]);
    let mut post = Box::new(Posteriors::EMPTY);
    assert_eq!(
        GoalWorkspace::new(&mut amps, &mut entries, &mut mask, &mut post).map(|w| w.qubits()),
        Err(WorkspaceError::NotPowerOfTwo { len: 24 })
    );
}

#[test]
fn same_seed_same_plan() {
    let lattice = fixture("gen-48-r45-s3");
    let grid = qrrt_harness::agreement::ref_grid(&lattice);
    let (labels, sizes) = grid.components();
    let big = (0..sizes.len()).max_by_key(|&l| sizes[l]).unwrap() as u32;
    let cells: Vec<usize> = (0..labels.len()).filter(|&i| labels[i] == Some(big)).collect();
    let at = |i: usize| Point::new((i % grid.width) as f32 + 0.5, (i / grid.width) as f32 + 0.5);
    for algo in [Algo::QrrtGoal, Algo::QrrtConnect, Algo::QrrtStar] {
        let req = request(algo, at(cells[0]), at(cells[cells.len() / 2]), 2000, 11);
        let one = planning::run(&lattice, &req, &mut Rng::seed_from_u64(11)).unwrap();
        let two = planning::run(&lattice, &req, &mut Rng::seed_from_u64(11)).unwrap();
        assert_eq!(serde_json::to_string(&one).unwrap(), serde_json::to_string(&two).unwrap());
    }
}
