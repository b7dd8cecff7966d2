//! The `capel` command line: parses arguments, installs the miette report hook and calls
//! one library function per verb.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use capel::commands;

#[derive(Parser)]
#[command(
    name = "capel",
    version,
    about = "Learn what a robot can do with furniture from its own experience (CAPEL)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Parse and check domain, rule and scenario files; report every problem at once.
    Check {
        /// Files to check (`*.capel`, `*.rules`, `*.scenario`).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// The domain for models and scenarios (otherwise found by name, see README).
        #[arg(long)]
        domain: Option<PathBuf>,
    },
    /// Print files in canonical form.
    Fmt(FmtArgs),
    /// Learn one NID rule set per action symbol from experiences (no clustering).
    LearnRules(LearnRulesArgs),
    /// Draw new after-states for experiences from a model (ground-truth generator).
    Sample(SampleArgs),
    /// Semantic diff of two models: exit 0 when equal, 1 when different, 2 on error.
    Diff {
        a: PathBuf,
        b: PathBuf,
        /// Probability changes up to this are not differences.
        #[arg(long, default_value_t = 1e-4)]
        tolerance: f64,
        /// Direction changes up to this many degrees are not differences.
        #[arg(long, default_value_t = 0.5)]
        angle_tolerance: f64,
    },
}

#[derive(Args)]
struct LearnRulesArgs {
    /// Experiences, one JSON object a line.
    data: PathBuf,
    /// The domain file declaring the predicates and actions.
    #[arg(long)]
    domain: PathBuf,
    /// Weight of the literal-count penalty.
    #[arg(long, default_value_t = capel::rules::DEFAULT_ALPHA)]
    alpha: f64,
    /// Probability the noise outcome gives any successor state.
    #[arg(long, default_value_t = capel::rules::DEFAULT_P_MIN)]
    p_min: f64,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The rule file to write.
    #[arg(short, long)]
    output: PathBuf,
}

#[derive(Args)]
struct SampleArgs {
    /// The model to sample from.
    model: PathBuf,
    /// Experiences whose before-states and actions are kept.
    #[arg(long)]
    from: PathBuf,
    /// The model's domain file (otherwise found by name, see README).
    #[arg(long)]
    domain: Option<PathBuf>,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The experience file to write.
    #[arg(short, long)]
    output: PathBuf,
}

#[derive(Args)]
struct FmtArgs {
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// List the files that would change and exit 1 if there are any.
    #[arg(long, conflicts_with = "write")]
    check: bool,
    /// Rewrite the files in place (atomically).
    #[arg(long)]
    write: bool,
}

fn main() -> ExitCode {
    miette::set_hook(Box::new(|_| {
        Box::new(
            miette::MietteHandlerOpts::new()
                .terminal_links(false)
                .context_lines(2)
                .build(),
        )
    }))
    .ok();
    let cli = Cli::parse();
    // `diff` reports errors with status 2, like diff(1); everything else with 1.
    let error_status = if matches!(cli.command, Command::Diff { .. }) {
        2
    } else {
        1
    };
    let result = match cli.command {
        Command::Check { files, domain } => {
            commands::check::run(&files, domain.as_deref()).map(|()| true)
        }
        Command::Fmt(a) => {
            let mode = match (a.check, a.write) {
                (true, _) => commands::fmt::Mode::Check,
                (_, true) => commands::fmt::Mode::Write,
                _ => commands::fmt::Mode::Stdout,
            };
            commands::fmt::run(&a.files, mode)
        }
        Command::LearnRules(a) => {
            let params = capel::rules::learn::LearnParams {
                alpha: a.alpha,
                p_min: a.p_min,
                seed: a.seed,
                ..Default::default()
            };
            commands::learn_rules::run(&commands::learn_rules::LearnRulesArgs {
                data: &a.data,
                domain: &a.domain,
                params,
                out: &a.output,
            })
            .map(|()| true)
        }
        Command::Sample(a) => commands::sample::run(&commands::sample::SampleArgs {
            model: &a.model,
            from: &a.from,
            domain: a.domain.as_deref(),
            seed: a.seed,
            out: &a.output,
        })
        .map(|()| true),
        Command::Diff {
            a,
            b,
            tolerance,
            angle_tolerance,
        } => commands::diff::run(
            &a,
            &b,
            capel::diff::Tolerance {
                probability: tolerance,
                angle_deg: angle_tolerance,
            },
        ),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(report) => {
            eprintln!("{report:?}");
            ExitCode::from(error_status)
        }
    }
}
