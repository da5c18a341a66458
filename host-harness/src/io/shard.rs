//! Sharded runs (`qrrt experiment`, `qrrt scen` and `qrrt report` with `--shard K/N`) and
//! their merge (`qrrt merge`).
//!
//! Every case's seed derives from the master seed, the concentration index and the case index
//! alone ([`crate::jobs::experiment::case_seed`]), so shard `K` of `N` runs exactly the cases the
//! whole run would give it, with the same results. A shard's folder holds `run.json` (this
//! module's [`Manifest`]), `results.json` (its cases) and `timings.json` (their wall times, in
//! the same order). [`merge`] checks that the folders are the `N` shards of one run and puts
//! their cases back in the whole run's order, so the merged `results.json` and `summary.csv`
//! equal the unsharded run's byte for byte.

use crate::jobs::experiment::{CaseResult, ExperimentConfig};
use crate::jobs::scen::ScenConfig;
use serde::{Deserialize, Serialize};

/// What a run of `qrrt experiment` was asked to do: its kind and its whole configuration,
/// serialised by the config itself (the fields of [`ExperimentConfig`], flattened).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Always `experiment` (other kinds of run may follow).
    pub kind: String,
    /// Everything the results depend on, `shard` last (`[K, N]`, `[1, 1]` for a whole run).
    #[serde(flatten)]
    pub config: ExperimentConfig,
}

impl Manifest {
    /// The manifest of a run of `cfg`.
    pub fn of(cfg: &ExperimentConfig) -> Manifest {
        Manifest { kind: "experiment".into(), config: cfg.clone() }
    }

