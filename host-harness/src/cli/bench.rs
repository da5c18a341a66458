//! `qrrt bench plan`, `qrrt bench grover`, `qrrt bench nearest` and `qrrt bench voxel`: real
//! work timed against a baseline measured in the same run.

use super::emitln;
use super::Failure;
use clap::{Args, Subcommand};
use qrrt_harness::jobs::experiment::{case_seed, make_case, run_planner};
use qrrt_harness::planning::{PlanRequest, QrrtRule};
use qrrt_harness::quantum;
use qrrt_harness::stats::median;
use std::process::ExitCode;

#[derive(Args)]
pub struct BenchArgs {
    #[command(subcommand)]
    command: BenchCommand,
}

mod voxel;

#[derive(Subcommand)]
enum BenchCommand {
    /// The exact walk's time per cell crossed at D = 2, 3 and 4 (the voxel oracle) against the
    /// plane's exact walk, the baseline, on empty lattices of about 65,536 cells.
    Voxel {
        /// Uniform pairs per lattice (1 to 10^6).
        #[arg(long, default_value_t = 20_000, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
        pairs: u64,
        /// Passes over the pairs; the best is reported (1 to 100).
        #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=100))]
        reps: u32,
        /// Seed.
        #[arg(long, default_value_t = 7, value_parser = super::args::seed, allow_hyphen_values = true)]
        seed: u64,
    },
    /// Median time per planning case, q-RRT and RRT, at the paper's configuration.
    Plan {
        /// Cases (1 to 100000).
        #[arg(long, default_value_t = 50, value_parser = clap::value_parser!(u64).range(1..=100_000))]
        cases: u64,
        /// Concentration.
        #[arg(long, default_value_t = 0.55, value_parser = super::args::probability, allow_hyphen_values = true)]
        r: f32,
        /// Seed.
        #[arg(long, default_value_t = 7, value_parser = super::args::seed, allow_hyphen_values = true)]
        seed: u64,
    },
    /// One Grover iterate versus a memcpy of the same 2^n-amplitude buffer.
    Grover {
        /// Qubits n.
        #[arg(long, default_value_t = 20)]
        qubits: u32,
        /// Interleaved repetitions (1 to 10000; medians are reported).
        #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u64).range(1..=10_000))]
        reps: u64,
        /// Iterates per batch for the amortised figure (1 to 1000).
        #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=1000))]
        batch: u32,
    },
    /// Cost against each dimension of the work (n, L, M, and Grover's N) with fitted
    /// exponents and R², and log-log plots in --out.
    Growth {
        /// Small ranges and one case per point (a check of the machinery, about 10 s).
        #[arg(long)]
        quick: bool,
        /// Output folder for growth.json, growth.txt and the plots.
        #[arg(long, default_value = "out/growth")]
        out: std::path::PathBuf,
    },
    /// Run one fixed workload once and print its result (for `bench/instructions/run`, which
    /// counts its instructions under valgrind's callgrind: only the `instr_*` function).
    Workload {
        /// Which workload.
        #[arg(value_enum)]
        name: WorkloadArg,
    },
    /// Nearest-parent query time against tree size: the bucket index versus the linear scan
    /// (the baseline), on a square map, trees of uniform random nodes growing in buffers for
    /// 65,536 nodes.
    Nearest {
        /// Map side in cells.
        #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..=4096))]
        side: u32,
        /// Queries per tree size (1 to 10^6).
        #[arg(long, default_value_t = 20_000, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
        queries: u64,
        /// Seed.
        #[arg(long, default_value_t = 7, value_parser = super::args::seed, allow_hyphen_values = true)]
        seed: u64,
    },
}

/// The fixed workloads `bench/instructions/run` counts under callgrind.
#[derive(Clone, Copy, clap::ValueEnum)]
enum WorkloadArg {
    /// One q-RRT case at the paper's configuration (L = 72, r = 0.55, M = 11, n = 9,
    /// `reference` rule).
    QrrtPaper,
    /// One classical RRT case on the same lattice (M = 11).
    Rrt,
    /// 1,000 oracle queries on the same lattice (half of them near their parent).
    #[value(name = "oracle-1000")]
    Oracle1000,
    /// Four Grover iterates at n = 16, m = 5, from W|0>.
    #[value(name = "grover-16")]
    Grover16,
}

/// Tree sizes of `bench nearest`: 16, 64, ..., 65,536.
const NEAREST_SIZES: [usize; 7] = [16, 64, 256, 1024, 4096, 16384, 65536];

