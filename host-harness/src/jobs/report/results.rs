//! Fig. pstarest (section V-A), Figs. resultOracle and resultTime (V-B) and Figs.
//! databasesizeoracle and databasesizetime (V-C): the experiment in the paper's settings,
//! with enough cases for a 2 % SE, plus the `fitted` rule beside the authors' `reference`.

use super::ReportError;
use super::{Check, Entry, ReportConfig};
use crate::jobs::experiment::{self, ExperimentConfig, SummaryRow};
use crate::planning::QrrtRule;
use crate::stats::mean_se;
use qrrt_kernel::theory::{self, PStarCoefficients};

/// Fig. pstarest's cases.
pub fn pstar_cases(cfg: &ReportConfig) -> usize {
    cfg.scale.pick(1000, 60)
}

/// Progress units of Fig. pstarest: cases.
pub fn pstar_units(cfg: &ReportConfig) -> u64 {
    pstar_cases(cfg) as u64
}

/// Fig. pstarest: L = 32, r = 0.6, M = 5, 2^11 entries.
pub fn pstar(
    cfg: &ReportConfig,
    out: &std::path::Path,
    tick: &(dyn Fn() + Sync),
) -> Result<Entry, ReportError> {
    let (size, r, nodes, qubits) = (32u32, 0.6f32, 5u32, 11u32);
    let cases = pstar_cases(cfg);
    let shares = experiment::pstar_shares(size, r, nodes as usize, qubits, cases, cfg.seed, tick)?;
    let l = size as f32;
    let p1 = f64::from(theory::p_star(r, l, PStarCoefficients::PAPER)?);
    let p2 = f64::from(theory::p2_star(r, l, nodes, PStarCoefficients::PAPER)?);
    experiment::plot_pstar(
        &shares,
        p1,
        p2,
        &out.join("pstarest.svg"),
        &format!("Reachable share of a 2^{qubits} database, L = {size}, r = {r}, M = {nodes}, {cases} cases"),
    )?;
    let (mean, se) = mean_se(&shares);
    let above = shares.iter().filter(|&&s| s > p2).count();
    let above_p1 = shares.iter().filter(|&&s| s > p1).count();
    Ok(Entry {
        figure: "fig:pstarest".into(),
        title: "p* and p2* against the reachable share of fresh databases".into(),
        files: vec!["pstarest.svg".into()],
        settings: format!(
            "L = {size}, r = {r}, a q-RRT tree of M = {nodes} nodes (rule reference), then one fresh 2^{qubits} database of \
             uniform candidates with their nearest nodes; share the LTI oracle reaches; {cases} random cases (the paper: 250)."
        ),
        paper: "p* is a slightly high estimate of the mean share; p2* bounds the shares from above (histogram of 250 cases).".into(),
        ours: format!(
            "mean share {mean:.4} +- {se:.4} (95 % CI {:.4} to {:.4}); p* = {p1:.4}, p2* = {p2:.4}; {above_p1} of {cases} cases \
             above p*, {above} above p2*.",
            mean - 1.96 * se,
            mean + 1.96 * se
        ),
        difference: {
            let l_star = 3.0 * f64::from(size) / f64::from(nodes).sqrt();
            let alt = f64::from(
                theory::p_star(r, l / (nodes as f32).sqrt(), PStarCoefficients::PAPER)?,
            );
            let above_alt = shares.iter().filter(|&&s| s > alt).count();
            let first = if mean < p1 { "p* lies above the mean share, as the paper says." } else { "p* lies below the mean share, unlike the paper." };
            if above == 0 {
                format!("{first} No case exceeds p2*, as the paper says.")
            } else {
                format!(
                    "{first} Theorem 2 as printed takes L* = 3 L / sqrt(M) = {l_star:.1}, longer than L = {size} whenever M < 9, \
                     so p2* < p* and p2* bounds nothing here: {above} of {cases} cases exceed it. With L* = L / sqrt(M) (the \
                     proof's CVT length, without the factor 3) p2* would be {alt:.4}, exceeded by {above_alt} cases."
                )
            }
        },
        checks: vec![Check::refutes(
            "cases whose reachable share exceeds p2* (Theorem 2: p2* bounds the shares)",
            0.0,
            above as f64,
            0.0,
            "a bound admits no case above it",
        )],
    })
}

