//! `qrrt plan`: one planner run, SPEC 5 JSON or a summary line, optionally an SVG picture.
//! Every option belongs to the planners it applies to; giving it to another is refused.

use super::args::{non_negative, positive, probability, Coords, GeneratorArg, SystemArgs};
use super::Failure;
use super::{emitln, write_file};
use clap::{ArgGroup, Args, ValueEnum};
use qrrt_harness::io::maps;
use qrrt_harness::io::svg::{self, Edges};
use qrrt_harness::planning::{
    self, Algo, L1Request, L1Shape, PlanRequest, Planner, QfpsRequest, QrrtRequest, QrrtRule,
    QuantumGoalRequest, TreeRequest,
};
use qrrt_kernel::planner::adaptive::AdaptiveConfig;
use qrrt_kernel::planner::qconnect::Interleave;
use qrrt_kernel::planner::qfps::PathCount;
use qrrt_kernel::planner::qgoal::GoalBiasDesign;
use qrrt_kernel::planner::quantum::qround::Search;
use qrrt_kernel::planner::{Budget, Metric};
use qrrt_kernel::Rng;
use std::path::PathBuf;
use std::process::ExitCode;

mod options;
mod voxel;

/// q-RRT iteration rules and strategies (SPEC 3; `l1` is section V-D's Eq. L1).
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RuleArg {
    /// Eq. pstar as printed, k = floor(pi/4 sqrt(1/p*)), no averaging (needs r, L; about 530
    /// calls at the paper's configuration against the paper's 308).
    Paper,
    /// The authors' code: k averaged with p* at L/sqrt(databases built) (needs r, L).
    Reference,
    /// Algorithm 2 line 10 as printed: the code's averaging with p* at L/sqrt(size(T)), the
    /// tree size (needs r, L).
    Line10,
    /// Theorem 2 (needs r, L, M).
    P2,
    /// The code's averaging with Eq. pstar refitted to LTI reachability by `qrrt report`
    /// (needs r, L; --coefficients FILE for your own fit).
    Fitted,
    /// The true m (simulator only).
    Exact,
    /// Quantum counting (--counting-bits).
    Counting,
    /// BBHT search (needs nothing).
    Bbht,
    /// Eq. L1 (needs r and an L1 distance).
    L1,
    /// Learns k from the final checks (needs nothing).
    Adaptive,
}

impl RuleArg {
    /// The harness rule, with the counting precision when it is the counting rule.
    pub fn rule(self, counting_bits: u32) -> QrrtRule {
        match self {
            RuleArg::Paper => QrrtRule::Paper,
            RuleArg::Reference => QrrtRule::Reference,
            RuleArg::Line10 => QrrtRule::PrintedLine10,
            RuleArg::P2 => QrrtRule::P2,
            RuleArg::Fitted => QrrtRule::Fitted(None),
            RuleArg::Exact => QrrtRule::Exact,
            RuleArg::Counting => QrrtRule::Counting { bits: counting_bits },
            RuleArg::Bbht => QrrtRule::Bbht,
            RuleArg::L1 => QrrtRule::L1,
            RuleArg::Adaptive => QrrtRule::Adaptive,
        }
    }

    /// Whether the rule needs no model of the map (adaptive, exact, counting, bbht): what
    /// the goal-directed planners and the D-dimensional ones take ([`QrrtRule::search`]).
    pub fn is_model_free(self) -> bool {
        self.rule(1).search(AdaptiveConfig::default()).is_some()
    }
}

/// The nearest-parent metric.
#[derive(Clone, Copy, ValueEnum)]
pub enum MetricArg {
    /// Euclidean (the paper's text).
    L2,
    /// Manhattan (the authors' code).
    L1,
}

impl From<MetricArg> for Metric {
    fn from(m: MetricArg) -> Self {
        match m {
            MetricArg::L2 => Metric::L2,
            MetricArg::L1 => Metric::L1,
        }
    }
}

