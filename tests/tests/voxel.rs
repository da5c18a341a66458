//! D-dimensional lattices (SPEC 7, issue 35): the kernel's `D = 2` voxel oracle against the
//! plane's oracle (the same answers, pair for pair), the kernel's 3-D and 4-D oracle against
//! the plain `f64` reference (every disagreement a near-tie: the curve within 1e-3 cells of an
//! edge of cells), components against the reference's breadth-first search, and the random
//! generators against the plane's.

use qrrt_harness::reference::voxel::RefVoxels;
use qrrt_kernel::grid::generate::Generator;
use qrrt_kernel::oracle::{ClosedLoop, FastLtiOracle, LtiSystem};
use qrrt_kernel::voxel::components::Components;
use qrrt_kernel::voxel::generate::random_voxels;
use qrrt_kernel::voxel::sums::VolumeSums;
use qrrt_kernel::voxel::{Rates, VoxelGrid, VoxelOracle};
use qrrt_kernel::{Point, Rng};
use rayon::prelude::*;

use qrrt_tests::{plane_and_voxels, voxel_host as host};

fn reference<const D: usize>(g: &VoxelGrid<Vec<u32>, D>) -> RefVoxels {
    RefVoxels {
        dims: g.dims().iter().map(|&l| l as usize).collect(),
        blocked: (0..g.cells()).map(|i| g.is_blocked_index(i)).collect(),
    }
}

/// A uniform point, and one within `near` cells of `p` (clamped inside).
fn points<const D: usize>(dims: [u32; D], rng: &mut Rng, near: Option<&[f32; D]>) -> [f32; D] {
    let mut q = [0.0f32; D];
    for (k, x) in q.iter_mut().enumerate() {
        let l = dims[k] as f32;
        *x = match near {
            None => rng.unit_f32() * l,
            Some(p) => (p[k] + (rng.unit_f32() - 0.5) * 8.0).clamp(0.0, l - 1e-3),
        };
        if *x >= l {
            *x = l - 1e-3;
        }
    }
    q
}

#[test]
fn plane_voxel_oracle_answers_as_the_plane() {
    let closed = ClosedLoop::new(&LtiSystem::PAPER).unwrap();
    let mut rng = Rng::seed_from_u64(35);
    let (mut pairs, mut near_ties) = (0, 0);
    for (l, r) in [(16u32, 0.2f32), (32, 0.35), (64, 0.45), (48, 0.6)] {
        let (plane, vox) = plane_and_voxels(l, r, u64::from(l));
        let mut table = vec![0u32; qrrt_kernel::grid::sums::BlockedSums::len_for(l, l)];
        let mut fast = FastLtiOracle::new(&plane, closed, &mut table).unwrap();
        let mut vtable = vec![0u32; VolumeSums::len_for(&[l, l])];
        let refv = reference(&vox);
        let mut voxel = VoxelOracle::with_sums(&vox, Rates::spec(), &mut vtable).unwrap();
        for i in 0..20_000 {
            let p = points([l, l], &mut rng, None);
            let t = points([l, l], &mut rng, (i % 2 == 0).then_some(&p));
            let want = fast.query(Point::new(p[0], p[1]), Point::new(t[0], t[1]));
            let got = voxel.query(&p, &t);
            pairs += 1;
            if got == want {
                continue;
            }
            // The voxel walk counts an f32 near-tie as a corner crossing (TIE_TIME): it may
            // say blocked where the plane says free, only where the curve passes a corner
            // closer than 1e-3 cells.
            assert_eq!((got, want), (Ok(false), Ok(true)), "L = {l}, r = {r}: {p:?} -> {t:?}");
            let f = |q: &[f32; 2]| q.iter().map(|&x| f64::from(x)).collect::<Vec<_>>();
            let margin = refv.reach(&[-2.7, -4.0], &f(&p), &f(&t)).tie_margin;
            assert!(margin < 1e-3, "L = {l}, r = {r}: {p:?} -> {t:?} differs {margin} cells from a corner");
            near_ties += 1;
        }
    }
    eprintln!("{pairs} pairs, {near_ties} near-tie corners the voxel walk refuses and the plane's passes");
    assert_eq!(pairs, 80_000);
    assert!(near_ties * 1000 <= pairs);
}

