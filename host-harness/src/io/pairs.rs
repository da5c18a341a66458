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

/// Parse pairs text given as bytes (a file or standard input). Errors name `source`, the
/// 1-based line and the problem: not UTF-8, not 4 fields, a bad or non-finite number.
pub fn parse(bytes: &[u8], source: &str) -> Result<Vec<PairLine>, String> {
    let body = bytes.strip_suffix(b"\n").unwrap_or(bytes);
    if body.is_empty() {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    for (i, raw) in body.split(|&b| b == b'\n').enumerate() {
        let n = i + 1;
        let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        let line = std::str::from_utf8(raw).map_err(|e| {
            format!("{source}:{n}: not UTF-8 text (invalid byte at column {})", e.valid_up_to() + 1)
        })?;
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            out.push(PairLine::Skip);
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != 4 {
            return Err(format!(
                "{source}:{n}: expected 4 comma-separated numbers px,py,tx,ty, found {}",
                fields.len()
            ));
        }
        let mut v = [0f32; 4];
        for (slot, f) in v.iter_mut().zip(&fields) {
            *slot = f.parse::<f32>().map_err(|_| format!("{source}:{n}: bad number {f:?}"))?;
            if !slot.is_finite() {
                return Err(format!("{source}:{n}: number {f:?} is not finite"));
            }
        }
        out.push(PairLine::Query(v));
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
        assert!(parse(b"1,2,3,4\n1,2,\xff,4\n", "p").unwrap_err().starts_with("p:2: not UTF-8"));
        assert!(parse(b"1,2,3\n", "p").unwrap_err().contains("p:1: expected 4"));
        assert!(parse(b"1,2,3,inf\n", "p").unwrap_err().contains("not finite"));
    }
}