mod instr {
    //! The counted workloads: each `instr_*` function is the whole measured work (setup is
    //! outside it), not inlined, so callgrind's `--toggle-collect=*instr_*` counts it alone.
    use crate::cli::Failure;
    use qrrt_harness::io::maps::HostLattice;
    use qrrt_harness::jobs::experiment::make_case;
    use qrrt_kernel::grid::sample::uniform_point;
    use qrrt_kernel::grid::Grid;
    use qrrt_kernel::oracle::{LtiOracle, LtiSystem, Reachability};
    use qrrt_kernel::planner::qrrt::{self, QrrtBuffers, QrrtConfig};
    use qrrt_kernel::planner::rrt::{self, RrtConfig};
    use qrrt_kernel::planner::rules::Environment;
    use qrrt_kernel::planner::{PlanStats, Tree};
    use qrrt_kernel::quantum::{words_for, Amp, MarkedSet, StateVector};
    use qrrt_kernel::{Point, Rng};

    /// The paper's lattice and start (seed 7).
    pub fn case() -> Result<(HostLattice, Point), Failure> {
        Ok(make_case(72, 0.55, 7)?)
    }

    #[inline(never)]
    pub fn instr_qrrt_paper(lattice: &HostLattice, start: Point) -> Result<PlanStats, Failure> {
        let env = Environment { concentration: 0.55, length: 72.0 };
        let cfg = QrrtConfig::paper(env);
        let mut buffers = Box::new(QrrtBuffers::<512, { words_for(512) }>::new());
        let mut oracle = LtiOracle::new(lattice, &LtiSystem::PAPER)?;
        let mut tree = Tree::<11>::new(start);
        Ok(qrrt::plan(&mut oracle, &cfg, buffers.workspace(), &mut tree, &mut Rng::seed_from_u64(8))?)
    }

    #[inline(never)]
    pub fn instr_rrt(lattice: &HostLattice, start: Point) -> Result<PlanStats, Failure> {
        let mut oracle = LtiOracle::new(lattice, &LtiSystem::PAPER)?;
        let mut tree = Tree::<11>::new(start);
        Ok(rrt::plan(&mut oracle, &RrtConfig::paper(), &mut tree, &mut Rng::seed_from_u64(9))?)
    }

    /// 1,000 (parent, target) pairs: parents at free-cell centres, targets uniform or within
    /// 3 cells.
    pub fn pairs(lattice: &HostLattice) -> Vec<(Point, Point)> {
        let mut rng = Rng::seed_from_u64(10);
        let (w, h) = (lattice.width(), lattice.height());
        let mut out = Vec::with_capacity(1000);
        for i in 0..100_000u32 {
            if out.len() == 1000 {
                break;
            }
            let p = uniform_point(w, h, &mut rng);
            let (cx, cy) = (p.x as i64, p.y as i64);
            if !lattice.is_free(cx, cy) {
                continue;
            }
            let t = if i % 2 == 0 {
                uniform_point(w, h, &mut rng)
            } else {
                let d = uniform_point(6, 6, &mut rng);
                Point::new(
                    (p.x + d.x - 3.0).clamp(0.0, w as f32 - 0.01),
                    (p.y + d.y - 3.0).clamp(0.0, h as f32 - 0.01),
                )
            };
            out.push((p, t));
        }
        out
    }

    #[inline(never)]
    pub fn instr_oracle_1000(lattice: &HostLattice, pairs: &[(Point, Point)]) -> Result<usize, Failure> {
        let mut oracle = LtiOracle::new(lattice, &LtiSystem::PAPER)?;
        let mut rng = Rng::seed_from_u64(11);
        let mut yes = 0;
        for &(p, t) in pairs {
            yes += usize::from(oracle.reachable(p, t, &mut rng)?);
        }
        Ok(yes)
    }

    #[inline(never)]
    pub fn instr_grover_16(buf: &mut [Amp], words: &mut [u32]) -> Result<f32, Failure> {
        let n = 1usize << 16;
        let mut set = MarkedSet::new(words, n)?;
        for i in 0..5 {
            set.insert((i * 9973) % n)?;
        }
        let mut sv = StateVector::new(buf, 16)?;
        sv.grover(&set, 4)?;
        Ok(sv.probability(&set)?)
    }
}

fn bench_growth(quick: bool, out: &std::path::Path) -> Result<(), Failure> {
    use qrrt_harness::jobs::growth;
    let cfg = if quick { growth::GrowthConfig::quick() } else { growth::GrowthConfig::full() };
    super::out_dir(out)?;
    let points = cfg.qubits.len() + cfg.sides.len() + cfg.nodes.len() + cfg.grover_qubits.len();
    let bar = super::args::progress(points as u64, "growth");
    let t = std::time::Instant::now();
    let series = growth::run(&cfg, &|label| {
        bar.set_message(format!("growth: {label}"));
        bar.inc(1);
    });
    bar.finish_and_clear();
    let series = series?;
    let table = growth::table(&series);
    let head = format!(
        "cost growth, one thread ({:.1} s): L = 72, r = 0.55, M = 11, n = 9, reference rule unless varied; \
         medians of {} cases (2 at n >= 18 and M > 1000)\n",
        t.elapsed().as_secs_f64(),
        cfg.cases
    );
    emitln(&format!("{head}{table}"))?;
    super::write_file(&out.join("growth.txt"), format!("{head}{table}").as_bytes())?;
    let json = serde_json::to_string_pretty(&series)?;
    super::write_file(&out.join("growth.json"), json.as_bytes())?;
    let files = growth::plot(&series, out)?;
    emitln(&format!("wrote {}/growth.txt, growth.json, {}", out.display(), files.join(", ")))
}

