//! The command line fuzzed as an adversarial user would (issue 27): argument vectors built
//! from clap's own definitions (`qrrt cli-spec`), so every option of every fast subcommand is
//! covered and new options join by themselves; the long subcommands are fuzzed too, with the
//! options that set their amount of work pinned small. Values mix valid ones, boundary values and
//! malformed files. Each run must exit 0, 2, 3 or 4; a refusal (2) is exactly one
//! `qrrt: error:` line; nothing panics or aborts; a run ends within its time limit under a
//! 4 GiB address-space limit; no output prints NaN or inf; `--json` output parses. Output
//! paths stay inside a fresh temporary folder.
//!
//! `QRRT_CLI_FUZZ_CASES` (default 400), `QRRT_CLI_FUZZ_LONG_CASES` (default 60) and
//! `QRRT_CLI_FUZZ_SEED` (default 1) set the campaign;
//! a longer one: `QRRT_CLI_FUZZ_CASES=20000 cargo test --release -p qrrt-harness --test cli_fuzz`.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The subcommands fuzzed: the ones whose every run is short on the fixtures. The long
/// jobs (experiment, scen, report, the benchmarks) have their bounds in tests/bad-inputs.txt.
const FAST: &[&str] = &[
    "map stats",
    "map random",
    "map scen",
    "reach",
    "grover",
    "theory",
    "plan",
    "digest",
    "figure l1",
    "figure goal-advantage",
    "merge",
];

/// Per-run wall-clock limit.
const TIME_LIMIT: Duration = Duration::from_secs(30);
/// A regular file in each case's folder, for output paths under it.
const BAD_OUT_FILE: &str = "plain-file";
/// A FIFO in each case's folder, read while the run lasts.
const FIFO: &str = "fifo";
/// A refusal of a bad output path must come within this (issue 39: before any work).
const OUT_REFUSAL: Duration = Duration::from_secs(2);

/// A reader of the case's FIFO for the run's whole life: it opens the FIFO (which waits for a
/// writer) and reads to its end; [`FifoReader::finish`] unblocks it when the run never opened
/// the FIFO.
struct FifoReader {
    path: PathBuf,
    thread: std::thread::JoinHandle<usize>,
}

impl FifoReader {
    fn start(path: &Path) -> Self {
        let p = path.to_path_buf();
        let thread = std::thread::spawn(move || {
            let mut buf = Vec::new();
            std::fs::File::open(&p).and_then(|mut f| f.read_to_end(&mut buf)).unwrap_or(0)
        });
        FifoReader { path: path.to_path_buf(), thread }
    }

    /// After the run: open the FIFO for writing without waiting (O_NONBLOCK), which lets a
    /// reader still waiting in open() go on to read nothing; then join it.
    fn finish(self) {
        use std::os::unix::fs::OpenOptionsExt;
        const O_NONBLOCK: i32 = 0o4000;
        drop(std::fs::OpenOptions::new().write(true).custom_flags(O_NONBLOCK).open(&self.path));
        let _ = self.thread.join();
    }
}

struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        self.0 >> 33
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a>(&mut self, v: &'a [String]) -> &'a str {
        &v[self.below(v.len())]
    }
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A value for an option: its fixed values (and one that is not), or a mix of valid,
/// boundary and malformed values, with files that exist, do not, or are broken.
fn value(rng: &mut Lcg, name: &str, values: &[String], tmp: &Path) -> String {
    if !values.is_empty() && rng.below(5) > 0 {
        return rng.pick(values).to_string();
    }
    let fixtures = root().join("fixtures/lattices");
    let bad = root().join("tests/bad-inputs");
    let is_out = ["out", "svg", "ompl-log"].contains(&name);
    if is_out {
        // Mostly a fresh path; else what issue 39 says must be refused at once (a path under
        // a regular file, a missing folder, a folder for a file), a FIFO (the run gets a
        // reader, as a shell pipeline gives it) or standard output.
        return match rng.below(10) {
            0 => tmp.join(BAD_OUT_FILE).join("x").display().to_string(),
            1 => tmp.join("nosuch").join("x").display().to_string(),
            2 => tmp.display().to_string(),
            3 => tmp.join(FIFO).display().to_string(),
            4 => "-".into(),
            _ => tmp.join(format!("o{}", rng.below(4))).display().to_string(),
        };
    }
    let files: Vec<String> = ["maze.map", "gen-32-r30-s1.map", "empty.map", "blocked.map", "corridor.map"]
        .iter()
        .map(|f| fixtures.join(f).display().to_string())
        .chain(std::fs::read_dir(&bad).map_or_else(
            |_| Vec::new(),
            |d| d.filter_map(|e| e.ok()).map(|e| e.path().display().to_string()).collect(),
        ))
        .chain([tmp.join("missing").display().to_string(), "/dev/null".into(), "-".into()])
        .collect();
    let pool: Vec<String> = [
        "0",
        "1",
        "-1",
        "-0",
        "2",
        "3",
        "7",
        "12",
        "0.5",
        "0.05",
        "1e30",
        "-1e30",
        "1e-40",
        "nan",
        "inf",
        "-inf",
        "",
        "é",
        "4294967295",
        "18446744073709551616",
        "3.5,3.5",
        "1.5,1.5",
        "13.5,13.5",
        "-1,2",
        "1,2,3,4",
        "0.5,0.5",
        "1/2",
        "0/0",
        "rrt,qrrt",
        "x",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain(["y".repeat(300)])
    .collect();
    let file_like = ["map", "pairs", "coefficients", "file", "dirs", "set", "ompl"].contains(&name);
    if file_like && rng.below(4) > 0 {
        let f = rng.pick(&files).to_string();
        if name == "set" || name == "ompl" {
            return format!("s={f}");
        }
        return f;
    }
    rng.pick(&pool).to_string()
}

fn run(args: &[String], tmp: &Path) -> (Option<i32>, String, String, Duration) {
    let exe = env!("CARGO_BIN_EXE_qrrt");
    // A 4 GiB address-space limit: a run that tries to allocate more aborts and is caught.
    let mut child = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 4194304; exec \"$0\" \"$@\"")
        .arg(exe)
        .args(args)
        .current_dir(tmp)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn qrrt");
    let (mut out, mut err) = (child.stdout.take().unwrap(), child.stderr.take().unwrap());
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = out.read_to_string(&mut s);
        s
    });
    let err_reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = err.read_to_string(&mut s);
        s
    });
    let started = Instant::now();
    let code = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status.code();
        }
        if started.elapsed() > TIME_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let elapsed = started.elapsed();
    (code, reader.join().unwrap_or_default(), err_reader.join().unwrap_or_default(), elapsed)
}

