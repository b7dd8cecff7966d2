//! `capel score MODEL.rules DATA.jsonl`: a model's log-likelihood on experiences, per
//! action: total and mean, the penalty, experiences given a probability below `p_min`,
//! the share the default rule takes (see [`crate::rules::score_model`]); text or JSON.

use std::fmt::Write as _;
use std::path::Path;

use crate::experience::read_examples;
use crate::load::load_model;
use crate::logic::{Binding, Example, Symbols};
use crate::rules::{DefaultPricing, EvalOptions, ModelScore, RuleSet, score_model};
use crate::syntax::{Diagnostics, Problem, Span};

/// How the score is printed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Format {
    #[default]
    Text,
    Json,
}

/// The options of `score`.
#[derive(Clone, Debug)]
pub struct ScoreArgs<'a> {
    pub model: &'a Path,
    pub data: &'a Path,
    pub domain: Option<&'a Path>,
    /// Penalty per literal (default: the model's `:alpha`, else 0.5).
    pub alpha: Option<f64>,
    /// Noise probability scale (default: the model's `:p-min`, else 1e-10).
    pub p_min: Option<f64>,
    pub binding: Binding,
    pub default: DefaultPricing,
    pub format: Format,
}

fn problem(code: &'static str, message: String, help: &str) -> Diagnostics {
    Diagnostics::new(vec![
        Problem::error(code, message, Span::default()).help(help.to_string()),
    ])
}

/// Scores the model on the experiences.
pub fn score(args: &ScoreArgs<'_>) -> Result<ModelScore, Diagnostics> {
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

/// Runs `capel score`: prints the score on stdout (a closed pipe ends it quietly).
pub fn run(args: &ScoreArgs<'_>) -> miette::Result<()> {
    let s = score(args)?;
    let text = match args.format {
        Format::Text => to_text(&s),
        Format::Json => {
            let mut t = serde_json::to_string_pretty(&s)
                .map_err(|e| miette::miette!("cannot serialise the score: {e}"))?;
            t.push('\n');
            t
        }
    };
    use std::io::Write as _;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(miette::miette!(
            help = "check where the output goes",
            "cannot write the score: {e}"
        )),
        _ => Ok(()),
    }
}
