//! `capel fmt [--check | --write] FILE...`: the canonical form of each file.
//!
//! Without a flag the formatted text goes to standard output. `--check` lists the files
//! whose text would change and fails if there are any; `--write` rewrites them
//! atomically. A file whose comments the printer could not keep (comments inside a form,
//! or after its last item) is not rewritten.

use std::path::PathBuf;

use crate::io::write_atomic;
use crate::load::parse_path;
use crate::syntax::{Diagnostics, Problem, Span, print_checked};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Stdout,
    Check,
    Write,
}

/// What formatting found: files that differ from their canonical form.
#[derive(Debug, Default)]
pub struct Report {
    pub changed: Vec<PathBuf>,
}

/// Formats `files`. Problems (syntax errors, dropped comments) are returned together.
pub fn format_paths(files: &[PathBuf], mode: Mode) -> Result<Report, Diagnostics> {
    let mut diags = Diagnostics::default();
    let mut report = Report::default();
    for f in files {
        let loaded = match parse_path(f) {
            Ok(l) => l,
            Err(e) => {
                diags.extend(e);
                continue;
            }
        };
        let name = f.display().to_string();
        let text = match print_checked(&loaded.file, &name) {
            Ok(t) => t,
            Err(p) => {
                diags.push(p);
                continue;
            }
        };
        let before = comment_spans(&loaded.text);
        let after = comment_spans(&text).len();
        if after < before.len() {
            // Point at the first comment that was not kept.
            let kept: Vec<&str> = comment_texts(&text);
            let lost = before
                .iter()
                .find(|s| !kept.contains(&loaded.text[s.start..s.end].trim()))
                .copied()
                .unwrap_or_default();
            diags.push(
                Problem::error(
                    "capel::fmt::comment",
                    format!("formatting would drop {} comment{}", before.len() - after, if before.len() - after == 1 { "" } else { "s" }),
                    lost,
                )
                .label("not kept")
                .help("the printer keeps whole-line comments written before an item; move this one onto its own line before the item it describes")
                .in_source(&loaded.src),
            );
            continue;
        }
        if text != loaded.text {
            report.changed.push(f.clone());
        }
        match mode {
            Mode::Stdout => print!("{text}"),
            Mode::Check => {}
            Mode::Write => {
                if text != loaded.text
                    && let Err(e) = write_atomic(f, text.as_bytes())
                {
                    diags.push(
                        Problem::error(
                            "capel::io",
                            format!("cannot write `{}`: {e}", f.display()),
                            Span::default(),
                        )
                        .help("check that the directory is writable"),
                    );
                }
            }
        }
    }
    diags.into_result(report)
}

/// The spans of the `;` comments in a capel text (strings may hold `;`).
fn comment_spans(text: &str) -> Vec<Span> {
    let mut spans = Vec::new();
    let mut in_string = false;
    let mut start = None;
    for (i, c) in text.char_indices() {
        match (start, c) {
            (Some(s), '\n') => {
                spans.push(Span::new(s, i));
                start = None;
            }
            (Some(_), _) => {}
            (None, '"') => in_string = !in_string,
            (None, ';') if !in_string => start = Some(i),
            (None, '\n') => in_string = false,
            _ => {}
        }
    }
    if let Some(s) = start {
        spans.push(Span::new(s, text.len()));
    }
    spans
}

fn comment_texts(text: &str) -> Vec<&str> {
    comment_spans(text)
        .into_iter()
        .map(|s| text[s.start..s.end].trim())
        .collect()
}

/// Runs `capel fmt`; with `--check`, fails when a file would change.
pub fn run(files: &[PathBuf], mode: Mode) -> miette::Result<bool> {
    let report = format_paths(files, mode)?;
    match mode {
        Mode::Check => {
            for f in &report.changed {
                println!("would reformat {}", f.display());
            }
            Ok(report.changed.is_empty())
        }
        Mode::Write => {
            for f in &report.changed {
                eprintln!("reformatted {}", f.display());
            }
            Ok(true)
        }
        Mode::Stdout => Ok(true),
    }
}
