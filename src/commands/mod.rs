//! The command line, one module per verb. Each owns its clap [`clap::Args`] (a doc line
//! for every argument, an example in its `--help`) and a `run` that turns the arguments
//! into library calls and the results into text; [`Exit`] is the process's status.

use clap::{CommandFactory, Parser, Subcommand};

/// Writes to standard output; a closed pipe ends the output quietly (see [`out`]).
macro_rules! outln {
    () => {
        $crate::commands::out::write("\n")
    };
    ($($t:tt)*) => {
        $crate::commands::out::write(&format!("{}\n", format_args!($($t)*)))
    };
}

/// [`outln!`] without the newline.
macro_rules! out {
    ($($t:tt)*) => {
        $crate::commands::out::write(&format!($($t)*))
    };
}

pub mod act;
pub mod check;
pub mod collect;
pub mod completions;
pub mod convert;
pub mod demo;
pub mod diff;
pub mod eval;
mod exit;
pub mod export;
pub mod fmt;
pub mod learn;
pub mod learn_rules;
pub mod lsp;
pub mod man;
mod out;
mod parse;
pub mod plan;
pub mod render;
pub mod sample;
mod scene;
pub mod score;
mod shared;
mod support;
pub mod test;
pub mod urdf_inertia;

pub use exit::Exit;

/// `capel`: parses the command line; [`Command::run`] runs the verb.
#[derive(Parser)]
#[command(
    name = "capel",
    version,
    about = "Learn what a robot can do with furniture from its own experience (CAPEL)",
    after_help = "Exit status: 0 success, 1 a negative answer (problems found, files differ, \
                  goal not reached, expectations failed), 2 an error.\n\
                  Example: capel demo"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    Check(check::Args),
    Fmt(fmt::Args),
    Lsp(lsp::Args),
    Test(test::Args),
    LearnRules(learn_rules::Args),
    Sample(sample::Args),
    Score(score::Args),
    Learn(learn::Args),
    Collect(collect::Args),
    Act(act::Args),
    Render(render::Args),
    Plan(plan::Args),
    Export(export::Args),
    Eval(eval::Args),
    Demo(demo::Args),
    Convert(convert::Args),
    UrdfInertia(urdf_inertia::Args),
    Diff(diff::Args),
    Completions(completions::Args),
    Man(man::Args),
}

impl Command {
    /// Runs the verb.
    pub fn run(self) -> Exit {
        match self {
            Command::Check(a) => check::run(&a).into(),
            Command::Fmt(a) => fmt::run(&a).into(),
            Command::Lsp(a) => lsp::run(&a).into(),
            Command::Test(a) => test::run(&a).into(),
            Command::LearnRules(a) => learn_rules::run(&a).into(),
            Command::Sample(a) => sample::run(&a).into(),
            Command::Score(a) => score::run(&a).into(),
            Command::Learn(a) => learn::run(&a).into(),
            Command::Collect(a) => collect::run(&a).into(),
            Command::Act(a) => act::run(&a).into(),
            Command::Render(a) => render::run(&a).into(),
            Command::Plan(a) => plan::run(&a).into(),
            Command::Export(a) => export::run(&a).into(),
            Command::Eval(a) => eval::run(&a).into(),
            Command::Demo(a) => demo::run(&a).into(),
            Command::Convert(a) => convert::run(&a).into(),
            Command::UrdfInertia(a) => urdf_inertia::run(&a).into(),
            Command::Diff(a) => diff::run(&a).into(),
            Command::Completions(a) => completions::run(&a, Cli::command()).into(),
            Command::Man(a) => man::run(&a, Cli::command()).into(),
        }
    }
}
