//! The architecture's boundaries, checked on the source: the layer order is
//! written once, as the order of `pub mod` lines in `src/lib.rs` (a blank line
//! between layers; modules of one paragraph are one layer), and no module may
//! name (`crate::x`) a module of a later layer. Every function stays within
//! 80 lines.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Modules outside the layering: the test fixtures (compiled only for unit
/// tests) and the Python extension module, which sits on top of everything.
const OUTSIDE_LAYERS: [&str; 2] = ["test_support", "py"];

/// The longest a function may be, lines from its signature to its closing brace.
const MAX_FUNCTION_LINES: usize = 80;

/// Each layered module of `lib_rs` and its layer (0: the lowest).
fn layers(lib_rs: &str) -> BTreeMap<String, usize> {
    let mut layer = 0;
    let mut seen_module_in_layer = false;
    let mut out = BTreeMap::new();
    for line in lib_rs.lines() {
        let line = line.trim();
        if line.is_empty() {
            if seen_module_in_layer {
                layer += 1;
                seen_module_in_layer = false;
            }
            continue;
        }
        if let Some(name) = line.strip_prefix("pub mod").and_then(|r| r.trim().strip_suffix(';')) {
            out.insert(name.trim().to_string(), layer);
            seen_module_in_layer = true;
        }
    }
    out
}

/// Every `.rs` file under `dir`.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    common::files_with_extension(dir, "rs")
}

/// The top-level module a file of `src/` belongs to (`src/planner/game.rs` → `planner`).
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).ok()?;
    let first = rel.components().next()?.as_os_str().to_str()?;
    Some(first.trim_end_matches(".rs").to_string())
}

/// The modules `text` names as `crate::name`, with the line of each (comments skipped).
fn crate_paths(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(at) = rest.find("crate::") {
            let after = &rest[at + "crate::".len()..];
            let name: String = after.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            if !name.is_empty() {
                out.push((n + 1, name));
            }
            rest = after;
        }
    }
    out
}

/// The upward imports of the tree at `src`: (file, line, its module, the module it names).
fn upward_imports(src: &Path) -> Vec<String> {
    let lib = std::fs::read_to_string(src.join("lib.rs")).expect("lib.rs");
    let layer = layers(&lib);
    let mut bad = Vec::new();
    for file in rust_files(src) {
        let Some(module) = module_of(src, &file) else { continue };
        if OUTSIDE_LAYERS.contains(&module.as_str()) {
            continue;
        }
        let Some(&own) = layer.get(&module) else { continue };
        let text = std::fs::read_to_string(&file).expect("source");
        for (line, name) in crate_paths(&text) {
            if let Some(&theirs) = layer.get(&name) {
                if theirs > own {
                    bad.push(format!(
                        "{}:{line}: `{module}` imports `{name}`, a later layer",
                        file.display()
                    ));
                }
            }
        }
    }
    bad
}

/// The functions of `text` longer than [`MAX_FUNCTION_LINES`]: a line that
/// opens a function (`fn name(` after optional qualifiers) at some indentation
/// runs to the first later line that is `}` at that indentation (the layout
/// `cargo fmt` gives).
fn long_functions(text: &str) -> Vec<(usize, String, usize)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let trimmed = line.trim_start();
        let indent = line.len() - trimmed.len();
        let signature = trimmed
            .trim_start_matches("pub(crate) ")
            .trim_start_matches("pub(super) ")
            .trim_start_matches("pub ")
            .trim_start_matches("const ")
            .trim_start_matches("unsafe ")
            .trim_start_matches("extern \"C\" ");
        let Some(after) = signature.strip_prefix("fn ") else {
            continue;
        };
        let name: String = after.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
        // A declaration without a body (a trait method) ends with `;` before
        // any `{`; a one-line function closes on its own line.
        let Some(open) = lines[i..]
            .iter()
            .position(|l| l.contains('{') || l.trim_end().ends_with(';'))
        else {
            continue;
        };
        if !lines[i + open].contains('{') || lines[i + open].trim_end().ends_with('}') {
            continue;
        }
        let close = " ".repeat(indent) + "}";
        let Some(end) = lines[i..].iter().position(|l| *l == close) else {
            continue;
        };
        let length = end + 1;
        if length > MAX_FUNCTION_LINES {
            out.push((i + 1, name, length));
        }
    }
    out
}

fn src_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

#[test]
fn no_module_imports_one_of_a_later_layer() {
    let bad = upward_imports(&src_dir());
    assert!(
        bad.is_empty(),
        "upward imports (layer order: src/lib.rs):\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_layer_check_sees_an_upward_import() {
    let dir = std::env::temp_dir().join(format!("densemerge-layers-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("geom")).expect("scratch tree");
    std::fs::write(dir.join("lib.rs"), "pub mod geom;\n\npub mod planner;\n").expect("lib.rs");
    std::fs::write(dir.join("geom/mod.rs"), "use crate::planner::Plan; // up\n").expect("geom");
    std::fs::write(dir.join("planner.rs"), "use crate::geom::Box;\n").expect("planner");
    let bad = upward_imports(&dir);
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(bad.len(), 1, "{bad:?}");
    assert!(bad[0].contains("`geom` imports `planner`"), "{bad:?}");
}

#[test]
fn every_function_is_at_most_eighty_lines() {
    let mut bad = Vec::new();
    for file in rust_files(&src_dir()) {
        let text = std::fs::read_to_string(&file).expect("source");
        for (line, name, length) in long_functions(&text) {
            bad.push(format!("{}:{line}: fn {name} is {length} lines", file.display()));
        }
    }
    assert!(
        bad.is_empty(),
        "functions over {MAX_FUNCTION_LINES} lines:\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_length_check_measures_a_function_from_signature_to_brace() {
    let body: String = (0..MAX_FUNCTION_LINES).map(|_| "    x += 1;\n").collect();
    let long = format!("pub fn long() {{\n{body}}}\n\nfn short() {{\n    x\n}}\n");
    assert_eq!(
        long_functions(&long),
        vec![(1, "long".to_string(), MAX_FUNCTION_LINES + 2)]
    );
    let trait_decl = "trait T {\n    fn declared(&self);\n}\n";
    assert!(long_functions(trait_decl).is_empty());
}
