//! Output paths that are not regular files (issue 26): the binary never replaces a link, a
//! FIFO or a device with a regular file; a write that fails exits 2, names the path, and
//! leaves no temporary file behind. Every test checks that /dev/full is still a character
//! device afterwards.

mod common;

use common::{fresh_dir, qrrt};
use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::Command;

fn map() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/lattices/maze.map").display().to_string()
}

/// `qrrt plan` on the maze with an SVG written to `svg`.
fn plan_svg(svg: &Path) -> (i32, String, String) {
    qrrt(&["plan", "--map", &map(), "--algo", "rrt", "--nodes", "20", "--svg", svg.to_str().unwrap()])
}

fn dev_full_is_a_device() {
    let m = std::fs::metadata("/dev/full").expect("/dev/full");
    assert!(m.file_type().is_char_device(), "/dev/full is no longer a character device");
}

/// No `.NAME.tmp-PID` files left in `dir`.
fn no_temporaries(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.contains(".tmp-"), "temporary file {name} left behind");
    }
}

#[test]
fn a_symlink_is_followed_and_kept() {
    let dir = fresh_dir("output", "link");
    std::fs::create_dir(dir.join("real")).unwrap();
    let target = dir.join("real/tree.svg");
    std::fs::write(&target, b"old").unwrap();
    let link = dir.join("tree.svg");
    std::os::unix::fs::symlink("real/tree.svg", &link).unwrap();
    let (code, _, err) = plan_svg(&link);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link was replaced");
    let svg = std::fs::read_to_string(&target).unwrap();
    assert!(svg.starts_with("<svg"), "the target was not written: {svg:.40}");
    // A dangling link: its target is created.
    let dangling = dir.join("new.svg");
    std::os::unix::fs::symlink("real/new.svg", &dangling).unwrap();
    assert_eq!(plan_svg(&dangling).0, 0);
    assert!(std::fs::symlink_metadata(&dangling).unwrap().file_type().is_symlink());
    assert!(std::fs::read_to_string(dir.join("real/new.svg")).unwrap().starts_with("<svg"));
    no_temporaries(&dir);
    no_temporaries(&dir.join("real"));
    dev_full_is_a_device();
}

#[test]
fn a_fifo_is_streamed_into_and_kept() {
    let dir = fresh_dir("output", "fifo");
    let fifo = dir.join("pipe.svg");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("SKIP a_fifo_is_streamed_into_and_kept: mkfifo is not available");
        return;
    }
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let (code, _, err) = plan_svg(&fifo);
    assert_eq!(code, 0, "{err}");
    let got = reader.join().unwrap();
    assert!(got.starts_with(b"<svg"), "the reader got {} bytes", got.len());
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo(), "the FIFO was replaced");
    no_temporaries(&dir);
    dev_full_is_a_device();
}

#[test]
fn a_full_device_fails_cleanly() {
    let (code, _, err) = plan_svg(Path::new("/dev/full"));
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.starts_with("qrrt: error: cannot write /dev/full:"), "{err}");
    dev_full_is_a_device();
    no_temporaries(Path::new("/dev"));
}

#[test]
fn folders_missing_folders_and_stdout() {
    let dir = fresh_dir("output", "folders");
    let (code, _, err) = plan_svg(&dir);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("it is a folder"), "{err}");
    let missing: PathBuf = dir.join("no/such/folder/tree.svg");
    let (code, _, err) = plan_svg(&missing);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("does not exist"), "{err}");
    // `-` is standard output, and so is /dev/stdout (a link, through /proc, to a pipe here).
    for stdout in ["-", "/dev/stdout"] {
        let (code, out, err) = plan_svg(Path::new(stdout));
        assert_eq!(code, 0, "{stdout}: {err}");
        assert!(out.contains("<svg"), "{stdout}: {out:.80}");
    }
    no_temporaries(&dir);
    dev_full_is_a_device();
}

#[test]
fn a_read_only_folder_fails_cleanly() {
    let uid =
        Command::new("id").arg("-u").output().map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    if uid.as_deref().ok() == Some("0") {
        eprintln!(
            "SKIP a_read_only_folder_fails_cleanly: running as root, which writes into read-only folders"
        );
        dev_full_is_a_device();
        return;
    }
    let dir = fresh_dir("output", "readonly");
    let mut perm = std::fs::metadata(&dir).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perm, 0o555);
    std::fs::set_permissions(&dir, perm).unwrap();
    let (code, _, err) = plan_svg(&dir.join("tree.svg"));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("cannot write"), "{err}");
    no_temporaries(&dir);
    dev_full_is_a_device();
}