/// `--l1-near`: what the L1 sphere does with a draw nearer than D (section V-D).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum L1NearArg {
    /// Push it out to D along its direction, then clamp into the map.
    Push,
    /// Draw again, and never clamp (the authors' code).
    Redraw,
}

/// `--bias-design`: where goal-biased q-RRT's goal bias acts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum DesignArg {
    /// With probability b per round, one classical step toward the goal instead of a database.
    Attempt,
    /// A share b of each database's entries aims at the goal (costs no call).
    Entries,
}

impl From<DesignArg> for GoalBiasDesign {
    fn from(d: DesignArg) -> Self {
        match d {
            DesignArg::Attempt => GoalBiasDesign::Attempt,
            DesignArg::Entries => GoalBiasDesign::Entries,
        }
    }
}

/// q-RRT-Connect's interleaving from `--bridge-percent` / `--bridge-every` (default: the
/// kernel's).
pub fn interleave(percent: Option<u16>, every: Option<u32>) -> Interleave {
    match (percent, every) {
        (_, Some(grows)) => Interleave::Every { grows },
        (Some(percent), None) => Interleave::Balanced { percent },
        (None, None) => Interleave::default(),
    }
}

/// The goal-directed quantum planners' `--rule`: adaptive (their default), exact, counting
/// (with `counting_bits`) or bbht; the rules that model the map are refused.
pub fn quantum_goal_search(rule: Option<RuleArg>, counting_bits: u32) -> Result<Search, Failure> {
    rule.unwrap_or(RuleArg::Adaptive)
        .rule(counting_bits)
        .search(AdaptiveConfig::default())
        .ok_or_else(|| GOAL_RULES.into())
}

/// What [`quantum_goal_search`] refuses with.
pub const GOAL_RULES: &str = "qrrt-goal, qrrt-connect and qrrt-star take --rule adaptive (the prior-free posterior), exact (the true m, a bound), counting or bbht";

