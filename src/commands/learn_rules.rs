//! `capel learn-rules DATA.jsonl --domain DOMAIN`: one rule set per relational action
//! symbol, learned from all experiences (no clustering), written in canonical syntax.
//! With `--alpha auto` (the default) one alpha for all actions is chosen by k-fold
//! cross-validation (the actions' held-out log-likelihoods summed per grid value) and
//! recorded in the header with `:folds` and `:validation-ll`, together with the pricing
//! of the default rule's examples (`:default-cost`, chosen the same way unless given).

use std::path::{Path, PathBuf};

use capel::rules::files::{LearnRulesOptions, learn_rules_model};
use capel::rules::learn::{AlphaSearch, LearnParams};
use capel::rules::{DEFAULT_P_MIN, DefaultCost, NOISE_FLOOR};
use capel::syntax::ast::File;
use capel::syntax::{Diagnostics, print_checked};

use super::parse::{self, Alpha};
use super::shared::DomainArg;
use super::support::{distinct_output, model_name, write_file};

/// Learn one NID rule set per action symbol from experiences (no clustering).
#[derive(clap::Args)]
#[command(after_help = "Example: capel learn-rules push.jsonl --domain push.capel -o push.rules")]
pub struct Args {
    /// Experiences, one JSON object a line (`-`: standard input).
    pub data: PathBuf,
    #[command(flatten)]
    pub domain: DomainArg,
    /// Penalty per literal against the summed log-likelihood (0 to 1e6), or `auto`:
    /// chosen by k-fold cross-validated held-out likelihood.
    #[arg(long, default_value = "auto", value_parser = parse::alpha)]
    pub alpha: Alpha,
    /// Folds of `--alpha auto` (at least 2).
    #[arg(long, default_value_t = AlphaSearch::default().folds)]
    pub folds: usize,
    /// Probability the noise outcome gives any successor state, in (0, 1).
    #[arg(long, default_value_t = DEFAULT_P_MIN)]
    pub p_min: f64,
    /// The least noise probability of any learned rule or default rule, in [0, 1).
    #[arg(long, default_value_t = NOISE_FLOOR)]
    pub noise_floor: f64,
    /// What an outcome explains: `pasula` (its literals hold afterwards, also where they
    /// already held) or `changes` (it made them true; outcomes that cannot change
    /// anything in a state are no option there). docs/src/learning.md#coverage-semantics.
    #[arg(long, default_value = "pasula", value_parser = parse::coverage)]
    pub coverage: capel::logic::Semantics,
    /// How the search prices the default rule's experiences: `fitted`, `prada`, or
    /// `auto` (chosen with alpha by held-out likelihood; needs `--alpha auto`).
    #[arg(long, default_value = "auto", value_parser = default_cost)]
    pub default_cost: Cost,
    /// At most this many deictic references per rule.
    #[arg(long, default_value_t = LearnParams::default().max_refs)]
    pub max_refs: usize,
    /// Most specific rules ExplainExamples trims per lifted change in one round (a
    /// number from 1), or `all`: every example's in one round, as Pasula et al. (see
    /// docs/src/learning.md#rule-learning).
    #[arg(long, default_value_t = Budget(LearnParams::learn_rules().explain_budget), value_parser = explain_budget)]
    pub explain_budget: Budget,
    /// Seed of the learner's random choices.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The rule file to write (`-`: standard output); its stem names the model.
    #[arg(short, long)]
    pub output: PathBuf,
}

/// `--default-cost auto` or a fixed pricing.
#[derive(Clone, Copy, Debug)]
pub struct Cost(Option<DefaultCost>);

fn default_cost(s: &str) -> Result<Cost, String> {
    if s == "auto" {
        return Ok(Cost(None));
    }
    DefaultCost::parse(s)
        .map(|c| Cost(Some(c)))
        .ok_or_else(|| format!("unknown default cost `{s}`; use `auto`, `fitted` or `prada`"))
}

/// `--explain-budget`: a number from 1, or `all` (`usize::MAX`).
#[derive(Clone, Copy, Debug)]
pub struct Budget(usize);

