//! Reading a file no further than its header declares: a map file's header gives its size,
//! so a reader first takes [`HEADER_BYTES`], asks the header how long the whole file may be,
//! and stops there. `/dev/zero`, a 500 MB file of NUL bytes, or a header followed by endless
//! text are refused after at most the declared size plus one byte, never read whole.

use std::io::Read;
use std::path::Path;

/// How much of a file is read before its header is parsed (a header is a few short lines).
pub const HEADER_BYTES: u64 = 64 * 1024;

/// Why a bounded read stopped.
#[derive(Debug)]
pub enum BoundedError<E> {
    /// The file could not be opened or read.
    Io(std::io::Error),
    /// The header (in the first [`HEADER_BYTES`]) is malformed or declares too large a map.
    Header(E),
    /// The file is longer than its header declares.
    TooLong {
        /// The most bytes the header allows.
        limit: u64,
    },
}

/// Read `path`, at most [`HEADER_BYTES`] first; a file that ends within them is returned whole
/// (its parser checks it). Otherwise `declared(prefix)` gives the most bytes the whole file
/// may hold by its header, or the header's error, and reading stops one byte past that.
pub fn read_declared<E>(
    path: &Path,
    declared: impl FnOnce(&[u8]) -> Result<u64, E>,
) -> Result<Vec<u8>, BoundedError<E>> {
    let file = std::fs::File::open(path).map_err(BoundedError::Io)?;
    let mut bytes = Vec::new();
    (&file).take(HEADER_BYTES).read_to_end(&mut bytes).map_err(BoundedError::Io)?;
    if (bytes.len() as u64) < HEADER_BYTES {
        return Ok(bytes);
    }
    let limit = declared(&bytes).map_err(BoundedError::Header)?;
    let rest = limit.saturating_sub(bytes.len() as u64).saturating_add(1);
    (&file).take(rest).read_to_end(&mut bytes).map_err(BoundedError::Io)?;
    if bytes.len() as u64 > limit {
        return Err(BoundedError::TooLong { limit });
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn declared_10k(_: &[u8]) -> Result<u64, String> {
        Ok(HEADER_BYTES + 10_000)
    }

    #[test]
    fn dev_zero_stops_at_the_declared_size() {
        let path = Path::new("/dev/zero");
        if !path.exists() {
            return;
        }
        match read_declared(path, declared_10k) {
            Err(BoundedError::TooLong { limit }) => assert_eq!(limit, HEADER_BYTES + 10_000),
            other => panic!("expected TooLong, got {:?}", other.map(|b| b.len())),
        }
        let refused = read_declared(path, |_| Err::<u64, _>("bad header"));
        assert!(matches!(refused, Err(BoundedError::Header("bad header"))));
    }

    #[test]
    fn short_and_declared_files_are_read_whole() {
        let dir = std::env::temp_dir().join(format!("qrrt-bounded-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let short = dir.join("short");
        std::fs::write(&short, b"type octile\n").unwrap();
        assert_eq!(read_declared(&short, declared_10k).unwrap(), b"type octile\n");
        let long = dir.join("long");
        let n = (HEADER_BYTES + 10_000) as usize;
        std::fs::write(&long, vec![b'.'; n]).unwrap();
        assert_eq!(read_declared(&long, declared_10k).unwrap().len(), n);
        std::fs::write(&long, vec![b'.'; n + 1]).unwrap();
        assert!(matches!(read_declared(&long, declared_10k), Err(BoundedError::TooLong { .. })));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
