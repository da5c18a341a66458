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
use std::path::PathBuf;

/// Why run folders could not be read or merged; each message names the folder or file.
#[derive(Debug, thiserror::Error)]
pub enum ShardError {
    /// A file could not be read.
    #[error("cannot read {}: {source}", .path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file is not the JSON it should be.
    #[error("{}: {source}", .path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// Why.
        source: serde_json::Error,
    },
    /// `timings.json` and `results.json` differ in length.
    #[error("{}: timings.json has {times} times for {results} results", .dir.display())]
    Timings {
        /// The folder.
        dir: PathBuf,
        /// Times in `timings.json`.
        times: usize,
        /// Results in `results.json`.
        results: usize,
    },
    /// A run of another kind than `qrrt merge` was asked to merge.
    #[error("{}: a run of kind {kind:?}; qrrt merge reads experiment runs", .dir.display())]
    Kind {
        /// The folder.
        dir: PathBuf,
        /// Its kind.
        kind: String,
    },
    /// No folders given.
    #[error("qrrt merge: give the folders of the shards")]
    NoFolders,
    /// A folder of another run.
    #[error("{name} is a shard of another run than {first} (its settings differ)")]
    OtherRun {
        /// The folder.
        name: String,
        /// The first folder.
        first: String,
    },
    /// A shard of another split.
    #[error("{name}: shard {k}/{of} does not fit shards of {n}")]
    DoesNotFit {
        /// The folder.
        name: String,
        /// Its shard.
        k: usize,
        /// Its shard count.
        of: usize,
        /// The first folder's shard count.
        n: usize,
    },
    /// A shard given twice.
    #[error("shard {k}/{n} is given twice ({name})")]
    Twice {
        /// The shard.
        k: usize,
        /// Of how many.
        n: usize,
        /// The second folder holding it.
        name: String,
    },
    /// A shard not given.
    #[error("shard {k}/{n} is missing")]
    Missing {
        /// The shard.
        k: usize,
        /// Of how many.
        n: usize,
    },
    /// A case at a concentration the run does not sweep.
    #[error("a case at r = {r} which the run does not sweep")]
    Unswept {
        /// Its concentration.
        r: f32,
    },
    /// A case in the wrong shard's folder.
    #[error("{name}: case {case} at r = {r} belongs to another shard than {k}/{n}")]
    CaseElsewhere {
        /// The folder.
        name: String,
        /// The case.
        case: usize,
        /// Its concentration.
        r: f32,
        /// The folder's shard.
        k: usize,
        /// Of how many.
        n: usize,
    },
    /// A result of a planner the run does not name.
    #[error("{name}: a run of planner {planner} which the run does not name")]
    UnknownPlanner {
        /// The folder.
        name: String,
        /// The planner.
        planner: String,
    },
    /// A problem in the wrong shard's folder.
    #[error("{name}: problem {index} belongs to another shard than {k}/{n}")]
    ProblemElsewhere {
        /// The folder.
        name: String,
        /// The problem's index.
        index: usize,
        /// The folder's shard.
        k: usize,
        /// Of how many.
        n: usize,
    },
}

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
pub fn read_json<T: serde::de::DeserializeOwned>(dir: &std::path::Path, file: &str) -> Result<T, ShardError> {
    let path = dir.join(file);
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(source) => return Err(ShardError::Read { path, source }),
    };
    serde_json::from_str(&text).map_err(|source| ShardError::Json { path, source })
}

/// Read a run folder's `results.json` and put back the wall times of its `timings.json`
/// (one per result, in the same order) with `set_time`.
pub fn read_timed<T: serde::de::DeserializeOwned>(
    dir: &std::path::Path,
    set_time: fn(&mut T, f64),
) -> Result<Vec<T>, ShardError> {
    let mut results: Vec<T> = read_json(dir, "results.json")?;
    let seconds: Vec<f64> = read_json(dir, "timings.json")?;
    if seconds.len() != results.len() {
        return Err(ShardError::Timings { dir: dir.into(), times: seconds.len(), results: results.len() });
    }
    for (r, s) in results.iter_mut().zip(seconds) {
        set_time(r, s);
    }
    Ok(results)
}

