//! Value parsers and argument groups shared by several subcommands.

use super::Failure;
use qrrt_kernel::grid::generate::Generator;
use qrrt_kernel::oracle::LtiSystem;
use qrrt_kernel::Point;

/// The goal radius of every subcommand that takes `--goal-radius` (`plan`, `scen`): a node
/// within it of the goal tries the exact goal (one oracle call, SPEC 1). 4 cells, the value
/// `bench/ompl` gives OMPL's planners and qrrt's alike (one default, in
/// docs/cli.md).
pub const DEFAULT_GOAL_RADIUS: f32 = 4.0;

/// A probability, rate or concentration: a number in `[0, 1]`.
pub fn probability(s: &str) -> Result<f32, String> {
    let v: f32 = s.trim().parse().map_err(|_| format!("expected a number in [0, 1], got {s:?}"))?;
    if (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("must be in [0, 1], got {s}"))
    }
}

/// A positive, finite number.
pub fn positive(s: &str) -> Result<f32, String> {
    let v: f32 = s.trim().parse().map_err(|_| format!("expected a positive number, got {s:?}"))?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("must be positive and finite, got {s}"))
    }
}

/// Most seconds `--time-limit` takes (about 31.7 years): a `Duration` holds it, where 1e30
/// seconds panicked in `Duration::from_secs_f32` (the command-line fuzzer found it).
pub const MAX_TIME_LIMIT: f32 = 1e9;

/// A wall-clock limit in seconds: positive, finite, at most [`MAX_TIME_LIMIT`].
pub fn seconds(s: &str) -> Result<f32, String> {
    let v = positive(s)?;
    if v <= MAX_TIME_LIMIT {
        Ok(v)
    } else {
        Err(format!("at most {MAX_TIME_LIMIT:e} seconds, got {s}"))
    }
}

/// A non-negative, finite number.
pub fn non_negative(s: &str) -> Result<f32, String> {
    let v: f32 = s.trim().parse().map_err(|_| format!("expected a number >= 0, got {s:?}"))?;
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("must be >= 0 and finite, got {s}"))
    }
}

/// A seed: an integer in `[0, 2^64)`.
pub fn seed(s: &str) -> Result<u64, String> {
    let t = s.trim();
    let digits = |d: &str| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit());
    // `-0` is 0; any other negative integer is refused as negative.
    if let Some(d) = t.strip_prefix('-').filter(|d| digits(d)) {
        if d.chars().all(|c| c == '0') {
            return Ok(0);
        }
        return Err(format!("a seed must be >= 0, got {s}"));
    }
    t.parse::<u64>().map_err(|_| format!("a seed is an integer in [0, 2^64), got {s:?}"))
}

/// A progress bar on stderr for `len` steps: drawn only on a terminal (indicatif hides it
/// when stderr is piped or redirected).
pub fn progress(len: u64, message: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len}, {elapsed} elapsed, eta {eta}")
    {
        bar.set_style(style);
    }
    bar.set_message(message.to_string());
    bar
}

/// A point of any dimension: `x,y` on the plane, `x,y,z` on a 3-D map (finite numbers).
#[derive(Debug, Clone, PartialEq)]
pub struct Coords(pub Vec<f32>);

impl Coords {
    /// The point on the plane; `flag` names the option in the error.
    pub fn plane(&self, flag: &str) -> Result<Point, String> {
        match self.0.as_slice() {
            [x, y] => Ok(Point::new(*x, *y)),
            v => Err(format!("{flag} takes x,y on a 2-D map, got {} numbers", v.len())),
        }
    }

    /// The point in `D` dimensions; `flag` names the option in the error.
    pub fn voxel<const D: usize>(&self, flag: &str) -> Result<[f32; D], String> {
        <[f32; D]>::try_from(self.0.as_slice())
            .map_err(|_| format!("{flag} takes {D} numbers on a {D}-D map, got {}", self.0.len()))
    }
}

impl std::fmt::Display for Coords {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let parts: Vec<String> = self.0.iter().map(|x| x.to_string()).collect();
        f.write_str(&parts.join(","))
    }
}

/// A point `x,y` (or `x,y,z`, ...: 2 to 8 finite numbers).
pub fn coords(s: &str) -> Result<Coords, String> {
    if !s.contains(',') {
        return Err(format!("expected x,y (or x,y,z on a 3-D map), got {s:?}"));
    }
    let v = s
        .split(',')
        .map(|a| a.trim().parse::<f32>().map_err(|_| format!("bad number {a:?} in {s:?}")))
        .collect::<Result<Vec<f32>, String>>()?;
    if v.iter().any(|x| !x.is_finite()) {
        return Err(format!("coordinates must be finite, got {s:?}"));
    }
    if v.len() > qrrt_kernel::voxel::MAX_DIM {
        return Err(format!("at most {} coordinates, got {}", qrrt_kernel::voxel::MAX_DIM, v.len()));
    }
    Ok(Coords(v))
}

