//! The fast-path oracle (`FastLtiOracle`, issue 25) against the exact walk, result for result,
//! and against the f64 reference: random pairs on 25 random lattices (r from 0.1 to 0.8, L
//! from 8 to 128), on every shared real map, and on a non-diagonal closed loop (no fast path,
//! the conservative method's results).

use qrrt_harness::agreement::{compare_fast_oracle, paper, FastAgreement};
use qrrt_harness::io::maps;
use qrrt_kernel::grid::generate::{random_lattice, Generator};
use qrrt_kernel::oracle::{ClosedLoop, Method};
use qrrt_kernel::Rng;
use qrrt_tests::skip_without_shared_maps;

fn random_lattices(seed: u64) -> Vec<maps::HostLattice> {
    let mut rng = Rng::seed_from_u64(seed);
    let mut out = Vec::new();
    for l in [8, 16, 32, 64, 128] {
        for r in [0.1, 0.3, 0.45, 0.6, 0.8] {
            let mut lattice = maps::lattice(l, l).unwrap();
            random_lattice(&mut lattice, l, l, r, Generator::Exact, &mut rng).unwrap();
            out.push(lattice);
        }
    }
    out
}

fn check(what: &str, a: &FastAgreement) {
    eprintln!(
        "{what}: {} pairs, fast paths: {} target blocked, {} start blocked, {} free box, {} walks; {} near-ties against the reference",
        a.reference.pairs,
        a.paths.target_blocked,
        a.paths.start_blocked,
        a.paths.free_box,
        a.paths.walks,
        a.reference.near_ties
    );
    assert!(
        a.exact_mismatches.is_empty(),
        "{what}: fast != exact on {:?}",
        &a.exact_mismatches[..a.exact_mismatches.len().min(5)]
    );
    assert!(
        a.reference.real.is_empty(),
        "{what}: real disagreements with the reference: {:?}",
        &a.reference.real[..a.reference.real.len().min(5)]
    );
    assert_eq!(a.reference.kernel_errors, 0, "{what}: errors instead of answers");
}

#[test]
fn fast_paths_give_the_exact_walks_answers() {
    let (closed, m64) = paper().unwrap();
    let mut total = FastAgreement::default();
    for (i, lattice) in random_lattices(25).iter().enumerate() {
        let a = compare_fast_oracle(lattice, closed, m64, 500 + i as u64, 2000).unwrap();
        check(&format!("random lattice {i}"), &a);
        total.paths.free_box += a.paths.free_box;
        total.paths.walks += a.paths.walks;
        total.paths.target_blocked += a.paths.target_blocked;
    }
    // Every path is exercised, so each is compared with the walk.
    assert!(
        total.paths.free_box > 1000 && total.paths.walks > 1000 && total.paths.target_blocked > 1000,
        "{:?}",
        total.paths
    );
    let shared = maps::shared_maps();
    if shared.is_empty() {
        skip_without_shared_maps("fast_paths_give_the_exact_walks_answers (shared maps)");
        return;
    }
    for p in shared {
        let a = compare_fast_oracle(&maps::load(&p).unwrap(), closed, m64, 9, 2000).unwrap();
        check(&p.display().to_string(), &a);
    }
}

#[test]
fn a_non_diagonal_loop_takes_no_fast_path() {
    let rotating = ClosedLoop::from_matrix([[-1.0, -2.0], [2.0, -1.0]], Method::Conservative).unwrap();
    let lattices = random_lattices(7);
    for (i, lattice) in lattices.iter().enumerate().step_by(5) {
        let a =
            compare_fast_oracle(lattice, rotating, [[-1.0, -2.0], [2.0, -1.0]], 70 + i as u64, 400).unwrap();
        assert!(a.exact_mismatches.is_empty(), "lattice {i}: {:?}", a.exact_mismatches);
        assert_eq!(a.paths.skipped(), 0, "lattice {i}: {:?}", a.paths);
        assert_eq!(a.paths.walks, 400);
    }
}
