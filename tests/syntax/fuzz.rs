//! A deterministic mutation fuzz of every file kind: the shipped domains and the test
//! fixtures, each mutated (byte flips, token deletion and duplication, paren swaps, odd
//! numbers, long lines, deep nesting) and then parsed, checked, rendered through miette's
//! graphical handler and, when it checks clean, formatted. Nothing may panic or report an
//! internal error; `fmt` must be idempotent and its output must check clean again.
//!
//! `CAPEL_FUZZ_N` sets the mutations per file kind (default 5,000); the nightly size is
//! `CAPEL_FUZZ_N=100000 cargo test --release --test fuzz`.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::cell::Cell;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Once;

use capel::check::check_file;
use capel::load::find_domain;
use capel::syntax::ast::{Domain, File};
use capel::syntax::{Diagnostics, parse_file, parse_partial, print_checked, print_file, source};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// One seed file and the domain its checks use.
struct Seed {
    path: PathBuf,
    text: String,
    domain: Option<Domain>,
}

fn seeds(extension: &str) -> Vec<Seed> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut paths = Vec::new();
    let mut dirs = vec![root.join("domains"), root.join("tests/fixtures")];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == extension) {
                paths.push(path);
            }
        }
    }
    paths.sort();
    paths
        .into_iter()
        .map(|path| {
            let text = std::fs::read_to_string(&path).unwrap();
            let name = match parse_file(&text, "seed") {
                Ok(File::Model(m)) => Some(m.header.domain.node),
                Ok(File::Scenario(s)) => Some(s.domain.node),
                _ => None,
            };
            let domain = name.and_then(|n| find_domain(&n, &path, &[]).map(|(_, d)| d));
            Seed { path, text, domain }
        })
        .collect()
}

/// Odd numbers: out of range, not numbers at all, negative, tiny, huge integers.
const NUMBERS: &[&str] = &[
    "1e305",
    "-1e305",
    "1.8e304",
    "1e309",
    "1e300",
    "-1e300",
    "NaN",
    "inf",
    "-inf",
    "1e-400",
    "-0.0",
    "-1",
    "-5",
    "0",
    "0.00001",
    "99999999999999999999999",
    "18446744073709551616",
    "123456789012.34567",
    "9007199254740993",
];

const BYTES: &[u8] = b"()\";:?-.0123456789eaz \n\t\x7f";

/// Token boundaries: runs of non-space characters, parentheses on their own.
fn tokens(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, c) in text.char_indices() {
        let single = c == '(' || c == ')';
        if c.is_whitespace() || single {
            if let Some(s) = start.take() {
                out.push((s, i));
            }
            if single {
                out.push((i, i + 1));
            }
        } else if start.is_none() {
            start = Some(i);
        }
    }
    if let Some(s) = start {
        out.push((s, text.len()));
    }
    out
}

