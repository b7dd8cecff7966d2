//! `capel test SCENARIO|DIR... [--filter NAME] [--format text|json] [--junit FILE]
//! [--review] [--accept]`: run the expectations of scenario files (a directory stands for
//! every `*.scenario` below it) and report what passed and what was seen instead.

use std::path::PathBuf;

use capel::expect::{self, Snapshots, Verdict, report};
use capel::load::load_scenario;

use super::parse::Format;
use super::shared::{DomainArg, ReportArg};
use super::support::write_file;

/// Run the expectations of scenario files in the simulator and report what passed.
#[derive(clap::Args)]
#[command(after_help = "Example: capel test domains/ --junit report.xml\n\
                        Exit status: 0 all passed, 1 an expectation failed, 2 an error.")]
pub struct Args {
    /// Scenario files, or directories searched for `*.scenario` files.
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    #[command(flatten)]
    pub domain: DomainArg,
    /// Run only the expectations whose name contains this (settle checks are named
    /// `settle-CONFIG`).
    #[arg(long)]
    pub filter: Option<String>,
    #[command(flatten)]
    pub report: ReportArg,
    /// Also write the report as JUnit XML to this file (`-`: standard output).
    #[arg(long)]
    pub junit: Option<PathBuf>,
    /// Run only the snapshot expectations and show the diff of every changed snapshot.
    #[arg(long)]
    pub review: bool,
    /// Rewrite every snapshot that differs from the model learned now.
    #[arg(long)]
    pub accept: bool,
}

/// Runs every expectation; `Ok(true)` when all pass.
pub fn run(args: &Args) -> miette::Result<bool> {
    let files = expect::scenario_files(&args.paths).map_err(|e| {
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
    let mut outcomes: Vec<Verdict> = Vec::new();
    for f in &files {
        let (scenario, domain, _) = load_scenario(f, args.domain.path())?;
        let mut got = expect::run(&scenario, &domain, f, args.filter.as_deref(), snapshots)?;
        if args.review {
            got.retain(|o| o.kind == "snapshot");
        }
        outcomes.extend(got);
    }
    match args.report.format {
        Format::Text => out!("{}", report::text(&outcomes)),
        Format::Json => out!("{}", report::json(&outcomes)),
    }
    if let Some(path) = &args.junit {
        write_file(path, &report::junit(&outcomes))?;
    }
    Ok(outcomes.iter().all(|o| o.passed))
}
