//! Moving AI `.scen` scenario files, version 1 (SPEC section 1), parsed over `&[u8]` so that
//! firmware can `include_bytes!` one.
//!
//! ```text
//! version 1
//! <bucket> \t <map file> \t <width> \t <height> \t <start x> \t <start y> \t <goal x> \t <goal y> \t <optimal length>
//! ```
//! Start and goal are cells; the planners use their centres `(x + 0.5, y + 0.5)`. The optimal
//! length is the 8-connected octile length without corner cutting. [`scenarios`] yields one
//! [`Scenario`] per line lazily (no allocation); errors carry the 1-based line and what was
//! wrong. [`Scenario::check_map`] refuses a scenario whose map name or size does not match the
//! map it is run on, or whose start or goal lies outside it. Line ends may be `\n` or `\r\n`;
//! blank lines are skipped.

use super::map::trim;
use crate::point::Point;
use core::fmt;

/// What was wrong with a `.scen` line.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ScenErrorKind {
    /// The first line is not `version <v>`.
    MissingVersion,
    /// A version other than 1 (or 1.0).
    UnsupportedVersion,
    /// A line without exactly 9 tab-separated fields.
    FieldCount {
        /// Fields found.
        found: u32,
    },
    /// A field that is not the number it must be, at this 1-based field.
    BadNumber {
        /// 1-based field (1 = bucket, 3 = width, ..., 9 = optimal length).
        field: u32,
    },
    /// The scenario names another map file than the one it is run on.
    MapNameMismatch,
    /// The scenario's width or height differs from the map's.
    MapSizeMismatch,
    /// The start or goal cell lies outside the scenario's width and height.
    CellOutside,
}

/// A `.scen` error: the 1-based line and what was wrong.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ScenError {
    /// 1-based line number.
    pub line: u32,
    /// What was wrong.
    pub kind: ScenErrorKind,
}

impl fmt::Display for ScenError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: ", self.line)?;
        match self.kind {
            ScenErrorKind::MissingVersion => f.write_str("expected `version 1` as the first line"),
            ScenErrorKind::UnsupportedVersion => {
                f.write_str("only scenario files of version 1 are supported")
            }
            ScenErrorKind::FieldCount { found } => {
                write!(f, "expected 9 tab-separated fields (bucket, map, width, height, start x, start y, goal x, goal y, optimal length), found {found}")
            }
            ScenErrorKind::BadNumber { field } => write!(f, "field {field} is not a valid number"),
            ScenErrorKind::MapNameMismatch => f.write_str("the scenario is for another map file"),
            ScenErrorKind::MapSizeMismatch => {
                f.write_str("the scenario's width and height differ from the map's")
            }
            ScenErrorKind::CellOutside => f.write_str("the start or goal cell lies outside the map"),
        }
    }
}

impl core::error::Error for ScenError {}

/// One problem of a scenario file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scenario<'a> {
    /// 1-based line of the scenario in its file.
    pub line: u32,
    /// Bucket (Moving AI groups problems by optimal length into buckets of 4).
    pub bucket: u32,
    /// The map file name as written (a path may precede it).
    pub map: &'a [u8],
    /// Map width the scenario was made for.
    pub width: u32,
    /// Map height the scenario was made for.
    pub height: u32,
    /// Start cell `(x, y)`.
    pub start: (u32, u32),
    /// Goal cell `(x, y)`.
    pub goal: (u32, u32),
    /// Optimal 8-connected octile length.
    pub optimal: f64,
}

