//! `capel learn-rules DATA.jsonl --domain DOMAIN`: one rule set per relational action
//! symbol, learned from all experiences (no clustering), written in canonical syntax.
//! With `--alpha auto` (the default) one alpha for all actions is chosen by k-fold
//! cross-validation (the actions' held-out log-likelihoods summed per grid value) and
//! recorded in the header with `:folds` and `:validation-ll`, together with the pricing
//! of the default rule's examples (`:default-cost`, chosen the same way unless given).

use std::path::Path;

use crate::experience::read_examples;
use crate::io::write_atomic;
use crate::load::load_domain;
use crate::logic::{Example, Symbols};
use crate::rules::learn::{AlphaSearch, LearnParams, learn_rule_set, learn_rule_sets_auto};
use crate::syntax::ast::{Comments, File, Model, ModelHeader};
use crate::syntax::{Diagnostics, Loc, Real, Spanned, print_checked};

/// The options of `learn-rules`.
#[derive(Clone, Debug)]
pub struct LearnRulesArgs<'a> {
    pub data: &'a Path,
    pub domain: &'a Path,
    /// `params.alpha` is used when `auto` is `None`.
    pub params: LearnParams,
    /// Choose alpha by cross-validation over this grid.
    pub auto: Option<AlphaSearch>,
    pub out: &'a Path,
}

/// Learns and returns the model (not yet written).
pub fn learn_model(args: &LearnRulesArgs<'_>) -> Result<Model, Diagnostics> {
    let domain = load_domain(args.domain)?;
    let mut symbols = Symbols::from_domain(&domain).map_err(|e| {
        Diagnostics::new(vec![crate::syntax::Problem::error(
            "capel::learn::domain",
            e.to_string(),
            crate::syntax::Span::default(),
        )])
    })?;
    let data = read_examples(args.data, &mut symbols)?;
    let refs: Vec<&Example> = data.examples.iter().collect();
    let weights = vec![1.0; refs.len()];
    let action_ids: Vec<_> = symbols
        .actions()
        .map(|(a, _)| a)
        .filter(|&a| refs.iter().any(|e| e.action == a))
        .collect();
    let mut alpha = args.params.alpha;
    let mut cost = args.params.default_cost;
    let mut validation = None;
    let mut folds = None;
    let reports = match &args.auto {
        Some(search) => {
            let shared =
                learn_rule_sets_auto(&refs, &weights, &action_ids, &symbols, &args.params, search);
            alpha = shared.alpha;
            cost = shared.default_cost;
            validation = shared.validation_ll;
            folds = (shared.folds > 0).then_some(shared.folds as u64);
            shared.reports
        }
        None => action_ids
            .iter()
            .map(|&a| learn_rule_set(&refs, &weights, a, &symbols, &args.params))
            .collect(),
    };
    let mut actions = Vec::new();
    let (mut ll, mut penalty) = (0.0, 0.0);
    for (&action, report) in action_ids.iter().zip(&reports) {
        let count = refs.iter().filter(|e| e.action == action).count();
        ll += report.score.log_likelihood;
        penalty += alpha * report.score.literals as f64;
        let mut la = report.rule_set.to_ast(&symbols);
        la.experiences = Some(Spanned::unspanned(count as u64));
        actions.push(la);
    }
    let name = args
        .out
        .file_stem()
        .and_then(|s| s.to_str())
        .filter(|s| valid_name(s))
        .unwrap_or("learned")
        .to_string();
    let real = |x: f64| Some(Spanned::unspanned(Real(x)));
    Ok(Model {
        name: Spanned::unspanned(name),
        header: ModelHeader {
            domain: domain.name.clone(),
            data: Some(Spanned::unspanned(args.data.display().to_string())),
            strategy: Some(Spanned::unspanned("rules".to_string())),
            seed: Some(Spanned::unspanned(args.params.seed)),
            alpha: real(alpha),
            p_min: real(args.params.p_min),
            loss: real(-ll + penalty),
            loss_likelihood: real(-ll),
            loss_penalty: real(penalty),
            folds: folds.map(Spanned::unspanned),
            validation_ll: validation.and_then(real),
            default_cost: Some(Spanned::unspanned(cost.name().to_string())),
            ..ModelHeader::default()
        },
        actions,
        comments: Comments::default(),
        loc: Loc::default(),
    })
}

/// Whether `s` can name a model (the output file's stem names it).
pub(super) fn valid_name(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-'))
}

/// Runs `capel learn-rules`.
pub fn run(args: &LearnRulesArgs<'_>) -> miette::Result<()> {
    let model = learn_model(args)?;
    let path = args.out.display().to_string();
    let text = print_checked(&File::Model(model), &path).map_err(|p| Diagnostics::new(vec![p]))?;
    write_atomic(args.out, text.as_bytes()).map_err(|e| {
        miette::miette!(
            help = "check that the directory exists and is writable",
            "cannot write `{path}`: {e}"
        )
    })?;
    Ok(())
}
