//! Shared helpers for qrrt's regression tests: where the fixtures are, what the manifest
//! says, the `BLESS=1` golden-file comparison, and host voxel lattices with free points.

use std::path::{Path, PathBuf};

/// The repository's `fixtures/` folder.
pub fn fixtures_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures")
}

/// One manifest line.
#[derive(Debug, Clone)]
pub struct Fixture {
    /// File stem under `fixtures/lattices`.
    pub name: String,
    /// `hand` or `generated`.
    pub kind: String,
    /// The rest of the line: a description, or the `qrrt map random` arguments.
    pub params: String,
}

impl Fixture {
    /// Path of the `.map` file.
    pub fn map_path(&self) -> PathBuf {
        fixtures_dir().join("lattices").join(format!("{}.map", self.name))
    }

    /// For a generated fixture, the value of `--flag` in its parameters.
    pub fn param(&self, flag: &str) -> Option<String> {
        let mut it = self.params.split_whitespace();
        while let Some(tok) = it.next() {
            if tok == flag {
                return it.next().map(str::to_string);
            }
        }
        None
    }
}

/// Every fixture in `fixtures/manifest.txt`.
pub fn manifest() -> Vec<Fixture> {
    let text = std::fs::read_to_string(fixtures_dir().join("manifest.txt")).expect("fixtures/manifest.txt");
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            let mut parts = l.splitn(3, ' ');
            Fixture {
                name: parts.next().unwrap_or_default().to_string(),
                kind: parts.next().unwrap_or_default().to_string(),
                params: parts.next().unwrap_or_default().to_string(),
            }
        })
        .collect()
}

/// Compare `actual` with the golden file at `path`; with `BLESS=1` in the environment,
/// rewrite the file instead. Panics with a diff hint when they differ.
pub fn check_golden(path: &Path, actual: &str) {
    if std::env::var("BLESS").is_ok_and(|v| v == "1") {
        std::fs::create_dir_all(path.parent().expect("golden path has a parent")).expect("mkdir");
        std::fs::write(path, actual).expect("write golden");
        return;
    }
    let expected = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("missing golden {} ({e}); run with BLESS=1 to create it", path.display()));
    if expected != actual {
        let first = expected
            .lines()
            .zip(actual.lines())
            .enumerate()
            .find(|(_, (a, b))| a != b)
            .map(|(i, (a, b))| format!("line {}:\n  golden: {a}\n  actual: {b}", i + 1))
            .unwrap_or_else(|| "files differ in length".to_string());
        panic!(
            "{} differs from the kernel's output ({first}); if intended, rerun with BLESS=1",
            path.display()
        );
    }
}

/// Print why a test that needs `../shared/maps` did nothing.
pub fn skip_without_shared_maps(test: &str) {
    eprintln!(
        "{test}: ../shared/maps not found; skipping the real-map part (set QRRT_SHARED_MAPS to run it)"
    );
}

/// A start and a goal in one component of `grid`: the first and last free cells (row-major)
/// of the largest component, at their centres. `None` for a map with no free cell.
pub fn endpoints(
    grid: &qrrt_harness::reference::RefGrid,
) -> Option<(qrrt_kernel::Point, qrrt_kernel::Point)> {
    let (labels, sizes) = grid.components();
    let big = (0..sizes.len()).max_by_key(|&l| (sizes[l], std::cmp::Reverse(l)))? as u32;
    let cells: Vec<usize> = (0..labels.len()).filter(|&i| labels.get(i) == Some(&Some(big))).collect();
    let at = |i: usize| qrrt_kernel::Point::new((i % grid.width) as f32 + 0.5, (i / grid.width) as f32 + 0.5);
    Some((at(*cells.first()?), at(*cells.last()?)))
}

/// An empty `D`-dimensional lattice in host storage.
pub fn voxel_host<const D: usize>(dims: [u32; D]) -> qrrt_kernel::voxel::VoxelGrid<Vec<u32>, D> {
    let words = qrrt_kernel::voxel::words_for_dims(&dims).expect("a lattice size the build has");
    qrrt_kernel::voxel::VoxelGrid::blank(vec![0u32; words], dims).expect("a lattice size the build has")
}

/// A free voxel's centre, drawn uniformly (panics on a lattice with hardly a free voxel).
pub fn free_voxel<const D: usize>(
    g: &qrrt_kernel::voxel::VoxelGrid<Vec<u32>, D>,
    rng: &mut qrrt_kernel::Rng,
) -> [f32; D] {
    for _ in 0..10_000 {
        let i = rng.below(g.cells() as u64).expect("a non-empty lattice") as usize;
        if !g.is_blocked_index(i) {
            return g.cell_at(i).expect("an index below the cells").map(|c| c as f32 + 0.5);
        }
    }
    panic!("no free voxel found in 10,000 draws");
}

/// The same `l x l` random lattice twice (SPEC 1's `exact` generator, blocked share `r`, one
/// seed): as the plane's lattice and as a `D = 2` voxel lattice, for the tests that hold the
/// voxel layer to the plane.
pub fn plane_and_voxels(
    l: u32,
    r: f32,
    seed: u64,
) -> (qrrt_kernel::grid::Lattice256, qrrt_kernel::voxel::VoxelGrid<Vec<u32>, 2>) {
    use qrrt_kernel::grid::generate::{random_lattice, Generator};
    let mut plane = qrrt_kernel::grid::Lattice256::new(1, 1).expect("a 1 x 1 lattice");
    random_lattice(&mut plane, l, l, r, Generator::Exact, &mut qrrt_kernel::Rng::seed_from_u64(seed))
        .expect("a plane lattice of side l");
    let mut vox = voxel_host([l, l]);
    qrrt_kernel::voxel::generate::random_voxels(
        &mut vox,
        [l, l],
        r,
        Generator::Exact,
        &mut qrrt_kernel::Rng::seed_from_u64(seed),
    )
    .expect("a voxel lattice of side l");
    (plane, vox)
}
