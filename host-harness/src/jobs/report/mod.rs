//! `qrrt report`: every figure of the paper, in the paper's settings, as SVG, with the
//! paper's numbers beside ours (mean with SE and 95 % CI) and stated tolerances.
//!
//! One module per figure group; each returns an [`Entry`] for `README.md` and `report.json`.
//! Nothing in an entry depends on the wall clock except the run-time figures' pictures, so
//! the report's text is the same on every run with the same settings, sharded or not.

pub mod amplitudes;
pub mod dimensions;
pub mod environment;
pub mod fit;
pub mod fpfn;
pub mod infill;
pub mod l1;
pub mod results;
pub mod workers;

use serde::{Deserialize, Serialize};

/// How much work the report does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Scale {
    /// The paper's sample sizes or more (about 10 minutes on 2 cores).
    Full,
    /// Small samples for CI (under a minute); the tolerances widen with the SE.
    Quick,
}

impl Scale {
    /// `full` or `quick`.
    pub fn name(self) -> &'static str {
        match self {
            Scale::Full => "full",
            Scale::Quick => "quick",
        }
    }

    /// `full` when `Full`, else `quick`.
    pub fn pick<T>(self, full: T, quick: T) -> T {
        match self {
            Scale::Full => full,
            Scale::Quick => quick,
        }
    }
}