fn has_undefined_number(s: &str) -> bool {
    s.split(|c: char| !(c.is_ascii_alphanumeric() || c == '-' || c == '.'))
        .any(|w| matches!(w, "NaN" | "nan" | "inf" | "-inf" | "Infinity" | "-Infinity"))
}

/// The long subcommands, each with the options that set its amount of work pinned to small
/// values (and left out of the fuzzing); every other option is fuzzed as for the fast ones.
/// `bench growth` and `report` are left out: even their quick forms take minutes, and their
/// bounds are rows of tests/bad-inputs.txt and tests of their own.
fn long_pins() -> Vec<(&'static str, Vec<String>)> {
    let r = root();
    let scen = r.join("fixtures/scen/gen-72-r55-s7.scen").display().to_string();
    let maps = r.join("fixtures/lattices").display().to_string();
    let v = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    vec![
        ("validate", v(&["--pairs", "200", "--map-pairs", "50"])),
        (
            "experiment",
            v(&["--cases", "1", "--concentrations", "0.5", "--size", "16", "--nodes", "4", "--qubits", "6"]),
        ),
        (
            "figure advantage",
            v(&[
                "--cases",
                "1",
                "--map-cases",
                "0",
                "--concentrations",
                "0.5",
                "--size",
                "16",
                "--nodes",
                "3",
                "--qubits",
                "6",
            ]),
        ),
        ("figure pstar", v(&["--cases", "2", "--size", "16", "--nodes", "3", "--qubits", "6"])),
        (
            "figure parallel",
            v(&["--cases", "1", "--size", "16", "--nodes", "3", "--qubits", "6", "--workers", "1,4"]),
        ),
        (
            "chain",
            v(&[
                "--links",
                "5",
                "--runs",
                "1",
                "--max-oracle-calls",
                "5000",
                "--max-nodes",
                "256",
                "--qubits",
                "4",
            ]),
        ),
        ("bench plan", v(&["--cases", "1"])),
        ("bench grover", v(&["--qubits", "10", "--reps", "1", "--batch", "1"])),
        ("bench workload", Vec::new()),
        ("bench nearest", v(&["--side", "64", "--queries", "100"])),
        (
            "scen",
            vec![
                scen,
                "--map-dir".into(),
                maps,
                "--max-nodes".into(),
                "256".into(),
                "--qubits".into(),
                "6".into(),
                "--runs".into(),
                "1".into(),
                "--max-oracle-calls".into(),
                "5000".into(),
                "--max-simplify-calls".into(),
                "200".into(),
            ],
        ),
    ]
}

