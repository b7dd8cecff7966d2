//! `capel test SCENARIO|DIR... [--filter NAME] [--format text|json] [--junit FILE]
//! [--review] [--accept]`: run the expectations of scenario files (a directory stands for
//! every `*.scenario` below it) and report what passed and what was seen instead.

use std::path::{Path, PathBuf};

use crate::expect::{self, Outcome, Snapshots, report};
use crate::io::write_atomic;
use crate::load::load_scenario;

/// How `capel test` reports on standard output.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Text,
    Json,
}

pub struct TestArgs<'a> {
    pub paths: &'a [PathBuf],
    pub domain: Option<&'a Path>,
    pub filter: Option<&'a str>,
    pub format: Format,
    pub junit: Option<&'a Path>,
    /// Run only snapshot expectations and show their diffs.
    pub review: bool,
    /// Rewrite snapshots that differ.
    pub accept: bool,
}

/// Scenario files: each path itself, or for a directory every `*.scenario` below it, in
/// path order.
fn scenario_files(paths: &[PathBuf]) -> std::io::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut stack = vec![p.clone()];
            let mut found = Vec::new();
            while let Some(dir) = stack.pop() {
                for entry in std::fs::read_dir(&dir)? {
                    let path = entry?.path();
                    if path.is_dir() {
                        stack.push(path);
                    } else if path.extension().is_some_and(|e| e == "scenario") {
                        found.push(path);
                    }
                }
            }
            found.sort();
            out.extend(found);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

/// Runs every expectation; `Ok(true)` when all pass.
pub fn run(args: &TestArgs<'_>) -> miette::Result<bool> {
    let files = scenario_files(args.paths).map_err(|e| {
        miette::miette!(
            help = "give scenario files or directories that hold them",
            "cannot read the paths to test: {e}"
        )
    })?;
    let snapshots = if args.accept {
        Snapshots::Accept
    } else {
        Snapshots::Check
    };
    let mut outcomes: Vec<Outcome> = Vec::new();
    for f in &files {
        let (scenario, domain, _) = load_scenario(f, args.domain)?;
        let mut got = expect::run(&scenario, &domain, f, args.filter, snapshots)?;
        if args.review {
            got.retain(|o| o.kind == "snapshot");
        }
        outcomes.extend(got);
    }
    match args.format {
        Format::Text => print!("{}", report::text(&outcomes)),
        Format::Json => print!("{}", report::json(&outcomes)),
    }
    if let Some(path) = args.junit {
        write_atomic(path, report::junit(&outcomes).as_bytes()).map_err(|e| {
            miette::miette!(
                help = "check that the directory exists and is writable",
                "cannot write `{}`: {e}",
                path.display()
            )
        })?;
    }
    Ok(outcomes.iter().all(|o| o.passed))
}
