//! The `reachrl` binary: parse the command line, run, report errors.

use clap::Parser;

fn main() -> std::process::ExitCode {
    let cli = reachrl::cli::Cli::parse();
    match cli.run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
