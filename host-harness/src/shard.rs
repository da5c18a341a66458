//! Sharded experiment runs (`qrrt experiment --shard K/N`) and their merge (`qrrt merge`).
//!
//! Every case's seed derives from the master seed, the concentration index and the case index
//! alone ([`crate::experiment::case_seed`]), so shard `K` of `N` runs exactly the cases the
//! whole run would give it, with the same results. A shard's folder holds `run.json` (this
//! module's [`Manifest`]), `results.json` (its cases) and `timings.json` (their wall times, in
//! the same order). [`merge`] checks that the folders are the `N` shards of one run and puts
//! their cases back in the whole run's order, so the merged `results.json` and `summary.csv`
//! equal the unsharded run's byte for byte.

use crate::experiment::{CaseResult, ExperimentConfig};
use qrrt_kernel::grid::generate::Generator;
use qrrt_kernel::planner::Metric;
use serde::{Deserialize, Serialize};

/// What a run of `qrrt experiment` was asked to do: everything its results depend on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Always `experiment` (other kinds of run may follow).
    pub kind: String,
    /// Lattice side `L`.
    pub size: u32,
    /// Tree size `M`.
    pub nodes: usize,
    /// Database qubits.
    pub qubits: Vec<u32>,
    /// q-RRT rule names.
    pub rules: Vec<String>,
    /// Concentrations, in run order.
    pub concentrations: Vec<f32>,
    /// Cases per concentration.
    pub cases: usize,
    /// Master seed.
    pub seed: u64,
    /// Whether classical RRT ran.
    pub rrt: bool,
    /// Nearest-parent metric (`l2` or `l1`).
    pub metric: String,
    /// Random-lattice model (`exact`, `bernoulli` or `authors`).
    pub generator: String,
    /// `[K, N]`: shard `K` of `N` (`[1, 1]` for a whole run).
    pub shard: (usize, usize),
}

impl Manifest {
    /// The manifest of a run of `cfg`.
    pub fn of(cfg: &ExperimentConfig) -> Manifest {
        Manifest {
            kind: "experiment".into(),
            size: cfg.size,
            nodes: cfg.nodes,
            qubits: cfg.qubits.clone(),
            rules: cfg.rules.iter().map(|r| r.name().to_string()).collect(),
            concentrations: cfg.concentrations.clone(),
            cases: cfg.cases,
            seed: cfg.seed,
            rrt: cfg.rrt,
            metric: match cfg.metric {
                Metric::L1 => "l1".into(),
                _ => "l2".into(),
            },
            generator: match cfg.generator {
                Generator::Exact => "exact".into(),
                Generator::Bernoulli => "bernoulli".into(),
                Generator::Authors => "authors".into(),
            },
            shard: cfg.shard,
        }
    }

    fn whole(&self) -> Manifest {
        Manifest { shard: (1, 1), ..self.clone() }
    }
}

/// One shard's folder, read back.
#[derive(Debug, Clone)]
pub struct Part {
    /// Where it was read from (for error messages).
    pub name: String,
    /// Its `run.json`.
    pub manifest: Manifest,
    /// Its `results.json`, with the wall times of `timings.json` put back.
    pub results: Vec<CaseResult>,
}

/// Read a shard's folder: `run.json`, `results.json` and `timings.json`.
pub fn read_part(dir: &std::path::Path) -> Result<Part, String> {
    let read = |file: &str| {
        let path = dir.join(file);
        std::fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))
    };
    let parse_err = |file: &str, e: serde_json::Error| format!("{}: {e}", dir.join(file).display());
    let manifest: Manifest =
        serde_json::from_str(&read("run.json")?).map_err(|e| parse_err("run.json", e))?;
    if manifest.kind != "experiment" {
        return Err(format!(
            "{}: a run of kind {:?}; qrrt merge reads experiment runs",
            dir.display(),
            manifest.kind
        ));
    }
    let mut results: Vec<CaseResult> =
        serde_json::from_str(&read("results.json")?).map_err(|e| parse_err("results.json", e))?;
    let seconds: Vec<f64> =
        serde_json::from_str(&read("timings.json")?).map_err(|e| parse_err("timings.json", e))?;
    if seconds.len() != results.len() {
        return Err(format!(
            "{}: timings.json has {} times for {} results",
            dir.display(),
            seconds.len(),
            results.len()
        ));
    }
    for (c, s) in results.iter_mut().zip(seconds) {
        c.seconds = s;
    }
    Ok(Part { name: dir.display().to_string(), manifest, results })
}

/// Merge the `N` shards of one run into the whole run: the same manifest (but `[1, 1]`) and
/// the cases in the order the whole run makes them. Errors name what does not fit: a folder
/// of another run, a shard missing or given twice, a case of the wrong shard.
pub fn merge(parts: Vec<Part>) -> Result<(Manifest, Vec<CaseResult>), String> {
    let first = parts.first().ok_or("qrrt merge: give the folders of the shards")?;
    let whole = first.manifest.whole();
    let n = first.manifest.shard.1;
    let mut seen = vec![false; n];
    for p in &parts {
        if p.manifest.whole() != whole {
            return Err(format!(
                "{} is a shard of another run than {} (run.json differs)",
                p.name, first.name
            ));
        }
        let (k, pn) = p.manifest.shard;
        if pn != n || k == 0 || k > n {
            return Err(format!("{}: shard {k}/{pn} does not fit shards of {n}", p.name));
        }
        if std::mem::replace(&mut seen[k - 1], true) {
            return Err(format!("shard {k}/{n} is given twice ({})", p.name));
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(format!("shard {}/{n} is missing", k + 1));
    }
    let index = |c: &CaseResult| -> Result<(usize, usize), String> {
        let ri = whole
            .concentrations
            .iter()
            .position(|&r| r == c.r)
            .ok_or_else(|| format!("a case at r = {} which the run does not sweep", c.r))?;
        Ok((ri, c.case))
    };
    let mut keyed = Vec::new();
    for p in parts {
        let (k, n) = p.manifest.shard;
        for c in p.results {
            let (ri, case) = index(&c)?;
            if (ri * whole.cases + case) % n != k - 1 {
                return Err(format!(
                    "{}: case {case} at r = {} belongs to another shard than {k}/{n}",
                    p.name, c.r
                ));
            }
            keyed.push(((ri, case), c));
        }
    }
    // Stable: the runs of one case keep their order (q-RRT rules, then RRT).
    keyed.sort_by_key(|(key, _)| *key);
    Ok((whole, keyed.into_iter().map(|(_, c)| c).collect()))
}
