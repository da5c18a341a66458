//! Moving AI `.map` files (SPEC section 1): parser over `&[u8]` and writer.
//!
//! ```text
//! type octile
//! height H
//! width W
//! map
//! <H rows of W characters>
//! ```
//! Row `y` is the `y`-th line after `map`. Free: `.` `G` `S`; blocked: `@` `O` `T` `W`.
//! The parser works on a byte slice so firmware can `include_bytes!` a map; errors carry the
//! 1-based line number and what was wrong. Line ends may be `\n` or `\r\n`; blank lines after
//! the last row are allowed.

use super::{BitGrid, Grid};
use core::fmt;

/// What was wrong with a `.map` file.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum MapErrorKind {
    /// The first line is not `type <name>`.
    MissingType,
    /// No `height N` line before `map`.
    MissingHeight,
    /// No `width N` line before `map`.
    MissingWidth,
    /// A header line that is none of `type`, `height`, `width`, `map`.
    UnknownHeader,
    /// `height` or `width` is not a positive decimal integer.
    BadNumber,
    /// The header ended (or the file did) without a `map` line.
    MissingMapLine,
    /// A character that is neither free nor blocked, at this 0-based column.
    BadCell {
        /// 0-based column of the character.
        column: u32,
    },
    /// A row with fewer than `W` characters.
    ShortRow {
        /// Characters found.
        found: u32,
    },
    /// A row with more than `W` characters.
    LongRow {
        /// Characters found.
        found: u32,
    },
    /// The file ended before `H` rows.
    MissingRows {
        /// Rows found.
        found: u32,
    },
    /// A non-blank line after the `H`-th row.
    ExtraRow,
    /// `W x H` exceeds the lattice's capacity (or a side is over 65535).
    TooLarge,
    /// A second `height` or `width` line.
    DuplicateHeader,
}

/// A `.map` parse error: the 1-based line it was found on and what was wrong.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct MapError {
    /// 1-based line number.
    pub line: u32,
    /// What was wrong.
    pub kind: MapErrorKind,
}

impl fmt::Display for MapError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: ", self.line)?;
        match self.kind {
            MapErrorKind::MissingType => f.write_str("expected `type <name>` as the first line"),
            MapErrorKind::MissingHeight => f.write_str("no `height N` line before `map`"),
            MapErrorKind::MissingWidth => f.write_str("no `width N` line before `map`"),
            MapErrorKind::UnknownHeader => {
                f.write_str("unknown header line (expected `height`, `width` or `map`)")
            }
            MapErrorKind::BadNumber => f.write_str("size is not a positive integer"),
            MapErrorKind::MissingMapLine => f.write_str("header has no `map` line"),
            MapErrorKind::BadCell { column } => {
                write!(f, "column {column}: character is not a map cell (free: . G S, blocked: @ O T W)")
            }
            MapErrorKind::ShortRow { found } => write!(f, "short row ({found} characters)"),
            MapErrorKind::LongRow { found } => write!(f, "long row ({found} characters)"),
            MapErrorKind::MissingRows { found } => {
                write!(f, "file ends after {found} map rows, fewer than `height`")
            }
            MapErrorKind::ExtraRow => f.write_str("extra row after the last map row"),
            MapErrorKind::TooLarge => f.write_str("map is larger than the lattice's capacity"),
            MapErrorKind::DuplicateHeader => f.write_str("`height` or `width` given twice"),
        }
    }
}

impl core::error::Error for MapError {}

/// The `width` and `height` a header declares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MapHeader {
    /// `W`.
    pub width: u32,
    /// `H`.
    pub height: u32,
    /// 1-based number of the `map` line (= 0-based index of the first row).
    first_row: u32,
}

impl MapHeader {
    /// 1-based number of the `map` line (where a size error is reported).
    pub fn map_line(&self) -> u32 {
        self.first_row
    }
}

