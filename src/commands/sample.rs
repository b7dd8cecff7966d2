//! `capel sample MODEL.rules --from DATA.jsonl`: keeps each experience's before-state and
//! action and draws a new after-state from the model (noise changes nothing). The
//! ground-truth generator for learner tests.

use std::collections::HashMap;
use std::path::Path;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::experience::{Experience, read_examples, write_experiences};
use crate::load::load_model;
use crate::logic::{ActionId, Symbols};
use crate::rules::RuleSet;
use crate::syntax::{Diagnostics, Problem, Span};

/// The options of `sample`.
#[derive(Clone, Debug)]
pub struct SampleArgs<'a> {
    pub model: &'a Path,
    pub from: &'a Path,
    /// The model's domain file (otherwise found by name next to the model).
    pub domain: Option<&'a Path>,
    pub seed: u64,
    pub out: &'a Path,
}

fn problem(code: &'static str, message: String, help: &str) -> Diagnostics {
    Diagnostics::new(vec![
        Problem::error(code, message, Span::default()).help(help.to_string()),
    ])
}

/// The resampled experiences, in input order.
pub fn sample(args: &SampleArgs<'_>) -> Result<Vec<Experience>, Diagnostics> {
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

/// Runs `capel sample`.
pub fn run(args: &SampleArgs<'_>) -> miette::Result<()> {
    let out = sample(args)?;
    write_experiences(args.out, &out)
}
