//! The documentation checks itself: every command example of README.md and `docs/src/`
//! runs as written and prints what the text says it prints (trycmd), and every relative
//! link of the project's Markdown files reaches an existing file and heading.

#![allow(
    clippy::unwrap_used,
    reason = "test code: a file that cannot be read should stop the run"
)]

use std::fs;
use std::path::{Path, PathBuf};

mod examples;
mod links;

/// Every Markdown file under `dir` (not under a `node_modules`), sorted.
fn markdown_under(dir: &Path) -> Vec<PathBuf> {
    files_under(dir, "md")
}

/// Every file with extension `ext` under `dir` (not under a `node_modules`), sorted.
fn files_under(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut dirs = vec![dir.to_path_buf()];
    while let Some(dir) = dirs.pop() {
        for entry in fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                if !path.ends_with("node_modules") {
                    dirs.push(path);
                }
            } else if path.extension().is_some_and(|e| e == ext) {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}
