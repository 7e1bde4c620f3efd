//! `report.html`: one self-contained page (no network; styles, script and
//! pictures inlined) holding the digest, the tables along the sweep's axes,
//! every cell in a table that sorts by any column and filters by text, every
//! failing episode with the command that replays it, and the pictures.

use super::digest::{cell_title, replay_command, ReplaySource};
use super::row::EpisodeRow;
use super::summary::Cell;
use super::table::share_above;
use crate::episode::Outcome;
use base64::Engine;
use std::fmt::Write;

/// The most failing episodes the page lists.
pub const FAILURES_LISTED: usize = 2000;

/// `text` with `&`, `<`, `>` and `"` escaped.
pub fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Inline Markdown of the report's own text: `code` spans.
fn inline(text: &str) -> String {
    let mut out = String::new();
    for (i, part) in escape(text).split('`').enumerate() {
        if i % 2 == 1 {
            let _ = write!(out, "<code>{part}</code>");
        } else {
            out.push_str(part);
        }
    }
    out
}

fn table_cells(line: &str) -> Vec<&str> {
    line.trim().trim_matches('|').split(" | ").map(str::trim).collect()
}

/// The subset of Markdown the report writes (headings, pipe tables, list
/// items, paragraphs) as HTML; tables become sortable.
pub fn markdown_to_html(md: &str) -> String {
    let mut out = String::new();
    let lines: Vec<&str> = md.lines().collect();
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        if let Some(h) = line.strip_prefix("### ") {
            let _ = writeln!(out, "<h3>{}</h3>", inline(h));
        } else if line.starts_with('|') {
            let _ = writeln!(out, "<table class=\"sortable\"><thead><tr>");
            for h in table_cells(line) {
                let _ = write!(out, "<th>{}</th>", inline(h));
            }
            out.push_str("</tr></thead><tbody>\n");
            i += 1;
            while i < lines.len() && lines[i].starts_with('|') {
                if !lines[i].starts_with("|---") {
                    out.push_str("<tr>");
                    for c in table_cells(lines[i]) {
                        let _ = write!(out, "<td>{}</td>", inline(c));
                    }
                    out.push_str("</tr>\n");
                }
                i += 1;
            }
            out.push_str("</tbody></table>\n");
            continue;
        } else if let Some(item) = line.strip_prefix("- ") {
            let _ = writeln!(out, "<p class=\"item\">{}</p>", inline(item));
        } else if let Some(cont) = line.strip_prefix("  ") {
            let _ = writeln!(out, "<p class=\"cont\">{}</p>", inline(cont));
        } else if !line.trim().is_empty() {
            let _ = writeln!(out, "<p>{}</p>", inline(line));
        }
        i += 1;
    }
    out
}

fn imposed_hard(c: &Cell) -> Option<f64> {
    share_above(c.metric("imposed_max_decel_mps2"), 8.0, true)
}

fn num_cell(out: &mut String, v: Option<f64>, decimals: usize, unit: &str) {
    match v {
        Some(x) => {
            let _ = write!(out, "<td data-v=\"{x}\">{x:.decimals$}{unit}</td>");
        }
        None => out.push_str("<td data-v=\"\">–</td>"),
    }
}

