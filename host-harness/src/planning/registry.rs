//! The one table of planners. Every list of planners the program prints or checks comes from
//! it: `--algo`'s values and help in every subcommand (each lists the planners it runs), the
//! refusals that name the planners an option or a space takes, and the Python package's lists
//! and OMPL planner classes. Adding a planner means its kernel file, one entry here and its
//! tests.

use super::Algo;

/// Where a planner runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Surface {
    /// A 2-D lattice (`.map`, `--random`): `qrrt plan`, `qrrt scen` on `.scen` files,
    /// `qrrt.plan`.
    Plane,
    /// Any [`qrrt_kernel::space::Space`]: 3-D and 4-D voxel maps (`qrrt plan`, `qrrt scen`
    /// on `.3dscen` files), the kinematic chain (`qrrt chain`) and the Python callback space
    /// (`qrrt.plan_space`, `qrrt.ompl`), all through `planning::spaces::plan_on`.
    Space,
}

/// One planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Planner {
    /// The planner.
    pub algo: Algo,
    /// Its name (SPEC 5's `algorithm`).
    pub name: &'static str,
    /// One line on what it is.
    pub about: &'static str,
    /// Whether it needs a goal (the others also grow a tree to `--nodes` without one).
    pub needs_goal: bool,
    /// Whether it amplifies (its calls follow SPEC 6's quantum prices).
    pub quantum: bool,
    /// Whether it runs `--workers` parallel workers.
    pub workers: bool,
    /// Where it runs.
    pub surfaces: &'static [Surface],
    /// The `qrrt plan` options it takes beyond the map, start, goal, seed, budgets and output
    /// (an option given to a planner that does not take it is refused).
    pub options: &'static [&'static str],
}

const BOTH: &[Surface] = &[Surface::Plane, Surface::Space];
const PLANE: &[Surface] = &[Surface::Plane];

