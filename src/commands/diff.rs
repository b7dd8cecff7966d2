//! `capel diff A.rules B.rules [--tolerance T]`: a semantic diff of two models.
//!
//! Exit status as `diff`'s: 0 when the models are equal within the tolerance, 1 when they
//! differ, 2 on error.

use std::path::PathBuf;

use capel::diff::{Change, Tolerance, diff_paths};

use super::parse;
use super::shared::ReportArg;

/// Semantic diff of two models: exit 0 when equal, 1 when different, 2 on error.
#[derive(clap::Args)]
#[command(
    after_help = "Example: capel diff latches.rules action-only.rules --tolerance 0.01\n\
                        Exit status: 0 equal, 1 different, 2 an error."
)]
pub struct Args {
    /// The first model (`-`: standard input).
    pub a: PathBuf,
    /// The second model.
    pub b: PathBuf,
    /// Probability changes up to this are not differences (0 to 1).
    #[arg(long, default_value_t = 1e-4)]
    pub tolerance: f64,
    /// Direction changes up to this many degrees are not differences (0 to 180).
    #[arg(long, default_value_t = 0.5)]
    pub angle_tolerance: f64,
    #[command(flatten)]
    pub report: ReportArg,
}

/// Runs `capel diff`; `Ok(true)` when the models are equal.
pub fn run(args: &Args) -> miette::Result<bool> {
    parse::require(
        "--tolerance",
        args.tolerance,
        (0.0..=1.0).contains(&args.tolerance),
        "a number from 0 to 1",
    )?;
    parse::require(
        "--angle-tolerance",
        args.angle_tolerance,
        (0.0..=180.0).contains(&args.angle_tolerance),
        "a number of degrees from 0 to 180",
    )?;
    let tol = Tolerance {
        probability: args.tolerance,
        angle_deg: args.angle_tolerance,
    };
    let d = diff_paths(&args.a, &args.b, tol)?;
    if args.report.json() {
        let entries: Vec<serde_json::Value> = d
            .entries
            .iter()
            .map(|e| {
                let kind = match e.kind {
                    Change::Added => "added",
                    Change::Removed => "removed",
                    Change::Changed => "changed",
                };
                serde_json::json!({ "kind": kind, "scope": e.scope, "what": e.what })
            })
            .collect();
        let v = serde_json::json!({
            "a": args.a.display().to_string(),
            "b": args.b.display().to_string(),
            "equal": d.is_empty(),
            "entries": entries,
        });
        outln!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
        return Ok(d.is_empty());
    }
    if d.is_empty() {
        return Ok(true);
    }
    outln!("--- {}\n+++ {}", args.a.display(), args.b.display());
    out!("{d}");
    Ok(false)
}
