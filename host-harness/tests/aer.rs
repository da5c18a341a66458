//! bench/aer's comparison machinery, quickly: Qiskit Aer and qrrt on n = 10 and 12 agree
//! with sin^2((2k+1) theta) and both get timed. Skipped (with a message) when qiskit and
//! qiskit-aer cannot be installed; the rest of the suite does not depend on them.

use std::path::Path;
use std::process::Command;

#[test]
fn aer_and_qrrt_agree_on_small_grover_problems() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let venv = root.join("target/venv/aer");
    let made = Command::new(root.join("tools/python-venv"))
        .arg(&venv)
        .args(["qiskit==2.6.3", "qiskit-aer==0.18.4"])
        .output();
    let python = match made {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).trim().to_string(),
        Ok(o) => {
            let err = String::from_utf8_lossy(&o.stderr);
            eprintln!(
                "SKIP aer_and_qrrt_agree_on_small_grover_problems: cannot install qiskit-aer: {}",
                err.lines().last().unwrap_or("")
            );
            return;
        }
        Err(e) => {
            eprintln!("SKIP aer_and_qrrt_agree_on_small_grover_problems: cannot run tools/python-venv: {e}");
            return;
        }
    };
    let out = std::env::temp_dir().join(format!("qrrt-aer-{}", std::process::id()));
    let run = Command::new(&python)
        .arg(root.join("bench/aer/aer_vs_qrrt.py"))
        .args(["--qrrt", env!("CARGO_BIN_EXE_qrrt"), "--quick", "--out"])
        .arg(&out)
        .output()
        .expect("run aer_vs_qrrt.py");
    assert!(
        run.status.success(),
        "{}{}",
        String::from_utf8_lossy(&run.stdout),
        String::from_utf8_lossy(&run.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(v["meta"]["agreement"], true);
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    for r in rows {
        assert!(r["qrrt_p_error"].as_f64().unwrap() <= 1e-5);
        assert!(r["aer_double_p_error"].as_f64().unwrap() <= 1e-9);
        assert!(r["qrrt_ms"].as_f64().unwrap() > 0.0);
    }
    assert!(out.join("aer_vs_qrrt.svg").is_file() && out.join("results.md").is_file());
}