/// A 2 x 2 matrix `m11,m12,m21,m22` of finite numbers.
pub fn mat2(s: &str) -> Result<[[f32; 2]; 2], String> {
    let v: Vec<f32> = s
        .split(',')
        .map(|x| x.trim().parse::<f32>().map_err(|_| format!("bad number {x:?} in matrix {s:?}")))
        .collect::<Result<_, _>>()?;
    match v.as_slice() {
        [a, b, c, d] if v.iter().all(|x| x.is_finite()) => Ok([[*a, *b], [*c, *d]]),
        _ => Err(format!("a matrix is 4 finite numbers m11,m12,m21,m22, got {s:?}")),
    }
}

/// The oracle's plant and controller (SPEC 2); each matrix row-major as `m11,m12,m21,m22`.
#[derive(clap::Args, Debug, Clone)]
pub struct SystemArgs {
    /// State matrix A (default: the paper's -1.5,-2,1,3).
    #[arg(long = "a", value_parser = mat2, allow_hyphen_values = true)]
    pub a: Option<[[f32; 2]; 2]>,
    /// Input matrix B (default: 0.5,0.25,0,1).
    #[arg(long = "b", value_parser = mat2, allow_hyphen_values = true)]
    pub b: Option<[[f32; 2]; 2]>,
    /// Feedback gain K (default: 1.9,-7.5,1,7).
    #[arg(long = "k", value_parser = mat2, allow_hyphen_values = true)]
    pub k: Option<[[f32; 2]; 2]>,
}

impl SystemArgs {
    /// The system with the paper's matrices where none was given.
    pub fn system(&self) -> LtiSystem {
        let p = LtiSystem::PAPER;
        LtiSystem { a: self.a.unwrap_or(p.a), b: self.b.unwrap_or(p.b), k: self.k.unwrap_or(p.k) }
    }

    /// Whether any matrix was given.
    pub fn given(&self) -> bool {
        self.a.is_some() || self.b.is_some() || self.k.is_some()
    }
}

/// The random-lattice model (SPEC 1).
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum GeneratorArg {
    /// Exactly round(r W H) blocked cells.
    Exact,
    /// Each cell blocked with probability r.
    Bernoulli,
    /// What the authors' code ran: floor(r W H) blocked cells, never the corners (0, 0) and
    /// (W-1, H-1).
    Authors,
}

impl From<GeneratorArg> for Generator {
    fn from(g: GeneratorArg) -> Self {
        match g {
            GeneratorArg::Exact => Generator::Exact,
            GeneratorArg::Bernoulli => Generator::Bernoulli,
            GeneratorArg::Authors => Generator::Authors,
        }
    }
}

/// `K/N` with 1 <= K <= N.
pub fn shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("a shard is K/N with 1 <= K <= N (for example 3/8), got {s:?}");
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// Eq. (pstar) coefficients from a JSON file `{"a": .., "b": .., "c": .., "d": .., "f": ..}`
/// (what `qrrt report` writes to `lti_coefficients.json`), for `--rule fitted`.
pub fn load_coefficients(path: &std::path::Path) -> Result<qrrt_kernel::theory::PStarCoefficients, Failure> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let get = |k: &str| -> Result<f32, Failure> {
        let x = v.get(k).and_then(serde_json::Value::as_f64).ok_or_else(|| {
            format!(
                "{}: needs a number \"{k}\" (the file holds a, b, c, d and f of Eq. pstar)",
                path.display()
            )
        })?;
        if x.is_finite() {
            Ok(x as f32)
        } else {
            Err(format!("{}: \"{k}\" is not finite", path.display()).into())
        }
    };
    Ok(qrrt_kernel::theory::PStarCoefficients {
        a: get("a")?,
        b: get("b")?,
        c: get("c")?,
        d: get("d")?,
        f: get("f")?,
    })
}

/// Put the coefficients of `--coefficients FILE` into every `fitted` rule; refuse the file
/// when no rule is `fitted`.
pub fn with_coefficients(
    rules: &mut [qrrt_harness::planning::QrrtRule],
    file: Option<&std::path::Path>,
) -> Result<(), Failure> {
    use qrrt_harness::planning::QrrtRule;
    let Some(path) = file else { return Ok(()) };
    if !rules.iter().any(|r| matches!(r, QrrtRule::Fitted(_))) {
        return Err("--coefficients applies to --rule fitted only".into());
    }
    let c = load_coefficients(path)?;
    for r in rules.iter_mut().filter(|r| matches!(r, QrrtRule::Fitted(_))) {
        *r = QrrtRule::Fitted(Some(c));
    }
    Ok(())
}

/// A worker pool of `jobs` threads (`None`: one per core), for `--jobs`.
pub fn pool(jobs: Option<u64>) -> Result<rayon::ThreadPool, Failure> {
    Ok(rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0) as usize)
        .build()
        .map_err(|e| format!("cannot start worker threads: {e}"))?)
}
