//! Moving AI 3-D voxel files on the host (SPEC 7): `.3dmap` maps and `.3dscen` scenarios,
//! read into the kernel's [`VoxelGrid`] over a `Vec`, written back, and summarised.
//!
//! * `.3dmap`: a header `voxel X Y Z`, then one blocked voxel `x y z` per line (0-based). The
//!   ShortestPathLab sets' `rev_voxel X Y Z` header lists the *free* voxels instead; it is
//!   read too. Blank lines are skipped.
//! * `.3dscen`: `version 1` (or `2`), the map's file name, then one problem per line:
//!   `sx sy sz gx gy gz cost ratio` (version 2 may add a ninth field). Start and goal are
//!   voxels; the planners use their centre points.
//!
//! Anything malformed (a missing or bad header, a voxel outside the header's box, a field that
//! is not a number, the wrong number of fields, a map over [`HOST_MAX_VOXELS`]) is an error
//! that names the line.

use super::bounded::{read_declared, BoundedError, HEADER_BYTES};
use qrrt_kernel::grid::GridError;
use qrrt_kernel::voxel::components::Components;
use qrrt_kernel::voxel::{words_for_dims, VoxelGrid};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The host's `D`-dimensional lattice: the kernel's grid over a `Vec` sized to the map.
pub type HostVoxels<const D: usize> = VoxelGrid<Vec<u32>, D>;

/// Most voxels the host accepts: 2^28 (32 MiB of bits; components take 2 GiB at that size).
pub const HOST_MAX_VOXELS: usize = 1 << 28;

/// Largest side of a random cube (`map random --dim 3`, `plan --random L --dim 3`): `256^3`
/// voxels, the cell count of the plane's largest random lattice (`4096^2`).
pub const MAX_RANDOM_SIDE_3D: u32 = 256;

/// Largest side of a random 4-D lattice (`plan --random L --dim 4`): `64^4` cells, the same
/// count.
pub const MAX_RANDOM_SIDE_4D: u32 = 64;

/// Why a voxel file could not be read; each message is one line.
#[derive(Debug, thiserror::Error)]
pub enum VoxelFileError {
    /// The file could not be read.
    #[error("cannot read {}: {source}", .path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A problem at a line of a named file.
    #[error("{}:{line}: {problem}", .path.display())]
    At {
        /// The file.
        path: PathBuf,
        /// 1-based line (0: the file as a whole).
        line: usize,
        /// What is wrong.
        problem: String,
    },
}

/// A `dims` host lattice with every voxel free, at most [`HOST_MAX_VOXELS`].
pub fn voxels<const D: usize>(dims: [u32; D]) -> Result<HostVoxels<D>, GridError> {
    let words = words_for_dims(&dims)?;
    let cells = dims.iter().fold(1usize, |n, &l| n.saturating_mul(l as usize));
    if cells > HOST_MAX_VOXELS {
        return Err(GridError::TooLarge { need: cells, have: HOST_MAX_VOXELS });
    }
    VoxelGrid::blank(vec![0u32; words], dims)
}

fn at(path: &Path, line: usize, problem: impl Into<String>) -> VoxelFileError {
    VoxelFileError::At { path: path.into(), line, problem: problem.into() }
}

/// A `.3dmap` file's text, read no further than its header declares ([`declared_bytes`]).
fn read_text(path: &Path) -> Result<String, VoxelFileError> {
    let bytes = read_declared(path, |prefix| declared_bytes(prefix, path)).map_err(|e| match e {
        BoundedError::Io(source) => VoxelFileError::Read { path: path.into(), source },
        BoundedError::Header(e) => e,
        BoundedError::TooLong { limit } => {
            at(path, 0, format!("the file is longer than its header declares: more than {limit} bytes"))
        }
    })?;
    String::from_utf8(bytes).map_err(|e| {
        let line =
            1 + e.as_bytes().iter().take(e.utf8_error().valid_up_to()).filter(|&&b| b == b'\n').count();
        at(path, line, "not UTF-8 text")
    })
}

