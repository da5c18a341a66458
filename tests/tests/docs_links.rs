//! The front page and the book link only to what exists: every relative link and image in
//! `README.md` and `docs/**/*.md` names a file or folder of the repository, and every
//! `#anchor` names a heading of the file it points into (slugs as GitHub and mdBook make
//! them). Every chapter in `docs/` is in the book's `SUMMARY.md`, and the front page stays a
//! front page (at most 250 lines). `mdbook build docs` (CI) renders the book.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The text outside fenced code blocks and inline code spans, line by line (links inside code
/// are not links).
fn prose(text: &str) -> Vec<String> {
    let mut fence = false;
    let mut out = Vec::new();
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fence = !fence;
            out.push(String::new());
            continue;
        }
        if fence {
            out.push(String::new());
            continue;
        }
        // Drop `...` spans.
        let mut kept = String::new();
        let mut in_code = false;
        for c in line.chars() {
            if c == '`' {
                in_code = !in_code;
            } else if !in_code {
                kept.push(c);
            }
        }
        out.push(kept);
    }
    out
}

/// Every `[text](target)` and `![alt](target)` target, with its line number.
fn links(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (i, line) in prose(text).iter().enumerate() {
        let mut rest = line.as_str();
        while let Some(at) = rest.find("](") {
            let after = &rest[at + 2..];
            let Some(end) = after.find(')') else { break };
            let target = after[..end].trim();
            // `[text](target "title")`: the target is the first word.
            let target = target.split_whitespace().next().unwrap_or("");
            out.push((i + 1, target.to_string()));
            rest = &after[end..];
        }
    }
    out
}

/// A heading's anchor as GitHub and mdBook make it: lower case, letters, digits, `-` and `_`
/// kept, spaces to `-`, everything else (backticks, punctuation) dropped.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of a Markdown file's headings (outside code), duplicates numbered `-1`, `-2`.
fn anchors(text: &str) -> HashSet<String> {
    let mut seen = HashSet::new();
    let mut fence = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fence = !fence;
            continue;
        }
        if fence || !line.starts_with('#') {
            continue;
        }
        let title = line.trim_start_matches('#');
        if !title.starts_with(' ') {
            continue;
        }
        let base = slug(title);
        let mut id = base.clone();
        let mut n = 0;
        while seen.contains(&id) {
            n += 1;
            id = format!("{base}-{n}");
        }
        seen.insert(id);
    }
    seen
}

/// The broken links of `file` (its text `text`), as `file:line: target: why`.
fn broken(file: &Path, text: &str) -> Vec<String> {
    let dir = file.parent().unwrap_or(Path::new("."));
    let mut bad = Vec::new();
    for (line, target) in links(text) {
        if target.is_empty() || target.contains("://") || target.starts_with("mailto:") {
            continue;
        }
        let (path, anchor) = match target.split_once('#') {
            Some((p, a)) => (p, Some(a)),
            None => (target.as_str(), None),
        };
        let resolved = if path.is_empty() { file.to_path_buf() } else { dir.join(path) };
        let why = if !resolved.exists() {
            Some("no such file".to_string())
        } else if let Some(a) = anchor.filter(|_| resolved.extension().is_some_and(|e| e == "md")) {
            let body = std::fs::read_to_string(&resolved).unwrap_or_default();
            (!anchors(&body).contains(a)).then(|| format!("no heading with anchor #{a}"))
        } else {
            None
        };
        if let Some(why) = why {
            bad.push(format!("{}:{line}: {target}: {why}", file.display()));
        }
    }
    bad
}

fn markdown_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let mut entries: Vec<_> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            markdown_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "md") {
            out.push(p);
        }
    }
}

#[test]
fn every_link_of_the_readme_and_the_book_resolves() {
    let mut files = vec![root().join("README.md")];
    markdown_files(&root().join("docs"), &mut files);
    assert!(files.len() > 10, "the book's chapters are missing: {files:?}");
    let mut bad = Vec::new();
    let mut checked = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        checked += links(&text).len();
        bad.extend(broken(f, &text));
    }
    println!("{checked} links in {} files", files.len());
    assert!(bad.is_empty(), "broken links:\n{}", bad.join("\n"));
}

#[test]
fn every_chapter_is_in_the_summary_and_the_readme_is_a_front_page() {
    let docs = root().join("docs");
    let summary = std::fs::read_to_string(docs.join("SUMMARY.md")).unwrap();
    let listed: HashSet<String> = links(&summary).into_iter().map(|(_, t)| t).collect();
    for entry in std::fs::read_dir(&docs).unwrap().flatten() {
        let name = entry.file_name().to_string_lossy().to_string();
        if name.ends_with(".md") && name != "SUMMARY.md" {
            assert!(listed.contains(&name), "docs/{name} is not in docs/SUMMARY.md");
        }
    }
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let lines = readme.lines().count();
    assert!(lines <= 250, "README.md has {lines} lines; the front page keeps at most 250");
    // Every chapter is one link away from the front page.
    for (_, chapter) in links(&summary) {
        if !chapter.contains('/') {
            let target = format!("docs/{chapter}");
            assert!(readme.contains(&format!("]({target}")), "README.md does not link {target}");
        }
    }
}

#[test]
fn the_checker_notices_broken_links_and_anchors() {
    let file = root().join("README.md");
    let text = "[ok](docs/SUMMARY.md) [gone](docs/no-such-chapter.md) `[code](nowhere.md)`\n\
                [bad anchor](docs/cli.md#no-such-heading) [good anchor](docs/cli.md#the-command-line)\n\
                ```\n[fenced](nowhere.md)\n```\n";
    let bad = broken(&file, text);
    assert_eq!(bad.len(), 2, "{bad:?}");
    assert!(bad[0].contains("no-such-chapter.md: no such file"), "{bad:?}");
    assert!(bad[1].contains("#no-such-heading: no heading"), "{bad:?}");
    assert_eq!(slug(" Moving AI scenarios: `qrrt scen`"), "moving-ai-scenarios-qrrt-scen");
    assert_eq!(slug(" Planners and the paper's experiment"), "planners-and-the-papers-experiment");
}