/// Lines of a byte slice with their 1-based numbers, `\r` stripped.
fn lines(bytes: &[u8]) -> impl Iterator<Item = (u32, &[u8])> {
    let body = bytes.strip_suffix(b"\n").unwrap_or(bytes);
    body.split(|&b| b == b'\n').enumerate().map(|(i, l)| {
        let l = l.strip_suffix(b"\r").unwrap_or(l);
        ((i as u32).saturating_add(1), l)
    })
}

/// `s` without leading and trailing ASCII white space.
pub(crate) fn trim(s: &[u8]) -> &[u8] {
    let start = s.iter().position(|b| !b.is_ascii_whitespace()).unwrap_or(s.len());
    let end = s.iter().rposition(|b| !b.is_ascii_whitespace()).map_or(start, |e| e + 1);
    s.get(start..end).unwrap_or(&[])
}

fn parse_number(s: &[u8]) -> Option<u32> {
    let s = trim(s);
    if s.is_empty() || s.len() > 9 {
        return None;
    }
    let mut v: u32 = 0;
    for &b in s {
        if !b.is_ascii_digit() {
            return None;
        }
        v = v * 10 + u32::from(b - b'0');
    }
    if v == 0 {
        None
    } else {
        Some(v)
    }
}

/// Read only the header: `W`, `H` and where the rows start.
pub fn parse_header(bytes: &[u8]) -> Result<MapHeader, MapError> {
    let mut width = None;
    let mut height = None;
    let mut last = 0;
    for (n, line) in lines(bytes) {
        last = n;
        let t = trim(line);
        if n == 1 {
            if !t.starts_with(b"type") {
                return Err(MapError { line: n, kind: MapErrorKind::MissingType });
            }
            continue;
        }
        if t == b"map" {
            let height = height.ok_or(MapError { line: n, kind: MapErrorKind::MissingHeight })?;
            let width = width.ok_or(MapError { line: n, kind: MapErrorKind::MissingWidth })?;
            return Ok(MapHeader { width, height, first_row: n });
        }
        let slot = match (t.strip_prefix(b"height"), t.strip_prefix(b"width")) {
            (Some(rest), _) => Some((&mut height, rest)),
            (None, Some(rest)) => Some((&mut width, rest)),
            (None, None) => None,
        };
        if let Some((slot, rest)) = slot {
            if slot.is_some() {
                return Err(MapError { line: n, kind: MapErrorKind::DuplicateHeader });
            }
            *slot = Some(parse_number(rest).ok_or(MapError { line: n, kind: MapErrorKind::BadNumber })?);
        } else {
            return Err(MapError { line: n, kind: MapErrorKind::UnknownHeader });
        }
    }
    let kind = if last == 0 { MapErrorKind::MissingType } else { MapErrorKind::MissingMapLine };
    Err(MapError { line: last.max(1), kind })
}

/// Parse a `.map` file into `lattice` (resized to the file's `W x H`; any word storage with
/// room for it: a fixed [`super::Lattice`], lent words, or a host `Vec`).
pub fn parse_map<S: AsRef<[u32]> + AsMut<[u32]>>(
    bytes: &[u8],
    lattice: &mut BitGrid<S>,
) -> Result<MapHeader, MapError> {
    let header = parse_header(bytes)?;
    lattice
        .reset(header.width, header.height)
        .map_err(|_| MapError { line: header.first_row, kind: MapErrorKind::TooLarge })?;
    let mut rows: u32 = 0;
    let mut last_line = header.first_row;
    for (n, line) in lines(bytes).skip(header.first_row as usize) {
        last_line = n;
        if rows == header.height {
            if !trim(line).is_empty() {
                return Err(MapError { line: n, kind: MapErrorKind::ExtraRow });
            }
            continue;
        }
        // Characters first: a row with a character that is no cell (a multi-byte UTF-8 one
        // included) is that error, whatever its length.
        if let Some(x) =
            line.iter().position(|c| !matches!(c, b'.' | b'G' | b'S' | b'@' | b'O' | b'T' | b'W'))
        {
            return Err(MapError { line: n, kind: MapErrorKind::BadCell { column: x as u32 } });
        }
        let found = line.len() as u32;
        if found < header.width {
            return Err(MapError { line: n, kind: MapErrorKind::ShortRow { found } });
        }
        if found > header.width {
            return Err(MapError { line: n, kind: MapErrorKind::LongRow { found } });
        }
        for (x, &c) in line.iter().enumerate() {
            let blocked = matches!(c, b'@' | b'O' | b'T' | b'W');
            if blocked {
                lattice
                    .set_blocked(x as u32, rows, true)
                    .map_err(|_| MapError { line: n, kind: MapErrorKind::TooLarge })?;
            }
        }
        rows += 1;
    }
    if rows < header.height {
        return Err(MapError {
            line: last_line.saturating_add(1),
            kind: MapErrorKind::MissingRows { found: rows },
        });
    }
    Ok(header)
}