/// The longest line of a voxel, `x y z` of ten digits each with a `\r\n` ending, and some.
const VOXEL_LINE_BYTES: u64 = 36;

/// The most bytes a `.3dmap` file may hold by its header (the first non-blank line of the
/// file's first [`HEADER_BYTES`]): that prefix, one voxel line per voxel of the box, and as
/// much again of blank space. A header that is malformed or over [`HOST_MAX_VOXELS`] is
/// refused here, before the voxels are read.
fn declared_bytes(prefix: &[u8], path: &Path) -> Result<u64, VoxelFileError> {
    let text = String::from_utf8_lossy(prefix);
    let (_, _, dims) = header_of(&text, path, "no header `voxel X Y Z` in the file's first 64 KiB")?;
    let cells = dims.iter().fold(1u64, |c, &l| c.saturating_mul(u64::from(l)));
    Ok(2 * HEADER_BYTES + cells * VOXEL_LINE_BYTES)
}

/// The header of `.3dmap` text: its line, whether it lists the free voxels (`rev_voxel`), and
/// the box, at most [`HOST_MAX_VOXELS`]; `missing` when the text has no non-blank line.
fn header_of(text: &str, path: &Path, missing: &str) -> Result<(usize, bool, [u32; 3]), VoxelFileError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim()));
    let Some((n, header)) = lines.find(|(_, l)| !l.is_empty()) else {
        return Err(at(path, 1, missing));
    };
    let (kind, sizes) = header.split_once(char::is_whitespace).unwrap_or((header, ""));
    let reversed = match kind {
        "voxel" => false,
        "rev_voxel" => true,
        _ => {
            let found = super::text::excerpt(header, 40);
            return Err(at(path, n, format!("expected a header `voxel X Y Z`, found {found}")));
        }
    };
    let dims = triple(sizes).map_err(|e| at(path, n, format!("header: {e}")))?;
    let cells = dims.iter().fold(1u64, |c, &l| c.saturating_mul(u64::from(l)));
    if cells > HOST_MAX_VOXELS as u64 {
        let [x, y, z] = dims;
        return Err(at(
            path,
            n,
            format!("a {x} x {y} x {z} map: more than the host's {HOST_MAX_VOXELS} voxels"),
        ));
    }
    Ok((n, reversed, dims))
}

/// Three whitespace-separated unsigned integers (a voxel), or what is wrong with the line.
fn triple(line: &str) -> Result<[u32; 3], String> {
    let fields: Vec<&str> = line.split_whitespace().collect();
    if fields.len() != 3 {
        return Err(format!("expected a voxel `x y z`, found {} fields", fields.len()));
    }
    let mut v = [0u32; 3];
    for (slot, f) in v.iter_mut().zip(&fields) {
        *slot = f.parse().map_err(|_| format!("bad voxel coordinate {f:?}"))?;
    }
    Ok(v)
}

/// Read a `.3dmap` file.
pub fn load_3dmap(path: &Path) -> Result<HostVoxels<3>, VoxelFileError> {
    parse_3dmap(&read_text(path)?, path)
}

/// Parse `.3dmap` text (`path` names it in errors).
pub fn parse_3dmap(text: &str, path: &Path) -> Result<HostVoxels<3>, VoxelFileError> {
    let (n, reversed, dims) = header_of(text, path, "empty file: expected a header `voxel X Y Z`")?;
    let lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim())).skip(n);
    let mut grid = voxels(dims)
        .map_err(|e| at(path, n, format!("a {} x {} x {} map: {e}", dims[0], dims[1], dims[2])))?;
    if reversed {
        for i in 0..grid.cells() {
            let _ = grid.set_blocked_index(i, true);
        }
    }
    for (n, line) in lines {
        if line.is_empty() {
            continue;
        }
        let v = triple(line).map_err(|e| at(path, n, e))?;
        if v.iter().zip(&dims).any(|(c, l)| c >= l) {
            return Err(at(
                path,
                n,
                format!(
                    "voxel ({}, {}, {}) is outside the header's {} x {} x {} box",
                    v[0], v[1], v[2], dims[0], dims[1], dims[2]
                ),
            ));
        }
        grid.set_blocked(&v, !reversed).map_err(|e| at(path, n, e.to_string()))?;
    }
    Ok(grid)
}

