//! The Python package (`python/`): build its wheel into a virtual environment with
//! pip (maturin from PyPI) and run its pytest suite against this build's `qrrt`. Skipped
//! (with a message) when the environment or its packages cannot be installed; a wheel that
//! does not build, or a failing Python test, fails here.

use std::path::Path;
use std::process::Command;

fn tail(bytes: &[u8], lines: usize) -> String {
    let text = String::from_utf8_lossy(bytes);
    let all: Vec<&str> = text.lines().collect();
    all[all.len().saturating_sub(lines)..].join("\n")
}

#[test]
fn python_package_builds_and_its_tests_pass() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let venv = root.join("target/venv/python");
    let base = ["maturin>=1.9,<2", "numpy>=1.21", "pytest>=7", "hypothesis>=6"];
    let venv_with = |extra: &[&str]| {
        Command::new(root.join("tools/python-venv")).arg(&venv).args(base).args(extra).output()
    };
    // OMPL's wheel for the adapter's tests and mypy for the book's examples; without them
    // those tests skip.
    let made = match venv_with(&["ompl==2.0.1", "mypy>=1.8"]) {
        Ok(o) if o.status.success() => Ok(o),
        _ => venv_with(&[]),
    };
    let python = match made {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).trim().to_string(),
        Ok(o) => {
            eprintln!("SKIP python_package_builds_and_its_tests_pass: cannot install maturin, numpy, pytest, hypothesis: {}", tail(&o.stderr, 1));
            return;
        }
        Err(e) => {
            eprintln!("SKIP python_package_builds_and_its_tests_pass: cannot run tools/python-venv: {e}");
            return;
        }
    };
    // Without build isolation maturin's shim runs the `maturin` beside the interpreter.
    let bin = Path::new(&python).parent().map(Path::to_path_buf).unwrap_or_default();
    let path = std::env::join_paths(
        std::iter::once(bin).chain(std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default())),
    )
    .expect("a PATH");
    let install = Command::new(&python)
        .args(["-m", "pip", "install", "--no-build-isolation", "--disable-pip-version-check", "-q"])
        .arg(root.join("python"))
        .env("PATH", &path)
        .output()
        .expect("run pip install ./python");
    assert!(install.status.success(), "pip install ./python failed:\n{}", tail(&install.stderr, 40));
    let run = Command::new(&python)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider", "-rs"])
        .arg(root.join("python/tests"))
        .env("QRRT_BIN", env!("CARGO_BIN_EXE_qrrt"))
        .current_dir(&root)
        .output()
        .expect("run pytest");
    eprintln!("{}", tail(&run.stdout, 15));
    assert!(run.status.success(), "pytest failed:\n{}\n{}", tail(&run.stdout, 80), tail(&run.stderr, 20));
}