/// Every planner, in `--algo`'s order.
pub const PLANNERS: [Planner; 12] = [
    Planner {
        algo: Algo::Qrrt,
        name: "qrrt",
        about: "q-RRT (Algorithm 2)",
        needs_goal: false,
        quantum: true,
        workers: false,
        surfaces: BOTH,
        options: &[
            "--nodes",
            "--qubits",
            "--rule",
            "--metric",
            "--simplify",
            "--no-final-check",
            "--l1-distance",
            "--oracle-budget",
            "--l1-ball",
            "--l1-near",
            "--max-databases",
            "--max-samples",
            "--counting-bits",
            "--a/--b/--k",
        ],
    },
    Planner {
        algo: Algo::Rrt,
        name: "rrt",
        about: "Classical RRT (with a goal: OMPL's goal bias and range, SPEC 6)",
        needs_goal: false,
        quantum: false,
        workers: false,
        surfaces: BOTH,
        options: &[
            "--nodes",
            "--metric",
            "--goal-bias",
            "--range",
            "--no-range",
            "--simplify",
            "--time-limit",
            "--l1-distance",
            "--oracle-budget",
            "--l1-ball",
            "--l1-near",
            "--max-samples",
            "--a/--b/--k",
        ],
    },
    Planner {
        algo: Algo::Qfps,
        name: "qfps",
        about: "q-FPS (Algorithm 1)",
        needs_goal: true,
        quantum: true,
        workers: false,
        surfaces: BOTH,
        options: &[
            "--qubits",
            "--no-final-check",
            "--max-databases",
            "--waypoints",
            "--deviation",
            "--exact-count",
            "--counting-bits",
        ],
    },
    Planner {
        algo: Algo::RrtConnect,
        name: "rrt-connect",
        about: "RRT-Connect as OMPL's RRTConnect runs it (SPEC 6)",
        needs_goal: true,
        quantum: false,
        workers: false,
        surfaces: BOTH,
        options: &[
            "--nodes",
            "--metric",
            "--range",
            "--simplify",
            "--time-limit",
            "--max-samples",
            "--a/--b/--k",
        ],
    },
    Planner {
        algo: Algo::RrtStar,
        name: "rrt-star",
        about: "RRT* as OMPL's RRTstar runs it (SPEC 6)",
        needs_goal: true,
        quantum: false,
        workers: false,
        surfaces: BOTH,
        options: &[
            "--nodes",
            "--goal-bias",
            "--range",
            "--simplify",
            "--time-limit",
            "--max-samples",
            "--a/--b/--k",
        ],
    },
    Planner {
        algo: Algo::QrrtGoal,
        name: "qrrt-goal",
        about: "Goal-biased q-RRT: q-RRT's rounds with OMPL's range and a goal bias",
        needs_goal: true,
        quantum: true,
        workers: false,
        surfaces: BOTH,
        options: &[
            "--nodes",
            "--qubits",
            "--rule",
            "--metric",
            "--goal-bias",
            "--range",
            "--no-range",
            "--bias-design",
            "--simplify",
            "--time-limit",
            "--max-databases",
            "--counting-bits",
            "--a/--b/--k",
        ],
    },
    Planner {
        algo: Algo::QrrtConnect,
        name: "qrrt-connect",
        about: "q-RRT-Connect: two trees grown by q-RRT rounds, joined by amplified bridge rounds",
        needs_goal: true,
        quantum: true,
        workers: false,
        surfaces: BOTH,
        options: &[
            "--nodes",
            "--qubits",
            "--rule",
            "--metric",
            "--range",
            "--no-range",
            "--bridge-percent",
            "--bridge-every",
            "--no-direct",
            "--greedy-connect",
            "--simplify",
            "--time-limit",
            "--max-databases",
            "--counting-bits",
            "--a/--b/--k",
        ],
    },
    Planner {
        algo: Algo::QrrtStar,
        name: "qrrt-star",
        about: "q-RRT*: goal-biased q-RRT's amplified extension, then RRT*'s choose-parent and rewiring",
        needs_goal: true,
        quantum: true,
        workers: false,
        surfaces: BOTH,
        options: &[
            "--nodes",
            "--qubits",
            "--rule",
            "--goal-bias",
            "--range",
            "--bias-design",
            "--amplified-insert",
            "--simplify",
            "--time-limit",
            "--max-databases",
            "--counting-bits",
            "--a/--b/--k",
        ],
    },
    Planner {
        algo: Algo::Pqrrt,
        name: "pqrrt",
        about: "Pq-RRT: `--workers` quantum workers measure each shared q-RRT database",
        needs_goal: false,
        quantum: true,
        workers: true,
        surfaces: PLANE,
        options: &[
            "--nodes",
            "--qubits",
            "--rule",
            "--metric",
            "--workers",
            "--simplify",
            "--no-final-check",
            "--l1-distance",
            "--oracle-budget",
            "--l1-ball",
            "--l1-near",
            "--max-databases",
            "--max-samples",
            "--counting-bits",
            "--a/--b/--k",
        ],
    },
    Planner {
        algo: Algo::ParallelRrt,
        name: "parallel-rrt",
        about: "Parallel RRT: `--workers` samples per round against one snapshot of the tree",
        needs_goal: false,
        quantum: false,
        workers: true,
        surfaces: PLANE,
        options: &[
            "--nodes",
            "--metric",
            "--goal-bias",
            "--range",
            "--no-range",
            "--workers",
            "--simplify",
            "--time-limit",
            "--l1-distance",
            "--oracle-budget",
            "--l1-ball",
            "--l1-near",
            "--max-samples",
            "--a/--b/--k",
        ],
    },
    Planner {
        algo: Algo::PqrrtConnect,
        name: "pqrrt-connect",
        about: "Pq-RRT-Connect: q-RRT-Connect whose grow and bridge databases `--workers` workers share",
        needs_goal: true,
        quantum: true,
        workers: true,
        surfaces: PLANE,
        options: &[
            "--nodes",
            "--qubits",
            "--rule",
            "--metric",
            "--range",
            "--no-range",
            "--workers",
            "--bridge-percent",
            "--bridge-every",
            "--no-direct",
            "--simplify",
            "--time-limit",
            "--max-databases",
            "--counting-bits",
            "--a/--b/--k",
        ],
    },
    Planner {
        algo: Algo::ParallelRrtConnect,
        name: "parallel-rrt-connect",
        about: "Parallel RRT-Connect: `--workers` extensions per round, each new node connecting",
        needs_goal: true,
        quantum: false,
        workers: true,
        surfaces: PLANE,
        options: &[
            "--nodes",
            "--metric",
            "--range",
            "--workers",
            "--simplify",
            "--time-limit",
            "--max-samples",
            "--a/--b/--k",
        ],
    },
];

