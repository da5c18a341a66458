//! Output files. A regular file (or a path that does not exist yet) is written atomically: to
//! a temporary file in the same folder, then renamed, so an interrupted run never leaves a
//! truncated results.json, CSV or SVG behind. Anything else is never replaced:
//! * a symbolic link is followed, and its target written by the same rules (so `out.svg ->
//!   results/out.svg` updates the target and keeps the link);
//! * a FIFO, a character device or a socket (`/dev/stdout`, a named pipe) is written in place,
//!   streaming, and `-` means standard output;
//! * a folder is refused.
//!
//! A write that fails (no space, no permission, a missing folder) is an error that names the
//! path, and leaves no temporary file behind.

use std::io::{ErrorKind, Write};
use std::path::{Path, PathBuf};

/// Links followed at most before the path is refused (the kernel's own limit is 40).
const MAX_LINKS: usize = 40;

/// Why an output could not be written; every message names the path.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The path is a folder.
    #[error("cannot write {}: it is a folder", .path.display())]
    Folder {
        /// The path.
        path: PathBuf,
    },
    /// Writing, creating or renaming failed.
    #[error("cannot write {}: {source}", .path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Writing a link's target failed.
    #[error("cannot write {} (the target of {}): {source}", .target.display(), .path.display())]
    Target {
        /// The target written.
        target: PathBuf,
        /// The link given.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A link could not be resolved.
    #[error("cannot resolve the link {}: {source}", .path.display())]
    Resolve {
        /// The link.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A link could not be read.
    #[error("cannot read the link {}: {source}", .path.display())]
    ReadLink {
        /// The link.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Too many links in a row.
    #[error("cannot write {}: more than {MAX_LINKS} symbolic links in a row", .path.display())]
    LinkLoop {
        /// The path given.
        path: PathBuf,
    },
    /// The folder of a new file does not exist.
    #[error("cannot write {}: the folder {} does not exist", .path.display(), .dir.display())]
    NoFolder {
        /// The file.
        path: PathBuf,
        /// Its folder.
        dir: PathBuf,
    },
    /// A folder was wanted and the path is something else.
    #[error("cannot write into {}: it is not a folder", .path.display())]
    NotFolder {
        /// The path.
        path: PathBuf,
    },
    /// Standard output failed (a closed pipe is not a failure).
    #[error("cannot write to standard output: {0}")]
    Stdout(std::io::Error),
}

/// Write `bytes` to `path` by the rules of this module. The error names the file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    if path.as_os_str() == "-" {
        return write_stdout(bytes);
    }
    // The kernel follows the links (also /proc's magic ones, as /dev/stdout is).
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(WriteError::Folder { path: path.into() }),
        Ok(m) if !m.is_file() => {
            write_in_place(path, bytes).map_err(|source| WriteError::Io { path: path.into(), source })
        }
        Ok(_) => {
            let is_link = std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
            let target = if is_link {
                std::fs::canonicalize(path)
                    .map_err(|source| WriteError::Resolve { path: path.into(), source })?
            } else {
                path.to_path_buf()
            };
            replace(&target, bytes).map_err(|e| fail(path, &target, e))
        }
        Err(e) if e.kind() == ErrorKind::NotFound => {
            // Nothing there, or a dangling link: create the file (the link's target).
            let target = resolve(path)?;
            let dir = folder_of(&target);
            if !dir.is_dir() {
                return Err(WriteError::NoFolder { path: target, dir });
            }
            replace(&target, bytes).map_err(|e| fail(path, &target, e))
        }
        Err(source) => Err(WriteError::Io { path: path.into(), source }),
    }
}

/// The error of a write to `target`, reached from `path`.
fn fail(path: &Path, target: &Path, source: std::io::Error) -> WriteError {
    if target == path {
        WriteError::Io { path: path.into(), source }
    } else {
        WriteError::Target { target: target.into(), path: path.into(), source }
    }
}

/// The path a chain of symbolic links leads to (the path itself when it is none); a link's
/// relative target is taken from the link's folder. A dangling link leads to its target.
fn resolve(path: &Path) -> Result<PathBuf, WriteError> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = std::fs::read_link(&p)
                    .map_err(|source| WriteError::ReadLink { path: p.clone(), source })?;
                p = if to.is_absolute() { to } else { folder_of(&p).join(to) };
            }
            _ => return Ok(p),
        }
    }
    Err(WriteError::LinkLoop { path: path.into() })
}

fn folder_of(path: &Path) -> PathBuf {
    path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new(".")).to_path_buf()
}

/// A temporary file in the target's folder, then a rename over the target.
fn replace(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
    let tmp = folder_of(path).join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Open an existing special file for writing and stream the bytes into it.
fn write_in_place(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut f = std::fs::OpenOptions::new().write(true).open(path)?;
    f.write_all(bytes)?;
    f.flush()
}

/// `-`: standard output; a closed pipe ends the output quietly, as for every other output.
fn write_stdout(bytes: &[u8]) -> Result<(), WriteError> {
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|()| out.flush()) {
        Err(e) if e.kind() != ErrorKind::BrokenPipe => Err(WriteError::Stdout(e)),
        _ => Ok(()),
    }
}

/// Check, before any work, that [`write_atomic`] can write `path`: `-`, a FIFO or
/// another special file are taken as they are (a FIFO is not opened: that would wait for its
/// reader); a folder is refused; a regular file, a link's target or a new file needs a folder
/// that exists and takes a new file (a probe file is made there and removed).
pub fn check_file(path: &Path) -> Result<(), WriteError> {
    if path.as_os_str() == "-" {
        return Ok(());
    }
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(WriteError::Folder { path: path.into() }),
        Ok(m) if !m.is_file() => Ok(()),
        Ok(_) | Err(_) => {
            let target = match std::fs::canonicalize(path) {
                Ok(t) => t,
                Err(_) => resolve(path)?,
            };
            let dir = folder_of(&target);
            if dir.exists() && !dir.is_dir() {
                return Err(WriteError::NotFolder { path: dir });
            }
            if !dir.is_dir() {
                return Err(WriteError::NoFolder { path: target, dir });
            }
            probe(&dir).map_err(|e| fail(path, &target, e))
        }
    }
}

/// Make the output folder `dir` with its parents, before any work, and check that it takes
/// new files: a path under a regular file, a read-only place or a file given as a
/// folder is refused with its reason.
pub fn prepare_dir(dir: &Path) -> Result<(), WriteError> {
    // The nearest part of the path that exists must be a folder (`file.csv/x` names a file).
    if let Some(there) = dir.ancestors().find(|a| !a.as_os_str().is_empty() && a.exists()) {
        if !there.is_dir() {
            return Err(WriteError::NotFolder { path: there.into() });
        }
    }
    std::fs::create_dir_all(dir).map_err(|source| WriteError::Io { path: dir.into(), source })?;
    probe(dir).map_err(|source| WriteError::Io { path: dir.into(), source })
}

/// Create and remove a probe file in `dir`: whether the folder takes new files.
fn probe(dir: &Path) -> std::io::Result<()> {
    let p = dir.join(format!(".qrrt-probe-{}", std::process::id()));
    std::fs::File::create(&p)?;
    std::fs::remove_file(&p)
}