/// Write any grid in the `.map` format (`type octile`, `.` free, `@` blocked, `\n` endings).
/// [`parse_map`] reads back exactly the same lattice.
pub fn write_map<G: Grid + ?Sized, O: fmt::Write>(grid: &G, out: &mut O) -> fmt::Result {
    write!(out, "type octile\nheight {}\nwidth {}\nmap\n", grid.height(), grid.width())?;
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            let c = if grid.is_free(i64::from(x), i64::from(y)) { '.' } else { '@' };
            out.write_char(c)?;
        }
        out.write_char('\n')?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Lattice32;

    #[test]
    fn parses_and_reports_lines() {
        let mut l = Lattice32::new(1, 1).unwrap();
        let ok = b"type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n.@T\r\nGSO\r\n\r\n";
        let h = parse_map(ok, &mut l).unwrap();
        assert_eq!((h.width, h.height), (3, 2));
        assert!(l.is_blocked(1, 0) && l.is_blocked(2, 0) && l.is_blocked(2, 1));
        assert_eq!(l.blocked_count(), 3);

        let bad = b"type octile\nheight 2\nwidth 3\nmap\n.@.\n.x.\n";
        assert_eq!(
            parse_map(bad, &mut l),
            Err(MapError { line: 6, kind: MapErrorKind::BadCell { column: 1 } })
        );
        let accent = "type octile\nheight 1\nwidth 9\nmap\n........\u{e9}\n".as_bytes();
        assert_eq!(
            parse_map(accent, &mut l),
            Err(MapError { line: 5, kind: MapErrorKind::BadCell { column: 8 } })
        );
        let short = b"type octile\nheight 2\nwidth 3\nmap\n..\n...\n";
        assert_eq!(parse_map(short, &mut l).unwrap_err().line, 5);
        let missing = b"type octile\nheight 3\nwidth 3\nmap\n...\n...\n";
        assert_eq!(parse_map(missing, &mut l).unwrap_err().kind, MapErrorKind::MissingRows { found: 2 });
        let big = b"type octile\nheight 40\nwidth 40\nmap\n";
        assert_eq!(parse_map(big, &mut l).unwrap_err().kind, MapErrorKind::TooLarge);
        assert_eq!(parse_header(b"").unwrap_err().kind, MapErrorKind::MissingType);
        assert_eq!(
            parse_header(b"type octile\nheight x\n").unwrap_err(),
            MapError { line: 2, kind: MapErrorKind::BadNumber }
        );
        assert_eq!(
            parse_header(b"type octile\nwidth 3\nmap\n").unwrap_err().kind,
            MapErrorKind::MissingHeight
        );
        assert_eq!(
            parse_header(b"type octile\nheight 3\nheight 4\nwidth 3\nmap\n").unwrap_err(),
            MapError { line: 3, kind: MapErrorKind::DuplicateHeader }
        );
    }
}
