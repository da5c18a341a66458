//! Host drivers for the kernel's QAA simulator: `qrrt grover`, `qrrt theory`, and the
//! Grover-iterate bandwidth benchmark.

use crate::reference::quantum as refq;
use crate::stats::median;
use qrrt_kernel::quantum::{words_for, Amp, BornSampler, MarkedSet, StateVector, MAX_QUBITS};
use qrrt_kernel::theory::{self, PStarCoefficients};
use qrrt_kernel::Rng;
use serde::Serialize;
use std::time::Instant;

/// Largest register the host CLI simulates.
pub const HOST_MAX_QUBITS: u32 = 24;

/// How many iterates to apply.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Iterations {
    /// A fixed count.
    Fixed(u32),
    /// `floor(pi/4 sqrt(N/m))`, Eq. (imax).
    Optimal,
}

impl std::str::FromStr for Iterations {
    type Err = QuantumError;
    fn from_str(s: &str) -> Result<Self, QuantumError> {
        if s == "optimal" {
            return Ok(Iterations::Optimal);
        }
        s.parse::<u32>().map(Iterations::Fixed).map_err(|_| QuantumError::Iterations(s.to_string()))
    }
}

/// Why a Grover run, a bandwidth measurement or a theory query was refused.
#[derive(Debug, thiserror::Error)]
pub enum QuantumError {
    /// `--iterations` neither a count nor `optimal`.
    #[error("--iterations must be an integer or `optimal`, got {0:?}")]
    Iterations(String),
    /// A database over the host's capacity.
    #[error("--qubits {0} is over this build's capacity of {HOST_MAX_QUBITS}")]
    OverCapacity(u32),
    /// A bandwidth measurement over the host's capacity.
    #[error("--qubits {0} is over {HOST_MAX_QUBITS}")]
    BandwidthOver(u32),
    /// A theory database over `2^62`.
    #[error("--qubits {0} is too large (at most 62)")]
    TheoryQubits(u32),
    /// More marked entries than the database holds.
    #[error("--marked {marked} exceeds the database size 2^{qubits} = {n}")]
    MarkedOver {
        /// `m`.
        marked: u64,
        /// `n`.
        qubits: u32,
        /// `2^n`.
        n: u64,
    },
    /// A theory `m` outside `[1, 2^n]`.
    #[error("--marked must be in [1, 2^{qubits} = {n}], got {marked}")]
    MarkedRange {
        /// `m`.
        marked: u64,
        /// `n`.
        qubits: u32,
        /// `2^n`.
        n: u64,
    },
    /// `--iterations optimal` without a marked entry.
    #[error("--iterations optimal needs --marked >= 1")]
    OptimalNeedsMarked,
    /// Too many shots.
    #[error("--shots {0}: at most {max} per run", max = crate::limits::MAX_SHOTS)]
    Shots(u64),
    /// A concentration outside [0, 1].
    #[error("--concentration must be in [0, 1], got {0}")]
    Concentration(f32),
    /// A size that is not positive.
    #[error("--size must be positive, got {0}")]
    Size(f32),
    /// An equation outside its domain: the equation, its arguments, the reason.
    #[error("{equation} at {arguments}: {source}")]
    Refusal {
        /// The equation's name.
        equation: String,
        /// The arguments it was asked at.
        arguments: String,
        /// The kernel's reason.
        source: theory::TheoryError,
    },
    /// A run over the work limit.
    #[error(transparent)]
    Limit(#[from] crate::limits::LimitError),
    /// A kernel error, with its own message.
    #[error(transparent)]
    Kernel(#[from] qrrt_kernel::Error),
}

crate::from_kernel!(QuantumError);

/// What `qrrt grover --json` prints.
#[derive(Debug, Serialize)]
pub struct GroverReport {
    /// `n`.
    pub qubits: u32,
    /// `m`.
    pub marked: u64,
    /// `k`.
    pub iterations: u32,
    /// Closed form `sin^2((2k+1) theta)` in `f64`.
    pub p_theory: f64,
    /// The kernel's `f32` state vector: the Born probability of a marked entry (the marked
    /// sum over the total, so the `f32` norm drift cancels), at most 1.
    pub p_statevector: f64,
    /// The state's total probability `sum |a_i|^2` as the `f32` state vector holds it.
    pub norm: f32,
    /// Shots that measured a marked entry, over all shots.
    pub success_frequency: f64,
    /// Shots.
    pub shots: u64,
    /// Oracle calls: `k` per shot (each shot re-prepares the state); 0 without shots.
    pub oracle_calls: u64,
    /// Oracle calls of one preparation.
    pub oracle_calls_per_shot: u64,
    /// Classical evaluations the simulator made to build the phase mask (`N`).
    pub oracle_evaluations: u64,
    /// Seed.
    pub seed: u64,
    /// Wall time of the `k` iterates alone (from `W|0>`, without marking, allocation or
    /// shots), in seconds: what `bench/aer` compares with Qiskit Aer. Differs between runs.
    pub iterate_seconds: f64,
}

/// Run `qrrt grover`: `m` distinct marked entries drawn with the seed (Floyd sampling), `k`
/// iterates on the `f32` state vector, `shots` Born-rule measurements of that state (one
/// `O(N)` preparation, then `O(log N)` per shot; the same shots as the kernel's linear
/// `measure`). Runs over the limits of [`crate::limits`] are refused before any work.
/// `progress(done, total)` is called as work proceeds: `total` counts the iterates plus one
/// unit per 2^20 shots.
pub fn grover(
    qubits: u32,
    marked: u64,
    iterations: Iterations,
    shots: u64,
    seed: u64,
    progress: &dyn Fn(u64, u64),
) -> Result<GroverReport, QuantumError> {
    if qubits > HOST_MAX_QUBITS.min(MAX_QUBITS) {
        return Err(QuantumError::OverCapacity(qubits));
    }
    let n = 1u64 << qubits;
    if marked > n {
        return Err(QuantumError::MarkedOver { marked, qubits, n });
    }
    let k = match iterations {
        Iterations::Fixed(k) => k,
        Iterations::Optimal if marked == 0 => return Err(QuantumError::OptimalNeedsMarked),
        Iterations::Optimal => theory::i_max(n as f32, marked as f32)?,
    };
    crate::limits::grover_work(k, qubits)?;
    if shots > crate::limits::MAX_SHOTS {
        return Err(QuantumError::Shots(shots));
    }
    let mut rng = Rng::seed_from_u64(seed);
    let mut words = vec![0u32; words_for(n as usize)];
    let mut set = MarkedSet::new(&mut words, n as usize)?;
    for j in (n - marked)..n {
        let t = rng.below(j + 1)? as usize;
        let pick = if set.contains(t) { j as usize } else { t };
        set.insert(pick)?;
    }
    let mut buf = vec![Amp::new(0.0, 0.0); n as usize];
    let mut state = StateVector::new(&mut buf, qubits)?;
    const SHOT_CHUNK: u64 = 1 << 20;
    let total = u64::from(k) + shots.div_ceil(SHOT_CHUNK);
    let t = std::time::Instant::now();
    state.grover_observed(&set, k, |j| progress(u64::from(j), total))?;
    let iterate_seconds = t.elapsed().as_secs_f64();
    let p = state.probability(&set)?;
    let norm = state.norm_sqr();
    let mut hits = 0u64;
    if shots > 0 {
        let mut cum = vec![0.0f64; n as usize];
        let sampler = BornSampler::new(&state, &mut cum)?;
        for s in 0..shots {
            hits += u64::from(set.contains(sampler.sample(&mut rng)));
            if (s + 1) % SHOT_CHUNK == 0 {
                progress(u64::from(k) + (s + 1) / SHOT_CHUNK, total);
            }
        }
    }
    Ok(GroverReport {
        qubits,
        marked,
        iterations: k,
        p_theory: if marked == 0 { 0.0 } else { refq::grover_probability(n as f64, marked as f64, k) },
        p_statevector: f64::from(p),
        iterate_seconds,
        norm,
        success_frequency: if shots == 0 { 0.0 } else { hits as f64 / shots as f64 },
        shots,
        oracle_calls: u64::from(k) * shots,
        oracle_calls_per_shot: u64::from(k),
        oracle_evaluations: n,
        seed,
    })
}

/// An `f32` as the JSON number of its shortest round-trip decimal (not its `f64` widening:
/// `0.55f32` prints as `0.55`, not `0.550000011920929`).
fn num(x: f32) -> serde_json::Value {
    x.to_string().parse::<f64>().map(serde_json::Value::from).unwrap_or(serde_json::Value::Null)
}

/// A theory refusal that names the equation and the arguments it was asked at,
/// then the kernel's reason.
fn refusal(equation: &str, arguments: &str, source: theory::TheoryError) -> QuantumError {
    QuantumError::Refusal { equation: equation.into(), arguments: arguments.into(), source }
}

/// `x` in a short form: scientific notation below 1e-4 and from 1e6 on (Display writes a
/// subnormal with 40 zeros).
fn compact(x: f32) -> String {
    let a = x.abs();
    if a != 0.0 && !(1e-4..1e6).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// `qrrt theory --qubits n --marked m`. A value outside its equation's domain is `null`, with
/// the reason in `notes`.
pub fn theory_database(qubits: u32, marked: u64) -> Result<serde_json::Value, QuantumError> {
    if qubits > 62 {
        return Err(QuantumError::TheoryQubits(qubits));
    }
    let n = 1u64 << qubits;
    if marked == 0 || marked > n {
        return Err(QuantumError::MarkedRange { marked, qubits, n });
    }
    let (nf, mf) = (n as f32, marked as f32);
    let at = format!("N = {n}, m = {marked}");
    let e = |eq: &str, r: Result<f32, theory::TheoryError>| r.map(num).map_err(|err| refusal(eq, &at, err));
    let i_max = theory::i_max(nf, mf).map_err(|err| refusal("Eq. imax", &at, err))?;
    let fraction = marked as f64 / n as f64;
    let mut notes = Vec::new();
    // The paper fitted its linear P^(E) over m/N in (0.04, 0.75) only.
    let p_e_linear = if fraction > 0.04 && fraction < 0.75 {
        e("the linear fit of Eq. ThmPE", theory::p_e_linear(mf / nf))?
    } else {
        notes.push(format!(
            "p_e_linear: the paper's linear fit of Eq. ThmPE holds for m/N in (0.04, 0.75); m/N = {fraction} is outside"
        ));
        serde_json::Value::Null
    };
    Ok(serde_json::json!({
        "qubits": qubits,
        "database": n,
        "marked": marked,
        "fraction": fraction,
        "i_max": i_max,
        "i_max_exact": e("Eq. imaxexact", theory::i_max_exact(nf, mf))?,
        "p_success_at_i_max": e("Eq. Ec", theory::success_probability(nf, mf, i_max))?,
        "p_e": e("Theorem 1, Eq. ThmPE", theory::p_e(nf, mf))?,
        "p_e_linear": p_e_linear,
        "classical_expected_calls": n as f64 / marked as f64 / 2.0,
        "notes": notes,
    }))
}

/// `qrrt theory --concentration r --size L [--nodes M] [--q Q --v V] [--oracle-budget NX]`.
pub fn theory_lattice(
    r: f32,
    size: f32,
    nodes: Option<u32>,
    q: f32,
    v: f32,
    oracle_budget: Option<f32>,
) -> Result<serde_json::Value, QuantumError> {
    if !(0.0..=1.0).contains(&r) {
        return Err(QuantumError::Concentration(r));
    }
    if size.is_nan() || size <= 0.0 {
        return Err(QuantumError::Size(size));
    }
    let at = format!("r = {}, L = {}", compact(r), compact(size));
    let e = |eq: &str, r: Result<f32, theory::TheoryError>| r.map(num).map_err(|err| refusal(eq, &at, err));
    let mut notes: Vec<String> = Vec::new();
    // Eq. pstar is a fitted logistic model of a share: above 1 it is no probability.
    let share = |notes: &mut Vec<String>, name: &str, value: f32, what: &str| -> serde_json::Value {
        if (0.0..=1.0).contains(&value) {
            num(value)
        } else {
            notes.push(format!(
                "{name}: {what} gives {value} at r = {r}, L = {size}: above 1, not a probability (outside the model)"
            ));
            serde_json::Value::Null
        }
    };
    let p_star_f =
        theory::p_star(r, size, PStarCoefficients::PAPER).map_err(|err| refusal("Eq. pstar", &at, err))?;
    let p_star_ref_f = theory::p_star(r, size, PStarCoefficients::REFERENCE)
        .map_err(|err| refusal("Eq. pstar (the code's coefficients)", &at, err))?;
    let p_star = share(&mut notes, "p_star", p_star_f, "Eq. pstar (paper coefficients)");
    let p_star_ref =
        share(&mut notes, "p_star_reference", p_star_ref_f, "Eq. pstar (the code's coefficients)");
    let valid = |p: f32| (0.0..=1.0).contains(&p);
    let iters = |p: f32| {
        if valid(p) {
            serde_json::json!(theory::iterations_for_share(p))
        } else {
            serde_json::Value::Null
        }
    };
    let mut out = serde_json::json!({
        "concentration": num(r),
        "size": num(size),
        "p_star": p_star,
        "p_star_reference": p_star_ref,
        "iterations_paper": iters(p_star_f),
        "iterations_reference": iters(p_star_ref_f),
        // Eq. (imax) and Theorem 1's P(E) for a database whose marked share is p*.
        "i_max": iters(p_star_f),
        "p_e": if valid(p_star_f) { e("Theorem 1, Eq. ThmPE at m/N = p*", theory::p_e(1.0, p_star_f))? } else { serde_json::Value::Null },
    });
    if r > 0.0 {
        out["p_e_lim"] = serde_json::json!(e("Theorem 1, Eq. ThmPEupper", theory::p_e_lim(r))?);
        out["p_g_lim"] = serde_json::json!(e(
            &format!("Proposition 1, Eq. limG (q = {q}, v = {v})"),
            theory::p_g_lim(r, q, v)
        )?);
        out["q"] = num(q);
        out["v"] = num(v);
        notes.push(format!(
            "p_e_lim: Eq. ThmPEupper as printed puts r = {r} in place of m/N, although the reachable share is at most 1 - r = {}",
            1.0 - r
        ));
    }
    if let Some(m) = nodes {
        out["nodes"] = serde_json::json!(m);
        let at_m = format!("{at}, M = {m}");
        let p2 = theory::p2_star(r, size, m, PStarCoefficients::PAPER)
            .map_err(|err| refusal("Theorem 2 (p2*)", &at_m, err))?;
        let p2_ref = theory::p2_star(r, size, m, PStarCoefficients::REFERENCE)
            .map_err(|err| refusal("Theorem 2 (p2*, the code's coefficients)", &at_m, err))?;
        out["p2_star"] = share(&mut notes, "p2_star", p2, "Theorem 2 (paper coefficients)");
        out["p2_star_reference"] =
            share(&mut notes, "p2_star_reference", p2_ref, "Theorem 2 (the code's coefficients)");
        if r > 0.0 {
            out["p_f_bound"] = serde_json::json!(e(
                &format!("Theorem 1, Eq. ThmAtLeastOnce (M = {m})"),
                theory::p_f_bound(r, m)
            )?);
            out["p_fstar_bound"] = serde_json::json!(e(
                &format!("Proposition 1, Eqs. Fstar1-2 (M = {m}, q = {q}, v = {v})"),
                theory::p_fstar_bound(r, q, v, m)
            )?);
        }
    }
    if let Some(nx) = oracle_budget {
        out["oracle_budget"] = num(nx);
        out["l1_distance"] = serde_json::json!(e(
            &format!("Eq. L1inverse (N_X = {})", compact(nx)),
            theory::l1_distance(r, nx)
        )?);
    }
    out["notes"] = serde_json::json!(notes);
    Ok(out)
}

/// One line of the bandwidth benchmark.
#[derive(Debug, Serialize)]
pub struct BandwidthReport {
    /// `n`.
    pub qubits: u32,
    /// Buffer bytes.
    pub bytes: usize,
    /// Median seconds of one `memcpy` of the buffer.
    pub memcpy_s: f64,
    /// Median seconds of the first Grover iterate after the Walsh-Hadamard start (what
    /// Algorithm 2 does for every database: one fused pass).
    pub iterate_s: f64,
    /// Median seconds of one Grover iterate on an arbitrary state (a signed-sum pass plus
    /// the fused pass).
    pub iterate_general_s: f64,
    /// Median seconds per iterate inside a run of `batch` iterates (one fused pass each).
    pub iterate_in_batch_s: f64,
    /// Iterates per batch.
    pub batch: u32,
    /// `memcpy_s / iterate_s`: the iterate's share of memcpy bandwidth.
    pub ratio_single: f64,
    /// `memcpy_s / iterate_general_s`.
    pub ratio_general: f64,
    /// Memory-copy bandwidth: bytes read plus bytes written per second (`2 B / memcpy_s`).
    pub memcpy_gb_s: f64,
    /// The iterate after `W|0>`: one read-modify-write pass, `2 B / iterate_s`.
    pub iterate_gb_s: f64,
    /// An iterate on an arbitrary state: a read pass and a read-modify-write pass,
    /// `3 B / iterate_general_s`.
    pub iterate_general_gb_s: f64,
    /// In a batch: `(B + 2 B batch) / batch` bytes per iterate.
    pub iterate_in_batch_gb_s: f64,
    /// `memcpy_s / iterate_in_batch_s`.
    pub ratio_batch: f64,
}

/// Time one Grover iterate on `2^qubits` amplitudes against a `memcpy` of the same buffer,
/// interleaving the measurements `reps` times and taking medians.
pub fn bandwidth(qubits: u32, reps: usize, batch: u32) -> Result<BandwidthReport, QuantumError> {
    if qubits > HOST_MAX_QUBITS {
        return Err(QuantumError::BandwidthOver(qubits));
    }
    let n = 1usize << qubits;
    let mut words = vec![0u32; words_for(n)];
    let mut set = MarkedSet::new(&mut words, n)?;
    let mut rng = Rng::seed_from_u64(1);
    for _ in 0..(n / 8).max(1) {
        let i = rng.below(n as u64)? as usize;
        set.insert(i)?;
    }
    let mut buf = vec![Amp::new(0.0, 0.0); n];
    let mut copy = vec![Amp::new(1.0, 0.0); n];
    let mut state = StateVector::new(&mut buf, qubits)?;
    let (mut tc, mut ti, mut tg, mut tb) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..reps.max(1) {
        let t = Instant::now();
        copy.copy_from_slice(state.amplitudes());
        tc.push(t.elapsed().as_secs_f64());
        std::hint::black_box(&copy);
        state.uniform();
        let t = Instant::now();
        state.grover(&set, 1)?;
        ti.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        state.grover(&set, 1)?;
        tg.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        state.grover(&set, batch)?;
        tb.push(t.elapsed().as_secs_f64() / f64::from(batch.max(1)));
    }
    let (c, i, g, b) = (median(tc), median(ti), median(tg), median(tb));
    let bytes = (n * std::mem::size_of::<Amp>()) as f64;
    let per_batch = (bytes + 2.0 * bytes * f64::from(batch.max(1))) / f64::from(batch.max(1));
    Ok(BandwidthReport {
        qubits,
        bytes: n * std::mem::size_of::<Amp>(),
        memcpy_s: c,
        iterate_s: i,
        iterate_general_s: g,
        iterate_in_batch_s: b,
        batch,
        ratio_single: c / i,
        ratio_general: c / g,
        memcpy_gb_s: 2.0 * bytes / c / 1e9,
        iterate_gb_s: 2.0 * bytes / i / 1e9,
        iterate_general_gb_s: 3.0 * bytes / g / 1e9,
        iterate_in_batch_gb_s: per_batch / b / 1e9,
        ratio_batch: c / b,
    })
}
