//! `capel sample MODEL.rules --from DATA.jsonl`: keeps each experience's before-state and
//! action and draws a new after-state from the model (noise changes nothing). The
//! ground-truth generator for learner tests.

use std::path::{Path, PathBuf};

use capel::experience::to_jsonl;
use capel::rules::files::{SampleOptions, sample_experiences};

use super::shared::DomainArg;
use super::support::{distinct_output, write_file};

/// Draw new after-states for experiences from a model (ground-truth generator).
#[derive(clap::Args)]
#[command(
    after_help = "Example: capel sample truth.rules --from random.jsonl --seed 1 -o sampled.jsonl"
)]
pub struct Args {
    /// The model to sample from.
    pub model: PathBuf,
    /// Experiences whose before-states and actions are kept (`-`: standard input).
    #[arg(long)]
    pub from: PathBuf,
    #[command(flatten)]
    pub domain: DomainArg,
    /// Seed of the outcome draws.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The experience file to write (`-`: standard output).
    #[arg(short, long)]
    pub output: PathBuf,
}

/// Samples and writes the experiences to `output`.
fn sample_to_file(args: &SampleOptions<'_>, output: &Path) -> miette::Result<()> {
    let out = sample_experiences(args)?;
    let text = to_jsonl(&out).map_err(|e| miette::miette!("cannot serialise experiences: {e}"))?;
    write_file(output, &text)?;
    Ok(())
}

/// Runs `capel sample`.
pub fn run(args: &Args) -> miette::Result<()> {
    distinct_output(&args.output, &[&args.model, &args.from])?;
    sample_to_file(
        &SampleOptions {
            model: &args.model,
            from: &args.from,
            domain: args.domain.path(),
            seed: args.seed,
        },
        &args.output,
    )
}