#[derive(Args)]
#[command(group(ArgGroup::new("lattice").required(true).args(["map", "random"])))]
pub struct PlanArgs {
    /// A .map file.
    #[arg(long)]
    map: Option<PathBuf>,
    /// A random L x L lattice (generated with the run's seed, before planning; needs
    /// --concentration).
    #[arg(long)]
    random: Option<u32>,
    /// Concentration r: of the random lattice, or (with --map) the r the p* and l1 rules
    /// assume (default: the map's blocked share).
    #[arg(long, value_parser = probability)]
    concentration: Option<f32>,
    /// Random-lattice generator.
    #[arg(long, value_enum, requires = "random")]
    generator: Option<GeneratorArg>,
    /// Dimension of the --random lattice (SPEC 7): 2, 3 for an L x L x L voxel lattice, or 4
    /// for an L^4 one (start and goal then take 4 numbers).
    #[arg(long, requires = "random", value_parser = clap::value_parser!(u32).range(2..=4))]
    dim: Option<u32>,
    /// Planner.
    #[arg(long, value_enum, default_value_t = Algo::Qrrt)]
    algo: Algo,
    /// The tree planners: target tree size M (each tree's cap for the goal-directed ones)
    /// [default: 11].
    #[arg(long)]
    nodes: Option<usize>,
    /// The quantum planners: database qubits n (2^n entries) [default: 9].
    #[arg(long)]
    qubits: Option<u32>,
    /// qrrt: iteration rule (SPEC 3; `l1` is section V-D's Eq. L1) [default: `adaptive` on a
    /// --map, which needs no knowledge of the map; `reference`, the authors' rule, on a
    /// --random lattice, whose r and L it models].
    #[arg(long, value_enum)]
    rule: Option<RuleArg>,
    /// rrt, qrrt: nearest-parent metric [default: l2].
    #[arg(long, value_enum)]
    metric: Option<MetricArg>,
    /// Start point x,y (x,y,z on a .3dmap) [default: centre of a random cell of the largest
    /// component].
    #[arg(long, value_parser = super::args::coords)]
    start: Option<Coords>,
    /// Goal point x,y (x,y,z on a .3dmap; required by qfps and the goal-directed planners).
    #[arg(long, value_parser = super::args::coords)]
    goal: Option<Coords>,
    /// Goal radius in cells: a node within it tries the exact goal (one call) [default: 4].
    #[arg(long, requires = "goal", value_parser = positive)]
    goal_radius: Option<f32>,
    /// rrt, qrrt: candidates at this L1 distance from their parent (section V-D).
    #[arg(long, conflicts_with = "oracle_budget", value_parser = positive)]
    l1_distance: Option<f32>,
    /// rrt, qrrt: per-node oracle-call budget N_X; gives the L1 distance by Eq. L1inverse.
    #[arg(long, value_parser = positive)]
    oracle_budget: Option<f32>,
    /// rrt, qrrt: with an L1 distance, sample uniformly in the L1 ball instead of on its sphere.
    #[arg(long, conflicts_with = "l1_near")]
    l1_ball: bool,
    /// rrt, qrrt: on the L1 sphere, what happens to a draw nearer than D to its parent: push
    /// (moved out to D, then clamped into the map) or redraw (drawn again, never clamped: the
    /// authors' code).
    #[arg(long, value_enum)]
    l1_near: Option<L1NearArg>,
    /// qrrt --rule fitted: Eq. pstar coefficients from a JSON file {a, b, c, d, f} (what
    /// `qrrt report` writes to lti_coefficients.json) instead of the built-in fit.
    #[arg(long)]
    coefficients: Option<PathBuf>,
    /// qrrt, qfps: admit the measured entry without the final check (Theorem 1 experiments).
    #[arg(long)]
    no_final_check: bool,
    /// Seed of the run's generator.
    #[arg(long, default_value_t = 1, value_parser = super::args::seed, allow_hyphen_values = true)]
    seed: u64,
    /// Print SPEC 5's JSON object (otherwise a short summary).
    #[arg(long)]
    json: bool,
    /// Draw the lattice, tree, root, goal and path to this SVG file.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// qrrt, qfps, qrrt-goal, qrrt-connect, qrrt-star: database (round) budget [default: 100000].
    #[arg(long)]
    max_databases: Option<u64>,
    /// rrt and the other classical planners: sample budget; qrrt and pqrrt with `--l1-near redraw`:
    /// draws, redraws included, after which no database starts [default: 10000000].
    #[arg(long)]
    max_samples: Option<u64>,
    /// Oracle-call budget [default: 100000000].
    #[arg(long)]
    max_oracle_calls: Option<u64>,
    /// qfps: intermediate waypoints K per path [default: 3].
    #[arg(long)]
    waypoints: Option<usize>,
    /// qfps: largest waypoint perturbation per axis, in cells [default: 8].
    #[arg(long, value_parser = non_negative)]
    deviation: Option<f32>,
    /// qfps: count feasible paths exactly (simulator-only) instead of by quantum counting.
    #[arg(long)]
    exact_count: bool,
    /// Precision bits t of quantum counting (qfps, and qrrt's `counting` rule) [default: 7].
    #[arg(long)]
    counting_bits: Option<u32>,
    /// rrt, rrt-star, qrrt-goal, qrrt-star: probability that a candidate is the goal itself
    /// (SPEC 6) [default with --goal: 0.05, OMPL's; without a goal: 0].
    #[arg(long, value_parser = probability, allow_hyphen_values = true)]
    goal_bias: Option<f32>,
    /// rrt, rrt-connect, rrt-star and the quantum goal planners: longest step from the nearest
    /// node, in cells (SPEC 6) [default with --goal, and always for the others: 0.2 x the
    /// map's diagonal, OMPL's; rrt without a goal: none].
    #[arg(long, value_parser = positive, conflicts_with = "no_range", allow_hyphen_values = true)]
    range: Option<f32>,
    /// rrt, qrrt-goal, qrrt-connect: no range limit (the paper's RRT), also with a goal.
    #[arg(long)]
    no_range: bool,
    /// qrrt-goal, qrrt-star: where the goal bias acts [default: entries].
    #[arg(long, value_enum)]
    bias_design: Option<DesignArg>,
    /// qrrt-connect: run a bridge round whenever the bridge rounds have spent at most this
    /// percentage of the grow rounds' calls [default: 10].
    #[arg(long, conflicts_with = "bridge_every", value_parser = clap::value_parser!(u16).range(1..=10_000))]
    bridge_percent: Option<u16>,
    /// qrrt-connect: no direct classical connection attempts (start to goal first, then from
    /// every new node to the other tree's nearest; one call each).
    #[arg(long)]
    no_direct: bool,
    /// qrrt-connect on 3-D and 4-D maps: RRT-Connect's greedy connection from the other tree
    /// toward each new node (steps of at most the range, one call each) in place of its
    /// single direct attempt.
    #[arg(long, conflicts_with = "no_direct")]
    greedy_connect: bool,
    /// qrrt-star: amplified choose-parent (Durr-Hoyer minimum finding over the k nearest) and
    /// rewiring (repeated amplified searches) instead of RRT*'s one-by-one checks.
    #[arg(long)]
    amplified_insert: bool,
    /// qrrt-connect: a bridge round after every N grow rounds instead.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    bridge_every: Option<u32>,
    /// rrt, qrrt, rrt-connect, rrt-star: simplify the found path (OMPL's PathSimplifier; its
    /// checks are counted in oracle_calls and reported as simplify_oracle_calls).
    #[arg(long, overrides_with = "no_simplify")]
    simplify: bool,
    /// Do not simplify (the default of `qrrt plan`).
    #[arg(long, overrides_with = "simplify")]
    no_simplify: bool,
    /// With --simplify: oracle calls the simplification may spend, beyond --max-oracle-calls
    /// (both are counted in oracle_calls) [default: 10000].
    #[arg(long, requires = "simplify", value_parser = clap::value_parser!(u64).range(1..=1_000_000_000))]
    max_simplify_calls: Option<u64>,
    /// The goal-directed planners: wall-clock limit of the planning in seconds (the run then
    /// ends budget_exhausted, or complete when RRT* or q-RRT* has a path).
    #[arg(long, value_parser = super::args::seconds, allow_hyphen_values = true)]
    time_limit: Option<f32>,
    /// pqrrt, parallel-rrt, pqrrt-connect, parallel-rrt-connect: parallel workers P (Pq-RRT's
    /// measure each shared database; parallel RRT's draw one sample each per round)
    /// [default: 8, the authors' code].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=64))]
    workers: Option<u32>,
    /// Imperfect oracle (Proposition 1): probability an unreachable target is tagged reachable.
    #[arg(long, default_value_t = 0.0, value_parser = probability)]
    false_positive: f32,
    /// Imperfect oracle (Proposition 1): probability a reachable target is tagged unreachable.
    #[arg(long, default_value_t = 0.0, value_parser = probability)]
    false_negative: f32,
    #[command(flatten)]
    system: SystemArgs,
}

