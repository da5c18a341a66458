//! The command line: parsing, dispatch, and the one-line error contract (exit 2 on bad
//! input, with `qrrt: error: ...` on stderr; `qrrt plan` also exits 3 when a budget ran out).

mod args;
mod bench;
mod chain;
mod digest;
mod experiment;
mod figure;
mod grover;
pub mod map;
mod merge;
pub mod plan;
mod reach;
mod report;
mod scen;
mod theory;
mod validate;

use clap::{Parser, Subcommand};
use std::io::Write;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "qrrt", version, about = "Quantum search approaches to sampling-based motion planning")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Map files: statistics and random lattices.
    Map(map::MapArgs),
    /// Answer reachability queries: one line `1` or `0` per `px,py,tx,ty` line of PAIRS.
    Reach(reach::ReachArgs),
    /// Cross-check the kernel oracle against the f64 reference on random lattices and the
    /// shared real maps, printing agreement counts.
    Validate(validate::ValidateArgs),
    /// Simulate Grover search: m random marked entries of 2^n, k iterates, S shots.
    Grover(grover::GroverArgs),
    /// The paper's closed-form quantities as JSON, for a database (--qubits, --marked) or a
    /// lattice (--concentration, --size [--nodes]).
    Theory(theory::TheoryArgs),
    /// Plan with q-RRT, classical RRT or q-FPS and print the tree (SPEC 5 JSON with --json).
    /// Exit status: 0 complete, 3 budget exhausted (or tree full before the goal), 2 bad input.
    Plan(plan::PlanArgs),
    /// The paper's experiment (sections V-B, V-C): q-RRT (one or more rules) vs classical RRT
    /// building an M-node tree in random L x L lattices over a sweep of r, or on real maps
    /// (--maps); prints a table with standard errors and writes results.json, summary.csv and
    /// two SVG figures. The main job: runs on defaults.
    Experiment(experiment::ExperimentArgs),
    /// The paper's other figures: `pstar` (section V-A, p* and p2* against measured
    /// database shares), `l1` (section V-D, connectivity against L1 distance), and
    /// `advantage` (RRT's calls over q-RRT's against the reachable share).
    Figure(figure::FigureArgs),
    /// Print the firmware workloads' digest as the host computes it (firmware/check compares
    /// it byte for byte with the Cortex-M4F and Cortex-M0 runs under QEMU).
    Digest(digest::DigestArgs),
    /// Benchmarks (real work, timed in this run against a baseline measured in the same run).
    Bench(bench::BenchArgs),
    /// Run every problem of a Moving AI scenario file with each planner (solved = the tree
    /// holds the exact goal); prints a summary by bucket and writes results.json,
    /// results.csv, summary.txt, two SVG plots and, with --ompl-log, OMPL's benchmark log.
    Scen(scen::ScenArgs),
    /// OMPL's kinematic-chain benchmark (SPEC 8): qrrt's planners on d links in the horn.
    Chain(chain::ChainArgs),
    /// Every figure of the paper in its own settings (SVG) and DIR/README.md comparing the
    /// paper's numbers with ours within stated tolerances. Exit status 4 when a comparison
    /// fails.
    Report(report::ReportArgs),
    /// Merge the folders of `--shard K/N` runs of `qrrt experiment`, `qrrt scen` or `qrrt
    /// report` into the whole run's folder (byte for byte the unsharded run's, but for the
    /// wall times).
    Merge(merge::MergeArgs),
    /// The command line itself as JSON (every subcommand and its options, from clap's own
    /// definitions), for the command-line fuzzer (`host-harness/tests/cli_fuzz.rs`).
    #[command(hide = true)]
    CliSpec,
}

/// Parse, run, and turn every failure into one line on stderr.
pub fn main() -> ExitCode {
    main_from(std::env::args_os())
}

/// [`main`] on the given words (the first is the program's name), as the Python package's
/// `qrrt.cli` runs a subcommand in its own process.
pub fn main_from<I, T>(words: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(words) {
        Ok(cli) => cli,
        Err(e) => return clap_error(e),
    };
    let result = match cli.command {
        Command::Map(a) => map::run(a),
        Command::Reach(a) => reach::run(a),
        Command::Validate(a) => validate::run(a),
        Command::Grover(a) => grover::run(a),
        Command::Theory(a) => theory::run(a),
        Command::Plan(a) => plan::run(a),
        Command::Experiment(a) => experiment::run(a),
        Command::Figure(a) => figure::run(a),
        Command::Digest(a) => digest::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Scen(a) => scen::run(a),
        Command::Chain(a) => chain::run(a),
        Command::Report(a) => report::run(a),
        Command::Merge(a) => merge::run(a),
        Command::CliSpec => cli_spec(),
    };
    match result {
        Ok(code) => {
            // A run that went through prints its warnings last; a failed one only its error.
            for w in take_warnings() {
                let _ =
                    writeln!(std::io::stderr(), "qrrt: warning: {}", qrrt_harness::io::text::one_line(&w));
            }
            code
        }
        Err(msg) => {
            let _ = writeln!(
                std::io::stderr(),
                "qrrt: error: {}",
                qrrt_harness::io::text::one_line(&msg.to_string())
            );
            ExitCode::from(2)
        }
    }
}

