//! The commands the documentation shows, checked against the command line:
//! every `densemerge …` command in README.md and docs/ (in inline code or a
//! code block) that names a file is parsed by [`super::Cli`] as a user would
//! type it, and each bundled scenario or spec it names exists.

use super::Cli;
use clap::Parser;
use std::path::{Path, PathBuf};

/// The program names a documented command may start with.
const PROGRAMS: [&str; 3] = ["target/release/densemerge", "scripts/densemerge.sh", "densemerge"];

/// README.md and every Markdown file under docs/.
fn doc_files(root: &Path) -> Vec<PathBuf> {
    let mut out = vec![root.join("README.md")];
    let mut stack = vec![root.join("docs")];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).expect("docs/") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "md") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// The pieces of `text` that may hold a command: inline code spans and the
/// lines of fenced code blocks.
fn code_pieces(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_block = false;
    let mut prose = String::new();
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            in_block = !in_block;
            continue;
        }
        if in_block {
            out.push(line.trim().trim_start_matches("$ ").to_string());
        } else {
            prose.push_str(line);
            prose.push('\n');
        }
    }
    out.extend(prose.split('`').skip(1).step_by(2).map(str::to_string));
    out
}

/// The arguments of a documented command (program first), or None when
/// `piece` is no concrete command: no program first, a synopsis (`[`, `…`,
/// upper-case placeholders) or no file named.
fn command_of(piece: &str) -> Option<Vec<String>> {
    let words: Vec<&str> = piece.split_whitespace().collect();
    let program = words.first().filter(|w| PROGRAMS.contains(w))?;
    let args: Vec<&str> = words[1..]
        .iter()
        .copied()
        .take_while(|w| !w.starts_with('#') && !w.starts_with('|') && !w.starts_with('>') && *w != "&&")
        .collect();
    let placeholder = |w: &&str| {
        w.contains('[') || w.contains('…') || (w.len() > 1 && w.chars().all(|c| c.is_ascii_uppercase() || c == '_'))
    };
    let names_file = args
        .iter()
        .any(|w| w.contains('/') || w.ends_with(".toml") || w.ends_with(".csv"));
    if args.iter().any(placeholder) || !names_file {
        return None;
    }
    let _ = program;
    Some(std::iter::once("densemerge").chain(args).map(str::to_string).collect())
}

#[test]
fn every_documented_command_parses_and_names_files_that_exist() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut checked = 0;
    let mut bad = Vec::new();
    for file in doc_files(root) {
        let text = std::fs::read_to_string(&file).expect("doc");
        for args in code_pieces(&text).iter().filter_map(|p| command_of(p)) {
            checked += 1;
            let shown = args.join(" ");
            if let Err(e) = Cli::try_parse_from(&args) {
                bad.push(format!("{}: `{shown}`: {}", file.display(), e.kind()));
            }
            for path in args
                .iter()
                .filter(|a| a.starts_with("scenarios/") || a.starts_with("sumo_nets/"))
            {
                if !root.join(path).exists() {
                    bad.push(format!("{}: `{shown}`: {path} does not exist", file.display()));
                }
            }
        }
    }
    assert!(checked >= 10, "only {checked} documented commands found");
    assert!(
        bad.is_empty(),
        "documented commands that do not work:\n{}",
        bad.join("\n")
    );
}

#[test]
fn a_documented_command_with_a_wrong_flag_or_a_missing_file_is_caught() {
    let args = command_of("densemerge run scenarios/gap-4.8.toml --seeed 3").expect("a command");
    assert!(Cli::try_parse_from(&args).is_err());
    assert_eq!(command_of("densemerge run SCENARIO [--seed N]"), None, "a synopsis");
    assert_eq!(command_of("densemerge net"), None, "a mention");
    let pieces =
        code_pieces("text `densemerge check scenarios/x.toml` more\n```sh\n$ densemerge report a.csv # note\n```\n");
    let commands: Vec<_> = pieces.iter().filter_map(|p| command_of(p)).collect();
    assert_eq!(commands.len(), 2, "{pieces:?}");
    assert_eq!(commands[0], ["densemerge", "report", "a.csv"]);
}
