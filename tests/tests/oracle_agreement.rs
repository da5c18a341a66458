//! The kernel's f32 oracle against the f64 reference: at least 100,000 random pairs over at
//! least 20 lattices (r from 0.1 to 0.8, L from 8 to 128) plus every shared real map. Every
//! disagreement must be a near-tie (the curve within 1e-3 cells of a grid corner); the test
//! prints how many there were.

use qrrt_harness::agreement::{compare_oracle, paper, Agreement};
use qrrt_harness::io::maps;
use qrrt_kernel::grid::generate::{random_lattice, Generator};
use qrrt_kernel::oracle::{ClosedLoop, Method};
use qrrt_kernel::Rng;
use qrrt_tests::skip_without_shared_maps;

const SIZES: [u32; 5] = [8, 16, 32, 64, 128];
const RS: [f32; 5] = [0.1, 0.3, 0.45, 0.6, 0.8];

fn random_lattices(seed: u64) -> Vec<maps::HostLattice> {
    let mut rng = Rng::seed_from_u64(seed);
    let mut out = Vec::new();
    for &l in &SIZES {
        for &r in &RS {
            let mut lattice = maps::lattice(256, 257).unwrap();
            random_lattice(&mut lattice, l, l, r, Generator::Exact, &mut rng).unwrap();
            out.push(lattice);
        }
    }
    out
}

fn report(what: &str, a: &Agreement) {
    eprintln!(
        "{what}: {} pairs, {} reachable (reference), {} near-tie disagreements, {} real disagreements, {} kernel errors",
        a.pairs,
        a.reachable,
        a.near_ties,
        a.real.len(),
        a.kernel_errors
    );
}

/// The reference writes out its own copy of the paper's matrices (it shares no kernel code);
/// the two copies must hold the same numbers, and their closed loops the same `diag(-2.7, -4)`.
#[test]
fn reference_matrices_equal_the_kernels() {
    use qrrt_harness::reference::{paper_closed_loop, PAPER_A, PAPER_B, PAPER_K};
    use qrrt_kernel::oracle::LtiSystem;
    let kernel = LtiSystem::PAPER;
    let widen = |m: [[f32; 2]; 2]| m.map(|row| row.map(f64::from));
    // Each kernel entry against the reference's rounded to f32: a typo in either copy fails.
    for (name, k, r) in [("A", kernel.a, PAPER_A), ("B", kernel.b, PAPER_B), ("K", kernel.k, PAPER_K)] {
        assert_eq!(k, r.map(|row| row.map(|v| v as f32)), "{name}: kernel and reference differ");
    }
    let (k, r) = (widen(kernel.closed_loop()), paper_closed_loop());
    for i in 0..2 {
        for j in 0..2 {
            assert!(
                (k[i][j] - r[i][j]).abs() < 1e-6,
                "A - B K [{i}][{j}]: kernel {} reference {}",
                k[i][j],
                r[i][j]
            );
        }
    }
}

#[test]
fn exact_oracle_agrees_with_reference() {
    let (closed, m64) = paper().unwrap();
    let mut total = Agreement::default();
    let lattices = random_lattices(2023);
    assert!(lattices.len() >= 20);
    for (i, lattice) in lattices.iter().enumerate() {
        total.merge(compare_oracle(lattice, closed, m64, 1000 + i as u64, 4200));
    }
    report("random lattices", &total);
    assert!(total.pairs >= 100_000);
    let shared = maps::shared_maps();
    if shared.is_empty() {
        skip_without_shared_maps("exact_oracle_agrees_with_reference");
    }
    for p in shared {
        let a = compare_oracle(&maps::load(&p).unwrap(), closed, m64, 7, 2000);
        report(&p.display().to_string(), &a);
        total.merge(a);
    }
    report("total", &total);
    assert!(total.reachable > 10_000, "too few reachable pairs to mean anything");
    assert!(total.real.is_empty(), "real disagreements: {:?}", &total.real[..total.real.len().min(5)]);
    assert_eq!(total.kernel_errors, 0, "the exact oracle returned errors instead of answers");
}

#[test]
fn conservative_oracle_never_accepts_unreachable() {
    let (_, m64) = paper().unwrap();
    let m = [[m64[0][0] as f32, 0.0], [0.0, m64[1][1] as f32]];
    let conservative = ClosedLoop::from_matrix(m, Method::Conservative).unwrap();
    let exact = ClosedLoop::from_matrix(m, Method::Exact).unwrap();
    let rotating = [[-1.0f32, -2.0], [2.0, -1.0]];
    let rot = ClosedLoop::from_matrix(rotating, Method::Conservative).unwrap();
    let rot64 = [[-1.0, -2.0], [2.0, -1.0]];
    let mut total = Agreement::default();
    let mut total_rot = Agreement::default();
    let (mut accepted_cons, mut accepted_exact) = (0usize, 0usize);
    for (i, lattice) in random_lattices(99).iter().enumerate().step_by(2) {
        let a = compare_oracle(lattice, conservative, m64, 50 + i as u64, 1000);
        let pairs = qrrt_harness::io::fixtures::near_pairs(lattice, 3 + i as u64, 500, 6.0);
        for (p, t) in pairs {
            accepted_cons += usize::from(conservative.reachable(lattice, p, t).unwrap());
            accepted_exact += usize::from(exact.reachable(lattice, p, t).unwrap());
        }
        total.merge(a);
        total_rot.merge(compare_oracle(lattice, rot, rot64, 70 + i as u64, 1000));
    }
    report("conservative, paper loop", &total);
    report("conservative, rotating loop", &total_rot);
    eprintln!(
        "conservative accepts {accepted_cons} of the {accepted_exact} near pairs the exact walk accepts"
    );
    assert!(total.real.is_empty() && total_rot.real.is_empty());
    assert_eq!(total.kernel_errors + total_rot.kernel_errors, 0, "the conservative oracle was undecided");
    assert!(accepted_cons <= accepted_exact);
    // Conservative, but not uselessly so.
    assert!(accepted_cons * 10 >= accepted_exact * 7, "{accepted_cons} vs {accepted_exact}");
}