/// Why a figure group of the report failed, or its shards did not merge.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Something a figure needs that its data lack (its message names it).
    #[error("no {0}")]
    Missing(&'static str),
    /// A summary row the figure needs.
    #[error("no {0} row")]
    NoRow(String),
    /// A fit with too few points.
    #[error("a fit of {parameters} parameters needs more than {points} points")]
    FitTooFewPoints {
        /// Parameters to fit.
        parameters: usize,
        /// Points given.
        points: usize,
    },
    /// A fit that did not converge (the solver's termination).
    #[error("the least-squares fit did not converge: {0}")]
    FitDiverged(String),
    /// Eq. L1inverse gives no distance.
    #[error("Eq. L1inverse at N_X = {budget}: {source}")]
    L1Inverse {
        /// `N_X`.
        budget: f32,
        /// Why.
        source: qrrt_kernel::theory::TheoryError,
    },
    /// A figure group that does not exist.
    #[error("no such figure group {0:?} (figure groups: {names})", names = GROUPS.iter().map(|g| g.id).collect::<Vec<_>>().join(", "))]
    NoSuchGroup(String),
    /// A shard's manifest without the entry of one of its figures.
    #[error("{name}: no entry for {id}")]
    NoEntry {
        /// The shard's folder.
        name: String,
        /// The figure group.
        id: String,
    },
    /// The shards do not cover one report.
    #[error(transparent)]
    Shard(#[from] crate::io::shard::ShardError),
    /// A case's plan.
    #[error(transparent)]
    Planning(#[from] crate::planning::PlanningError),
    /// An experiment behind a figure.
    #[error(transparent)]
    Experiment(#[from] crate::jobs::experiment::ExperimentError),
    /// A map or a draw from it.
    #[error(transparent)]
    Map(#[from] crate::io::maps::MapFileError),
    /// A figure's drawing.
    #[error(transparent)]
    Plot(#[from] crate::io::plot::PlotError),
    /// A data file next to the figures.
    #[error(transparent)]
    Write(#[from] crate::io::output::WriteError),
    /// A plan on a voxel lattice.
    #[error(transparent)]
    Voxel(#[from] crate::jobs::voxel::VoxelRunError),
    /// A kernel error, with its own message.
    #[error(transparent)]
    Kernel(#[from] qrrt_kernel::Error),
}

crate::from_kernel!(ReportError);

/// What the whole report was asked to do (serialised as it is into `report.json`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReportConfig {
    /// Sample sizes.
    pub scale: Scale,
    /// Master seed.
    pub seed: u64,
    /// q-RRT's rule in the result figures (`--rule`; the authors' code's by default). A rule
    /// that does not reproduce the paper's 308 fails the report's check of it.
    #[serde(default = "reference_rule")]
    pub rule: crate::planning::QrrtRule,
    /// Fig. infillsigmoid's figure and checks on periodic lattices (`--periodic`; both are
    /// always measured and fitted).
    #[serde(default)]
    pub periodic: bool,
}

fn reference_rule() -> crate::planning::QrrtRule {
    crate::planning::QrrtRule::Reference
}

/// What the report says about a paper value: that ours reproduces it, or that it does not.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Claim {
    /// Ours lies within the tolerance of the paper's value.
    #[default]
    Within,
    /// Ours lies outside it: the report refutes the paper's value or claim.
    Outside,
}

/// A paper value compared with ours, and what the report says about it. The check passes
/// when the numbers bear the report out, so a refutation that stops holding fails as surely
/// as an agreement that stops holding.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// What is compared.
    pub what: String,
    /// The paper's value.
    pub paper: f64,
    /// Ours.
    pub ours: f64,
    /// Largest `|ours - paper|` that counts as agreement.
    pub tolerance: f64,
    /// Where the tolerance comes from.
    pub basis: String,
    /// What the report says: within the tolerance (it reproduces the paper) or outside it.
    #[serde(default)]
    pub claim: Claim,
    /// Whether the numbers bear the claim out: `|ours - paper| <= tolerance` for `within`,
    /// `>` for `outside`.
    pub pass: bool,
}

impl Check {
    /// A check that `ours` reproduces `paper` within `tolerance`.
    pub fn new(what: &str, paper: f64, ours: f64, tolerance: f64, basis: &str) -> Check {
        Check {
            what: what.into(),
            paper,
            ours,
            tolerance,
            basis: basis.into(),
            claim: Claim::Within,
            pass: (ours - paper).abs() <= tolerance,
        }
    }

    /// A check that `ours` does not reproduce `paper`: it lies beyond `tolerance`.
    pub fn refutes(what: &str, paper: f64, ours: f64, tolerance: f64, basis: &str) -> Check {
        Check {
            claim: Claim::Outside,
            pass: (ours - paper).abs() > tolerance,
            ..Check::new(what, paper, ours, tolerance, basis)
        }
    }
}

/// One figure group of the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    /// The paper's figure label(s), e.g. `fig:amplitudes`.
    pub figure: String,
    /// Section heading.
    pub title: String,
    /// SVG files written, relative to the report folder.
    pub files: Vec<String>,
    /// Settings and sample sizes used.
    pub settings: String,
    /// What the paper reports.
    pub paper: String,
    /// What we measured (with SE or 95 % CI).
    pub ours: String,
    /// Where and why we differ.
    pub difference: String,
    /// The paper's numbers checked against ours.
    pub checks: Vec<Check>,
}

/// How a figure group runs: settings, output folder, and a progress tick.
pub type RunGroup = fn(&ReportConfig, &std::path::Path, &(dyn Fn() + Sync)) -> Result<Entry, ReportError>;

/// One figure group of the report: its name, how it runs (`tick` reports progress), and how
/// many progress units it reports.
pub struct Group {
    /// The name `--only` takes.
    pub id: &'static str,
    /// Make the group into the folder.
    pub run: RunGroup,
    /// Progress units at this scale.
    pub units: fn(&ReportConfig) -> u64,
}

/// The figure groups, in report order.
pub const GROUPS: [Group; 10] = [
    Group { id: "amplitudes", run: |c, o, _| amplitudes::run(c, o), units: |_| 1 },
    Group { id: "falseposfalseneg", run: fpfn::run, units: fpfn::units },
    Group { id: "environment", run: |c, o, _| environment::run(c, o), units: |_| 1 },
    Group {
        id: "infillsigmoid",
        run: infill::run,
        units: |_| (infill::grid_r().len() * infill::GRID_L.len()) as u64,
    },
    Group { id: "pstarest", run: results::pstar, units: results::pstar_units },
    Group { id: "results", run: results::run, units: results::units },
    Group { id: "l1connectivity", run: l1::connectivity, units: |_| l1::connectivity_units() },
    Group { id: "l1proof", run: l1::proof, units: l1::proof_units },
    Group { id: "workers", run: workers::run, units: workers::units },
    Group { id: "dimensions", run: dimensions::run, units: dimensions::units },
];

/// The group named `id`, or an error that lists the names.
pub fn group(id: &str) -> Result<&'static Group, ReportError> {
    GROUPS.iter().find(|g| g.id == id).ok_or_else(|| ReportError::NoSuchGroup(id.to_string()))
}

fn num(v: f64) -> String {
    if v.abs() >= 100.0 {
        format!("{v:.1}")
    } else if v.abs() >= 1.0 {
        format!("{v:.3}")
    } else {
        format!("{v:.4}")
    }
}

/// `DIR/README.md`: per figure, the pictures, settings, the paper's numbers, ours, the
/// difference, and the checks with their tolerances.
pub fn readme(cfg: &ReportConfig, entries: &[Entry]) -> String {
    let checks: Vec<&Check> = entries.iter().flat_map(|e| &e.checks).collect();
    let passed = checks.iter().filter(|c| c.pass).count();
    let mut s = format!(
        "# The paper's figures, regenerated\n\n\
         Made by `qrrt report{}` (seed {}). Every mean comes with its standard error (SE) or a 95 % \
         confidence interval (mean +- 1.96 SE). Each number the paper prints is checked against ours \
         within the tolerance given next to it, and the report says whether ours reproduces it (`within`) or \
         refutes it (`outside`); a check passes when the numbers bear the report out: {passed} of {} checks pass.\n\n",
        if cfg.scale == Scale::Quick { " --quick" } else { "" },
        cfg.seed,
        checks.len()
    );
    for e in entries {
        s += &format!("## {} (`{}`)\n\n", e.title, e.figure);
        for f in &e.files {
            s += &format!("![{f}]({f})\n");
        }
        s += &format!(
            "\n- **Settings:** {}\n- **Paper:** {}\n- **Ours:** {}\n- **Difference:** {}\n",
            e.settings, e.paper, e.ours, e.difference
        );
        if !e.checks.is_empty() {
            s += "\n| check | paper | ours | tolerance | basis | the report says | pass |\n|---|---|---|---|---|---|---|\n";
            for c in &e.checks {
                s += &format!(
                    "| {} | {} | {} | {} | {} | {} | {} |\n",
                    c.what,
                    num(c.paper),
                    num(c.ours),
                    num(c.tolerance),
                    c.basis,
                    match c.claim {
                        Claim::Within => "within",
                        Claim::Outside => "outside",
                    },
                    if c.pass { "yes" } else { "**no**" }
                );
            }
        }
        s += "\n";
    }
    s
}

/// What a report folder holds besides its pictures: `report.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReportManifest {
    /// Always `report`.
    pub kind: String,
    /// The report's settings (`scale`, `seed`), flattened.
    #[serde(flatten)]
    pub config: ReportConfig,
    /// `[K, N]`: shard `K` of `N` (`[1, 1]` for a whole report).
    pub shard: (usize, usize),
    /// The figure groups asked for (before sharding), in report order.
    pub figures: Vec<String>,
    /// The entries made, in report order.
    pub entries: Vec<Entry>,
}

/// The figure groups of shard `(k, n)` of `figures`: every `n`-th from the `k`-th.
pub fn shard_figures(figures: &[String], (k, n): (usize, usize)) -> Vec<String> {
    figures
        .iter()
        .enumerate()
        .filter(|(i, _)| n > 0 && i % n == k.wrapping_sub(1))
        .map(|(_, f)| f.clone())
        .collect()
}

/// Merge the manifests of the `N` shards of one report: the same scale, seed and figure
/// list, every shard once; the entries in report order.
pub fn merge(parts: Vec<(String, ReportManifest)>) -> Result<ReportManifest, ReportError> {
    let (_, first) = parts.first().ok_or(crate::io::shard::ShardError::NoFolders)?;
    let cover: Vec<_> = parts
        .iter()
        .map(|(name, m)| (name.clone(), (m.config, &m.figures) == (first.config, &first.figures), m.shard))
        .collect();
    let n = crate::io::shard::check_cover(&cover)?;
    let mut entries = Vec::new();
    // Figure i went to shard i % n + 1, as its (i / n)-th entry (`shard_figures`).
    for (i, id) in first.figures.iter().enumerate() {
        let (name, m) =
            parts.iter().find(|(_, m)| m.shard.0 == i % n + 1).ok_or(ReportError::Missing("a shard"))?;
        entries.push(
            m.entries
                .get(i / n)
                .cloned()
                .ok_or_else(|| ReportError::NoEntry { name: name.clone(), id: id.clone() })?,
        );
    }
    Ok(ReportManifest { shard: (1, 1), entries, ..first.clone() })
}
