//! The `densemerge` binary: parse arguments, run, map errors to exit codes
//! (2 for bad input or a missing/wrong SUMO, 1 for failures while running).

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("densemerge: {e:#}");
            cli::exit_code_of(&e)
        }
    }
}
