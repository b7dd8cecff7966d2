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
    /// Collect random experience in the simulator (JSON Lines, written atomically).
    Collect {
        scenario: PathBuf,
        /// Number of experiences (default: the scenario's `:experiences`).
        #[arg(short = 'n', long)]
        experiences: Option<u64>,
        /// Dataset seed (default: the scenario's `:seed`).
        #[arg(long)]
        seed: Option<u64>,
        #[arg(short = 'o', long)]
        output: PathBuf,
        #[arg(long)]
        domain: Option<PathBuf>,
    },
    /// Run one push/pull action in the simulator and print its effect.
    Act {
        scenario: PathBuf,
        #[arg(long)]
        config: String,
        #[arg(long)]
        object: String,
        /// The direction in the object's frame, e.g. `--direction 1 0 0`.
        #[arg(long, num_args = 3, allow_negative_numbers = true, value_names = ["X", "Y", "Z"])]
        direction: Vec<f64>,
        /// Seed of the direction noise.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long)]
        domain: Option<PathBuf>,
    },
    /// Draw the scene's colliders (front and top views) to a `.png` or `.svg`.
    Render {
        scenario: PathBuf,
        #[arg(long)]
        config: Option<String>,
        #[arg(short = 'o', long)]
        output: PathBuf,
        #[arg(long)]
        domain: Option<PathBuf>,
    },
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
        Command::Collect {
            scenario,
            experiences,
            seed,
            output,
            domain,
        } => commands::collect::run(&scenario, domain.as_deref(), experiences, seed, &output)
            .map(|()| true),
        Command::Act {
            scenario,
            config,
            object,
            direction,
            seed,
            domain,
        } => {
            let d = [direction[0], direction[1], direction[2]];
            commands::act::run(&scenario, domain.as_deref(), &config, &object, d, seed)
                .map(|()| true)
        }
        Command::Render {
            scenario,
            config,
            output,
            domain,
        } => commands::render::run(&scenario, domain.as_deref(), config.as_deref(), &output)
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
