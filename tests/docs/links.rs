//! Every relative link `[text](target)` of the project's Markdown files resolves: the
//! file exists (relative to the linking file) and, for `target#anchor` or `#anchor`, the
//! target Markdown file has a heading with that anchor (mdBook's and GitHub's slugs).
//! Links in code blocks and code spans are text, not links; `http(s):` and `mailto:`
//! links are not followed. mdBook's `{{#include FILE}}` must name an existing file too.

use std::collections::HashSet;
use std::fs;
use std::path::{Path, PathBuf};

/// The Markdown files a reader follows links in.
fn documents(root: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = [
        "README.md",
        "ARCHITECTURE.md",
        "CHANGELOG.md",
        "results/README.md",
    ]
    .iter()
    .map(|f| root.join(f))
    .filter(|f| f.exists())
    .collect();
    files.extend(super::markdown_under(&root.join("docs/src")));
    files.extend(
        super::markdown_under(&root.join("editors"))
            .into_iter()
            .filter(|f| {
                f.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with("README"))
            }),
    );
    files.sort();
    files
}

/// The lines of a Markdown file outside fenced code blocks, with their numbers.
fn prose(text: &str) -> Vec<(usize, String)> {
    let mut fence: Option<String> = None;
    let mut lines = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        let marker: String = trimmed
            .chars()
            .take_while(|&c| c == '`' || c == '~')
            .collect();
        if marker.len() >= 3 {
            match &fence {
                None => fence = Some(marker),
                Some(open) if marker.starts_with(open.as_str()) => fence = None,
                Some(_) => {}
            }
            continue;
        }
        if fence.is_none() {
            lines.push((i + 1, without_code_spans(line)));
        }
    }
    lines
}

/// The line with its inline code spans blanked out.
fn without_code_spans(line: &str) -> String {
    let mut out = String::with_capacity(line.len());
    let mut rest = line;
    while let Some(start) = rest.find('`') {
        let ticks = rest[start..].chars().take_while(|&c| c == '`').count();
        let after = &rest[start + ticks..];
        match after.find(&"`".repeat(ticks)) {
            Some(end) => {
                out.push_str(&rest[..start]);
                out.push_str(" code ");
                rest = &after[end + ticks..];
            }
            None => break,
        }
    }
    out.push_str(rest);
    out
}

/// The targets of inline links and images `[..](target "title")` and of reference
/// definitions `[label]: target` on a line.
fn targets(line: &str) -> Vec<String> {
    let mut found = Vec::new();
    let trimmed = line.trim_start();
    if trimmed.starts_with('[')
        && let Some(end) = trimmed.find("]:")
        && !trimmed[..end].contains("](")
    {
        if let Some(target) = trimmed[end + 2..].split_whitespace().next() {
            found.push(target.trim_matches(['<', '>']).to_string());
        }
        return found;
    }
    let mut rest = line;
    while let Some(at) = rest.find("](") {
        let after = &rest[at + 2..];
        let end = after.find(')').unwrap_or(after.len());
        let target = after[..end].split_whitespace().next().unwrap_or("");
        found.push(target.trim_matches(['<', '>']).to_string());
        rest = &after[end..];
    }
    found
}

/// mdBook's anchor for a heading (GitHub's is the same for plain headings): lowercase
/// letters, digits, `-` and `_`, a space becoming `-`, everything else dropped.
fn slug(heading: &str) -> String {
    let mut text = String::new();
    let mut rest = heading;
    // `[text](url)` reads as text.
    while let Some(open) = rest.find('[') {
        match rest[open..].find("](") {
            Some(mid) => {
                let close = rest[open + mid..]
                    .find(')')
                    .map_or(rest.len(), |c| open + mid + c + 1);
                text.push_str(&rest[..open]);
                text.push_str(&rest[open + 1..open + mid]);
                rest = &rest[close..];
            }
            None => break,
        }
    }
    text.push_str(rest);
    text.chars()
        .filter_map(|c| {
            if c.is_alphanumeric() || c == '_' || c == '-' {
                Some(c.to_lowercase().next().unwrap_or(c))
            } else if c.is_whitespace() {
                Some('-')
            } else {
                None
            }
        })
        .collect()
}

/// Every anchor of a Markdown file: its headings' slugs (a repeated one also as
/// `slug-1`, `slug-2`, ...), explicit `<a name=..>` / `id=".."` anchors, and those of
/// the files it includes whole (`{{#include FILE}}`, as a page of the book does).
fn anchors(file: &Path) -> HashSet<String> {
    let text = fs::read_to_string(file).unwrap();
    let mut seen = HashSet::new();
    let mut fence = false;
    for line in text.lines() {
        if let Some(path) = line
            .trim()
            .strip_prefix("{{#include ")
            .and_then(|l| l.strip_suffix("}}"))
            && !path.contains(':')
        {
            seen.extend(anchors(&file.parent().unwrap().join(path)));
        }
        if line.trim_start().starts_with("```") {
            fence = !fence;
            continue;
        }
        if fence {
            continue;
        }
        let hashes = line.chars().take_while(|&c| c == '#').count();
        if (1..=6).contains(&hashes) && line[hashes..].starts_with(' ') {
            let base = slug(line[hashes..].trim().trim_end_matches('#').trim());
            let mut id = base.clone();
            let mut n = 0;
            while seen.contains(&id) {
                n += 1;
                id = format!("{base}-{n}");
            }
            seen.insert(id);
        }
        for key in ["id=\"", "name=\""] {
            let mut rest = line;
            while let Some(at) = rest.find(key) {
                let after = &rest[at + key.len()..];
                let end = after.find('"').unwrap_or(after.len());
                seen.insert(after[..end].to_string());
                rest = &after[end..];
            }
        }
    }
    seen
}

