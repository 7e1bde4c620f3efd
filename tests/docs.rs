//! The documentation's relative links resolve: every `[text](target)` in
//! README.md and docs/ that is not a web address names a file of the
//! repository, and its `#anchor` (if any) a heading of that file.

mod common;

use std::path::{Path, PathBuf};

fn doc_files(root: &Path) -> Vec<PathBuf> {
    let mut out = vec![root.join("README.md")];
    out.extend(common::files_with_extension(&root.join("docs"), "md"));
    out
}

/// GitHub's anchor of a heading: lower case, punctuation but `-` and `_`
/// dropped, spaces as `-`.
fn anchor_of(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// The anchors of `text`'s headings (outside code blocks).
fn anchors(text: &str) -> Vec<String> {
    let mut in_block = false;
    let mut out = Vec::new();
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            in_block = !in_block;
        } else if !in_block && line.starts_with('#') {
            out.push(anchor_of(line.trim_start_matches('#')));
        }
    }
    out
}

/// The link targets of `text`: what stands in `](…)` outside code blocks.
fn links(text: &str) -> Vec<String> {
    let mut in_block = false;
    let mut out = Vec::new();
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            in_block = !in_block;
            continue;
        }
        if in_block {
            continue;
        }
        let mut rest = line;
        while let Some(at) = rest.find("](") {
            let after = &rest[at + 2..];
            let Some(end) = after.find(')') else { break };
            out.push(after[..end].to_string());
            rest = &after[end..];
        }
    }
    out
}

/// The links of `file` that do not resolve.
fn broken_links(file: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(file).expect("doc");
    let mut bad = Vec::new();
    for target in links(&text) {
        if target.starts_with("http://") || target.starts_with("https://") || target.starts_with("mailto:") {
            continue;
        }
        let (path, anchor) = match target.split_once('#') {
            Some((p, a)) => (p, Some(a)),
            None => (target.as_str(), None),
        };
        let resolved = if path.is_empty() {
            file.to_path_buf()
        } else {
            file.parent().expect("in a folder").join(path)
        };
        if !resolved.exists() {
            bad.push(format!("{}: ({target}): no such file", file.display()));
            continue;
        }
        if let Some(a) = anchor {
            let theirs = std::fs::read_to_string(&resolved)
                .map(|t| anchors(&t))
                .unwrap_or_default();
            if !theirs.iter().any(|h| h == a) {
                bad.push(format!("{}: ({target}): no heading #{a}", file.display()));
            }
        }
    }
    bad
}

#[test]
fn every_relative_link_in_the_docs_resolves() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let files = doc_files(root);
    assert!(files.len() >= 5, "{files:?}");
    let bad: Vec<String> = files.iter().flat_map(|f| broken_links(f)).collect();
    assert!(bad.is_empty(), "broken links:\n{}", bad.join("\n"));
}

#[test]
fn a_broken_link_or_anchor_is_found() {
    let dir = std::env::temp_dir().join(format!("densemerge-docs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch");
    let page = dir.join("page.md");
    std::fs::write(
        &page,
        "# Title\n\n## CSV columns (`run`)\n\n[ok](#csv-columns-run) [self](page.md#title) [gone](missing.md) [no](#nowhere) [web](https://example.org)\n```\n[in code](nothing.md)\n```\n",
    )
    .expect("page");
    let bad = broken_links(&page);
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(bad.len(), 2, "{bad:?}");
    assert!(bad[0].contains("missing.md") && bad[1].contains("#nowhere"), "{bad:?}");
}