/// Read a shard's folder: `run.json`, `results.json` and `timings.json`.
pub fn read_part(dir: &std::path::Path) -> Result<Part, ShardError> {
    let manifest: Manifest = read_json(dir, "run.json")?;
    if manifest.kind != "experiment" {
        return Err(ShardError::Kind { dir: dir.into(), kind: manifest.kind });
    }
    let results = read_timed(dir, |c: &mut CaseResult, s| c.seconds = s)?;
    Ok(Part { name: dir.display().to_string(), manifest, results })
}

/// Check that the folders `(name, same, (k, n))` are the `n` shards of one run: each says
/// whether its settings equal the first folder's, and each shard comes once. Errors name the
/// folder that does not fit. Returns `n`.
pub fn check_cover(shards: &[(String, bool, (usize, usize))]) -> Result<usize, ShardError> {
    let (first, _, (_, n)) = shards.first().ok_or(ShardError::NoFolders)?;
    let n = *n;
    let mut seen = vec![false; n];
    for (name, same, (k, pn)) in shards {
        let (k, of) = (*k, *pn);
        if !same {
            return Err(ShardError::OtherRun { name: name.clone(), first: first.clone() });
        }
        let Some(slot) = seen.get_mut(k.wrapping_sub(1)).filter(|_| of == n) else {
            return Err(ShardError::DoesNotFit { name: name.clone(), k, of, n });
        };
        if std::mem::replace(slot, true) {
            return Err(ShardError::Twice { k, n, name: name.clone() });
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(ShardError::Missing { k: k + 1, n });
    }
    Ok(n)
}

/// Merge the `N` shards of one run into the whole run: the same manifest (but `[1, 1]`) and
/// the cases in the order the whole run makes them. Errors name what does not fit: a folder
/// of another run, a shard missing or given twice, a case of the wrong shard.
pub fn merge(parts: Vec<Part>) -> Result<(Manifest, Vec<CaseResult>), ShardError> {
    let first = parts.first().ok_or(ShardError::NoFolders)?;
    let whole = first.manifest.whole();
    let cover: Vec<_> = parts
        .iter()
        .map(|p| (p.name.clone(), p.manifest.whole() == whole, p.manifest.config.shard))
        .collect();
    check_cover(&cover)?;
    let index = |c: &CaseResult| -> Result<(usize, usize), ShardError> {
        let ri = whole
            .config
            .concentrations
            .iter()
            .position(|&r| r == c.r)
            .ok_or(ShardError::Unswept { r: c.r })?;
        Ok((ri, c.case))
    };
    let mut keyed = Vec::new();
    for p in parts {
        let (k, n) = p.manifest.config.shard;
        for c in p.results {
            let (ri, case) = index(&c)?;
            if (ri * whole.config.cases + case) % n != k - 1 {
                return Err(ShardError::CaseElsewhere { name: p.name, case, r: c.r, k, n });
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
) -> Result<(String, ScenManifest, Vec<crate::jobs::scen::ScenResult>), ShardError> {
    let manifest: ScenManifest = read_json(dir, "run.json")?;
    let results = read_timed(dir, |r: &mut crate::jobs::scen::ScenResult, s| r.time_s = s)?;
    Ok((dir.display().to_string(), manifest, results))
}

/// Merge the shards of one `qrrt scen` run: `(name, manifest, results with their times)`.
/// The results come back in the whole run's order, (problem, planner).
pub fn merge_scen(
    parts: Vec<(String, ScenManifest, Vec<crate::jobs::scen::ScenResult>)>,
) -> Result<(ScenManifest, Vec<crate::jobs::scen::ScenResult>), ShardError> {
    let (_, first, _) = parts.first().ok_or(ShardError::NoFolders)?;
    let whole = first.whole();
    let cover: Vec<_> =
        parts.iter().map(|(name, m, _)| (name.clone(), m.whole() == whole, m.config.shard)).collect();
    check_cover(&cover)?;
    let mut keyed = Vec::new();
    for (name, m, results) in parts {
        let (k, n) = m.config.shard;
        for r in results {
            let Some(planner) = whole.planners.iter().position(|p| *p == r.planner) else {
                return Err(ShardError::UnknownPlanner { name, planner: r.planner });
            };
            if r.problem.index % n != k - 1 {
                return Err(ShardError::ProblemElsewhere { name, index: r.problem.index, k, n });
            }
            keyed.push(((r.problem.index, planner, r.run), r));
        }
    }
    keyed.sort_by_key(|(key, _)| *key);
    Ok((whole, keyed.into_iter().map(|(_, r)| r).collect()))
}
