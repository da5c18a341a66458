//! `qrrt`: the host command line of the qrrt project. Each subcommand lives in its own module
//! under `cli/`, with its arguments and its `run`.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