#[test]
fn the_judge_notices_a_wrong_oracle() {
    // Swap the paper's two rates: the curve bends the other way. The reference must catch it.
    let (_, m64) = paper().unwrap();
    let swapped = ClosedLoop::from_matrix([[-4.0, 0.0], [0.0, -2.7]], Method::Exact).unwrap();
    let mut total = Agreement::default();
    for (i, lattice) in random_lattices(5).iter().enumerate() {
        total.merge(compare_oracle(lattice, swapped, m64, i as u64, 1000));
    }
    eprintln!("swapped rates: {} real disagreements out of {} pairs", total.real.len(), total.pairs);
    assert!(total.real.len() > 50);
}

/// A held-out check of more than 10^6 pairs: random lattices, every shared map, and random
/// stable systems. No wrong acceptance (the kernel says reachable, the reference not, and no
/// near tie explains it), and at most 2 % of the reachable pairs lost. It runs on every
/// backend; with `--features micromath` it shows that the micromath build decides reachability
/// with libm (`math::exact`), so the approximations cannot reach it.
#[test]
#[cfg_attr(
    not(feature = "micromath"),
    ignore = "about 50 s: CI runs it in the micromath build (cargo test -p qrrt-tests --features micromath)"
)]
fn a_million_held_out_pairs_without_a_wrong_acceptance() {
    use qrrt_harness::io::fixtures::{fixed_pairs, near_pairs};
    use qrrt_harness::reference::RefGrid;
    use rayon::prelude::*;
    let mut lattices: Vec<maps::HostLattice> = random_lattices(424_242);
    for p in maps::shared_maps() {
        lattices.push(maps::load(&p).unwrap());
    }
    let mut rng = Rng::seed_from_u64(77);
    let per_lattice = 1_000_000 / lattices.len() + 1;
    let (mut pairs, mut wrong, mut reachable, mut lost, mut ties) = (0usize, 0usize, 0usize, 0usize, 0usize);
    for (i, lattice) in lattices.iter().enumerate() {
        // A random stable closed loop per lattice: the paper's half the time, else
        // [[-a, b], [-c, -d]] with a, d > 0 and b c >= 0 (the conservative method).
        let (m32, m64) = if i % 2 == 0 {
            let m = qrrt_harness::reference::paper_closed_loop();
            ([[m[0][0] as f32, 0.0], [0.0, m[1][1] as f32]], m)
        } else {
            let v = |lo: f32, hi: f32, rng: &mut Rng| lo + (hi - lo) * rng.unit_f32();
            let (a, b, c, d) =
                (v(0.5, 5.0, &mut rng), v(0.0, 3.0, &mut rng), v(0.0, 3.0, &mut rng), v(0.5, 5.0, &mut rng));
            ([[-a, b], [-c, -d]], [[-f64::from(a), f64::from(b)], [-f64::from(c), -f64::from(d)]])
        };
        let method = if m32[0][1] == 0.0 && m32[1][0] == 0.0 { Method::Exact } else { Method::Conservative };
        let closed = ClosedLoop::from_matrix(m32, method).unwrap();
        let grid: RefGrid = qrrt_harness::agreement::ref_grid(lattice);
        let mut set = fixed_pairs(lattice, 9000 + i as u64, per_lattice / 2);
        set.extend(near_pairs(lattice, 9500 + i as u64, per_lattice - per_lattice / 2, 8.0));
        let counts = set
            .par_iter()
            .map(|&(p, t)| {
                let k = closed.reachable(lattice, p, t).unwrap_or(false);
                let r = grid.reach(m64, (p.x.into(), p.y.into()), (t.x.into(), t.y.into()));
                let tie = r.corner_margin < qrrt_harness::agreement::NEAR_TIE;
                (
                    usize::from(k && !r.reachable && !tie),
                    usize::from(r.reachable),
                    usize::from(!k && r.reachable && !tie),
                    usize::from(k != r.reachable && tie),
                )
            })
            .reduce(|| (0, 0, 0, 0), |a, b| (a.0 + b.0, a.1 + b.1, a.2 + b.2, a.3 + b.3));
        pairs += set.len();
        wrong += counts.0;
        reachable += counts.1;
        lost += counts.2;
        ties += counts.3;
    }
    eprintln!(
        "held out (micromath build: {}): {pairs} pairs on {} lattices and maps, {reachable} reachable; \
         {wrong} wrong acceptances, {lost} lost acceptances ({:.3} %), {ties} near ties",
        cfg!(feature = "micromath"),
        lattices.len(),
        100.0 * lost as f64 / reachable.max(1) as f64
    );
    assert!(pairs >= 1_000_000);
    assert_eq!(wrong, 0, "wrong acceptances");
    assert!(lost * 50 <= reachable, "{lost} of {reachable} reachable pairs lost");
}
