//! The Markdown printer of the report's document tree: each block, then one
//! blank line.

use std::fmt::Write as _;

use crate::report::doc::{Align, Block, Doc, Table};

/// Writes `doc` as Markdown.
pub fn print(doc: &Doc) -> String {
    let mut out = String::new();
    for b in &doc.blocks {
        match b {
            Block::Heading(level, text) => {
                let _ = writeln!(out, "{} {text}", "#".repeat(usize::from(*level)));
            }
            Block::Paragraph(text) => {
                let _ = writeln!(out, "{text}");
            }
            Block::List(items) => {
                for i in items {
                    let _ = writeln!(out, "- {i}");
                }
            }
            Block::Table(t) => table(t, &mut out),
            Block::Figure { caption, file } => {
                let _ = writeln!(out, "![{caption}]({file})");
            }
        }
        out.push('\n');
    }
    out
}

/// A table: the header, the alignment rule and the rows, one line each.
fn table(t: &Table, out: &mut String) {
    let line = |cells: &[String]| format!("| {} |", cells.join(" | "));
    let rule: Vec<&str> = t
        .align
        .iter()
        .map(|a| match a {
            Align::Left => "---",
            Align::Right => "---:",
            Align::Center => ":---:",
        })
        .collect();
    let _ = writeln!(out, "{}", line(&t.head));
    let _ = writeln!(out, "|{}|", rule.join("|"));
    for r in &t.rows {
        let _ = writeln!(out, "{}", line(r));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_block_is_followed_by_one_blank_line_and_a_table_by_its_rule() {
        let mut d = Doc::new();
        d.heading(2, "Verdict");
        d.paragraph("**Build**: x.");
        let mut t = Table::new().text("a").number("b").mark("c");
        t.row(vec!["x".into(), "1".into(), "yes".into()]);
        d.table(t);
        d.list(vec!["one".into(), "two".into()]);
        d.list(Vec::new());
        d.figure("cap", "f.png");
        assert_eq!(
            print(&d),
            "## Verdict\n\n**Build**: x.\n\n| a | b | c |\n|---|---:|:---:|\n| x | 1 | yes |\n\n- one\n- two\n\n![cap](f.png)\n\n"
        );
        assert_eq!(d.headings(2), vec!["Verdict"]);
    }
}