fn bench_workload(name: WorkloadArg) -> Result<(), Failure> {
    let (lattice, start) = instr::case()?;
    let line = match name {
        WorkloadArg::QrrtPaper => {
            let s = instr::instr_qrrt_paper(&lattice, start)?;
            format!(
                "qrrt-paper oracle_calls {} evaluations {} databases {}",
                s.oracle_calls, s.oracle_evaluations, s.databases
            )
        }
        WorkloadArg::Rrt => {
            let s = instr::instr_rrt(&lattice, start)?;
            format!("rrt oracle_calls {} samples {}", s.oracle_calls, s.samples)
        }
        WorkloadArg::Oracle1000 => {
            let pairs = instr::pairs(&lattice);
            format!(
                "oracle-1000 pairs {} reachable {}",
                pairs.len(),
                instr::instr_oracle_1000(&lattice, &pairs)?
            )
        }
        WorkloadArg::Grover16 => {
            let mut buf = vec![qrrt_kernel::quantum::Amp::new(0.0, 0.0); 1 << 16];
            let mut words = vec![0u32; qrrt_kernel::quantum::words_for(1 << 16)];
            format!("grover-16 iterates 4 p {}", instr::instr_grover_16(&mut buf, &mut words)?)
        }
    };
    emitln(&line)
}

fn bench_nearest(side: u32, queries: usize, seed: u64) -> Result<(), Failure> {
    use qrrt_kernel::grid::sample::uniform_point;
    use qrrt_kernel::planner::tree::linear_nearest;
    use qrrt_kernel::planner::{Metric, TreeStore};
    use qrrt_kernel::Rng;
    use std::hint::black_box;
    use std::time::Instant;
    emitln(&format!(
        "nearest parent (Euclidean) on a {side} x {side} map, {queries} uniform queries per size, one thread"
    ))?;
    emitln(&format!(
        "  {:>7} {:>14} {:>14} {:>9} {:>8}",
        "nodes M", "scan ns/query", "index ns/query", "speed-up", "agree"
    ))?;
    let mut rows = Vec::new();
    for &m in &NEAREST_SIZES {
        let mut rng = Rng::seed_from_u64(seed);
        // Buffers for the largest tree, as in a run that grows a tree toward 65,536 nodes: the
        // index is sized for the capacity, not for the M nodes it holds now.
        let mut buffers = qrrt_harness::trees::TreeBuffers::new(NEAREST_SIZES[6], side, side);
        let mut tree = buffers.tree(uniform_point(side, side, &mut rng))?;
        for i in 1..m {
            let parent = (i / 2) as u16;
            tree.push(uniform_point(side, side, &mut rng), parent)?;
        }
        let qs: Vec<_> = (0..queries).map(|_| uniform_point(side, side, &mut rng)).collect();
        // Interleave the two, three rounds each, and keep the fastest round of each.
        let (mut scan, mut index, mut agree) = (f64::INFINITY, f64::INFINITY, true);
        for _ in 0..3 {
            let t = Instant::now();
            let a: Vec<u16> =
                qs.iter().map(|&q| black_box(linear_nearest(tree.nodes(), q, Metric::L2))).collect();
            scan = scan.min(t.elapsed().as_secs_f64());
            let t = Instant::now();
            let b: Vec<u16> = qs.iter().map(|&q| black_box(tree.nearest(q, Metric::L2))).collect();
            index = index.min(t.elapsed().as_secs_f64());
            agree &= a == b;
        }
        let (ns_scan, ns_index) = (scan * 1e9 / queries as f64, index * 1e9 / queries as f64);
        emitln(&format!(
            "  {m:>7} {ns_scan:>14.1} {ns_index:>14.1} {:>8.1}x {:>8}",
            ns_scan / ns_index,
            if agree { "yes" } else { "NO" }
        ))?;
        rows.push((m as f64, ns_scan, ns_index));
        if !agree {
            return Err(format!("the index and the scan disagree at M = {m}").into());
        }
    }
    // The exponent of the least-squares power law over the sizes from `from` on.
    let fit = |pick: fn(&(f64, f64, f64)) -> f64, from: f64| {
        let pts: Vec<qrrt_harness::jobs::growth::GrowthPoint> = rows
            .iter()
            .filter(|r| r.0 >= from)
            .map(|r| qrrt_harness::jobs::growth::GrowthPoint { x: r.0, y: pick(r) })
            .collect();
        qrrt_harness::jobs::growth::fit(&pts).0
    };
    let from = qrrt_kernel::planner::tree::INDEX_FROM as f64;
    emitln(&format!(
        "  growth exponent (log-log fit of time per query against M): scan {:.2}, index {:.2} \
         (index from M = {from}, where it takes over from the scan: {:.2})",
        fit(|r| r.1, 0.0),
        fit(|r| r.2, 0.0),
        fit(|r| r.2, from)
    ))
}

