//! Every bad input in `tests/bad-inputs.txt`, run through the real binary: the exit code, a
//! fragment of the message, one `qrrt: error:` line on failure, no panic, under 5 s each.

use std::process::Command;
use std::time::{Duration, Instant};

#[test]
fn every_bad_input_is_a_clean_refusal_or_a_bounded_run() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let table = std::fs::read_to_string(root.join("tests/bad-inputs.txt")).unwrap();
    let out_dir = std::env::temp_dir().join(format!("qrrt-bad-inputs-{}", std::process::id()));
    std::fs::create_dir_all(&out_dir).unwrap();
    let fixtures = root.join("fixtures/lattices");
    let bad = root.join("tests/bad-inputs");
    let mut cases = 0;
    for (n, line) in table.lines().enumerate() {
        let line = line.trim();
        // The Python section (`PY | ...`) is run by python/tests/test_bad_inputs.py.
        if line.is_empty() || line.starts_with('#') || line.starts_with("PY |") {
            continue;
        }
        let parts: Vec<&str> = line.splitn(3, " | ").collect();
        let [exit, fragment, args] = parts[..] else { panic!("tests/bad-inputs.txt:{}: malformed", n + 1) };
        let exit: i32 = exit.parse().unwrap();
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_qrrt"));
        for word in args.split_whitespace() {
            let word = word
                .replace("{fixtures}", &fixtures.display().to_string())
                .replace("{bad}", &bad.display().to_string())
                .replace("{out}", &out_dir.display().to_string());
            match word.split_once('=') {
                Some((var, value)) if var.chars().all(|c| c.is_ascii_uppercase() || c == '_') => {
                    cmd.env(var, value);
                }
                _ => {
                    cmd.arg(word);
                }
            }
        }
        let start = Instant::now();
        let out = cmd.output().unwrap();
        let took = start.elapsed();
        let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
        let what = format!("tests/bad-inputs.txt:{}: qrrt {args}", n + 1);
        assert_eq!(out.status.code(), Some(exit), "{what}\nstdout: {stdout}\nstderr: {stderr}");
        assert!(
            stdout.contains(fragment) || stderr.contains(fragment),
            "{what}: no {fragment:?} in\n{stdout}\n{stderr}"
        );
        assert!(!stderr.contains("panicked"), "{what}: {stderr}");
        if exit == 2 {
            assert!(stderr.starts_with("qrrt: error:") && stderr.lines().count() == 1, "{what}: {stderr}");
        }
        assert!(took < Duration::from_secs(5), "{what}: took {took:?}");
        cases += 1;
    }
    assert!(cases >= 30, "only {cases} cases in tests/bad-inputs.txt");
}
