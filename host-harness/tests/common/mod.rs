//! What the binary's end-to-end tests share: running `qrrt` and a fresh temporary folder.

use std::path::PathBuf;
use std::process::Command;

/// Run the `qrrt` binary: `(exit code, stdout, stderr)`.
pub fn qrrt(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_qrrt")).args(args).output().expect("run qrrt");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// An empty folder `qrrt-<suite>-<pid>-<name>` in the temporary directory.
pub fn fresh_dir(suite: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("qrrt-{suite}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
