//! `capel eval SCENARIO... -o DIR`: the paper's evaluation sweep (collect, learn every
//! strategy x K x init x dataset, evaluate) and its report; see [`capel::eval`].

use std::path::PathBuf;

use clap::Subcommand;

use capel::cluster::Params;
use capel::cluster::Strategy;
use capel::eval::{SweepArgs, merge, run_sweep};

use super::parse::{self};
use super::shared::{DomainArg, ModelArgs, PlannerArg};

/// The paper's evaluation sweep and its report.
///
/// Collects (or reuses) datasets, learns every strategy x K x init x dataset, runs the
/// centroid, distribution and planning tests and writes the report.
#[derive(clap::Args)]
#[command(
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true,
    after_help = "Examples:\n  \
        capel eval domains/furniture/box-handle.scenario domains/furniture/latches.scenario -o sweep\n  \
        capel eval domains/furniture/latches.scenario --k 5,9 --inits 2 -n 200 --shard 0/2 -o part0\n  \
        capel eval merge part0 part1 -o sweep"
)]
pub struct Args {
    #[command(subcommand)]
    pub merge: Option<EvalCommand>,
    /// The scenarios to evaluate on.
    #[arg(required = true)]
    pub scenarios: Vec<PathBuf>,
    /// The sweep directory (data/, runs/, runs.csv, summary.md, fig5-*.svg/png).
    #[arg(short = 'o', long, required = true)]
    pub output: Option<PathBuf>,
    /// Run one slice `I/N` of the sweep (runs whose index is I mod N); join the
    /// slices' directories with `capel eval merge`.
    #[arg(long, value_parser = parse_shard)]
    pub shard: Option<(usize, usize)>,
    /// Datasets per scenario, numbered 1.. (the number is the collection seed); at
    /// least 1.
    #[arg(long, default_value_t = 3)]
    pub datasets: u64,
    /// Values of K: `5..12` (inclusive) or `5,6,9`; each from 1 to 10,000, at most
    /// 1,000 values.
    #[arg(long, default_value = "5..12", value_parser = parse_ks)]
    pub k: std::vec::Vec<usize>,
    /// Initialisations per setting, numbered 1.. (the clustering seed); at least 1.
    #[arg(long, default_value_t = 5)]
    pub inits: u64,
    /// `all` or a comma-separated list of strategies.
    #[arg(long, default_value = "all", value_parser = parse_strategies)]
    pub strategies: std::vec::Vec<Strategy>,
    /// Experiences per dataset, at least 1 (default: the scenario's `:collect
    /// :experiences`).
    #[arg(short = 'n', long)]
    pub experiences: Option<u64>,
    /// Threads (default: one per core).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Repetitions of the planning test per run, each with its own noise stream.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u64).range(1..))]
    pub planning_reps: u64,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub planner: PlannerArg,
    #[command(flatten)]
    pub domain: DomainArg,
}

#[derive(Subcommand)]
pub enum EvalCommand {
    /// Join the run files of sweep slices (`--shard`) and build the report in `-o OUT`.
    #[command(after_help = "Example: capel eval merge part0 part1 -o sweep")]
    Merge {
        /// The slices' sweep directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// The directory of the joined sweep.
        #[arg(short = 'o', long)]
        output: PathBuf,
    },
}

/// The most values `--k` may list, and the largest K.
const MAX_KS: usize = 1_000;
const MAX_K: usize = 10_000;

/// Parses `5..12` (inclusive) or `5,6,9`.
pub fn parse_ks(s: &str) -> Result<Vec<usize>, String> {
    let bad =
        || format!("`{s}` is not a K range; write `5..12` or `5,6,9`, each K from 1 to {MAX_K}");
    let ks: Vec<usize> = if let Some((a, b)) = s.split_once("..") {
        let a: usize = a.trim().parse().map_err(|_| bad())?;
        let b: usize = b.trim().parse().map_err(|_| bad())?;
        if b > MAX_K || b.saturating_sub(a) >= MAX_KS {
            return Err(bad());
        }
        (a..=b).collect()
    } else {
        s.split(',')
            .map(|x| x.trim().parse().map_err(|_| bad()))
            .collect::<Result<_, _>>()?
    };
    if ks.is_empty() || ks.len() > MAX_KS || ks.iter().any(|&k| k == 0 || k > MAX_K) {
        return Err(bad());
    }
    Ok(ks)
}

/// Parses `all` or a comma-separated list of strategy names.
pub fn parse_strategies(s: &str) -> Result<Vec<Strategy>, String> {
    if s == "all" {
        return Ok(Strategy::ALL.to_vec());
    }
    s.split(',').map(|x| parse::strategy(x.trim())).collect()
}

/// Parses `I/N` (`0 <= I < N`).
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("`{s}` is not a shard; write `I/N` with 0 <= I < N, e.g. `0/4`");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let i: usize = i.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// Runs the sweep (or `merge`) and prints where the report went.
pub fn run(args: &Args) -> miette::Result<()> {
    if let Some(EvalCommand::Merge { dirs, output }) = &args.merge {
        let copied = merge(dirs, output)?;
        eprintln!(
            "merged {} directories ({copied} new runs) into {}",
            dirs.len(),
            output.display()
        );
        return Ok(());
    }
    parse::positive("--datasets", args.datasets)?;
    parse::positive("--inits", args.inits)?;
    if let Some(n) = args.experiences {
        parse::positive("--experiences", n)?;
        let k = args.k.iter().copied().max().unwrap_or(0);
        parse::require(
            "--k",
            k,
            k as u64 <= n,
            &format!("at most the experiences per dataset ({n})"),
        )?;
    }
    // The clustering runs with the default parameters; these are the printed models'.
    let mut model = Params::default();
    args.model.apply(&mut model)?;
    if let Some(j) = args.jobs {
        parse::positive("--jobs", j as u64)?;
    }
    let sweep = SweepArgs {
        scenarios: args.scenarios.clone(),
        domain: args.domain.path.clone(),
        out: args.output.clone().unwrap_or_default(),
        shard: args.shard,
        datasets: args.datasets,
        ks: args.k.clone(),
        inits: args.inits,
        strategies: args.strategies.clone(),
        experiences: args.experiences,
        jobs: args.jobs,
        planning_reps: args.planning_reps as usize,
        final_models: model.final_models,
        semantics: model.learn.semantics,
        prior: model.prior,
        planner: args.planner.planner,
        final_alpha: model.final_alpha,
    };
    let start = std::time::Instant::now();
    let ran = run_sweep(&sweep)?;
    eprintln!(
        "ran {ran} runs in {:.1} s; report in {} (runs.csv, timings.csv, summary.md, fig5-*.svg/png)",
        start.elapsed().as_secs_f64(),
        sweep.out.display()
    );
    Ok(())
}