fn bench_plan(cases: usize, r: f32, seed: u64) -> Result<(), Failure> {
    let q = PlanRequest::qrrt(11, 9, QrrtRule::Reference);
    let c = PlanRequest::rrt(11);
    let (mut tq, mut tc, mut calls_q, mut calls_c) = (Vec::new(), Vec::new(), 0u64, 0u64);
    let bar = super::args::progress(cases as u64, "bench plan cases");
    for case in 0..cases {
        let s = case_seed(seed, 0, case);
        let (lattice, start) = make_case(72, r, s)?;
        let (rq, sq) = run_planner(&lattice, start, r, &q, s.wrapping_add(10))?;
        let (rc, sc) = run_planner(&lattice, start, r, &c, s.wrapping_add(100))?;
        tq.push(sq);
        tc.push(sc);
        calls_q += rq.oracle_calls;
        calls_c += rc.oracle_calls;
        bar.inc(1);
    }
    bar.finish_and_clear();
    let (mq, mc) = (median(tq), median(tc));
    emitln(&format!(
        "paper configuration: L = 72, M = 11, n = 9, rule reference, r = {r}, {cases} cases, one thread"
    ))?;
    emitln(&format!(
        "  q-RRT  median {:8.3} ms per case   mean oracle calls {:8.1}",
        mq * 1e3,
        calls_q as f64 / cases as f64
    ))?;
    emitln(&format!(
        "  RRT    median {:8.3} ms per case   mean oracle calls {:8.1}",
        mc * 1e3,
        calls_c as f64 / cases as f64
    ))?;
    emitln(&format!("  q-RRT / RRT time ratio {:.2}", mq / mc))
}

fn bench_grover(qubits: u32, reps: usize, batch: u32) -> Result<(), Failure> {
    let r = quantum::bandwidth(qubits, reps, batch)?;
    emitln(&format!(
        "grover iterate, n = {} ({} MiB of Complex<f32>), medians of {reps} interleaved runs:",
        r.qubits,
        r.bytes >> 20
    ))?;
    emitln(&format!(
        "  {:<32} {:>9} {:>10} {:>12} {:>15}",
        "", "time", "time ratio", "bandwidth", "bandwidth ratio"
    ))?;
    let line = |name: &str, t: f64, gbs: f64| {
        emitln(&format!(
            "  {name:<32} {:>6.3} ms {:>10.2} {:>7.1} GB/s {:>15.2}",
            t * 1e3,
            r.memcpy_s / t,
            gbs,
            gbs / r.memcpy_gb_s
        ))
    };
    line("memcpy of the buffer (baseline)", r.memcpy_s, r.memcpy_gb_s)?;
    line("one iterate after W|0>", r.iterate_s, r.iterate_gb_s)?;
    line("one iterate, arbitrary state", r.iterate_general_s, r.iterate_general_gb_s)?;
    line(&format!("per iterate in a batch of {}", r.batch), r.iterate_in_batch_s, r.iterate_in_batch_gb_s)?;
    emitln(
        "  (bandwidth = bytes read + written per second: memcpy and the iterate after W|0> move 2 x buffer,\n   \
         an arbitrary-state iterate 3 x buffer: one read pass for the signed sum, one read-modify-write pass)",
    )?;
    emitln(&serde_json::to_string(&r)?)
}

pub fn run(a: BenchArgs) -> Result<ExitCode, Failure> {
    match a.command {
        BenchCommand::Plan { cases, r, seed } => bench_plan(cases as usize, r, seed)?,
        BenchCommand::Grover { qubits, reps, batch } => bench_grover(qubits, reps as usize, batch)?,
        BenchCommand::Nearest { side, queries, seed } => bench_nearest(side, queries as usize, seed)?,
        BenchCommand::Workload { name } => bench_workload(name)?,
        BenchCommand::Voxel { pairs, reps, seed } => voxel::run(pairs as usize, reps, seed)?,
        BenchCommand::Growth { quick, out } => bench_growth(quick, &out)?,
    }
    Ok(ExitCode::SUCCESS)
}