impl Scenario<'_> {
    /// The start cell's centre.
    pub fn start_point(&self) -> Point {
        Point::new(self.start.0 as f32 + 0.5, self.start.1 as f32 + 0.5)
    }

    /// The goal cell's centre.
    pub fn goal_point(&self) -> Point {
        Point::new(self.goal.0 as f32 + 0.5, self.goal.1 as f32 + 0.5)
    }

    /// The map file name without a directory part.
    pub fn map_name(&self) -> &[u8] {
        match self.map.iter().rposition(|&b| b == b'/' || b == b'\\') {
            Some(i) => self.map.get(i + 1..).unwrap_or(&[]),
            None => self.map,
        }
    }

    /// Refuse the scenario on a map whose file name (without directories) or size does not
    /// match, or when its start or goal lies outside its own width and height.
    pub fn check_map(&self, map_name: &[u8], width: u32, height: u32) -> Result<(), ScenError> {
        let err = |kind| Err(ScenError { line: self.line, kind });
        let base = match map_name.iter().rposition(|&b| b == b'/' || b == b'\\') {
            Some(i) => map_name.get(i + 1..).unwrap_or(&[]),
            None => map_name,
        };
        if self.map_name() != base {
            return err(ScenErrorKind::MapNameMismatch);
        }
        if self.width != width || self.height != height {
            return err(ScenErrorKind::MapSizeMismatch);
        }
        let inside = |(x, y): (u32, u32)| x < width && y < height;
        if !inside(self.start) || !inside(self.goal) {
            return err(ScenErrorKind::CellOutside);
        }
        Ok(())
    }
}

fn integer(s: &[u8]) -> Option<u32> {
    let s = trim(s);
    if s.is_empty() || s.len() > 9 || !s.iter().all(u8::is_ascii_digit) {
        return None;
    }
    Some(s.iter().fold(0u32, |v, &b| v * 10 + u32::from(b - b'0')))
}

/// A non-negative decimal `digits[.digits]` (the optimal lengths of Moving AI files): the
/// nearest `f64` when all digits together are below 2^53, else within two roundings.
fn decimal(s: &[u8]) -> Option<f64> {
    let s = trim(s);
    let (int, frac) = match s.iter().position(|&b| b == b'.') {
        Some(i) => (s.get(..i)?, s.get(i + 1..)?),
        None => (s, &[][..]),
    };
    if int.is_empty() || int.len() > 15 || frac.len() > 15 {
        return None;
    }
    if !int.iter().chain(frac).all(u8::is_ascii_digit) {
        return None;
    }
    let whole = int.iter().fold(0u64, |v, &b| v * 10 + u64::from(b - b'0'));
    let part = frac.iter().fold(0u64, |v, &b| v * 10 + u64::from(b - b'0'));
    let scale = frac.iter().fold(1u64, |v, _| v * 10);
    // digits / 10^frac in one correctly rounded division when the digits are exact in an f64
    // (every Moving AI length: 8 decimals, under 10^7); otherwise the two parts.
    match whole.checked_mul(scale).and_then(|w| w.checked_add(part)) {
        Some(digits) if digits < 1 << 53 && scale < 1 << 53 => Some(digits as f64 / scale as f64),
        _ => Some(whole as f64 + part as f64 / scale as f64),
    }
}

/// The scenarios of a `.scen` file, one per non-blank line after the version line. The first
/// item is an error if the version line is missing or not version 1.
pub fn scenarios(bytes: &[u8]) -> impl Iterator<Item = Result<Scenario<'_>, ScenError>> {
    let body = bytes.strip_suffix(b"\n").unwrap_or(bytes);
    let mut lines = body
        .split(|&b| b == b'\n')
        .enumerate()
        .map(|(i, l)| ((i as u32).saturating_add(1), l.strip_suffix(b"\r").unwrap_or(l)));
    let mut header: Option<ScenError> = None;
    match lines.next() {
        Some((n, first)) => {
            let t = trim(first);
            match t.strip_prefix(b"version") {
                Some(v) if matches!(trim(v), b"1" | b"1.0") => {}
                Some(_) => header = Some(ScenError { line: n, kind: ScenErrorKind::UnsupportedVersion }),
                None => header = Some(ScenError { line: n, kind: ScenErrorKind::MissingVersion }),
            }
        }
        None => header = Some(ScenError { line: 1, kind: ScenErrorKind::MissingVersion }),
    }
    let failed = header.is_some();
    header.map(Err).into_iter().chain(
        lines.filter(move |_| !failed).filter(|(_, l)| !trim(l).is_empty()).map(|(n, l)| parse_line(n, l)),
    )
}