/// Every cell, sortable and filterable.
fn cells_table(out: &mut String, cells: &[Cell]) {
    let _ = writeln!(
        out,
        "<h2>Cells</h2>\n<p><input id=\"cell-filter\" type=\"search\" placeholder=\"filter cells: any text, e.g. regime=paper\" size=\"50\"> <span id=\"cell-count\">{n} of {n} cells</span></p>",
        n = cells.len()
    );
    out.push_str("<table class=\"sortable\" id=\"cells\"><thead><tr>");
    for h in [
        "Cell",
        "Policy",
        "Depth",
        "Episodes",
        "Merged",
        "Timeouts",
        "Collisions",
        "Off road",
        "Errors",
        "Mean merge (s)",
        "Imposed ≥ 8 m/s²",
        "Mean min distance (m)",
    ] {
        let _ = write!(out, "<th>{h}</th>");
    }
    out.push_str("</tr></thead><tbody>\n");
    for c in cells {
        let _ = write!(
            out,
            "<tr><td>{}</td><td>{}</td><td data-v=\"{}\">{}</td><td data-v=\"{}\">{}</td>",
            escape(&c.scenario),
            escape(&c.policy.to_string()),
            c.depth,
            c.depth,
            c.episodes,
            c.episodes
        );
        num_cell(out, Some(100.0 * c.success_rate()), 1, " %");
        for n in [c.timeouts, c.collisions, c.off_road, c.errors] {
            let _ = write!(out, "<td data-v=\"{n}\">{n}</td>");
        }
        num_cell(out, c.mean_merge_s, 1, "");
        num_cell(out, imposed_hard(c), 1, " %");
        num_cell(out, c.mean_min_distance_m, 2, "");
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody></table>\n");
}

/// Every failing episode with its replay command.
fn failures_table(out: &mut String, rows: &[EpisodeRow], source: ReplaySource) {
    let failed: Vec<&EpisodeRow> = rows
        .iter()
        .filter(|r| matches!(r.outcome, Outcome::Collision | Outcome::OffRoad | Outcome::Error))
        .collect();
    let _ = writeln!(out, "<h2>Failing episodes ({})</h2>", failed.len());
    if failed.is_empty() {
        out.push_str("<p>None: no collision, no off-road episode, no error.</p>\n");
        return;
    }
    out.push_str("<table class=\"sortable\" id=\"failures\"><thead><tr><th>Outcome</th><th>Cell</th><th>Seed</th><th>Error</th><th>Replay</th></tr></thead><tbody>\n");
    for r in failed.iter().take(FAILURES_LISTED) {
        let _ = writeln!(
            out,
            "<tr><td>{}</td><td>{}</td><td data-v=\"{}\">{}</td><td>{}</td><td><code>{}</code></td></tr>",
            r.outcome,
            escape(&cell_title(&r.cell_name(), r.variant(), r.depth)),
            r.seed,
            r.seed,
            escape(&r.error),
            escape(&replay_command(r, source))
        );
    }
    out.push_str("</tbody></table>\n");
    if failed.len() > FAILURES_LISTED {
        let _ = writeln!(
            out,
            "<p>… and {} more in report.md.</p>",
            failed.len() - FAILURES_LISTED
        );
    }
}

const STYLE: &str = "body{font-family:sans-serif;margin:1.5em;max-width:110em;color:#222}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}
th,td{border:1px solid #ccc;padding:.2em .5em;text-align:left}
th{background:#eef;cursor:pointer;user-select:none}
th[data-dir=asc]::after{content:' ▲'}th[data-dir=desc]::after{content:' ▼'}
tbody tr:nth-child(even){background:#f8f8f8}
p.cont{margin:-.6em 0 .4em 1.5em}code{font-size:.9em;background:#f3f3f3}
img{max-width:100%;border:1px solid #ddd;margin:.5em 0}
#cells{table-layout:fixed;width:100%}#cells th:first-child{width:30%}";

const SCRIPT: &str = "window.reportErrors = [];
window.addEventListener('error', e => window.reportErrors.push(String(e.message)));
function value(cell) { return cell.dataset.v !== undefined ? cell.dataset.v : cell.textContent.trim(); }
function sortBy(th) {
  const table = th.closest('table'), body = table.tBodies[0];
  const column = Array.prototype.indexOf.call(th.parentNode.children, th);
  const ascending = th.dataset.dir !== 'asc';
  table.querySelectorAll('th').forEach(h => delete h.dataset.dir);
  th.dataset.dir = ascending ? 'asc' : 'desc';
  const keyed = Array.from(body.rows).map(r => {
    const v = value(r.cells[column]);
    return { row: r, text: v, number: parseFloat(v) };
  });
  keyed.sort((a, b) => {
    let c;
    if (!isNaN(a.number) && !isNaN(b.number)) c = a.number - b.number;
    else if (!isNaN(a.number)) c = -1;
    else if (!isNaN(b.number)) c = 1;
    else c = a.text.localeCompare(b.text);
    return ascending ? c : -c;
  });
  // Reordered while out of the document: one layout instead of one per row.
  const next = body.nextSibling;
  table.removeChild(body);
  keyed.forEach(k => body.appendChild(k.row));
  table.insertBefore(body, next);
}
document.querySelectorAll('table.sortable th').forEach(th => th.addEventListener('click', () => sortBy(th)));
const filter = document.getElementById('cell-filter');
filter.addEventListener('input', () => {
  const words = filter.value.toLowerCase().split(/\\s+/).filter(w => w);
  const rows = Array.from(document.getElementById('cells').tBodies[0].rows);
  let shown = 0;
  rows.forEach(r => {
    const text = r.textContent.toLowerCase();
    r.hidden = !words.every(w => text.includes(w));
    if (!r.hidden) shown++;
  });
  document.getElementById('cell-count').textContent = shown + ' of ' + rows.length + ' cells';
});";

/// The page: `summary_md` (the digest and the tables along the axes, as
/// Markdown), every cell, every failure, and `pictures` (title, PNG bytes).
pub fn page(
    title: &str,
    summary_md: &str,
    rows: &[EpisodeRow],
    cells: &[Cell],
    source: ReplaySource,
    pictures: &[(String, Vec<u8>)],
) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{t}</title><style>{STYLE}</style></head><body>\n<h1>{t}</h1>",
        t = escape(title)
    );
    out.push_str(&markdown_to_html(summary_md));
    failures_table(&mut out, rows, source);
    cells_table(&mut out, cells);
    if !pictures.is_empty() {
        out.push_str("<h2>Pictures</h2>\n");
    }
    for (name, png) in pictures {
        let data = base64::engine::general_purpose::STANDARD.encode(png);
        let _ = writeln!(
            out,
            "<h3>{n}</h3><img alt=\"{n}\" src=\"data:image/png;base64,{data}\">",
            n = escape(name)
        );
    }
    let _ = writeln!(out, "<script>{SCRIPT}</script>\n</body></html>");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reports_markdown_becomes_tables_items_and_code() {
        let html = markdown_to_html("### A <b>\n\n| x | y |\n|---|---|\n| 1 | `c` |\n- item\n  `run x`\n");
        assert!(html.contains("<h3>A &lt;b&gt;</h3>"), "{html}");
        assert!(html.contains("<th>x</th><th>y</th>"), "{html}");
        assert!(html.contains("<td>1</td><td><code>c</code></td>"), "{html}");
        assert!(!html.contains("---"), "{html}");
        assert!(html.contains("<p class=\"cont\"><code>run x</code></p>"), "{html}");
    }

    #[test]
    fn the_page_needs_nothing_from_the_network() {
        let page = page(
            "t",
            "",
            &[],
            &[],
            ReplaySource::default(),
            &[("p".into(), vec![1, 2, 3])],
        );
        assert!(page.contains("src=\"data:image/png;base64,AQID\""), "{page}");
        assert!(!page.contains("http://") && !page.contains("https://"), "{page}");
    }
}
