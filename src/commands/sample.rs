//! `capel sample MODEL.rules --from DATA.jsonl`: keeps each experience's before-state and
//! action and draws a new after-state from the model (noise changes nothing). The
//! ground-truth generator for learner tests.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::experience::{Experience, read_examples, to_jsonl};
use crate::load::load_model;
use crate::logic::{ActionId, Symbols};
use crate::rules::RuleSet;
use crate::syntax::Diagnostics;

use super::{distinct_output, problem, write_file};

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
    /// The model's domain file (otherwise found by name, see README).
    #[arg(long)]
    pub domain: Option<PathBuf>,
    /// Seed of the outcome draws.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The experience file to write (`-`: standard output).
    #[arg(short, long)]
    pub output: PathBuf,
}

/// What to sample.
#[derive(Clone, Debug)]
pub struct Options<'a> {
    pub model: &'a Path,
    pub from: &'a Path,
    /// The model's domain file (otherwise found by name next to the model).
    pub domain: Option<&'a Path>,
    pub seed: u64,
}

/// The resampled experiences, in input order.
pub fn sample(args: &Options<'_>) -> Result<Vec<Experience>, Diagnostics> {
    let (model, domain) = load_model(args.model, args.domain)?;
    let mut symbols = Symbols::from_domain(&domain)
        .map_err(|e| problem("capel::sample::domain", e.to_string(), "fix the domain"))?;
    let mut sets: HashMap<ActionId, RuleSet> = HashMap::new();
    for la in &model.actions {
        let rs = RuleSet::from_ast(la, &mut symbols).map_err(|e| {
            problem(
                "capel::sample::model",
                format!("{}: action `{}`: {e}", args.model.display(), la.name.node),
                "run `capel check` on the model",
            )
        })?;
        sets.insert(rs.action, rs);
    }
    let data = read_examples(args.from, &mut symbols)?;
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    let mut out = Vec::with_capacity(data.examples.len());
    for ((ex, exp), line) in data.examples.iter().zip(&data.experiences).zip(&data.lines) {
        let Some(rs) = sets.get(&ex.action) else {
            return Err(problem(
                "capel::sample::action",
                format!(
                    "{}:{}: the model has no action `{}`",
                    args.from.display(),
                    line.number,
                    symbols.action_name(ex.action)
                ),
                "learn a model for every action the experiences use",
            ));
        };
        let after = rs.sample_successor(ex, &mut rng);
        let mut atoms: Vec<String> = after.atoms().iter().map(|a| a.display(&symbols)).collect();
        atoms.sort();
        let mut e = exp.clone();
        e.after = atoms;
        // The recorded joint positions described the old after-state.
        e.joints_after = None;
        out.push(e);
    }
    Ok(out)
}

/// Samples and writes the experiences to `output`.
pub fn sample_to_file(args: &Options<'_>, output: &Path) -> miette::Result<()> {
    let out = sample(args)?;
    let text = to_jsonl(&out).map_err(|e| miette::miette!("cannot serialise experiences: {e}"))?;
    write_file(output, &text)?;
    Ok(())
}

/// Runs `capel sample`.
pub fn run(args: &Args) -> miette::Result<()> {
    distinct_output(&args.output, &[&args.model, &args.from])?;
    sample_to_file(
        &Options {
            model: &args.model,
            from: &args.from,
            domain: args.domain.as_deref(),
            seed: args.seed,
        },
        &args.output,
    )
}
