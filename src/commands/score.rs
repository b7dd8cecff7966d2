//! `capel score MODEL.rules DATA.jsonl`: a model's log-likelihood on experiences, per
//! action: total and mean, the penalty, experiences given a probability below `p_min`,
//! the share the default rule takes (see [`capel::rules::score_model`]); text or JSON.

use std::fmt::Write as _;
use std::path::PathBuf;

use capel::logic::Binding;
use capel::rules::files::{ScoreOptions, score_files};
use capel::rules::{DefaultPricing, ModelScore};

use super::parse;
use super::parse::Format;
use super::shared::{DomainArg, ReportArg};

/// A model's log-likelihood on experiences, per action, under the model's `:coverage`.
///
/// The actions of a model `capel learn` wrote (`c1`.., each with a template and a
/// direction) score the template's experiences nearest their directions.
#[derive(clap::Args)]
#[command(after_help = "Example: capel score push.rules push.jsonl --format json")]
pub struct Args {
    /// The model to score (`-`: standard input).
    pub model: PathBuf,
    /// Experiences, one JSON object a line (`-`: standard input).
    pub data: PathBuf,
    #[command(flatten)]
    pub domain: DomainArg,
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
    #[command(flatten)]
    pub report: ReportArg,
}

fn binding(s: &str) -> Result<Binding, String> {
    Binding::parse(s).ok_or_else(|| format!("unknown binding `{s}`; use `ordered` or `joint`"))
}

fn default_pricing(s: &str) -> Result<DefaultPricing, String> {
    DefaultPricing::parse(s)
        .ok_or_else(|| format!("unknown default pricing `{s}`; use `model` or `prada`"))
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
    let s = score_files(&ScoreOptions {
        model: &args.model,
        data: &args.data,
        domain: args.domain.path(),
        alpha: args.alpha,
        p_min: args.p_min,
        binding: args.binding,
        default: args.default,
    })?;
    match args.report.format {
        Format::Text => out!("{}", to_text(&s)),
        Format::Json => {
            let t = serde_json::to_string_pretty(&s)
                .map_err(|e| miette::miette!("cannot serialise the score: {e}"))?;
            outln!("{t}");
        }
    }
    Ok(())
}