/// Cases per concentration of the experiment.
pub fn cases(cfg: &ReportConfig) -> usize {
    cfg.scale.pick(2000, 60)
}

/// Progress units of the experiment: cases.
pub fn units(cfg: &ReportConfig) -> u64 {
    (cases(cfg) * 6) as u64
}

/// The paper's cases per concentration under the report's reading of "50 planning problems,
/// in 50 random environments": 50.
const PAPER_PER_R: f64 = 50.0;

fn row<'a>(rows: &'a [SummaryRow], series: &str) -> Result<&'a SummaryRow, ReportError> {
    rows.iter()
        .find(|r| r.r.is_nan() && r.series == series)
        .ok_or_else(|| ReportError::NoRow(series.to_string()))
}

/// The SE of a series' mean over the sweep, stratified by r (the concentrations have equal
/// case counts, so the mean is the mean of the per-r means): ours from the per-r SE, and the
/// paper's for `paper_per_r` cases at each r, from our per-r SD.
fn stratified_se(rows: &[SummaryRow], series: &str, paper_per_r: f64) -> (f64, f64) {
    let per_r: Vec<&SummaryRow> = rows.iter().filter(|r| !r.r.is_nan() && r.series == series).collect();
    let k = per_r.len().max(1) as f64;
    let ours = per_r.iter().map(|r| r.se_oracle_calls.powi(2)).sum::<f64>().sqrt() / k;
    let paper =
        per_r.iter().map(|r| (r.se_oracle_calls.powi(2) * r.runs as f64) / paper_per_r).sum::<f64>().sqrt()
            / k;
    (ours, paper)
}

/// A paper mean against ours, the `all` row of a series of `rows`: the tolerance is 3
/// combined SE, ours and the paper's, both stratified by r (the paper's for `paper_per_r`
/// cases at each r, from our SD). `within` says the report claims agreement; otherwise it
/// claims the paper's mean is not reproduced.
fn mean_check(
    what: &str,
    paper: f64,
    rows: &[SummaryRow],
    all: &SummaryRow,
    paper_per_r: f64,
    within: bool,
) -> Check {
    let mean = all.mean_oracle_calls;
    let (ours, theirs) = stratified_se(rows, &all.series, paper_per_r);
    let tol = 3.0 * (ours.powi(2) + theirs.powi(2)).sqrt();
    let basis = format!(
        "3 combined SE, stratified by r: ours {ours:.1}, the paper's {paper_per_r:.0} cases per r {theirs:.1} (our SD)"
    );
    if within {
        Check::new(what, paper, mean, tol, &basis)
    } else {
        Check::refutes(what, paper, mean, tol, &basis)
    }
}

fn ci(r: &SummaryRow) -> String {
    let h = 1.96 * r.se_oracle_calls;
    format!(
        "{:.1} +- {:.1} (95 % CI {:.1} to {:.1})",
        r.mean_oracle_calls,
        r.se_oracle_calls,
        r.mean_oracle_calls - h,
        r.mean_oracle_calls + h
    )
}

/// One experiment figure: file, series shown, title, y axis, and the plotted mean and SE.
type Figure<'a> = (&'a str, &'a [&'a str], &'a str, &'a str, fn(&SummaryRow) -> (f64, f64));