/// Warnings of this run, printed when it ends well (a failure is one line).
static WARNINGS: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

/// Keep a warning for the end of the run (`qrrt: warning: ...` on stderr, only if the run
/// succeeds).
pub(crate) fn warn(message: String) {
    if let Ok(mut w) = WARNINGS.lock() {
        w.push(message);
    }
}

/// The warnings kept so far, taken (the Python package turns them into Python warnings).
pub fn take_warnings() -> Vec<String> {
    WARNINGS.lock().map(|mut w| std::mem::take(&mut *w)).unwrap_or_default()
}

/// Help and version go to stdout with status 0; a parse error becomes one line, status 2.
fn clap_error(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp
        | ErrorKind::DisplayVersion
        | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            let _ = write!(std::io::stdout(), "{e}");
            ExitCode::SUCCESS
        }
        _ => {
            let _ = writeln!(std::io::stderr(), "qrrt: error: {} (see `qrrt --help`)", clap_line(&e));
            ExitCode::from(2)
        }
    }
}

/// A clap error as one line: clap's message spans lines (the error, the arguments it names, a
/// usage block); this keeps the message and the names.
pub fn clap_line(e: &clap::Error) -> String {
    let text = e.to_string();
    let message: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty())
        .collect();
    let message = message.join(" ");
    message.strip_prefix("error: ").unwrap_or(&message).to_string()
}

/// A failure at the CLI edge: a library error or a refusal of the CLI's own, printed as its
/// one-line message (`qrrt: error: ...`, exit status 2). The library's errors are typed
/// (`thiserror`, one per module); here they only become text.
pub type Failure = Box<dyn std::error::Error + Send + Sync>;

/// Write `text` to stdout. A closed pipe (`qrrt ... | head`) is not an error: the reader has
/// what it wanted.
pub(crate) fn emit(text: &str) -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(format!("cannot write to standard output: {e}").into()),
    }
}

/// [`emit`] with a newline.
pub(crate) fn emitln(text: &str) -> Result<(), Failure> {
    emit(&format!("{text}\n"))
}

/// Pretty JSON of a value, or the serialiser's error as a message.
pub(crate) fn to_json<T: serde::Serialize + ?Sized>(v: &T) -> Result<String, Failure> {
    Ok(serde_json::to_string_pretty(v)?)
}

/// Write a file atomically (a temporary file in the same folder, then a rename), naming it in
/// the error.
/// Make an output folder and check that it takes files (before any work).
pub(crate) fn out_dir(dir: &std::path::Path) -> Result<(), Failure> {
    Ok(qrrt_harness::io::output::prepare_dir(dir)?)
}

/// Check that an output file can be written (before any work).
pub(crate) fn out_file(path: &std::path::Path) -> Result<(), Failure> {
    Ok(qrrt_harness::io::output::check_file(path)?)
}

pub(crate) fn write_file(path: &std::path::Path, bytes: &[u8]) -> Result<(), Failure> {
    Ok(qrrt_harness::io::output::write_atomic(path, bytes)?)
}

/// Every leaf subcommand (its path of names) with its arguments: long name (or the
/// positional's id), whether it takes a value, and its possible values when they are fixed.
fn cli_spec() -> Result<ExitCode, Failure> {
    use clap::CommandFactory;
    fn walk(cmd: &clap::Command, path: &mut Vec<String>, out: &mut Vec<serde_json::Value>) {
        let subs: Vec<&clap::Command> = cmd.get_subcommands().filter(|c| !c.is_hide_set()).collect();
        if subs.is_empty() {
            let args: Vec<serde_json::Value> = cmd
                .get_arguments()
                .filter(|a| !a.is_hide_set() && a.get_id() != "help" && a.get_id() != "version")
                .map(|a| {
                    serde_json::json!({
                        "long": a.get_long(),
                        "id": a.get_id().as_str(),
                        "positional": a.is_positional(),
                        "takes_value": a.get_action().takes_values(),
                        "values": a.get_possible_values().iter().map(|v| v.get_name().to_string()).collect::<Vec<_>>(),
                    })
                })
                .collect();
            out.push(serde_json::json!({ "path": path.clone(), "args": args }));
        }
        for sub in subs {
            path.push(sub.get_name().to_string());
            walk(sub, path, out);
            path.pop();
        }
    }
    let mut out = Vec::new();
    walk(&Cli::command(), &mut Vec::new(), &mut out);
    emitln(&serde_json::to_string(&out)?)?;
    Ok(ExitCode::SUCCESS)
}