/// Kernel against reference in `D` dimensions: (pairs, reachable, near-tie disagreements).
fn agree<const D: usize>(sides: &[u32], rs: &[f32], per: usize, seed: u64) -> (usize, usize, usize) {
    let mut totals = (0, 0, 0);
    for (i, &l) in sides.iter().enumerate() {
        for (j, &r) in rs.iter().enumerate() {
            let dims = [l; D];
            let mut g = host(dims);
            let mut rng = Rng::seed_from_u64(seed + (i * 10 + j) as u64);
            random_voxels(&mut g, dims, r, Generator::Exact, &mut rng).unwrap();
            let refv = reference(&g);
            let mut table = vec![0u32; VolumeSums::len_for(&dims)];
            let mut oracle = VoxelOracle::with_sums(&g, Rates::spec(), &mut table).unwrap();
            let rates: Vec<f64> = Rates::<D>::spec().get().iter().map(|&x| f64::from(x)).collect();
            let pairs: Vec<([f32; D], [f32; D], bool)> = (0..per)
                .map(|n| {
                    let p = points(dims, &mut rng, None);
                    let t = points(dims, &mut rng, (n % 4 != 0).then_some(&p));
                    let k = oracle.query(&p, &t).unwrap();
                    (p, t, k)
                })
                .collect();
            let graded: Vec<(bool, bool, f64)> = pairs
                .par_iter()
                .map(|(p, t, k)| {
                    let (pf, tf): (Vec<f64>, Vec<f64>) = (
                        p.iter().map(|&x| f64::from(x)).collect(),
                        t.iter().map(|&x| f64::from(x)).collect(),
                    );
                    let r = refv.reach(&rates, &pf, &tf);
                    (*k, r.reachable, r.tie_margin)
                })
                .collect();
            for (k, want, margin) in graded {
                totals.0 += 1;
                totals.1 += usize::from(want);
                if k != want {
                    // Near-ties count as corner crossings (TIE_TIME), so the kernel never
                    // passes a curve the reference blocks.
                    assert!(!k, "D = {D}, L = {l}, r = {r}: free in the kernel, blocked in the reference");
                    assert!(
                        margin < 1e-3,
                        "D = {D}, L = {l}, r = {r}: a disagreement {margin} cells from any edge"
                    );
                    totals.2 += 1;
                }
            }
        }
    }
    totals
}

#[test]
fn three_and_four_dimensional_oracles_agree_with_the_reference() {
    let (pairs, reachable, ties) = agree::<3>(&[6, 12, 20], &[0.1, 0.25, 0.4], 2_500, 300);
    eprintln!("D = 3: {pairs} pairs, {reachable} reachable (reference), {ties} near-tie disagreements");
    assert!(pairs >= 20_000 && reachable > pairs / 10 && ties * 1000 <= pairs);
    let (pairs, reachable, ties) = agree::<4>(&[5, 8], &[0.1, 0.25], 2_500, 400);
    eprintln!("D = 4: {pairs} pairs, {reachable} reachable (reference), {ties} near-tie disagreements");
    assert!(pairs >= 10_000 && reachable > pairs / 10 && ties * 1000 <= pairs);
}

#[test]
fn components_agree_with_breadth_first_search() {
    for (seed, r) in [(1u64, 0.2f32), (2, 0.3), (3, 0.45), (4, 0.7)] {
        let mut g = host([9, 7, 11]);
        random_voxels(&mut g, [9, 7, 11], r, Generator::Bernoulli, &mut Rng::seed_from_u64(seed)).unwrap();
        let (labels, sizes) = reference(&g).components();
        let (mut parent, mut size) = (vec![0u32; g.cells()], vec![0u32; g.cells()]);
        let mut c = Components::label(&g, &mut parent, &mut size).unwrap();
        assert_eq!(c.count(), sizes.len(), "r = {r}");
        assert_eq!(c.largest(), sizes.iter().copied().max().unwrap_or(0), "r = {r}");
        // The same partition: two voxels share a root exactly when they share a label.
        let roots: Vec<Option<u32>> = (0..g.cells()).map(|i| c.root(i)).collect();
        for i in 0..g.cells() {
            for j in [i + 1, i + 9, i + 63, i + 100] {
                if j < g.cells() {
                    assert_eq!(
                        roots[i].is_some() && roots[i] == roots[j],
                        labels[i].is_some() && labels[i] == labels[j]
                    );
                }
            }
        }
    }
}

#[test]
fn voxel_fixtures_regenerate_byte_for_byte() {
    use qrrt_harness::io::voxels::{load_3dmap, to_3dmap, to_3dscen, voxels};
    use qrrt_harness::jobs::voxelgen::{building, scenarios};
    let dir = qrrt_tests::fixtures_dir().join("voxels");
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).unwrap();
    let b = building([16, 16, 12], 2, 2, &mut Rng::seed_from_u64(1)).unwrap();
    assert_eq!(to_3dmap(&b), read("building-16.3dmap"));
    let loaded = load_3dmap(&dir.join("building-16.3dmap")).unwrap();
    assert_eq!(loaded.words(), b.words());
    let problems = scenarios(&loaded, 8, &mut Rng::seed_from_u64(1)).unwrap();
    assert_eq!(to_3dscen("building-16.3dmap", &problems), read("building-16.3dscen"));
    let mut g = voxels([12u32; 3]).unwrap();
    random_voxels(&mut g, [12; 3], 0.3, Generator::Exact, &mut Rng::seed_from_u64(2)).unwrap();
    assert_eq!(to_3dmap(&g), read("gen-12-r30-s2.3dmap"));
}