impl PlanArgs {
    /// The planners that plan from a start to a goal with SPEC 6's steering (all but rrt and
    /// the paper's two) need a goal and take no L1 sampling.
    fn goal_directed_inputs(&self) -> Result<(), Failure> {
        if self.goal.is_none() {
            return Err(format!("--algo {} needs --goal x,y", self.algo.name()).into());
        }
        if self.l1_distance.is_some() || self.oracle_budget.is_some() {
            return Err(format!("L1 sampling applies to rrt and qrrt only, not {}", self.algo.name()).into());
        }
        Ok(())
    }

    fn request(&self, concentration: Option<f32>) -> Result<PlanRequest, Failure> {
        let start = self.start.as_ref().map(|c| c.plane("--start")).transpose()?;
        let goal = self.goal.as_ref().map(|c| c.plane("--goal")).transpose()?;
        let bits = self.counting_bits.unwrap_or(7);
        let tree = || TreeRequest {
            nodes: self.nodes.unwrap_or(11),
            metric: self.metric.map(Metric::from).unwrap_or(Metric::L2),
            goal: goal.map(|g| (g, self.goal_radius.unwrap_or(super::args::DEFAULT_GOAL_RADIUS))),
            l1: match (self.l1_distance, self.oracle_budget) {
                (Some(d), _) => L1Request::Distance(d),
                (None, Some(nx)) => L1Request::OracleBudget(nx),
                (None, None) => L1Request::None,
            },
            l1_shape: match (self.l1_ball, self.l1_near) {
                (true, _) => L1Shape::Ball,
                (false, Some(L1NearArg::Redraw)) => L1Shape::Redraw,
                (false, _) => L1Shape::Push,
            },
            goal_bias: self.goal_bias,
            range: if self.no_range { Some(f32::INFINITY) } else { self.range },
        };
        let workers = self.workers.map_or(planning::DEFAULT_WORKERS, |w| w as usize);
        let planner = match self.algo {
            Algo::Rrt => Planner::Rrt(tree()),
            Algo::ParallelRrt => Planner::ParallelRrt { tree: tree(), workers },
            Algo::RrtConnect | Algo::RrtStar | Algo::ParallelRrtConnect => {
                self.goal_directed_inputs()?;
                match self.algo {
                    Algo::RrtConnect => Planner::RrtConnect(tree()),
                    Algo::ParallelRrtConnect => Planner::ParallelRrtConnect { tree: tree(), workers },
                    _ => Planner::RrtStar(tree()),
                }
            }
            Algo::Qrrt | Algo::Pqrrt => {
                let rule = self.rule.unwrap_or(if self.map.is_some() {
                    RuleArg::Adaptive
                } else {
                    RuleArg::Reference
                });
                if rule == RuleArg::L1 && self.l1_distance.is_none() && self.oracle_budget.is_none() {
                    return Err("--rule l1 needs --l1-distance D or --oracle-budget NX".into());
                }
                let mut rules = [rule.rule(bits)];
                super::args::with_coefficients(&mut rules, self.coefficients.as_deref())?;
                let qrrt = QrrtRequest {
                    tree: tree(),
                    qubits: self.qubits.unwrap_or(9),
                    rule: rules[0],
                    final_check: !self.no_final_check,
                    ..QrrtRequest::default()
                };
                if self.algo == Algo::Pqrrt {
                    Planner::Pqrrt { qrrt, workers }
                } else {
                    Planner::Qrrt(qrrt)
                }
            }
            Algo::QrrtGoal | Algo::QrrtConnect | Algo::QrrtStar | Algo::PqrrtConnect => {
                self.goal_directed_inputs()?;
                let q = QuantumGoalRequest {
                    qubits: self.qubits.unwrap_or(9),
                    search: quantum_goal_search(self.rule, bits)?,
                    design: self.bias_design.map(GoalBiasDesign::from).unwrap_or_default(),
                    interleave: interleave(self.bridge_percent, self.bridge_every),
                    direct: !self.no_direct,
                    amplified: self.amplified_insert,
                    ..QuantumGoalRequest::new(tree())
                };
                match self.algo {
                    Algo::PqrrtConnect => Planner::PqrrtConnect { quantum: q, workers },
                    algo => q.planner(algo).ok_or("not a quantum goal planner")?,
                }
            }
            Algo::Qfps => {
                let goal = goal.ok_or("--algo qfps needs --goal x,y")?;
                let base = QfpsRequest::to(goal);
                Planner::Qfps(QfpsRequest {
                    goal: (goal, self.goal_radius.unwrap_or(super::args::DEFAULT_GOAL_RADIUS)),
                    qubits: self.qubits.unwrap_or(base.qubits),
                    waypoints: self.waypoints.unwrap_or(base.waypoints),
                    deviation: self.deviation.unwrap_or(base.deviation),
                    count: if self.exact_count { PathCount::Exact } else { PathCount::Counting { bits } },
                    final_check: !self.no_final_check,
                })
            }
        };
        let d = Budget::default();
        Ok(PlanRequest {
            planner,
            start,
            concentration,
            budget: Budget {
                databases: self.max_databases.unwrap_or(d.databases),
                samples: self.max_samples.unwrap_or(d.samples),
                oracle_calls: self.max_oracle_calls.unwrap_or(d.oracle_calls),
            },
            seed: self.seed,
            system: self.system.system(),
            false_positive: self.false_positive,
            false_negative: self.false_negative,
            simplify: self.simplify,
            simplify_budget: self.max_simplify_calls.unwrap_or(planning::DEFAULT_SIMPLIFY_BUDGET),
            time_limit: self.time_limit.map(std::time::Duration::from_secs_f32),
            stop: None,
        })
    }
}

