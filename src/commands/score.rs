//! `capel score MODEL.rules DATA.jsonl`: a model's log-likelihood on experiences, per
//! action: total and mean, the penalty, experiences given a probability below `p_min`,
//! the share the default rule takes (see [`crate::rules::score_model`]); text or JSON.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::experience::read_examples;
use crate::load::load_model;
use crate::logic::{Binding, Example, Symbols};
use crate::rules::{DefaultPricing, EvalOptions, ModelScore, RuleSet, score_model};
use crate::syntax::Diagnostics;

use super::{Format, parse, problem};

/// A model's log-likelihood on experiences, per action (Pasula semantics).
#[derive(clap::Args)]
#[command(after_help = "Example: capel score push.rules push.jsonl --format json")]
pub struct Args {
    /// The model to score (`-`: standard input).
    pub model: PathBuf,
    /// Experiences, one JSON object a line (`-`: standard input).
    pub data: PathBuf,
    /// The model's domain file (otherwise found by name, see README).
    #[arg(long)]
    pub domain: Option<PathBuf>,
    /// Penalty per context, restriction and outcome literal, 0 to 1e6 (default: the
    /// model's `:alpha`, else 0.5).
    #[arg(long)]
    pub alpha: Option<f64>,
    /// Noise probability scale, in (0, 1) (default: the model's `:p-min`, else 1e-10).
    #[arg(long)]
    pub p_min: Option<f64>,
    /// Deictic references: `ordered` (capel's) or `joint` (libPRADA's).
    #[arg(long, default_value = "ordered", value_parser = binding)]
    pub binding: Binding,
    /// The default rule's experiences: `model` (its outcomes) or `prada` (libPRADA's learner).
    #[arg(long, default_value = "model", value_parser = default_pricing)]
    pub default: DefaultPricing,
    /// `text` or `json`.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

fn binding(s: &str) -> Result<Binding, String> {
    Binding::parse(s).ok_or_else(|| format!("unknown binding `{s}`; use `ordered` or `joint`"))
}

fn default_pricing(s: &str) -> Result<DefaultPricing, String> {
    DefaultPricing::parse(s)
        .ok_or_else(|| format!("unknown default pricing `{s}`; use `model` or `prada`"))
}

/// What to score and how.
#[derive(Clone, Debug)]
pub struct Options<'a> {
    pub model: &'a Path,
    pub data: &'a Path,
    pub domain: Option<&'a Path>,
    /// Penalty per literal (default: the model's `:alpha`, else 0.5).
    pub alpha: Option<f64>,
    /// Noise probability scale (default: the model's `:p-min`, else 1e-10).
    pub p_min: Option<f64>,
    pub binding: Binding,
    pub default: DefaultPricing,
}

/// Scores the model on the experiences.
pub fn score(args: &Options<'_>) -> Result<ModelScore, Diagnostics> {
    let (model, domain) = load_model(args.model, args.domain)?;
    let mut symbols = Symbols::from_domain(&domain)
        .map_err(|e| problem("capel::score::domain", e.to_string(), "fix the domain"))?;
    let mut sets: Vec<RuleSet> = Vec::new();
    for la in &model.actions {
        let rs = RuleSet::from_ast(la, &mut symbols).map_err(|e| {
            problem(
                "capel::score::model",
                format!("{}: action `{}`: {e}", args.model.display(), la.name.node),
                "run `capel check` on the model",
            )
        })?;
        sets.push(rs);
    }
    let data = read_examples(args.data, &mut symbols)?;
    let refs: Vec<&Example> = data.examples.iter().collect();
    if !refs.is_empty()
        && !refs
            .iter()
            .any(|e| sets.iter().any(|s| s.action == e.action))
    {
        let names: Vec<String> = model
            .actions
            .iter()
            .map(|a| format!("`{}`", a.name.node))
            .collect();
        return Err(problem(
            "capel::score::action",
            format!(
                "no action of the model ({}) is an action of the experiences in `{}`",
                names.join(", "),
                args.data.display()
            ),
            "score a model whose actions are the domain's (such as `capel learn-rules` writes)",
        ));
    }
    let header = &model.header;
    let opts = EvalOptions {
        alpha: args
            .alpha
            .or(header.alpha.as_ref().map(|a| a.node.0))
            .unwrap_or(0.5),
        p_min: args
            .p_min
            .or(header.p_min.as_ref().map(|a| a.node.0))
            .unwrap_or(1e-10),
        binding: args.binding,
        default: args.default,
        ..EvalOptions::default()
    };
    Ok(score_model(&sets, &refs, &symbols, &opts))
}

/// The score as an aligned table, one row per action and one for all.
pub fn to_text(s: &ModelScore) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<12} {:>11} {:>12} {:>9} {:>6} {:>9} {:>10} {:>12} {:>11} {:>6} {:>8}",
        "action",
        "experiences",
        "total_ll",
        "mean_ll",
        "rules",
        "literals",
        "penalty",
        "score",
        "below_p_min",
        "zero",
        "default"
    );
    for a in s.actions.iter().chain(std::iter::once(&s.total)) {
        let _ = writeln!(
            out,
            "{:<12} {:>11} {:>12.2} {:>9.4} {:>6} {:>9} {:>10.2} {:>12.2} {:>11} {:>6} {:>8.3}",
            a.action,
            a.experiences,
            a.total_ll,
            a.mean_ll,
            a.rules,
            format!("{}+{}", a.context_literals, a.outcome_literals),
            a.penalty,
            a.score,
            a.below_p_min,
            a.zero,
            a.default_share
        );
    }
    let _ = writeln!(
        out,
        "alpha {} per literal (context, restrictions, outcomes), p-min {}",
        s.alpha, s.p_min
    );
    out
}

/// Runs `capel score`: prints the score on stdout.
pub fn run(args: &Args) -> miette::Result<()> {
    if let Some(a) = args.alpha {
        parse::weight("--alpha", a)?;
    }
    if let Some(p) = args.p_min {
        parse::open_probability("--p-min", p)?;
    }
    let s = score(&Options {
        model: &args.model,
        data: &args.data,
        domain: args.domain.as_deref(),
        alpha: args.alpha,
        p_min: args.p_min,
        binding: args.binding,
        default: args.default,
    })?;
    match args.format {
        Format::Text => out!("{}", to_text(&s)),
        Format::Json => {
            let t = serde_json::to_string_pretty(&s)
                .map_err(|e| miette::miette!("cannot serialise the score: {e}"))?;
            outln!("{t}");
        }
    }
    Ok(())
}
