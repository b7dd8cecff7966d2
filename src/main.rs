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
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(report) => {
            eprintln!("{report:?}");
            ExitCode::from(1)
        }
    }
}