/// A map given by the caller instead of `--map` or `--random` (the Python package's maps,
/// loaded or built in memory); `--map` then only names it in messages.
#[derive(Clone, Copy)]
pub enum GivenMap<'a> {
    /// A plane lattice.
    Plane(&'a qrrt_harness::io::maps::HostLattice),
    /// A 3-D voxel map.
    Voxel(&'a qrrt_harness::io::voxels::HostVoxels<3>),
}

/// What one `qrrt plan` run produced: the JSON object `--json` prints, the summary line it
/// prints otherwise, and whether the plan is complete (exit 0, else 3).
pub struct Outcome {
    /// SPEC 5's JSON object (one line).
    pub json: String,
    /// The one-line summary.
    pub summary: String,
    /// Whether the plan is complete.
    pub complete: bool,
    /// A failure found after the plan ran (its output is still printed first).
    pub after: Option<String>,
}

/// Parse the words after `qrrt plan` (no program or subcommand name) as the CLI does.
pub fn parse(words: &[String]) -> Result<PlanArgs, clap::Error> {
    use clap::{FromArgMatches, Parser};
    #[derive(Parser)]
    #[command(name = "qrrt plan", no_binary_name = true)]
    struct Words {
        #[command(flatten)]
        plan: PlanArgs,
    }
    let m = <Words as clap::CommandFactory>::command().try_get_matches_from(words)?;
    Ok(Words::from_arg_matches(&m)?.plan)
}

/// The names of `qrrt plan`'s options (without `--`), with whether each takes a value.
pub fn option_names() -> Vec<(String, bool)> {
    let cmd = PlanArgs::augment_args(clap::Command::new("plan"));
    cmd.get_arguments()
        .filter_map(|a| a.get_long().map(|l| (l.to_string(), a.get_action().takes_values())))
        .filter(|(l, _)| l != "help")
        .collect()
}

pub fn run(args: PlanArgs) -> Result<ExitCode, Failure> {
    let out = outcome(&args, None, None)?;
    emitln(if args.json { &out.json } else { &out.summary })?;
    if let Some(e) = out.after {
        return Err(e.into());
    }
    Ok(if out.complete { ExitCode::SUCCESS } else { ExitCode::from(3) })
}

/// Run one plan as `qrrt plan` does, on `given` when there is one (else on `--map` or
/// `--random`), ending early when `stop` is raised; writes `--svg` when asked.
pub fn outcome(
    args: &PlanArgs,
    given: Option<GivenMap<'_>>,
    stop: Option<planning::StopFlag>,
) -> Result<Outcome, Failure> {
    args.refuse_foreign_options()?;
    let three_d = args.map.as_deref().is_some_and(super::map::is_3dmap) || matches!(args.dim, Some(3 | 4));
    match given {
        Some(GivenMap::Voxel(grid)) => return voxel::outcome(args, Some(grid), stop),
        None if three_d => return voxel::outcome(args, None, stop),
        _ => {}
    }
    if args.greedy_connect {
        return Err("--greedy-connect: a space option (3-D and 4-D maps, the chain); the plane's q-RRT-Connect makes single direct attempts".into());
    }
    if let Some(path) = &args.svg {
        super::out_file(path)?;
    }
    let mut rng = Rng::seed_from_u64(args.seed);
    let loaded;
    let (lattice, concentration) = match (given, &args.map, args.random) {
        (Some(GivenMap::Plane(l)), _, _) => (l, args.concentration),
        (_, Some(path), _) => {
            loaded = maps::load(path)?;
            (&loaded, args.concentration)
        }
        (_, None, Some(size)) => {
            let r = args.concentration.ok_or("--random needs --concentration r")?;
            if size == 0 || size > maps::HOST_MAX_SIDE {
                return Err(
                    format!("--random {size}: the side must be in [1, {}]", maps::HOST_MAX_SIDE).into()
                );
            }
            let generator = args.generator.unwrap_or(GeneratorArg::Exact).into();
            loaded = planning::random_lattice(size, r, generator, &mut rng)?;
            (&loaded, Some(r))
        }
        (_, None, None) => return Err("give --map FILE or --random L".into()),
    };
    if args.start.is_none() && lattice.blocked_count() == lattice.cells() {
        let what = args.map.as_ref().map_or_else(|| "--random".to_string(), |p| p.display().to_string());
        return Err(format!("{what}: every cell is blocked: there is no free cell to start from").into());
    }
    let req = PlanRequest { stop, ..args.request(concentration)? };
    let models_the_map = matches!(
        args.rule,
        Some(
            RuleArg::Paper
                | RuleArg::Reference
                | RuleArg::Line10
                | RuleArg::P2
                | RuleArg::Fitted
                | RuleArg::L1
        )
    );
    let report = planning::run(lattice, &req, &mut rng)?;
    // Warnings are printed when the run ends well: a failure stays one line.
    if args.map.is_some() && models_the_map && matches!(args.algo, Algo::Qrrt | Algo::Pqrrt) {
        let r = concentration.unwrap_or(lattice.blocked_count() as f32 / lattice.cells() as f32);
        let l = ((lattice.width() as f64) * (lattice.height() as f64)).sqrt();
        super::warn(format!(
            "this --rule assumes a random lattice of concentration r = {r} and length L = {l:.0} \
             (Eq. pstar or Eq. L1); a real map is not one, and its reachable share can be far from the model's: \
             --rule adaptive needs no such assumption"
        ));
    }
    if report.infeasible_edges > 0 {
        super::warn(format!(
            "{} of {} tree edges fail the exact oracle (the imperfect oracle admitted them{})",
            report.infeasible_edges,
            report.nodes.len().saturating_sub(1),
            if args.no_final_check { " without a final check" } else { "" }
        ));
    }
    if let Some(path) = &args.svg {
        let edges = Edges::Lti(qrrt_harness::agreement::closed_loop_f64(&req.system));
        write_file(path, svg::render(lattice, &report, edges).as_bytes())?;
    }
    let json = serde_json::to_string(&report)?;
    let summary = format!(
            "{} on {}x{}: {} nodes{}, {} oracle calls ({} mask evaluations), {} databases, {} failed final checks, status {}{}{}{}{}",
            report.algorithm.name(),
            report.map.width,
            report.map.height,
            report.nodes.len(),
            // A bidirectional planner's goal tree.
            report.goal_nodes.as_ref().map(|g| format!(" (+ {} in the goal tree)", g.len())).unwrap_or_default(),
            report.oracle_calls,
            report.oracle_evaluations,
            report.databases,
            report.failed_final_checks,
            report.status.as_str(),
            if report.status == qrrt_kernel::planner::Status::GoalUnreachable {
                " (the goal lies outside the start's 4-connected component: no planner can reach it)"
            } else {
                ""
            },
            report.path.as_ref().map(|p| format!(", path of {} nodes", p.len())).unwrap_or_default(),
            report
                .parallel_depth
                .map(|d| format!(", parallel depth {d} with {} workers", report.workers.unwrap_or(1)))
                .unwrap_or_default(),
        report.reachable_share.map(|p| format!(", reachable share {p:.4}")).unwrap_or_default()
    );
    Ok(Outcome { json, summary, complete: report.is_complete(), after: None })
}
