//! The `densemerge` binary: parse arguments, run, map errors to exit codes
//! (2 for bad input or a missing/wrong SUMO, 1 for failures while running).

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("densemerge: {}", one_line(&format!("{e:#}")));
            cli::exit_code_of(&e)
        }
    }
}

/// `message` on one line: a line break or other control character (a file
/// name may hold one) written as its escape, `\n`, so that an error is always
/// one line a script can read.
fn one_line(message: &str) -> String {
    message
        .chars()
        .flat_map(|c| {
            if c.is_control() {
                c.escape_default().collect::<Vec<_>>()
            } else {
                vec![c]
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn an_error_naming_a_file_with_a_line_break_stays_one_line() {
        assert_eq!(super::one_line("a\nb.toml: bad\tkey"), "a\\nb.toml: bad\\tkey");
        assert_eq!(super::one_line("plain: ok — ünï"), "plain: ok — ünï");
    }
}