/// The entry of `algo`.
pub fn entry(algo: Algo) -> &'static Planner {
    // Every Algo has an entry (the test below checks the table against the enum).
    PLANNERS.iter().find(|p| p.algo == algo).unwrap_or(&PLANNERS[0])
}

/// The planner named `name`.
pub fn by_name(name: &str) -> Option<&'static Planner> {
    PLANNERS.iter().find(|p| p.name == name)
}

/// The planners that run on `surface`, in the table's order; `with_tree`: also those that
/// grow a tree without a goal (else only those that plan to a goal, every planner being
/// able to).
pub fn on(surface: Surface) -> impl Iterator<Item = &'static Planner> {
    PLANNERS.iter().filter(move |p| p.surfaces.contains(&surface))
}

/// The planners that take the `qrrt plan` option `flag`.
pub fn taking(flag: &str) -> impl Iterator<Item = &'static Planner> + '_ {
    PLANNERS.iter().filter(move |p| p.options.contains(&flag))
}

/// Names joined for a sentence: "a, b and c".
pub fn sentence<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    let names: Vec<&str> = names.into_iter().collect();
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => names.concat(),
    }
}

/// [`sentence`] of owned strings.
pub fn sentence_owned(names: impl IntoIterator<Item = String>) -> String {
    let names: Vec<String> = names.into_iter().collect();
    sentence(names.iter().map(String::as_str))
}

/// The planners on `surface` that plan to a goal (every planner but those that only grow a
/// tree there: q-RRT over a space).
pub fn goal_planners(surface: Surface) -> impl Iterator<Item = &'static Planner> {
    on(surface).filter(move |p| p.needs_goal || p.algo == Algo::Rrt || surface == Surface::Plane)
}

/// The planners on `surface` that plan to a goal, as a sentence.
pub fn goal_names(surface: Surface) -> String {
    sentence(goal_planners(surface).map(|p| p.name))
}

/// The names of the planners on `surface`, as a sentence.
pub fn names(surface: Surface) -> String {
    sentence(on(surface).map(|p| p.name))
}

/// A clap value parser for `--algo` that takes (and lists in `--help`) only the goal
/// planners on `surface`.
pub fn goal_parser(surface: Surface) -> impl clap::builder::TypedValueParser<Value = Algo> {
    use clap::builder::TypedValueParser;
    let values: Vec<clap::builder::PossibleValue> =
        goal_planners(surface).map(|p| clap::builder::PossibleValue::new(p.name).help(p.about)).collect();
    clap::builder::PossibleValuesParser::new(values)
        .map(|name: String| by_name(&name).map_or(Algo::Rrt, |p| p.algo))
}

impl clap::ValueEnum for Algo {
    fn value_variants<'a>() -> &'a [Self] {
        &[
            Algo::Qrrt,
            Algo::Rrt,
            Algo::Qfps,
            Algo::RrtConnect,
            Algo::RrtStar,
            Algo::QrrtGoal,
            Algo::QrrtConnect,
            Algo::QrrtStar,
            Algo::Pqrrt,
            Algo::ParallelRrt,
            Algo::PqrrtConnect,
            Algo::ParallelRrtConnect,
        ]
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let p = entry(*self);
        Some(clap::builder::PossibleValue::new(p.name).help(p.about))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::ValueEnum;

    #[test]
    fn every_algo_has_one_entry_in_the_enums_order() {
        let algos: Vec<Algo> = PLANNERS.iter().map(|p| p.algo).collect();
        assert_eq!(algos, Algo::value_variants());
        for p in &PLANNERS {
            assert_eq!(entry(p.algo).name, p.name);
            assert_eq!(by_name(p.name).map(|q| q.algo), Some(p.algo));
            assert_eq!(p.workers, p.options.contains(&"--workers"), "{}", p.name);
        }
    }

    #[test]
    fn the_sentence_joins_with_and() {
        assert_eq!(sentence(["a"]), "a");
        assert_eq!(sentence(["a", "b", "c"]), "a, b and c");
    }
}
