//! Golden-output text: what the regression tests pin for each fixture lattice.
//!
//! Text a person can review: the lattice summary, every component's size, and the oracle's
//! answers on fixed pairs, each coordinate printed both as the shortest round-trip decimal and
//! as its `f32` bit pattern.

use crate::io::maps;
use qrrt_kernel::grid::components::label_components;
use qrrt_kernel::grid::sample::{clamp_half_open, point_in_cell, uniform_point};
use qrrt_kernel::grid::Grid;
use qrrt_kernel::oracle::{LtiOracle, LtiSystem};
use qrrt_kernel::{Point, Rng};
use std::fmt::Write;

/// Seed of the fixed oracle pairs in every golden file.
pub const PAIR_SEED: u64 = 20_230_101;
/// Oracle pairs per golden file.
pub const PAIRS: usize = 64;

/// Deterministic (parent, target) pairs on `lattice`: parent uniform in the free cells (any
/// cell if none is free), target uniform in `[0, W) x [0, H)`.
pub fn fixed_pairs<G: Grid + ?Sized>(lattice: &G, seed: u64, count: usize) -> Vec<(Point, Point)> {
    let mut rng = Rng::seed_from_u64(seed);
    let free: Vec<usize> = (0..lattice.cells()).filter(|&i| lattice.is_free_index(i)).collect();
    let w = lattice.width() as usize;
    (0..count)
        .map(|_| {
            let cell = if free.is_empty() {
                rng.below(lattice.cells() as u64).unwrap_or(0) as usize
            } else {
                free[rng.below(free.len() as u64).unwrap_or(0) as usize]
            };
            let c = ((cell % w) as u32, (cell / w) as u32);
            (point_in_cell(c, &mut rng), uniform_point(lattice.width(), lattice.height(), &mut rng))
        })
        .collect()
}

/// Deterministic pairs whose target lies near the parent: parent as in [`fixed_pairs`],
/// target uniform in the square `parent +- radius` intersected with the lattice. These
/// exercise long runs of free cells, where the walk order matters.
pub fn near_pairs<G: Grid + ?Sized>(
    lattice: &G,
    seed: u64,
    count: usize,
    radius: f32,
) -> Vec<(Point, Point)> {
    let mut rng = Rng::seed_from_u64(seed ^ 0x9e37_79b9_7f4a_7c15);
    let (w, h) = (lattice.width() as f32, lattice.height() as f32);
    let mut draw = |c: f32, hi: f32| {
        let lo = (c - radius).max(0.0);
        let top = (c + radius).min(hi);
        let v = lo + rng.unit_f32() * (top - lo);
        clamp_half_open(v, 0.0, hi)
    };
    fixed_pairs(lattice, seed, count)
        .into_iter()
        .map(|(p, _)| {
            let tx = draw(p.x, w);
            let ty = draw(p.y, h);
            (p, Point::new(tx, ty))
        })
        .collect()
}

/// The golden text for one fixture lattice.
pub fn golden_text<G: Grid + ?Sized>(name: &str, lattice: &G) -> String {
    let mut s = String::new();
    let st = maps::stats(lattice);
    let _ = writeln!(s, "# golden outputs of fixture `{name}`");
    let _ = writeln!(s, "# regenerate: BLESS=1 cargo test -p qrrt-tests --test golden");
    let _ = writeln!(s, "width {}\nheight {}\nblocked {}", st.width, st.height, st.blocked);
    let mut labels = vec![0u32; lattice.cells()];
    let mut sizes = vec![0u32; qrrt_kernel::grid::components::max_components(lattice.cells())];
    match label_components(lattice, &mut labels, &mut sizes) {
        Ok(c) => {
            let _ = writeln!(s, "components {}", c.count());
            let _ = writeln!(s, "largest {:?}", c.largest());
            let list: Vec<String> = c.sizes().iter().map(|v| v.to_string()).collect();
            let _ = writeln!(s, "sizes {}", list.join(" "));
        }
        Err(e) => {
            let _ = writeln!(s, "components error {e}");
        }
    }
    let _ = writeln!(s, "# oracle (paper system): px py tx ty -> answer, then the f32 bits");
    match LtiOracle::new(lattice, &LtiSystem::PAPER) {
        Ok(mut o) => {
            for (p, t) in fixed_pairs(lattice, PAIR_SEED, PAIRS) {
                let ans = match o.query(p, t) {
                    Ok(true) => "1".to_string(),
                    Ok(false) => "0".to_string(),
                    Err(e) => format!("error({e})"),
                };
                let _ = writeln!(
                    s,
                    "{} {} {} {} -> {ans}  [{:08x} {:08x} {:08x} {:08x}]",
                    p.x,
                    p.y,
                    t.x,
                    t.y,
                    p.x.to_bits(),
                    p.y.to_bits(),
                    t.x.to_bits(),
                    t.y.to_bits()
                );
            }
        }
        Err(e) => {
            let _ = writeln!(s, "oracle error {e}");
        }
    }
    s
}

