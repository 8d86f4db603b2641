//! The documentation's listings of spec files are the files: every fenced
//! block after a `<!-- listing: PATH -->` line in the README or `docs/` is
//! compared with PATH, so a listing cannot go stale.

use std::path::{Path, PathBuf};

/// Every (document, listed path, listed text) in a Markdown file.
fn listings(doc: &Path) -> Vec<(String, String)> {
    let text = std::fs::read_to_string(doc).unwrap();
    let mut out = Vec::new();
    let mut lines = text.lines();
    while let Some(l) = lines.next() {
        let Some(path) = l
            .trim()
            .strip_prefix("<!-- listing:")
            .and_then(|r| r.strip_suffix("-->"))
        else {
            continue;
        };
        let fence = lines.next().unwrap_or_default();
        assert!(
            fence.starts_with("```"),
            "{}: the listing of {path} is not followed by a fenced block",
            doc.display()
        );
        let mut body = String::new();
        for b in lines.by_ref() {
            if b.starts_with("```") {
                break;
            }
            body.push_str(b);
            body.push('\n');
        }
        out.push((path.trim().to_string(), body));
    }
    out
}

#[test]
fn every_listing_in_the_documentation_is_the_file_it_names() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut docs = vec![root.join("README.md")];
    for e in std::fs::read_dir(root.join("docs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            docs.push(p);
        }
    }
    let mut checked = 0;
    for doc in &docs {
        for (path, body) in listings(doc) {
            let file = std::fs::read_to_string(root.join(&path))
                .unwrap_or_else(|e| panic!("{}: lists {path}: {e}", doc.display()));
            assert_eq!(
                body,
                file,
                "{}: the listing of {path} differs from the file",
                doc.display()
            );
            checked += 1;
        }
    }
    // The README lists the other car's spec and docs/spec.md quick.yaml.
    assert!(checked >= 2, "only {checked} listings found");
}

#[test]
fn no_committed_report_prints_a_nan() {
    // A NaN that reaches a report is a bug upstream (an overflow, an empty
    // sample): every committed study's report and the quick one CI writes.
    let reports = crate::common::root().join("reports");
    let mut seen = 0;
    for e in std::fs::read_dir(&reports).unwrap() {
        let md = e.unwrap().path().join("report.md");
        let Ok(text) = std::fs::read_to_string(&md) else {
            continue;
        };
        seen += 1;
        for (i, line) in text.lines().enumerate() {
            assert!(
                !line.contains("NaN") && !line.contains("inf %"),
                "{}:{}: {line}",
                md.display(),
                i + 1
            );
        }
    }
    assert!(seen >= 4, "{seen} reports read");
}