    fn whole(&self) -> Manifest {
        Manifest { config: ExperimentConfig { shard: (1, 1), ..self.config.clone() }, ..self.clone() }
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

/// Read `dir/file` as JSON; errors name the file.
pub fn read_json<T: serde::de::DeserializeOwned>(dir: &std::path::Path, file: &str) -> Result<T, String> {
    let path = dir.join(file);
    let text = std::fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Read a run folder's `results.json` and put back the wall times of its `timings.json`
/// (one per result, in the same order) with `set_time`.
pub fn read_timed<T: serde::de::DeserializeOwned>(
    dir: &std::path::Path,
    set_time: fn(&mut T, f64),
) -> Result<Vec<T>, String> {
    let mut results: Vec<T> = read_json(dir, "results.json")?;
    let seconds: Vec<f64> = read_json(dir, "timings.json")?;
    if seconds.len() != results.len() {
        return Err(format!(
            "{}: timings.json has {} times for {} results",
            dir.display(),
            seconds.len(),
            results.len()
        ));
    }
    for (r, s) in results.iter_mut().zip(seconds) {
        set_time(r, s);
    }
    Ok(results)
}

/// Read a shard's folder: `run.json`, `results.json` and `timings.json`.
pub fn read_part(dir: &std::path::Path) -> Result<Part, String> {
    let manifest: Manifest = read_json(dir, "run.json")?;
    if manifest.kind != "experiment" {
        return Err(format!(
            "{}: a run of kind {:?}; qrrt merge reads experiment runs",
            dir.display(),
            manifest.kind
        ));
    }
    let results = read_timed(dir, |c: &mut CaseResult, s| c.seconds = s)?;
    Ok(Part { name: dir.display().to_string(), manifest, results })
}

/// Check that the folders `(name, same, (k, n))` are the `n` shards of one run: each says
/// whether its settings equal the first folder's, and each shard comes once. Errors name the
/// folder that does not fit. Returns `n`.
pub fn check_cover(shards: &[(String, bool, (usize, usize))]) -> Result<usize, String> {
    let (first, _, (_, n)) = shards.first().ok_or("qrrt merge: give the folders of the shards")?;
    let mut seen = vec![false; *n];
    for (name, same, (k, pn)) in shards {
        if !same {
            return Err(format!("{name} is a shard of another run than {first} (its settings differ)"));
        }
        if pn != n || *k == 0 || k > n {
            return Err(format!("{name}: shard {k}/{pn} does not fit shards of {n}"));
        }
        if std::mem::replace(&mut seen[k - 1], true) {
            return Err(format!("shard {k}/{n} is given twice ({name})"));
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(format!("shard {}/{n} is missing", k + 1));
    }
    Ok(*n)
}

/// Merge the `N` shards of one run into the whole run: the same manifest (but `[1, 1]`) and
/// the cases in the order the whole run makes them. Errors name what does not fit: a folder
/// of another run, a shard missing or given twice, a case of the wrong shard.
pub fn merge(parts: Vec<Part>) -> Result<(Manifest, Vec<CaseResult>), String> {
    let first = parts.first().ok_or("qrrt merge: give the folders of the shards")?;
    let whole = first.manifest.whole();
    let cover: Vec<_> = parts
        .iter()
        .map(|p| (p.name.clone(), p.manifest.whole() == whole, p.manifest.config.shard))
        .collect();
    check_cover(&cover)?;
    let index = |c: &CaseResult| -> Result<(usize, usize), String> {
        let ri = whole
            .config
            .concentrations
            .iter()
            .position(|&r| r == c.r)
            .ok_or_else(|| format!("a case at r = {} which the run does not sweep", c.r))?;
        Ok((ri, c.case))
    };
    let mut keyed = Vec::new();
    for p in parts {
        let (k, n) = p.manifest.config.shard;
        for c in p.results {
            let (ri, case) = index(&c)?;
            if (ri * whole.config.cases + case) % n != k - 1 {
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

/// What a run of `qrrt scen` was asked to do: the file, its planners' names, and the whole
/// configuration, serialised by the config itself (the fields of [`ScenConfig`], flattened).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenManifest {
    /// Always `scen`.
    pub kind: String,
    /// The scenario file, as given.
    pub file: String,
    /// Its stem (for the figures' titles).
    pub stem: String,
    /// Problems in the file (all shards).
    pub problems: usize,
    /// Planner names, in report order ([`ScenConfig::planner_name`]).
    pub planners: Vec<String>,
    /// Everything the results depend on (`shard`: `[K, N]`).
    #[serde(flatten)]
    pub config: ScenConfig,
}

impl ScenManifest {
    /// The manifest of a run of `config` on `file` (stem `stem`, `problems` problems).
    pub fn of(file: String, stem: String, problems: usize, config: &ScenConfig) -> ScenManifest {
        let planners = config.algos.iter().map(|&x| config.planner_name(x)).collect();
        ScenManifest { kind: "scen".into(), file, stem, problems, planners, config: config.clone() }
    }

    fn whole(&self) -> ScenManifest {
        ScenManifest { config: ScenConfig { shard: (1, 1), ..self.config.clone() }, ..self.clone() }
    }
}

/// Read a `qrrt scen` shard's folder: its name, `run.json`, and `results.json` with the times
/// of `timings.json`.
pub fn read_scen_part(
    dir: &std::path::Path,
) -> Result<(String, ScenManifest, Vec<crate::jobs::scen::ScenResult>), String> {
    let manifest: ScenManifest = read_json(dir, "run.json")?;
    let results = read_timed(dir, |r: &mut crate::jobs::scen::ScenResult, s| r.time_s = s)?;
    Ok((dir.display().to_string(), manifest, results))
}

/// Merge the shards of one `qrrt scen` run: `(name, manifest, results with their times)`.
/// The results come back in the whole run's order, (problem, planner).
pub fn merge_scen(
    parts: Vec<(String, ScenManifest, Vec<crate::jobs::scen::ScenResult>)>,
) -> Result<(ScenManifest, Vec<crate::jobs::scen::ScenResult>), String> {
    let (_, first, _) = parts.first().ok_or("qrrt merge: give the folders of the shards")?;
    let whole = first.whole();
    let cover: Vec<_> =
        parts.iter().map(|(name, m, _)| (name.clone(), m.whole() == whole, m.config.shard)).collect();
    check_cover(&cover)?;
    let mut keyed = Vec::new();
    for (name, m, results) in parts {
        let (k, n) = m.config.shard;
        for r in results {
            let planner = whole.planners.iter().position(|p| *p == r.planner).ok_or_else(|| {
                format!("{name}: a run of planner {} which the run does not name", r.planner)
            })?;
            if r.problem.index % n != k - 1 {
                return Err(format!(
                    "{name}: problem {} belongs to another shard than {k}/{n}",
                    r.problem.index
                ));
            }
            keyed.push(((r.problem.index, planner, r.run), r));
        }
    }
    keyed.sort_by_key(|(key, _)| *key);
    Ok((whole, keyed.into_iter().map(|(_, r)| r).collect()))
}
