//! `qrrt.Map`'s native half: a plane lattice or a 3-D voxel map, loaded from a file (`.map`,
//! `.3dmap`), built from a numpy array's bytes, or drawn at random (SPEC 1's generators).

use crate::errors::{guarded, raise, Kind};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use qrrt_harness::cli::map::is_3dmap;
use qrrt_harness::io::maps::{self, HostLattice};
use qrrt_harness::io::voxels::{self, HostVoxels};
use qrrt_kernel::grid::generate::Generator;
use qrrt_kernel::grid::Grid;
use qrrt_kernel::Rng;
use std::path::PathBuf;

/// The lattice behind a map.
pub enum Lattice {
    /// A plane lattice (a Moving AI `.map`; SPEC 1).
    Plane(HostLattice),
    /// A 3-D voxel map (a Moving AI `.3dmap`; SPEC 7).
    Voxel(HostVoxels<3>),
}

/// A map: its lattice and the name messages give it.
#[pyclass(module = "qrrt._qrrt", frozen)]
pub struct NativeMap {
    /// The lattice.
    pub lattice: Lattice,
    /// The file it came from, or what made it (`<array>`, `<random ...>`).
    pub name: String,
    /// A voxel map's summed-volume table, built at the first reachability query and kept:
    /// building it reads every voxel, a query reads a few.
    pub sums: std::sync::OnceLock<Vec<u32>>,
}

impl NativeMap {
    fn new(lattice: Lattice, name: String) -> Self {
        NativeMap { lattice, name, sums: std::sync::OnceLock::new() }
    }

    /// The lattice as the CLI's plan takes a map given in memory.
    pub fn given(&self) -> qrrt_harness::cli::plan::GivenMap<'_> {
        use qrrt_harness::cli::plan::GivenMap;
        match &self.lattice {
            Lattice::Plane(l) => GivenMap::Plane(l),
            Lattice::Voxel(g) => GivenMap::Voxel(g),
        }
    }
}

/// Whether a map of `dims` (the sides, x first) fits the host: 2 or 3 sides, each at least 1,
/// a plane at most `HOST_MAX_SIDE` a side, a voxel map at most `HOST_MAX_VOXELS` voxels.
fn check_dims(dims: &[u64]) -> Result<(), String> {
    if dims.contains(&0) {
        return Err(format!("an array of shape {dims:?} has no cell: every side must be at least 1"));
    }
    match *dims {
        [w, h] if w > u64::from(maps::HOST_MAX_SIDE) || h > u64::from(maps::HOST_MAX_SIDE) => Err(format!(
            "a {w} x {h} map is larger than the host build's {} cells a side",
            maps::HOST_MAX_SIDE
        )),
        [_, _] => Ok(()),
        [x, y, z] => {
            let cells = x.saturating_mul(y).saturating_mul(z);
            if cells > voxels::HOST_MAX_VOXELS as u64 {
                Err(format!(
                    "a {x} x {y} x {z} map has more than the host build's {} voxels",
                    voxels::HOST_MAX_VOXELS
                ))
            } else {
                Ok(())
            }
        }
        _ => {
            Err(format!("an array of {} dimensions: maps are 2-D (a[y, x]) or 3-D (a[z, y, x])", dims.len()))
        }
    }
}

fn generator(py: Python<'_>, name: &str) -> PyResult<Generator> {
    match name {
        "exact" => Ok(Generator::Exact),
        "bernoulli" => Ok(Generator::Bernoulli),
        "authors" => Ok(Generator::Authors),
        other => Err(raise(
            py,
            Kind::Input,
            format!("generator {other:?}: it is one of \"exact\", \"bernoulli\" and \"authors\""),
        )),
    }
}

