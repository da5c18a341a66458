//! The `qrrt reach` pairs format: one query `px,py,tx,ty` per line; blank lines and lines
//! starting with `#` are kept as lines (they answer nothing), so output line `n` always
//! belongs to input line `n`.

/// One line of a pairs file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PairLine {
    /// A query `[px, py, tx, ty]`.
    Query([f32; 4]),
    /// A blank or comment line.
    Skip,
}

/// A pairs line that does not parse: `source:line: problem`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{source_name}:{line}: {problem}")]
pub struct PairsError {
    /// The file name or `-`.
    pub source_name: String,
    /// 1-based line.
    pub line: usize,
    /// What is wrong with it.
    pub problem: PairsProblem,
}

/// What is wrong with a pairs line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PairsProblem {
    /// Not UTF-8 (1-based column of the first invalid byte).
    #[error("not UTF-8 text (invalid byte at column {0})")]
    NotUtf8(usize),
    /// Not 4 fields.
    #[error("expected 4 comma-separated numbers px,py,tx,ty, found {0}")]
    Fields(usize),
    /// Not `2 D` fields on a `D`-dimensional map (`want` fields).
    #[error("expected {want} comma-separated numbers (the start's {d} coordinates, then the target's), found {found}", d = .want / 2)]
    FieldsN {
        /// Fields a line needs.
        want: usize,
        /// Fields it has.
        found: usize,
    },
    /// A field that is not a number.
    #[error("bad number {0:?}")]
    BadNumber(String),
    /// A field that is not finite.
    #[error("number {0:?} is not finite")]
    NotFinite(String),
}

/// Parse pairs text given as bytes (a file or standard input). Errors name `source`, the
/// 1-based line and the problem: not UTF-8, not 4 fields, a bad or non-finite number.
pub fn parse(bytes: &[u8], source: &str) -> Result<Vec<PairLine>, PairsError> {
    Ok(parse_fields(bytes, source, 4)?
        .into_iter()
        .map(|l| match l.as_deref() {
            Some(&[a, b, c, d]) => PairLine::Query([a, b, c, d]),
            _ => PairLine::Skip,
        })
        .collect())
}

/// [`parse`] for lines of `n` numbers (`2 D` on a `D`-dimensional map): `None` for a blank or
/// comment line.
pub fn parse_fields(bytes: &[u8], source: &str, n: usize) -> Result<Vec<Option<Vec<f32>>>, PairsError> {
    let body = bytes.strip_suffix(b"\n").unwrap_or(bytes);
    if body.is_empty() {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    for (i, raw) in body.split(|&b| b == b'\n').enumerate() {
        let line_no = i + 1;
        let err = |problem| PairsError { source_name: source.to_string(), line: line_no, problem };
        let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        let line = std::str::from_utf8(raw).map_err(|e| err(PairsProblem::NotUtf8(e.valid_up_to() + 1)))?;
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            out.push(None);
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != n {
            let problem = if n == 4 {
                PairsProblem::Fields(fields.len())
            } else {
                PairsProblem::FieldsN { want: n, found: fields.len() }
            };
            return Err(err(problem));
        }
        let mut v = vec![0f32; n];
        for (slot, f) in v.iter_mut().zip(&fields) {
            *slot = f.parse::<f32>().map_err(|_| err(PairsProblem::BadNumber(f.to_string())))?;
            if !slot.is_finite() {
                return Err(err(PairsProblem::NotFinite(f.to_string())));
            }
        }
        out.push(Some(v));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_stay_aligned_and_errors_name_the_line() {
        let v = parse(b"1,2,3,4\n\n# note\r\n5,6,7,8\n", "p").unwrap();
        assert_eq!(v.len(), 4);
        assert_eq!(v[1], PairLine::Skip);
        assert_eq!(v[3], PairLine::Query([5.0, 6.0, 7.0, 8.0]));
        assert!(parse(b"1,2,3,4\n1,2,\xff,4\n", "p").unwrap_err().to_string().starts_with("p:2: not UTF-8"));
        assert!(parse(b"1,2,3\n", "p").unwrap_err().to_string().contains("p:1: expected 4"));
        assert!(parse(b"1,2,3,inf\n", "p").unwrap_err().to_string().contains("not finite"));
    }
}