/// The broken links of one file, as `file:line: target (why)`.
fn broken_links(file: &Path) -> Vec<String> {
    let text = fs::read_to_string(file).unwrap();
    let dir = file.parent().unwrap();
    let mut broken = Vec::new();
    for (number, line) in prose(&text) {
        let mut found = targets(&line);
        if let Some(at) = line.find("{{#include ")
            && !line[..at].ends_with('\\')
        {
            let path = line[at + 11..].split(['}', ':', ' ']).next().unwrap_or("");
            found.push(path.to_string());
        }
        for target in found {
            if target.is_empty()
                || ["http://", "https://", "mailto:"]
                    .iter()
                    .any(|s| target.starts_with(s))
            {
                continue;
            }
            let (path, anchor) = match target.split_once('#') {
                Some((path, anchor)) => (path, Some(anchor)),
                None => (target.as_str(), None),
            };
            let resolved = if path.is_empty() {
                file.to_path_buf()
            } else {
                dir.join(path)
            };
            let at = format!("{}:{number}: {target}", file.display());
            if !resolved.exists() {
                broken.push(format!("{at} (no such file)"));
                continue;
            }
            if let Some(anchor) = anchor
                && resolved.extension().is_some_and(|e| e == "md")
                && !anchors(&resolved).contains(anchor)
            {
                broken.push(format!("{at} (no heading with this anchor)"));
            }
        }
    }
    broken
}

#[test]
fn relative_links_resolve() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let files = documents(root);
    assert!(files.len() > 5, "found only {files:?}");
    let broken: Vec<String> = files.iter().flat_map(|f| broken_links(f)).collect();
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}

#[test]
fn a_broken_link_or_anchor_is_caught() {
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("page.md");
    fs::write(
        dir.path().join("other.md"),
        "# Other page\n\n## Final models (`--final`)\n",
    )
    .unwrap();
    fs::write(
        &page,
        "# Page\n\n[fine](other.md#final-models---final) [self](#page) `[code](nowhere.md)`\n\
         [gone](nowhere.md) [bad anchor](other.md#final-model)\n\n```text\n[fenced](nowhere.md)\n```\n",
    )
    .unwrap();
    let broken = broken_links(&page);
    assert_eq!(broken.len(), 2, "{broken:?}");
    assert!(
        broken[0].ends_with("nowhere.md (no such file)"),
        "{broken:?}"
    );
    assert!(
        broken[1].ends_with("other.md#final-model (no heading with this anchor)"),
        "{broken:?}"
    );
}

#[test]
fn slugs_follow_mdbook() {
    assert_eq!(slug("Coverage semantics"), "coverage-semantics");
    assert_eq!(slug("Final models (`--final`)"), "final-models---final");
    assert_eq!(slug("The `capel lsp` server"), "the-capel-lsp-server");
}

/// The `docs/src/PAGE.md#anchor` pointers that help texts, diagnostics and comments in
/// `src/` and `tests/` send readers to, with where each is written.
fn pointers_in_code(root: &Path) -> Vec<(String, String, String)> {
    let mut out = Vec::new();
    let mut files = super::files_under(&root.join("src"), "rs");
    files.extend(super::files_under(&root.join("tests"), "rs"));
    // This file names the pattern itself.
    files.retain(|p| !p.ends_with("docs/links.rs"));
    for path in files {
        let text = fs::read_to_string(&path).unwrap();
        for (n, line) in text.lines().enumerate() {
            let mut rest = line;
            while let Some(i) = rest.find("docs/src/") {
                rest = &rest[i..];
                let end = rest
                    .find(|c: char| !(c.is_ascii_alphanumeric() || "/._#-".contains(c)))
                    .unwrap_or(rest.len());
                let target = rest[..end].trim_end_matches(['.', '-']);
                let anchored = target.split_once('#');
                let (file, anchor) = anchored.unwrap_or((target, ""));
                if anchored.is_some() || file.ends_with(".md") {
                    let at = format!("{}:{}", path.display(), n + 1);
                    out.push((at, file.to_string(), anchor.to_string()));
                }
                rest = &rest[end..];
            }
        }
    }
    out
}

#[test]
fn pages_and_headings_that_the_code_names_exist() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let pointers = pointers_in_code(root);
    // The help texts of the shared flags name pages: the scan must find them.
    assert!(
        pointers
            .iter()
            .any(|(at, _, _)| at.contains("commands/shared.rs")),
        "no docs pointer found in src/commands/shared.rs: {pointers:?}"
    );
    let missing: Vec<String> = pointers
        .iter()
        .filter(|(_, file, anchor)| {
            let path = root.join(file);
            !path.is_file() || (!anchor.is_empty() && !anchors(&path).contains(anchor.as_str()))
        })
        .map(|(at, file, anchor)| format!("{at}: {file}#{anchor}"))
        .collect();
    assert!(missing.is_empty(), "no such page or heading: {missing:?}");
}