#[pymethods]
impl NativeMap {
    /// Read a `.map` file, or a `.3dmap` file (by its name), as `qrrt map stats` reads it: no
    /// further than its header declares. A file that cannot be opened or read raises
    /// `qrrt.MapIOError` (a `MapError` and an `OSError`), a malformed one `qrrt.MapError`.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<NativeMap> {
        guarded(py, || {
            let name = path.display().to_string();
            let lattice = if is_3dmap(&path) {
                Lattice::Voxel(voxels::load_3dmap(&path).map_err(|e| {
                    let kind = if matches!(e, voxels::VoxelFileError::Read { .. }) {
                        Kind::MapIo
                    } else {
                        Kind::Map
                    };
                    raise(py, kind, e.to_string())
                })?)
            } else {
                Lattice::Plane(maps::load(&path).map_err(|e| {
                    let kind =
                        if matches!(e, maps::MapFileError::Read { .. }) { Kind::MapIo } else { Kind::Map };
                    raise(py, kind, e.to_string())
                })?)
            };
            Ok(NativeMap::new(lattice, name))
        })
    }

    /// Whether a map of `dims` fits the host (`qrrt.Map.from_array` asks before it copies an
    /// array): `None`, or why not.
    #[staticmethod]
    fn dims_refused(dims: Vec<u64>) -> Option<String> {
        check_dims(&dims).err()
    }

    /// A map of `dims` (`[width, height]` or `[x, y, z]`) from one byte per cell in row-major
    /// order (x fastest, numpy's C order of `a[y, x]` or `a[z, y, x]`), nonzero = blocked,
    /// named `name` (default `<array>`).
    #[staticmethod]
    #[pyo3(signature = (dims, cells, name=None))]
    fn from_cells(py: Python<'_>, dims: Vec<u32>, cells: &[u8], name: Option<String>) -> PyResult<NativeMap> {
        guarded(py, || {
            let bad = |m: String| raise(py, Kind::Map, m);
            let wide: Vec<u64> = dims.iter().map(|&d| u64::from(d)).collect();
            check_dims(&wide).map_err(bad)?;
            let count = dims.iter().try_fold(1usize, |n, &d| n.checked_mul(d as usize));
            if count != Some(cells.len()) {
                return Err(bad(format!("{} cells do not fill dims {dims:?}", cells.len())));
            }
            let lattice = match dims.as_slice() {
                &[w, h] => {
                    let mut l = maps::lattice(w, h).map_err(|e| bad(e.to_string()))?;
                    for (i, &c) in cells.iter().enumerate() {
                        if c != 0 {
                            l.set_blocked_index(i, true).map_err(|e| bad(e.to_string()))?;
                        }
                    }
                    Lattice::Plane(l)
                }
                &[x, y, z] => {
                    let mut g = voxels::voxels([x, y, z]).map_err(|e| bad(e.to_string()))?;
                    for (i, &c) in cells.iter().enumerate() {
                        if c != 0 {
                            g.set_blocked_index(i, true).map_err(|e| bad(e.to_string()))?;
                        }
                    }
                    Lattice::Voxel(g)
                }
                other => {
                    return Err(bad(format!(
                        "an array of {} dimensions: maps are 2-D (a[y, x]) or 3-D (a[z, y, x])",
                        other.len()
                    )))
                }
            };
            Ok(NativeMap::new(lattice, name.unwrap_or_else(|| "<array>".to_string())))
        })
    }

    /// A random `width x height` lattice of concentration `r` with SPEC 1's generator, drawn
    /// from `Rng::seed_from_u64(seed)` (as `qrrt map random` draws it).
    #[staticmethod]
    fn random(
        py: Python<'_>,
        width: u32,
        height: u32,
        r: f32,
        seed: u64,
        generator_name: &str,
    ) -> PyResult<NativeMap> {
        guarded(py, || {
            let g = generator(py, generator_name)?;
            if !(0.0..=1.0).contains(&r) {
                return Err(raise(py, Kind::Input, format!("concentration r = {r}: it must lie in [0, 1]")));
            }
            if width == 0 || height == 0 || width > maps::HOST_MAX_SIDE || height > maps::HOST_MAX_SIDE {
                return Err(raise(
                    py,
                    Kind::Input,
                    format!(
                        "a {width} x {height} random map: each side must be in [1, {}]",
                        maps::HOST_MAX_SIDE
                    ),
                ));
            }
            let mut l = maps::lattice(width, height).map_err(|e| raise(py, Kind::Input, e.to_string()))?;
            let mut rng = Rng::seed_from_u64(seed);
            qrrt_kernel::grid::generate::random_lattice(&mut l, width, height, r, g, &mut rng)
                .map_err(|e| raise(py, Kind::Input, e.to_string()))?;
            let name = format!("<random {width} x {height}, r = {r}, seed {seed}>");
            Ok(NativeMap::new(Lattice::Plane(l), name))
        })
    }

    /// The sides: `[width, height]` or `[x, y, z]`.
    #[getter]
    pub fn dims(&self) -> Vec<u32> {
        match &self.lattice {
            Lattice::Plane(l) => vec![l.width(), l.height()],
            Lattice::Voxel(g) => g.dims().to_vec(),
        }
    }

    /// Where the map came from.
    #[getter]
    fn name(&self) -> String {
        self.name.clone()
    }

    /// How many cells are blocked.
    fn blocked_count(&self) -> usize {
        match &self.lattice {
            Lattice::Plane(l) => l.blocked_count(),
            Lattice::Voxel(g) => g.blocked_count(),
        }
    }

    /// One byte per cell in row-major order (x fastest), 1 = blocked.
    fn cells<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        let bytes: Vec<u8> = match &self.lattice {
            Lattice::Plane(l) => (0..l.cells()).map(|i| u8::from(l.is_blocked_index(i))).collect(),
            Lattice::Voxel(g) => (0..g.cells()).map(|i| u8::from(g.is_blocked_index(i))).collect(),
        };
        PyBytes::new(py, &bytes)
    }

    /// The map in its file format (`.map` text, or `.3dmap` text).
    fn to_text(&self) -> String {
        match &self.lattice {
            Lattice::Plane(l) => maps::to_text(l),
            Lattice::Voxel(g) => voxels::to_3dmap(g),
        }
    }

    /// Whether the point (2 or 3 coordinates, in cells) lies in a free cell of the map.
    fn point_is_free(&self, py: Python<'_>, point: Vec<f32>) -> PyResult<bool> {
        match (&self.lattice, point.as_slice()) {
            (Lattice::Plane(l), &[x, y]) => Ok(l.point_is_free(qrrt_kernel::Point::new(x, y))),
            (Lattice::Voxel(g), &[x, y, z]) => Ok(g.point_is_free(&[x, y, z])),
            (_, p) => Err(raise(
                py,
                Kind::Input,
                format!("a point of {} coordinates on a {}-D map", p.len(), self.dims().len()),
            )),
        }
    }
}