#[test]
fn every_generated_command_line_keeps_the_contract() {
    let cases: usize = std::env::var("QRRT_CLI_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(400);
    let pins: Vec<(&str, Vec<String>)> = FAST.iter().map(|&c| (c, Vec::new())).collect();
    campaign(&pins, cases, "fast");
}

#[test]
fn the_long_subcommands_keep_the_contract_with_their_work_pinned() {
    let cases: usize =
        std::env::var("QRRT_CLI_FUZZ_LONG_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(60);
    campaign(&long_pins(), cases, "long");
}

/// Run `cases` generated command lines over the subcommands of `pins` (each with its pinned
/// arguments first; pinned options and positionals are not fuzzed) and check the contract.
fn campaign(pins: &[(&str, Vec<String>)], cases: usize, what: &str) {
    let exe = env!("CARGO_BIN_EXE_qrrt");
    let spec = Command::new(exe).arg("cli-spec").output().expect("qrrt cli-spec");
    assert!(spec.status.success());
    let spec: serde_json::Value = serde_json::from_slice(&spec.stdout).expect("cli-spec JSON");
    let commands: Vec<(&serde_json::Value, &Vec<String>)> = spec
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|c| {
            let path: Vec<&str> = c["path"].as_array().unwrap().iter().map(|p| p.as_str().unwrap()).collect();
            let path = path.join(" ");
            pins.iter().find(|(name, _)| *name == path).map(|(_, pinned)| (c, pinned))
        })
        .collect();
    assert_eq!(commands.len(), pins.len(), "every {what} subcommand is in the spec");
    let seed: u64 = std::env::var("QRRT_CLI_FUZZ_SEED").ok().and_then(|v| v.parse().ok()).unwrap_or(1);
    let mut rng = Lcg(seed);
    let tmp = std::env::temp_dir().join(format!("qrrt-cli-fuzz-{what}-{}", std::process::id()));
    let mut failures = Vec::new();
    let mut codes = std::collections::BTreeMap::new();
    for case in 0..cases {
        let _ = std::fs::remove_dir_all(&tmp);
        std::fs::create_dir_all(&tmp).unwrap();
        std::fs::write(tmp.join(BAD_OUT_FILE), "a regular file\n").unwrap();
        let fifo = tmp.join(FIFO);
        assert!(Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success()), "mkfifo");
        let (c, pinned) = commands[rng.below(commands.len())];
        let mut args: Vec<String> =
            c["path"].as_array().unwrap().iter().map(|p| p.as_str().unwrap().into()).collect();
        args.extend(pinned.iter().cloned());
        let is_pinned = |name: &str, positional: bool| {
            (positional && !pinned.is_empty()) || pinned.iter().any(|a| a == &format!("--{name}"))
        };
        let opts = c["args"].as_array().unwrap();
        // Usually a map for the planners, so that runs get past the first refusal.
        if args[0] == "plan" && rng.below(4) > 0 {
            args.push("--map".into());
            args.push(root().join("fixtures/lattices/maze.map").display().to_string());
        }
        for _ in 0..rng.below(5) {
            let o = &opts[rng.below(opts.len())];
            let name = o["long"].as_str().unwrap_or(o["id"].as_str().unwrap()).to_string();
            let positional = o["positional"].as_bool().unwrap();
            if is_pinned(&name, positional) {
                continue;
            }
            let values: Vec<String> =
                o["values"].as_array().unwrap().iter().map(|v| v.as_str().unwrap().to_string()).collect();
            if !positional {
                args.push(format!("--{name}"));
            }
            if o["takes_value"].as_bool().unwrap() {
                args.push(value(&mut rng, &name, &values, &tmp));
            }
        }
        let reader = args.iter().any(|a| Path::new(a) == fifo).then(|| FifoReader::start(&fifo));
        let (code, out, err, elapsed) = run(&args, &tmp);
        if let Some(r) = reader {
            r.finish();
        }
        let bad_out = args.iter().any(|a| {
            a.starts_with(&tmp.join(BAD_OUT_FILE).display().to_string())
                || a.starts_with(&tmp.join("nosuch").display().to_string())
        });
        *codes.entry(code).or_insert(0) += 1;
        let mut why = Vec::new();
        match code {
            Some(0 | 3 | 4) => {}
            Some(2) => {
                if err.lines().count() != 1 || !err.starts_with("qrrt: error:") {
                    why.push(format!("a refusal of {} lines: {err:?}", err.lines().count()));
                }
            }
            Some(c) => why.push(format!("exit {c}")),
            None => why.push(format!("killed after {elapsed:?} (time limit or signal)")),
        }
        if err.contains("panicked") {
            why.push("a panic".into());
        }
        if bad_out && code == Some(2) && elapsed > OUT_REFUSAL {
            why.push(format!("a bad output path refused only after {elapsed:?}"));
        }
        if has_undefined_number(&out) {
            why.push("NaN or inf in stdout".into());
        }
        if args.iter().any(|a| a == "--json") && matches!(code, Some(0 | 3)) {
            for line in out.lines().filter(|l| l.starts_with('{') || l.starts_with('[')) {
                if serde_json::from_str::<serde_json::Value>(line).is_err() {
                    why.push(format!("unparsable JSON line {line:?}"));
                }
            }
        }
        if !why.is_empty() {
            failures.push(format!(
                "case {case}: qrrt {}: {}\n  stderr: {}",
                args.join(" "),
                why.join("; "),
                err.trim()
            ));
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
    eprintln!("cli fuzz ({what}): {cases} cases, seed {seed}, exit codes {codes:?}");
    assert!(
        failures.is_empty(),
        "{} of {cases} runs broke the contract:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
