//! Which `qrrt plan` options apply to which planner: an option given to a planner that does
//! not use it is refused, not ignored.

use super::{Algo, PlanArgs, RuleArg};
use crate::cli::Failure;

impl PlanArgs {
    /// Refuse every option given that `self.algo` does not use.
    pub(super) fn refuse_foreign_options(&self) -> Result<(), Failure> {
        let algo = self.algo;
        const TREES: &[Algo] = &[
            Algo::Rrt,
            Algo::Qrrt,
            Algo::Pqrrt,
            Algo::ParallelRrt,
            Algo::RrtConnect,
            Algo::ParallelRrtConnect,
            Algo::RrtStar,
            Algo::QrrtGoal,
            Algo::QrrtConnect,
            Algo::PqrrtConnect,
            Algo::QrrtStar,
        ];
        const GOAL_DIRECTED: &[Algo] = &[
            Algo::Rrt,
            Algo::ParallelRrt,
            Algo::RrtConnect,
            Algo::ParallelRrtConnect,
            Algo::RrtStar,
            Algo::QrrtGoal,
            Algo::QrrtConnect,
            Algo::PqrrtConnect,
            Algo::QrrtStar,
        ];
        const QUANTUM: &[Algo] = &[
            Algo::Qrrt,
            Algo::Pqrrt,
            Algo::Qfps,
            Algo::QrrtGoal,
            Algo::QrrtConnect,
            Algo::PqrrtConnect,
            Algo::QrrtStar,
        ];
        const CONNECT_Q: &[Algo] = &[Algo::QrrtConnect, Algo::PqrrtConnect];
        const PAPER_TREES: &[Algo] = &[Algo::Rrt, Algo::Qrrt, Algo::Pqrrt, Algo::ParallelRrt];
        let given: [(&str, bool, &[Algo]); 27] = [
            ("--nodes", self.nodes.is_some(), TREES),
            ("--qubits", self.qubits.is_some(), QUANTUM),
            (
                "--rule",
                self.rule.is_some(),
                &[
                    Algo::Qrrt,
                    Algo::Pqrrt,
                    Algo::QrrtGoal,
                    Algo::QrrtConnect,
                    Algo::PqrrtConnect,
                    Algo::QrrtStar,
                ],
            ),
            (
                "--metric",
                self.metric.is_some(),
                &[
                    Algo::Rrt,
                    Algo::Qrrt,
                    Algo::Pqrrt,
                    Algo::ParallelRrt,
                    Algo::RrtConnect,
                    Algo::ParallelRrtConnect,
                    Algo::QrrtGoal,
                    Algo::QrrtConnect,
                    Algo::PqrrtConnect,
                ],
            ),
            (
                "--goal-bias",
                self.goal_bias.is_some(),
                &[Algo::Rrt, Algo::ParallelRrt, Algo::RrtStar, Algo::QrrtGoal, Algo::QrrtStar],
            ),
            ("--range", self.range.is_some(), GOAL_DIRECTED),
            (
                "--no-range",
                self.no_range,
                &[Algo::Rrt, Algo::ParallelRrt, Algo::QrrtGoal, Algo::QrrtConnect, Algo::PqrrtConnect],
            ),
            (
                "--workers",
                self.workers.is_some(),
                &[Algo::Pqrrt, Algo::ParallelRrt, Algo::PqrrtConnect, Algo::ParallelRrtConnect],
            ),
            ("--bias-design", self.bias_design.is_some(), &[Algo::QrrtGoal, Algo::QrrtStar]),
            ("--bridge-percent", self.bridge_percent.is_some(), CONNECT_Q),
            ("--bridge-every", self.bridge_every.is_some(), CONNECT_Q),
            ("--no-direct", self.no_direct, CONNECT_Q),
            ("--amplified-insert", self.amplified_insert, &[Algo::QrrtStar]),
            ("--simplify", self.simplify, TREES),
            ("--time-limit", self.time_limit.is_some(), GOAL_DIRECTED),
            ("--l1-distance", self.l1_distance.is_some(), PAPER_TREES),
            ("--oracle-budget", self.oracle_budget.is_some(), PAPER_TREES),
            ("--l1-ball", self.l1_ball, PAPER_TREES),
            ("--l1-near", self.l1_near.is_some(), PAPER_TREES),
            ("--no-final-check", self.no_final_check, &[Algo::Qrrt, Algo::Pqrrt, Algo::Qfps]),
            ("--max-databases", self.max_databases.is_some(), QUANTUM),
            (
                "--max-samples",
                self.max_samples.is_some(),
                &[Algo::Rrt, Algo::ParallelRrt, Algo::RrtConnect, Algo::ParallelRrtConnect, Algo::RrtStar],
            ),
            ("--waypoints", self.waypoints.is_some(), &[Algo::Qfps]),
            ("--deviation", self.deviation.is_some(), &[Algo::Qfps]),
            ("--exact-count", self.exact_count, &[Algo::Qfps]),
            ("--counting-bits", self.counting_bits.is_some(), QUANTUM),
            ("--a/--b/--k", self.system.given(), TREES),
        ];
        for (flag, is_given, applies) in given {
            if is_given && !applies.contains(&algo) {
                let names: Vec<&str> = applies.iter().map(|a| a.name()).collect();
                return Err(format!(
                    "{flag} applies to --algo {} only, not {}",
                    names.join(" or "),
                    algo.name()
                )
                .into());
            }
        }
        for (flag, is_given) in [("--l1-ball", self.l1_ball), ("--l1-near", self.l1_near.is_some())] {
            if is_given && self.l1_distance.is_none() && self.oracle_budget.is_none() {
                return Err(format!(
                    "{flag} without an L1 distance has no effect: give --l1-distance D or --oracle-budget NX"
                )
                .into());
            }
        }
        let counting =
            matches!(self.rule, Some(RuleArg::Counting)) || (algo == Algo::Qfps && !self.exact_count);
        if self.counting_bits.is_some() && !counting {
            return Err("--counting-bits applies to quantum counting only: a quantum planner with --rule counting, or qfps without --exact-count".into());
        }
        Ok(())
    }
}
