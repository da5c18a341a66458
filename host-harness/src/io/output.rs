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

/// Write `bytes` to `path` by the rules of this module. The error names the file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    if path.as_os_str() == "-" {
        return write_stdout(bytes);
    }
    // The kernel follows the links (also /proc's magic ones, as /dev/stdout is).
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(format!("cannot write {}: it is a folder", path.display())),
        Ok(m) if !m.is_file() => {
            write_in_place(path, bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))
        }
        Ok(_) => {
            let is_link = std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
            let target = if is_link {
                std::fs::canonicalize(path)
                    .map_err(|e| format!("cannot resolve the link {}: {e}", path.display()))?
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
                return Err(format!(
                    "cannot write {}: the folder {} does not exist",
                    target.display(),
                    dir.display()
                ));
            }
            replace(&target, bytes).map_err(|e| fail(path, &target, e))
        }
        Err(e) => Err(format!("cannot write {}: {e}", path.display())),
    }
}

/// The error of a write to `target`, reached from `path`.
fn fail(path: &Path, target: &Path, e: std::io::Error) -> String {
    if target == path {
        format!("cannot write {}: {e}", path.display())
    } else {
        format!("cannot write {} (the target of {}): {e}", target.display(), path.display())
    }
}

/// The path a chain of symbolic links leads to (the path itself when it is none); a link's
/// relative target is taken from the link's folder. A dangling link leads to its target.
fn resolve(path: &Path) -> Result<PathBuf, String> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = std::fs::read_link(&p)
                    .map_err(|e| format!("cannot read the link {}: {e}", p.display()))?;
                p = if to.is_absolute() { to } else { folder_of(&p).join(to) };
            }
            _ => return Ok(p),
        }
    }
    Err(format!("cannot write {}: more than {MAX_LINKS} symbolic links in a row", path.display()))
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
fn write_stdout(bytes: &[u8]) -> Result<(), String> {
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|()| out.flush()) {
        Err(e) if e.kind() != ErrorKind::BrokenPipe => Err(format!("cannot write to standard output: {e}")),
        _ => Ok(()),
    }
}