/// A 3-D lattice as `.3dmap` text (`voxel X Y Z`, then its blocked voxels in row-major order).
pub fn to_3dmap<S: AsRef<[u32]>>(grid: &VoxelGrid<S, 3>) -> String {
    let [x, y, z] = grid.dims();
    let mut s = format!("voxel {x} {y} {z}\n");
    for i in (0..grid.cells()).filter(|&i| grid.is_blocked_index(i)) {
        if let Some([a, b, c]) = grid.cell_at(i) {
            let _ = writeln!(s, "{a} {b} {c}");
        }
    }
    s
}

/// One `.3dscen` problem.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VoxelProblem {
    /// 1-based line in the file.
    pub line: usize,
    /// Start voxel.
    pub start: [u32; 3],
    /// Goal voxel.
    pub goal: [u32; 3],
    /// The file's optimal cost.
    pub optimal: f64,
    /// The file's heuristic ratio.
    pub ratio: f64,
}

/// A `.3dscen` file: the map it names and its problems.
#[derive(Debug, Clone, PartialEq)]
pub struct VoxelScen {
    /// The map's file name as the scenario gives it.
    pub map: String,
    /// The problems, in file order.
    pub problems: Vec<VoxelProblem>,
}

/// Read a `.3dscen` file.
pub fn load_3dscen(path: &Path) -> Result<VoxelScen, VoxelFileError> {
    parse_3dscen(&read_text(path)?, path)
}

/// Parse `.3dscen` text (`path` names it in errors).
pub fn parse_3dscen(text: &str, path: &Path) -> Result<VoxelScen, VoxelFileError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim())).filter(|(_, l)| !l.is_empty());
    let version = match lines.next() {
        Some((_, "version 1")) => 1,
        Some((_, "version 2")) => 2,
        Some((n, l)) => return Err(at(path, n, format!("expected `version 1` or `version 2`, found {l:?}"))),
        None => return Err(at(path, 1, "empty file: expected `version 1`")),
    };
    let Some((_, map)) = lines.next() else {
        return Err(at(path, 2, "missing the map's file name"));
    };
    let mut problems = Vec::new();
    for (n, line) in lines {
        let fields: Vec<&str> = line.split_whitespace().collect();
        let ok = fields.len() == 8 || (version == 2 && fields.len() == 9);
        if !ok {
            let want = if version == 2 { "8 or 9" } else { "8" };
            return Err(at(
                path,
                n,
                format!("expected {want} fields `sx sy sz gx gy gz cost ratio`, found {}", fields.len()),
            ));
        }
        let mut v = [0u32; 6];
        for (slot, f) in v.iter_mut().zip(&fields) {
            *slot = f.parse().map_err(|_| at(path, n, format!("bad voxel coordinate {f:?}")))?;
        }
        let num = |i: usize| -> Result<f64, VoxelFileError> {
            let f = fields.get(i).copied().unwrap_or("");
            f.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| at(path, n, format!("bad number {f:?}")))
        };
        problems.push(VoxelProblem {
            line: n,
            start: [v[0], v[1], v[2]],
            goal: [v[3], v[4], v[5]],
            optimal: num(6)?,
            ratio: num(7)?,
        });
    }
    Ok(VoxelScen { map: map.to_string(), problems })
}

/// `.3dscen` text (version 1) naming `map`.
pub fn to_3dscen(map: &str, problems: &[VoxelProblem]) -> String {
    let mut s = format!("version 1\n{map}\n");
    for p in problems {
        let ([a, b, c], [d, e, f]) = (p.start, p.goal);
        let _ = writeln!(s, "{a} {b} {c} {d} {e} {f} {:.6} {:.6}", p.optimal, p.ratio);
    }
    s
}

