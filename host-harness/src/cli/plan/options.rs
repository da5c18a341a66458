//! Which `qrrt plan` options apply to which planner: an option given to a planner that does
//! not use it is refused, not ignored.

use super::{Algo, PlanArgs, RuleArg};
use crate::cli::Failure;
use qrrt_harness::planning::registry;

impl PlanArgs {
    /// Refuse every option given that `self.algo` does not use.
    pub(super) fn refuse_foreign_options(&self) -> Result<(), Failure> {
        let algo = self.algo;
        let given: [(&str, bool); 28] = [
            ("--nodes", self.nodes.is_some()),
            ("--qubits", self.qubits.is_some()),
            ("--rule", self.rule.is_some()),
            ("--metric", self.metric.is_some()),
            ("--goal-bias", self.goal_bias.is_some()),
            ("--range", self.range.is_some()),
            ("--no-range", self.no_range),
            ("--workers", self.workers.is_some()),
            ("--bias-design", self.bias_design.is_some()),
            ("--bridge-percent", self.bridge_percent.is_some()),
            ("--bridge-every", self.bridge_every.is_some()),
            ("--no-direct", self.no_direct),
            ("--greedy-connect", self.greedy_connect),
            ("--amplified-insert", self.amplified_insert),
            ("--simplify", self.simplify),
            ("--time-limit", self.time_limit.is_some()),
            ("--l1-distance", self.l1_distance.is_some()),
            ("--oracle-budget", self.oracle_budget.is_some()),
            ("--l1-ball", self.l1_ball),
            ("--l1-near", self.l1_near.is_some()),
            ("--no-final-check", self.no_final_check),
            ("--max-databases", self.max_databases.is_some()),
            ("--max-samples", self.max_samples.is_some()),
            ("--waypoints", self.waypoints.is_some()),
            ("--deviation", self.deviation.is_some()),
            ("--exact-count", self.exact_count),
            ("--counting-bits", self.counting_bits.is_some()),
            ("--a/--b/--k", self.system.given()),
        ];
        for (flag, is_given) in given {
            if is_given && !registry::entry(algo).options.contains(&flag) {
                let names: Vec<&str> = registry::taking(flag).map(|p| p.name).collect();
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
