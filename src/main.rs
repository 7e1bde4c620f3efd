//! The `densemerge` binary: parse arguments, run, map errors to exit codes
//! (2 for bad input or a missing/wrong SUMO, 1 for failures while running).

use std::process::ExitCode;

fn main() -> ExitCode {
    match densemerge::cli::run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("densemerge: {e:#}");
            densemerge::cli::exit_code_of(&e)
        }
    }
}
