//! `capel collect SCENARIO [-n N] [--seed S] -o DATA.jsonl`: random experience, written
//! atomically as JSON Lines, with the collection's own timing on standard error.

use std::path::PathBuf;

use capel::experience::effect_counts;
use capel::sim::collect;

use super::parse;
use super::scene::load_settled_scene;
use super::shared::DomainArg;
use super::support::{distinct_output, write_file};

/// Collect random experience in the simulator (JSON Lines, written atomically).
#[derive(clap::Args)]
#[command(
    after_help = "Example: capel collect domains/furniture/latches.scenario -n 300 --seed 2 -o latches.jsonl"
)]
pub struct Args {
    /// The scenario to collect in.
    pub scenario: PathBuf,
    /// Number of experiences, at least 1 (default: the scenario's `:experiences`).
    #[arg(short = 'n', long)]
    pub experiences: Option<u64>,
    /// Dataset seed (default: the scenario's `:seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// The experience file to write (`-`: standard output).
    #[arg(short = 'o', long)]
    pub output: PathBuf,
    #[command(flatten)]
    pub domain: DomainArg,
}

/// Collects the experiences into `--output`.
pub fn run(args: &Args) -> miette::Result<()> {
    if let Some(n) = args.experiences {
        parse::positive("-n", n)?;
    }
    distinct_output(&args.output, &[&args.scenario])?;
    let scene = load_settled_scene(&args.scenario, args.domain.path())?;
    let n = args.experiences.unwrap_or(scene.experiences);
    let seed = args.seed.unwrap_or(scene.seed);
    let data = collect(&scene, n, seed)?;
    write_file(&args.output, &data.to_jsonl()?)?;
    let secs = data.elapsed.as_secs_f64().max(1e-9);
    let changed = data
        .experiences
        .iter()
        .filter(|e| e.before != e.after)
        .count();
    eprintln!(
        "collected {n} experiences of `{}` (seed {seed}) in {secs:.2} s on {} threads: \
         {:.0} experiences/s, {:.0} physics steps/s; {changed} changed the state; wrote `{}`",
        scene.name,
        rayon::current_num_threads(),
        n as f64 / secs,
        data.steps as f64 / secs,
        args.output.display()
    );
    eprintln!("effects (experiences, effect):");
    for (effect, count) in effect_counts(&data.experiences) {
        eprintln!("{count:>7}  {effect}");
    }
    Ok(())
}