impl std::fmt::Display for Budget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            usize::MAX => f.write_str("all"),
            n => write!(f, "{n}"),
        }
    }
}

fn explain_budget(s: &str) -> Result<Budget, String> {
    if s == "all" {
        return Ok(Budget(usize::MAX));
    }
    match s.parse::<usize>() {
        Ok(n) if n >= 1 => Ok(Budget(n)),
        _ => Err(format!(
            "`{s}` is not a budget; use a number from 1 or `all`"
        )),
    }
}

impl Args {
    /// The learner's settings, each number checked.
    fn settings(&self) -> Result<(LearnParams, Option<AlphaSearch>), Diagnostics> {
        parse::alpha_value("--alpha", self.alpha)?;
        parse::open_probability("--p-min", self.p_min)?;
        parse::require(
            "--noise-floor",
            self.noise_floor,
            (0.0..1.0).contains(&self.noise_floor),
            "a number from 0 up to (not including) 1",
        )?;
        parse::require("--folds", self.folds, self.folds >= 2, "at least 2")?;
        let params = LearnParams {
            alpha: self.alpha.0.unwrap_or(capel::rules::DEFAULT_ALPHA),
            p_min: self.p_min,
            noise_floor: self.noise_floor,
            default_cost: self.default_cost.0.unwrap_or_default(),
            max_refs: self.max_refs,
            explain_budget: self.explain_budget.0,
            seed: self.seed,
            semantics: self.coverage,
            ..LearnParams::learn_rules()
        };
        let auto = self.alpha.0.is_none().then(|| {
            let search = AlphaSearch {
                folds: self.folds,
                ..Default::default()
            };
            match self.default_cost.0 {
                Some(c) => AlphaSearch {
                    costs: vec![c],
                    ..search
                },
                None => search,
            }
        });
        Ok((params, auto))
    }
}

/// Learns the model, writes it to `output` canonically and says on stderr what it
/// learned and how long that took (reading, learning and writing).
fn learn_to_file(args: &LearnRulesOptions<'_>, output: &Path) -> miette::Result<()> {
    let start = std::time::Instant::now();
    let model = learn_rules_model(args)?;
    let rules: usize = model.actions.iter().map(|a| a.rules.len()).sum();
    let actions = model.actions.len();
    let alpha = model.header.alpha.as_ref().map(|a| a.node.to_string());
    let validation = match (&model.header.folds, &model.header.validation_ll) {
        (Some(folds), Some(ll)) => format!(", {}-fold held-out ll {}", folds.node, ll.node),
        _ => String::new(),
    };
    let path = output.display().to_string();
    let text = print_checked(&File::Model(model), &path).map_err(Diagnostics::from)?;
    write_file(output, &text)?;
    let plural = |n: usize| if n == 1 { "" } else { "s" };
    eprintln!(
        "learned {rules} rule{} for {actions} action{} (alpha {}{validation}) in {:.2} s -> {path}",
        plural(rules),
        plural(actions),
        alpha.as_deref().unwrap_or("?"),
        start.elapsed().as_secs_f64(),
    );
    Ok(())
}

/// Runs `capel learn-rules`.
pub fn run(args: &Args) -> miette::Result<()> {
    let (params, auto) = args.settings()?;
    distinct_output(&args.output, &[&args.data])?;
    let domain = super::support::data_domain(args.domain.path(), &args.data)?;
    let options = LearnRulesOptions {
        data: &args.data,
        domain: &domain,
        params,
        auto,
        name: model_name(&args.output, "learned"),
    };
    learn_to_file(&options, &args.output)
}

#[cfg(test)]
mod tests {
    use super::explain_budget;

    #[test]
    fn explain_budget_is_a_positive_number_or_all() {
        assert_eq!(explain_budget("3").map(|b| b.0), Ok(3));
        assert_eq!(explain_budget("all").map(|b| b.0), Ok(usize::MAX));
        for bad in ["0", "-1", "many", ""] {
            assert!(explain_budget(bad).is_err(), "{bad}");
        }
    }
}