/// What `qrrt map stats` prints for a voxel map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VoxelStats {
    /// The sides.
    pub dims: Vec<u32>,
    /// Blocked voxels.
    pub blocked: usize,
    /// Face-connected components of the free voxels.
    pub components: usize,
    /// Voxels in the largest.
    pub largest_component: usize,
}

/// Labels the components (host-allocated buffers) and counts.
pub fn stats<S: AsRef<[u32]>, const D: usize>(grid: &VoxelGrid<S, D>) -> VoxelStats {
    let (mut parent, mut size) = (vec![0u32; grid.cells()], vec![0u32; grid.cells()]);
    let (components, largest) = match Components::label(grid, &mut parent, &mut size) {
        Ok(c) => (c.count(), c.largest()),
        // The buffers hold every cell, so this cannot happen.
        Err(_) => (0, 0),
    };
    VoxelStats {
        dims: grid.dims().to_vec(),
        blocked: grid.blocked_count(),
        components,
        largest_component: largest,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_round_trip_and_bad_lines_are_named() {
        let p = Path::new("m.3dmap");
        let g = parse_3dmap("voxel 3 4 5\n0 0 0\n2 3 4\n\n1 2 3\n", p).unwrap();
        assert_eq!((g.dims(), g.blocked_count()), ([3, 4, 5], 3));
        assert_eq!(parse_3dmap(&to_3dmap(&g), p).unwrap(), g);
        let r = parse_3dmap("rev_voxel 2 2 2\n0 0 0\n", p).unwrap();
        assert_eq!(r.blocked_count(), 7);
        for (text, want) in [
            ("", "m.3dmap:1: empty file"),
            ("voxels 3 3 3\n", "m.3dmap:1: expected a header"),
            ("voxel 3 3\n", "m.3dmap:1: header: expected a voxel"),
            ("voxel 3 3 3\n0 0 3\n", "m.3dmap:2: voxel (0, 0, 3) is outside"),
            ("voxel 3 3 3\n\n0 -1 0\n", "m.3dmap:3: bad voxel coordinate \"-1\""),
            ("voxel 3 3 0\n", "m.3dmap:1: a 3 x 3 x 0 map"),
            ("voxel 4096 4096 4096\n", "m.3dmap:1: a 4096 x 4096 x 4096 map"),
        ] {
            let e = parse_3dmap(text, p).unwrap_err().to_string();
            assert!(e.starts_with(want), "{text:?}: {e}");
        }
    }

    #[test]
    fn scenarios_parse_and_name_bad_lines() {
        let p = Path::new("s.3dscen");
        let s = parse_3dscen("version 1\nm.3dmap\n1 2 3 4 5 6 7.5 1.2\n", p).unwrap();
        assert_eq!(s.map, "m.3dmap");
        assert_eq!(s.problems[0].start, [1, 2, 3]);
        assert_eq!(parse_3dscen(&to_3dscen("m.3dmap", &s.problems), p).unwrap().problems[0].goal, [4, 5, 6]);
        assert!(parse_3dscen("version 2\nm\n1 2 3 4 5 6 7.5 1.2 1\n", p).is_ok());
        for (text, want) in [
            ("version 3\n", "s.3dscen:1: expected `version 1`"),
            ("version 1\n", "s.3dscen:2: missing"),
            ("version 1\nm\n1 2 3 4 5 6 7.5\n", "s.3dscen:3: expected 8 fields"),
            ("version 1\nm\n1 2 3 4 5 x 7.5 1\n", "s.3dscen:3: bad voxel coordinate \"x\""),
            ("version 1\nm\n1 2 3 4 5 6 nan 1\n", "s.3dscen:3: bad number \"nan\""),
        ] {
            let e = parse_3dscen(text, p).unwrap_err().to_string();
            assert!(e.starts_with(want), "{text:?}: {e}");
        }
    }
}