fn char_floor(text: &str, mut i: usize) -> usize {
    i = i.min(text.len());
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Applies one random mutation.
fn mutate(text: &str, rng: &mut ChaCha8Rng) -> String {
    let at = char_floor(text, rng.random_range(0..=text.len()));
    let toks = tokens(text);
    let tok = (!toks.is_empty()).then(|| toks[rng.random_range(0..toks.len())]);
    let splice = |a: usize, b: usize, with: &str| format!("{}{with}{}", &text[..a], &text[b..]);
    match rng.random_range(0..8) {
        0 => {
            let mut bytes = text.as_bytes().to_vec();
            if !bytes.is_empty() {
                let i = rng.random_range(0..bytes.len());
                bytes[i] = if rng.random_bool(0.8) {
                    BYTES[rng.random_range(0..BYTES.len())]
                } else {
                    rng.random()
                };
            }
            String::from_utf8_lossy(&bytes).into_owned()
        }
        1 => match tok {
            Some((a, b)) => splice(a, b, ""),
            None => text.to_string(),
        },
        2 => match tok {
            Some((a, b)) => splice(a, a, &format!("{} ", &text[a..b])),
            None => text.to_string(),
        },
        3 => {
            let parens: Vec<usize> = text
                .char_indices()
                .filter(|&(_, c)| c == '(' || c == ')')
                .map(|(i, _)| i)
                .collect();
            match (parens.is_empty(), rng.random_range(0..3)) {
                (false, 0) => {
                    let i = parens[rng.random_range(0..parens.len())];
                    let flipped = if &text[i..i + 1] == "(" { ")" } else { "(" };
                    splice(i, i + 1, flipped)
                }
                (false, 1) => {
                    let i = parens[rng.random_range(0..parens.len())];
                    splice(i, i + 1, "")
                }
                _ => splice(at, at, if rng.random_bool(0.5) { "(" } else { ")" }),
            }
        }
        4 => {
            let numbers: Vec<(usize, usize)> = toks
                .iter()
                .copied()
                .filter(|&(a, _)| {
                    text[a..]
                        .trim_start_matches('-')
                        .starts_with(|c: char| c.is_ascii_digit() || c == '.')
                })
                .collect();
            let n = NUMBERS[rng.random_range(0..NUMBERS.len())];
            match numbers.is_empty() {
                false => {
                    let (a, b) = numbers[rng.random_range(0..numbers.len())];
                    splice(a, b, n)
                }
                true => splice(at, at, &format!(" {n} ")),
            }
        }
        5 => {
            // Past column 65,535 (where miette's drawing gave out) now and then; past the
            // length at which diagnostics cut the shown line always.
            let n = if rng.random_bool(0.3) { 66_000 } else { 2_000 };
            let long = match rng.random_range(0..5) {
                // Spaces push what follows far right without changing the file.
                0 | 1 => " ".repeat(n),
                2 => format!("\n; {}\n", "x".repeat(n)),
                3 => format!(" {} ", "a".repeat(n)),
                _ => format!(" \"{}\" ", "x".repeat(n)),
            };
            splice(at, at, &long)
        }
        6 => {
            let n = [50, 99, 100, 101, 1_000, 10_000][rng.random_range(0..6)];
            let close = if rng.random_bool(0.7) { ")" } else { "" };
            let nested = format!(" {}{} ", "(".repeat(n), close.repeat(n));
            // As the value of a property, or anywhere.
            let keyword = toks.iter().filter(|&&(a, _)| text[a..].starts_with(':'));
            match keyword
                .clone()
                .nth(rng.random_range(0..keyword.count().max(1)))
            {
                Some(&(_, b)) if rng.random_bool(0.5) => splice(b, b, &nested),
                _ => splice(at, at, &nested),
            }
        }
        _ => match (tok, toks.len() > 1) {
            // Swap two tokens.
            (Some((a, b)), true) => {
                let (c, d) = toks[rng.random_range(0..toks.len())];
                if d <= a {
                    format!(
                        "{}{}{}{}{}",
                        &text[..c],
                        &text[a..b],
                        &text[d..a],
                        &text[c..d],
                        &text[b..]
                    )
                } else if c >= b {
                    format!(
                        "{}{}{}{}{}",
                        &text[..a],
                        &text[c..d],
                        &text[b..c],
                        &text[a..b],
                        &text[d..]
                    )
                } else {
                    text.to_string()
                }
            }
            _ => text.to_string(),
        },
    }
}

/// The `;` comments of a text, counted as `capel fmt` does (strings may hold `;`).
fn comment_count(text: &str) -> usize {
    text.lines()
        .filter(|line| {
            let mut in_string = false;
            line.chars().any(|c| {
                if c == '"' {
                    in_string = !in_string;
                }
                c == ';' && !in_string
            })
        })
        .count()
}

/// Every problem rendered as the CLI shows it; no problem may be an internal error.
fn render(diags: &Diagnostics) -> Result<(), String> {
    let text = diags.render_plain();
    match diags
        .problems
        .iter()
        .find(|p| p.code.starts_with("capel::internal") || p.message.contains("internal error"))
    {
        Some(p) => Err(format!("internal error reported: {}\n{text}", p.message)),
        None => Ok(()),
    }
}

/// Parse, check, render; when clean, format and check the formatted text again.
fn exercise(text: &str, seed: &Seed) -> Result<(), String> {
    let name = seed.path.display().to_string();
    let partial = parse_partial(text, &name);
    let file = match partial.file.clone() {
        Some(file) if !partial.problems.has_errors() => file,
        recovered => {
            render(&partial.problems)?;
            // What recovery kept is checked as `capel check` does.
            if let Some(file) = &recovered {
                let src = source(&name, text);
                let checked = check_file(file, seed.domain.as_ref(), &seed.path, &src);
                render(&partial.independent(checked))?;
            }
            return Ok(());
        }
    };
    let diags = check_file(
        &file,
        seed.domain.as_ref(),
        &seed.path,
        &source(&name, text),
    );
    render(&diags)?;
    if diags.has_errors() {
        return Ok(());
    }
    let printed = print_checked(&file, &name).map_err(|p| format!("fmt: {}", p.message))?;
    // The comments the parser says printing drops are exactly those missing.
    let lost = comment_count(text) as i64 - comment_count(&printed) as i64;
    if lost != partial.dropped_comments.len() as i64 {
        return Err(format!(
            "fmt drops {lost} comments, the parser says {}",
            partial.dropped_comments.len()
        ));
    }
    let again = parse_file(&printed, &name)
        .map_err(|d| format!("fmt output does not parse:\n{}", d.render_plain()))?;
    if print_file(&again) != printed {
        return Err("fmt is not idempotent".to_string());
    }
    let rechecked = check_file(
        &again,
        seed.domain.as_ref(),
        &seed.path,
        &source(&name, &printed),
    );
    if rechecked.has_errors() {
        return Err(format!(
            "fmt output does not check clean:\n{}",
            rechecked.render_plain()
        ));
    }
    Ok(())
}

thread_local! {
    static QUIET: Cell<bool> = const { Cell::new(false) };
}

/// Panics inside the fuzz loop are caught and reported with their input, not printed.
fn quiet_panics() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(Cell::get) {
                default(info);
            }
        }));
    });
}