fn parse_line(n: u32, line: &[u8]) -> Result<Scenario<'_>, ScenError> {
    let err = |kind| ScenError { line: n, kind };
    let mut fields: [&[u8]; 9] = [&[]; 9];
    let mut found = 0u32;
    for (i, f) in line.split(|&b| b == b'\t').enumerate() {
        if let Some(slot) = fields.get_mut(i) {
            *slot = f;
        }
        found = (i as u32).saturating_add(1);
    }
    if found != 9 {
        return Err(err(ScenErrorKind::FieldCount { found }));
    }
    let [bucket, map, width, height, sx, sy, gx, gy, optimal] = fields;
    let int = |s: &[u8], field: u32| integer(s).ok_or(err(ScenErrorKind::BadNumber { field }));
    Ok(Scenario {
        line: n,
        bucket: int(bucket, 1)?,
        map: trim(map),
        width: int(width, 3)?,
        height: int(height, 4)?,
        start: (int(sx, 5)?, int(sy, 6)?),
        goal: (int(gx, 7)?, int(gy, 8)?),
        optimal: decimal(optimal).ok_or(err(ScenErrorKind::BadNumber { field: 9 }))?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_a_real_line_and_reports_errors_with_lines() {
        let text = b"version 1\r\n75\tost003d.map\t194\t194\t131\t50\t129\t95\t301.63455963\r\n\n14\tmaps/ost003d.map\t194\t194\t96\t186\t114\t137\t56.45584412\n";
        let v: [Result<Scenario<'_>, ScenError>; 2] = {
            let mut it = scenarios(text);
            [it.next().unwrap(), it.next().unwrap()]
        };
        let a = v[0].unwrap();
        assert_eq!((a.line, a.bucket, a.width, a.start, a.goal), (2, 75, 194, (131, 50), (129, 95)));
        // The nearest f64 to the printed decimal, as Rust parses it.
        assert_eq!(a.optimal, 301.63455963);
        assert_eq!(v[1].unwrap().optimal, 56.45584412);
        assert_eq!(a.start_point(), Point::new(131.5, 50.5));
        let b = v[1].unwrap();
        assert_eq!((b.line, b.map_name()), (4, &b"ost003d.map"[..]));
        assert!(b.check_map(b"../shared/maps/ost003d.map", 194, 194).is_ok());
        assert_eq!(b.check_map(b"den520d.map", 194, 194).unwrap_err().kind, ScenErrorKind::MapNameMismatch);
        assert_eq!(b.check_map(b"ost003d.map", 194, 193).unwrap_err().kind, ScenErrorKind::MapSizeMismatch);
        assert_eq!(scenarios(text).count(), 2);

        let first = |t: &'static [u8]| scenarios(t).next().unwrap().unwrap_err();
        assert_eq!(first(b"vers 1\n"), ScenError { line: 1, kind: ScenErrorKind::MissingVersion });
        assert_eq!(first(b"version 2\n1\tm\t1\t1\t0\t0\t0\t0\t0\n").kind, ScenErrorKind::UnsupportedVersion);
        assert_eq!(
            scenarios(b"version 2\n1\tm\t1\t1\t0\t0\t0\t0\t0\n").count(),
            1,
            "nothing after a bad version"
        );
        assert_eq!(first(b""), ScenError { line: 1, kind: ScenErrorKind::MissingVersion });
        let bad = |t: &'static [u8]| scenarios(t).next().unwrap().unwrap_err();
        assert_eq!(
            bad(b"version 1\n1\tm\t4\t4\t0\t0\t0\t0\n"),
            ScenError { line: 2, kind: ScenErrorKind::FieldCount { found: 8 } }
        );
        assert_eq!(
            bad(b"version 1\n1\tm\t4\tx\t0\t0\t0\t0\t1\n").kind,
            ScenErrorKind::BadNumber { field: 4 }
        );
        assert_eq!(
            bad(b"version 1\n1\tm\t4\t4\t0\t0\t0\t0\t-1\n").kind,
            ScenErrorKind::BadNumber { field: 9 }
        );
        let outside = scenarios(b"version 1\n1\tm\t4\t4\t4\t0\t0\t0\t1\n").next().unwrap().unwrap();
        assert_eq!(outside.check_map(b"m", 4, 4).unwrap_err().kind, ScenErrorKind::CellOutside);
    }
}
