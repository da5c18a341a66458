//! `qrrt`: the host command line of the qrrt project. Each subcommand lives in its own module
//! under `cli/` of the library (so that the Python package parses the same options), with its
//! arguments and its `run`.

fn main() -> std::process::ExitCode {
    qrrt_harness::cli::main()
}