/// Golden text of the quantum simulator: amplitudes (bits) after `k` iterates at a few
/// `(n, m, k)`, marked entries `i * 37 mod N`, plus seeded counting and BBHT outcomes.
pub fn qaa_golden_text() -> String {
    use qrrt_kernel::quantum::{bbht, counting, words_for, Amp, MarkedSet, StateVector};
    let mut s = String::new();
    let _ = writeln!(s, "# golden outputs of the f32 QAA simulator (marked entries i*37 mod N, i < m)");
    let _ = writeln!(s, "# regenerate: BLESS=1 cargo test -p qrrt-tests --test golden");
    for &(n, m, k) in &[(3u32, 1usize, 1u32), (5, 3, 2), (6, 10, 3), (9, 7, 8), (10, 5, 11)] {
        let big = 1usize << n;
        let mut words = vec![0u32; words_for(big)];
        let mut set = match MarkedSet::new(&mut words, big) {
            Ok(set) => set,
            Err(e) => return format!("marked set error {e}"),
        };
        for i in 0..m {
            let _ = set.insert((i * 37) % big);
        }
        let mut buf = vec![Amp::new(0.0, 0.0); big];
        let Ok(mut sv) = StateVector::new(&mut buf, n) else { return "state vector error".into() };
        let _ = sv.grover(&set, k);
        let p = sv.probability(&set).unwrap_or(f32::NAN);
        let _ = writeln!(s, "n {n} m {m} k {k} p {p} [{:08x}]", p.to_bits());
        let shown: Vec<String> =
            sv.amplitudes().iter().take(8).map(|a| format!("{:08x}", a.re.to_bits())).collect();
        let _ = writeln!(s, "  re[0..8] {}", shown.join(" "));
        let marked_amp = sv.amplitudes().first().map(|a| a.re).unwrap_or(f32::NAN);
        let _ = writeln!(s, "  marked a[0] {marked_amp} [{:08x}]", marked_amp.to_bits());
        let mut rng = Rng::seed_from_u64(u64::from(n) * 1000 + m as u64);
        let shots: Vec<String> =
            (0..8).map(|_| sv.measure(&mut rng).map(|i| i.to_string()).unwrap_or_default()).collect();
        let _ = writeln!(s, "  shots {}", shots.join(" "));
        let mut rng = Rng::seed_from_u64(7);
        match bbht::search(&mut sv, &set, 10_000, &mut rng) {
            Ok(o) => {
                let _ = writeln!(
                    s,
                    "  bbht {:?} calls {} iterates {}",
                    o.status, o.oracle_calls, o.grover_iterations
                );
            }
            Err(e) => {
                let _ = writeln!(s, "  bbht error {e}");
            }
        }
        match counting::count(big as u64, m as u64, 6, &mut rng) {
            Ok(c) => {
                let _ = writeln!(
                    s,
                    "  counting t=6 outcome {} estimate {} calls {}",
                    c.outcome, c.estimate, c.oracle_calls
                );
            }
            Err(e) => {
                let _ = writeln!(s, "  counting error {e}");
            }
        }
    }
    s
}

/// Plans pinned by the golden test: `(label, fixture lattice, request)`.
pub fn golden_plans() -> Vec<(&'static str, &'static str, crate::planning::PlanRequest)> {
    use crate::planning::{L1Request, PlanRequest, Planner, QfpsRequest, QrrtRule, TreeRequest};
    use qrrt_kernel::Point;
    let qrrt = |seed: u64, rule: QrrtRule, l1: L1Request| PlanRequest {
        seed,
        ..PlanRequest::qrrt(8, 6, rule).with_tree(|t| t.l1 = l1)
    };
    let qfps = |seed: u64, start: Point, goal: Point, deviation: f32| {
        let q = QfpsRequest { qubits: 6, deviation, ..QfpsRequest::to(goal) };
        PlanRequest { seed, start: Some(start), ..PlanRequest::new(Planner::Qfps(q)) }
    };
    let mut out = Vec::new();
    for lattice in ["gen-32-r30-s1", "gen-72-r55-s7"] {
        out.push(("qrrt-reference", lattice, qrrt(11, QrrtRule::Reference, L1Request::None)));
        out.push(("qrrt-exact", lattice, qrrt(12, QrrtRule::Exact, L1Request::None)));
        out.push(("qrrt-bbht", lattice, qrrt(13, QrrtRule::Bbht, L1Request::None)));
        out.push(("qrrt-l1-sphere", lattice, qrrt(14, QrrtRule::L1, L1Request::Distance(4.0))));
        let rrt = PlanRequest::new(Planner::Rrt(TreeRequest { nodes: 8, ..TreeRequest::default() }));
        out.push(("rrt", lattice, PlanRequest { seed: 15, ..rrt }));
    }
    out.push(("qfps", "gen-32-r30-s1", qfps(16, Point::new(2.5, 2.5), Point::new(12.5, 9.5), 3.0)));
    out.push(("qfps", "maze", qfps(17, Point::new(1.5, 1.5), Point::new(5.5, 1.5), 0.4)));
    out
}

/// Golden text of one plan: counters, then every node with its parent and float bits.
pub fn plan_golden_text(label: &str, lattice_name: &str, report: &crate::planning::PlanReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "== {label} on {lattice_name} (seed {}): status {} calls {} evaluations {} databases {} failed_checks {} samples {}",
        report.seed,
        report.status.as_str(),
        report.oracle_calls,
        report.oracle_evaluations,
        report.databases,
        report.failed_final_checks,
        report.samples
    );
    for (i, (n, p)) in report.nodes.iter().zip(&report.parents).enumerate() {
        let _ = writeln!(s, "{i} <- {p}: {} {} [{:08x} {:08x}]", n[0], n[1], n[0].to_bits(), n[1].to_bits());
    }
    s
}