/// The experiment figures.
pub fn run(
    cfg: &ReportConfig,
    out: &std::path::Path,
    tick: &(dyn Fn() + Sync),
) -> Result<Entry, ReportError> {
    // The rule under test, and `fitted` beside it (once, when it is the rule under test).
    let mut rules = vec![cfg.rule, QrrtRule::Fitted(None)];
    rules.dedup();
    let ecfg = ExperimentConfig {
        qubits: vec![8, 9],
        rules,
        cases: cases(cfg),
        seed: cfg.seed,
        ..ExperimentConfig::default()
    };
    let results = experiment::run(&ecfg, tick)?;
    let rows = experiment::summarize(&results, &ecfg.concentrations);
    crate::io::output::write_atomic(&out.join("experiment_summary.csv"), experiment::csv(&rows).as_bytes())?;
    crate::io::output::write_atomic(
        &out.join("experiment_timing.csv"),
        experiment::timing_csv(&rows).as_bytes(),
    )?;
    let pick = |names: &[&str]| -> Vec<SummaryRow> {
        rows.iter().filter(|r| names.contains(&r.series.as_str())).cloned().collect()
    };
    let rule = cfg.rule.name();
    let (q9, q8) = (format!("qrrt n=9 {rule}"), format!("qrrt n=8 {rule}"));
    let (q9, q8, q9f, rrt) = (q9.as_str(), q8.as_str(), "qrrt n=9 fitted", "rrt");
    let fitted_title = format!("Rule fitted (LTI-reachability p*) against {rule}");
    let figures: [Figure; 5] = [
        (
            "resultOracle.svg",
            &[q9, rrt],
            "Oracle calls for an 11-node tree, L = 72",
            "oracle calls",
            experiment::calls_of,
        ),
        ("resultTime.svg", &[q9, rrt], "Planning time per case, L = 72", "ms", experiment::ms_of),
        (
            "databasesizeoracle.svg",
            &[q8, q9, rrt],
            "Oracle calls, databases of 2^8 and 2^9",
            "oracle calls",
            experiment::calls_of,
        ),
        (
            "databasesizetime.svg",
            &[q8, q9, rrt],
            "Planning time, databases of 2^8 and 2^9",
            "ms",
            experiment::ms_of,
        ),
        ("fittedrule.svg", &[q9, q9f, rrt], &fitted_title, "oracle calls", experiment::calls_of),
    ];
    for (file, series, title, y, value) in figures {
        experiment::plot(&pick(series), &out.join(file), title, y, value)?;
    }
    let (a9, a8, af, ar) = (row(&rows, q9)?, row(&rows, q8)?, row(&rows, q9f)?, row(&rows, rrt)?);
    let per_r = |series: &str| -> String {
        rows.iter()
            .filter(|r| !r.r.is_nan() && r.series == series)
            .map(|r| format!("{:.0}", r.mean_oracle_calls))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let n8_above: Vec<String> = ecfg
        .concentrations
        .iter()
        .filter(|&&r| {
            let m = |s: &str| {
                rows.iter().find(|x| x.r == r && x.series == s).map_or(f64::NAN, |x| x.mean_oracle_calls)
            };
            m(q8) > m(q9)
        })
        .map(|r| r.to_string())
        .collect();
    // "50 planning problems, in 50 random environments" per r: 50 cases (reading A, the
    // report's default) or 50 x 50 (reading B).
    let q_check = mean_check("q-RRT mean oracle calls, n = 9", 308.0, &rows, a9, PAPER_PER_R, true);
    let (strat_se, _) = stratified_se(&rows, q9, PAPER_PER_R);
    let reading_b = mean_check(
        "q-RRT mean oracle calls, n = 9, the paper's 50 x 50 cases per r",
        308.0,
        &rows,
        a9,
        2500.0,
        false,
    );
    let rrt_check = mean_check("RRT mean oracle calls", 3820.0, &rows, ar, PAPER_PER_R, true);
    // At --quick (60 cases per r) our SE cannot separate reading B; the refutation is checked
    // at full scale only.
    let reading_b_powered = cfg.scale == super::Scale::Full;
    // Fig. databasesizeoracle's ordering: 2^9 entries need fewer calls than 2^8. Over the
    // sweep (per r the two differ by about 1 SE at r = 0.45, so a per-r ordering would be a
    // coin toss there); times are not checked, they depend on the wall clock.
    let (s8, _) = stratified_se(&rows, q8, PAPER_PER_R);
    let excess = a8.mean_oracle_calls - a9.mean_oracle_calls;
    let order_check = Check::refutes(
        "excess of 2^8 entries' mean calls over 2^9's, against none (the paper: 2^9 need fewer; 0 when they do not)",
        0.0,
        excess.max(0.0),
        3.0 * (s8.powi(2) + strat_se.powi(2)).sqrt(),
        "3 combined SE stratified by r: the excess must exceed them, or 2^9 do not need fewer",
    );
    let mut checks = vec![q_check.clone(), rrt_check, order_check];
    if reading_b_powered {
        checks.push(reading_b.clone());
    }
    Ok(Entry {
        figure: "fig:resultOracle, fig:resultTime, fig:databasesizeoracle, fig:databasesizetime".into(),
        title: "q-RRT against RRT in random lattices (sections V-B and V-C)".into(),
        files: figures.iter().map(|f| f.0.to_string()).collect(),
        settings: format!(
            "L = 72, M = 11, r = 0.45 to 0.7 in steps of 0.05, {} cases per r (the paper: 50), Euclidean parent, SPEC 1 exact \
             lattices; q-RRT with 2^8 and 2^9 entries and the rules {rule} (`--rule`; by default reference, the authors' \
             code) and fitted (Eq. pstar \
             refitted to LTI reachability, `--rule fitted`), RRT on the same cases. Table in `experiment_summary.csv`.",
            ecfg.cases
        ),
        paper: "Over r in [0.45, 0.7] q-RRT averaged 308 oracle calls and RRT 3820; q-RRT 14.7 s per case against RRT's \
                4.3 s (Matlab, simulated quantum arrays). 2^9 entries need fewer calls than 2^8, especially at higher r; \
                the larger database takes longer to simulate."
            .into(),
        ours: format!(
            "q-RRT (n = 9, {rule}) {}; RRT {}; per r, q-RRT {} and RRT {}. n = 8: {} (per r {}); n = 8 needs more calls \
             than n = 9 at r = {}. Rule fitted: {} (per r {}). Run times are in the two time figures and \
             `experiment_timing.csv` (they vary from run to run, so this text leaves them out).",
            ci(a9),
            ci(ar),
            per_r(q9),
            per_r(rrt),
            ci(a8),
            per_r(q8),
            if n8_above.is_empty() { "none".to_string() } else { n8_above.join(", ") },
            ci(af),
            per_r(q9f)
        ),
        difference: format!(
            "The q-RRT mean (rule {rule}) sits {:.1} SE (stratified by r) from the paper's 308, {}; {} \
             the book's 'Which reading of the paper each rule is' (docs/planners.md) measures which reading of Algorithm 2 \
             gives 308. The rule fitted spends {:.0} calls against {rule}'s {:.0}: its p* is the share reachable from one \
             free point, below the share a growing tree in the largest component meets, so its k is too large. Run times \
             are not compared in this text: they depend on the wall clock (the two time figures and \
             `experiment_timing.csv` show them).",
            (a9.mean_oracle_calls - 308.0).abs() / strat_se,
            if q_check.pass {
                "within 3 combined SE of ours and of the paper's own sampling error (50 cases per r)"
            } else {
                "outside 3 combined SE of ours and of the paper's own sampling error (50 cases per r): this rule does not \
                 reproduce the paper's mean"
            },
            if reading_b_powered {
                format!(
                    "if the paper's \"50 planning problems, in 50 random environments\" were 50 x 50 cases per r, 308 would \
                     lie {} 3 combined SE ({:.1}) of ours;",
                    if reading_b.pass { "outside" } else { "within" },
                    reading_b.tolerance
                )
            } else {
                "at this scale our SE cannot tell whether 308 also fits a sample of 50 x 50 cases per r;".to_string()
            },
            af.mean_oracle_calls,
            a9.mean_oracle_calls
        ),
        checks,
    })
}
