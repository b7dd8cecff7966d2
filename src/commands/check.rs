//! `capel check FILE...`: parse and check every file, report every problem at once.

use std::path::PathBuf;

use capel::check::check_paths;
use capel::syntax::{Diagnostics, Problem};

use super::shared::{DomainArg, ReportArg};

/// Parse and check domain, rule and scenario files; report every problem at once.
#[derive(clap::Args)]
#[command(
    after_help = "Example: capel check domains/furniture/*.capel domains/furniture/*.scenario\n\
                  capel check --settle domains/furniture/latches.scenario\n\
                        Exit status: 0 no problems, 1 problems found, 2 an error."
)]
pub struct Args {
    /// Files to check (`*.capel`, `*.rules`, `*.scenario`; `-` reads standard input).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    #[command(flatten)]
    pub domain: DomainArg,
    #[command(flatten)]
    pub report: ReportArg,
    /// Also settle every configuration of the scenarios in the simulator and report the
    /// joints that move more than their `:settle-tolerance` (the value set, the value
    /// reached, and the joint's friction against its part's gravity load).
    #[arg(long)]
    pub settle: bool,
}

/// Runs `capel check`: `Ok(true)` when no file has an error.
pub fn run(args: &Args) -> miette::Result<bool> {
    let mut diags = check_paths(&args.files, args.domain.path());
    if args.settle && !diags.has_errors() {
        for f in args
            .files
            .iter()
            .filter(|f| f.extension().is_some_and(|e| e == "scenario"))
        {
            diags.extend(capel::sim::check_settled(f, args.domain.path())?);
        }
    }
    if args.report.json() {
        outln!("{}", json(&args.files, &diags));
        return Ok(!diags.has_errors());
    }
    if diags.has_errors() {
        eprintln!("{:?}", miette::Report::new(diags));
        return Ok(false);
    }
    let n = args.files.len();
    eprintln!(
        "checked {n} file{}: no problems",
        if n == 1 { "" } else { "s" }
    );
    Ok(true)
}

/// Line and column (1-based, in characters) of byte `at` of `text`.
fn line_col(text: &str, at: usize) -> (usize, usize) {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

fn problem_json(p: &Problem) -> serde_json::Value {
    let (line, column) = p
        .src
        .as_ref()
        .map(|s| line_col(s.inner(), p.span.start))
        .unzip();
    serde_json::json!({
        "code": p.code,
        "severity": if p.is_error() { "error" } else { "warning" },
        "message": p.message,
        "file": p.path(),
        "span": { "start": p.span.start, "end": p.span.end },
        "line": line,
        "column": column,
        "label": p.label,
        "help": p.help,
    })
}

fn json(files: &[PathBuf], diags: &Diagnostics) -> String {
    let v = serde_json::json!({
        "files": files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
        "ok": !diags.has_errors(),
        "problems": diags.problems.iter().map(problem_json).collect::<Vec<_>>(),
    });
    serde_json::to_string_pretty(&v).unwrap_or_default()
}