fn mutations() -> usize {
    std::env::var("CAPEL_FUZZ_N")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(5_000)
}

fn fuzz(extension: &str, seed: u64) {
    quiet_panics();
    let seeds = seeds(extension);
    assert!(seeds.len() >= 2, "few seed files for `.{extension}`");
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = mutations();
    let mut failures = Vec::new();
    let mut failed = 0;
    for i in 0..n {
        let s = &seeds[i % seeds.len()];
        let mut text = s.text.clone();
        // Mostly one mutation, so that a mutated file often still parses and checks.
        let edits = if rng.random_bool(0.6) {
            1
        } else {
            rng.random_range(2..=3)
        };
        for _ in 0..edits {
            text = mutate(&text, &mut rng);
        }
        QUIET.with(|q| q.set(true));
        let result = catch_unwind(AssertUnwindSafe(|| exercise(&text, s)));
        QUIET.with(|q| q.set(false));
        let why = match result {
            Ok(Ok(())) => continue,
            Ok(Err(why)) => why,
            Err(payload) => {
                let msg = payload
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                format!("panic: {msg}")
            }
        };
        failed += 1;
        if failures.len() < 5 {
            let shown: String = text.chars().take(3_000).collect();
            failures.push(format!(
                "mutation {i} of {}: {}\n--- input ---\n{shown}\n",
                s.path.display(),
                why.chars().take(3_000).collect::<String>()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{failed} of {n} mutated `.{extension}` files failed; the first:\n{}",
        failures.join("\n")
    );
}

#[test]
fn mutated_domains_never_panic_and_format_clean() {
    fuzz("capel", 1);
}

#[test]
fn mutated_models_never_panic_and_format_clean() {
    fuzz("rules", 2);
}

#[test]
fn mutated_scenarios_never_panic_and_format_clean() {
    fuzz("scenario", 3);
}

#[test]
fn a_megabyte_jsonl_line_renders_cut_around_its_error() {
    let padding = " ".repeat(1 << 20);
    let text = format!("{{\"object\": \"o1\",{padding} \"direction\": oops}}\n");
    let diags = capel::experience::parse_experiences(&text, "big.jsonl").unwrap_err();
    let p = &diags.problems[0];
    assert!(p.span.start > 1 << 20, "the span stays where the error is");
    let shown = diags.render_plain();
    assert!(
        shown.len() < 2_000,
        "the report shows a window, not the line"
    );
    assert!(shown.contains("big.jsonl:1:"), "{shown}");
}
