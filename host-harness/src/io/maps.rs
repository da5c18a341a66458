//! Map files on the host: read into lent host storage sized to the map, write, summarise.

use super::bounded::{read_declared, BoundedError, HEADER_BYTES};
use qrrt_kernel::grid::components::{label_components, max_components, Components};
use qrrt_kernel::grid::map::{parse_header, parse_map, write_map, MapError};
use qrrt_kernel::grid::{words_for, BitGrid, Grid, GridError};
use qrrt_kernel::rng::RngError;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Why a map could not be read, made or drawn from; each message is one line.
#[derive(Debug, thiserror::Error)]
pub enum MapFileError {
    /// Wider or taller than [`HOST_MAX_SIDE`].
    #[error("a {width} x {height} map is larger than the host's capacity of {HOST_MAX_SIDE} x {HOST_MAX_SIDE} cells")]
    TooLarge {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
    },
    /// The kernel refused the lattice.
    #[error(transparent)]
    Grid(#[from] GridError),
    /// The map text is malformed.
    #[error(transparent)]
    Map(#[from] MapError),
    /// The file could not be read.
    #[error("cannot read map {}: {source}", .path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A problem inside a named file.
    #[error("{}: {source}", .path.display())]
    InFile {
        /// The file.
        path: PathBuf,
        /// The problem.
        source: Box<MapFileError>,
    },
    /// A problem at a line of the map text.
    #[error("line {line}: {source}")]
    AtLine {
        /// 1-based line.
        line: u32,
        /// The problem.
        source: Box<MapFileError>,
    },
    /// The generator refused a draw.
    #[error(transparent)]
    Rng(#[from] RngError),
    /// A draw from a map without free cells.
    #[error("no free cell to draw from")]
    NoFreeCell,
    /// The file goes on past what its header declares (its rows and trailing blank space).
    #[error("the file is longer than its header declares: more than {limit} bytes")]
    TooLong {
        /// The most bytes the header allows.
        limit: u64,
    },
}

/// The host's lattice: the kernel's [`BitGrid`] over a `Vec` sized to the map (the kernel
/// stays fixed-capacity; the host lends it as much storage as a map needs).
pub type HostLattice = BitGrid<Vec<u32>>;

/// Longest side the host accepts (every Moving AI benchmark map fits).
pub const HOST_MAX_SIDE: u32 = 4096;
/// Most cells the host accepts: 4096 x 4096 (2 MiB of bits; component labels then take
/// 64 MiB).
pub const HOST_MAX_CELLS: usize = (HOST_MAX_SIDE as usize) * (HOST_MAX_SIDE as usize);

/// A `width x height` host lattice with every cell free.
pub fn lattice(width: u32, height: u32) -> Result<HostLattice, MapFileError> {
    let cells = width as usize * height as usize;
    if width > HOST_MAX_SIDE || height > HOST_MAX_SIDE {
        return Err(MapFileError::TooLarge { width, height });
    }
    Ok(BitGrid::with_storage(vec![0u32; words_for(cells)], width, height)?)
}

/// Read a `.map` file; the error is one line naming the file and the problem.
/// The file is read no further than its header declares ([`declared_bytes`]): a header
/// first, then at most its rows.
pub fn load(path: &Path) -> Result<HostLattice, MapFileError> {
    let in_file = |e: MapFileError| MapFileError::InFile { path: path.into(), source: Box::new(e) };
    let bytes = read_declared(path, declared_bytes).map_err(|e| match e {
        BoundedError::Io(source) => MapFileError::Read { path: path.into(), source },
        BoundedError::Header(e) => in_file(e),
        BoundedError::TooLong { limit } => in_file(MapFileError::TooLong { limit }),
    })?;
    parse(&bytes).map_err(in_file)
}

/// The most bytes a `.map` file may hold by its header (parsed from the file's first
/// [`HEADER_BYTES`]): that prefix, its `H` rows of `W` cells with `\r\n` endings, and as much
/// again of trailing blank space. A header over the host's capacity is refused here, before
/// its rows are read.
pub fn declared_bytes(prefix: &[u8]) -> Result<u64, MapFileError> {
    let header = parse_header(prefix)?;
    let (width, height) = (header.width, header.height);
    if width > HOST_MAX_SIDE || height > HOST_MAX_SIDE {
        let too_large = MapFileError::TooLarge { width, height };
        return Err(MapFileError::AtLine { line: header.map_line(), source: Box::new(too_large) });
    }
    let rows = u64::from(height) * (u64::from(width) + 2);
    Ok(2 * HEADER_BYTES + rows)
}

/// Parse map bytes into a host lattice of exactly the map's size (up to [`HOST_MAX_CELLS`]).
pub fn parse(bytes: &[u8]) -> Result<HostLattice, MapFileError> {
    let header = parse_header(bytes)?;
    let mut lattice = lattice(header.width, header.height)
        .map_err(|e| MapFileError::AtLine { line: header.map_line(), source: Box::new(e) })?;
    parse_map(bytes, &mut lattice)?;
    Ok(lattice)
}

/// Any grid as `.map` text.
pub fn to_text<G: Grid + ?Sized>(grid: &G) -> String {
    let mut s = String::new();
    // Writing into a String cannot fail.
    let _ = write_map(grid, &mut s);
    s
}

/// Labels and sizes of a lattice's components (host-allocated buffers).
pub fn components<G: Grid + ?Sized>(lattice: &G) -> (Vec<u32>, Vec<u32>) {
    let mut labels = vec![0u32; lattice.cells()];
    let mut sizes = vec![0u32; max_components(lattice.cells())];
    let count = match label_components(lattice, &mut labels, &mut sizes) {
        Ok(c) => c.count() as usize,
        // Buffers are sized to the documented bounds, so this cannot happen.
        Err(_) => 0,
    };
    sizes.truncate(count);
    (labels, sizes)
}

/// Labels of a lattice's 4-connected components on the torus: the left column is adjacent
/// to the right one and the top row to the bottom one (the periodic lattice of section IV-C's
/// p* estimate). Blocked cells get `NO_COMPONENT`; components are numbered in row-major order
/// of their first cell.
pub fn periodic_labels<G: Grid + ?Sized>(lattice: &G) -> Vec<u32> {
    use qrrt_kernel::grid::components::NO_COMPONENT;
    let (w, h) = (lattice.width() as usize, lattice.height() as usize);
    let free = |i: usize| lattice.is_free((i % w) as i64, (i / w) as i64);
    let mut labels = vec![NO_COMPONENT; w * h];
    let mut next = 0u32;
    let mut queue = std::collections::VecDeque::new();
    for first in 0..w * h {
        if labels[first] != NO_COMPONENT || !free(first) {
            continue;
        }
        labels[first] = next;
        queue.push_back(first);
        while let Some(i) = queue.pop_front() {
            let (x, y) = (i % w, i / w);
            let neighbours = [
                y * w + (x + 1) % w,
                y * w + (x + w - 1) % w,
                ((y + 1) % h) * w + x,
                ((y + h - 1) % h) * w + x,
            ];
            for j in neighbours {
                if labels[j] == NO_COMPONENT && free(j) {
                    labels[j] = next;
                    queue.push_back(j);
                }
            }
        }
        next += 1;
    }
    labels
}

/// The free cells of a labelled lattice, for uniform draws over its free space (the paper's
/// "free-random point", in any component).
pub struct FreeCells(Vec<(u32, u32)>);

impl FreeCells {
    /// The free cells of a `width x height` lattice labelled `comps`, in row-major order.
    pub fn of(comps: &Components<'_>, width: u32, height: u32) -> FreeCells {
        FreeCells(
            (0..height)
                .flat_map(|y| (0..width).map(move |x| (x, y)))
                .filter(|&(x, y)| comps.label(x, y).is_some())
                .collect(),
        )
    }

    /// Whether no cell is free.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// A uniform point of a uniformly drawn free cell (one `Rng::below`, then
    /// `point_in_cell`), and that cell.
    pub fn random_point(
        &self,
        rng: &mut qrrt_kernel::Rng,
    ) -> Result<(qrrt_kernel::Point, (u32, u32)), MapFileError> {
        let i = rng.below(self.0.len() as u64)? as usize;
        let cell = self.0.get(i).copied().ok_or(MapFileError::NoFreeCell)?;
        Ok((qrrt_kernel::grid::sample::point_in_cell(cell, rng), cell))
    }
}

/// What `qrrt map stats` prints.
#[derive(Serialize, Debug, Clone, PartialEq, Eq)]
pub struct MapStats {
    /// `W`.
    pub width: u32,
    /// `H`.
    pub height: u32,
    /// Blocked cells.
    pub blocked: usize,
    /// Number of 4-connected free components.
    pub components: usize,
    /// Cells in the largest component (0 when all blocked).
    pub largest_component: u32,
}

/// Summarise a lattice.
pub fn stats<G: Grid + ?Sized>(lattice: &G) -> MapStats {
    let (_, sizes) = components(lattice);
    MapStats {
        width: lattice.width(),
        height: lattice.height(),
        blocked: (0..lattice.cells()).filter(|&i| !lattice.is_free_index(i)).count(),
        components: sizes.len(),
        largest_component: sizes.iter().copied().max().unwrap_or(0),
    }
}

/// Where the shared real maps live, if this checkout has them (`../shared/maps` relative to
/// the workspace root, or `$QRRT_SHARED_MAPS`).
pub fn shared_maps_dir() -> Option<std::path::PathBuf> {
    if let Ok(p) = std::env::var("QRRT_SHARED_MAPS") {
        let p = std::path::PathBuf::from(p);
        return p.is_dir().then_some(p);
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/maps");
    root.is_dir().then_some(root)
}

/// All `.map` files in the shared maps folder, sorted by name (empty when absent).
pub fn shared_maps() -> Vec<std::path::PathBuf> {
    let Some(dir) = shared_maps_dir() else { return Vec::new() };
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "map"))
        .collect();
    v.sort();
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use qrrt_kernel::grid::components::NO_COMPONENT;

    #[test]
    fn the_torus_joins_opposite_edges_only() {
        // Open: the left and right columns are two components, and so are the top-left and
        // bottom-left corners' rows; on the torus the wrap joins each pair.
        let lattice = parse(b"type octile\nheight 3\nwidth 4\nmap\n.@@.\n@@@@\n.@@.\n").unwrap();
        let (open, sizes) = components(&lattice);
        assert_eq!(sizes.len(), 4);
        let torus = periodic_labels(&lattice);
        let at = |v: &[u32], x: usize, y: usize| v[y * 4 + x];
        assert_eq!(at(&torus, 0, 0), at(&torus, 3, 0), "left and right wrap");
        assert_eq!(at(&torus, 0, 0), at(&torus, 0, 2), "top and bottom wrap");
        assert_eq!(at(&torus, 0, 0), at(&torus, 3, 2));
        assert_ne!(at(&open, 0, 0), at(&open, 3, 0));
        assert_eq!(at(&torus, 1, 1), NO_COMPONENT);
        assert!(torus.iter().filter(|&&l| l != NO_COMPONENT).all(|&l| l == 0));
    }
}
