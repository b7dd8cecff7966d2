//! The rule learner, sampler and scorer on files: a domain, a model and experience files
//! in; a model, resampled experiences or a score out. `capel learn-rules`, `sample` and
//! `score` call these and only parse arguments and write or print the result.

use std::collections::HashMap;
use std::path::Path;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::experience::{Experience, read_examples};
use crate::load::load_model;
use crate::logic::{ActionId, Binding, Example, Semantics, Symbols};
use crate::syntax::ast::{Comments, Domain, Model, ModelHeader};
use crate::syntax::{Diagnostics, Loc, Problem, Real, Span, Spanned};

use super::evaluate::{DefaultPricing, EvalOptions, ModelScore, score_model};
use super::learn::{AlphaSearch, LearnParams, learn_rule_set, learn_rule_sets_auto};
use super::rule_set::RuleSet;

/// A diagnostic about a whole file.
fn problem(code: &'static str, message: String, help: &str) -> Diagnostics {
    Problem::error(code, message, Span::default())
        .help(help)
        .into()
}

/// What `learn-rules` learns from and with.
#[derive(Clone, Debug)]
pub struct LearnRulesOptions<'a> {
    /// The experiences (JSON Lines).
    pub data: &'a Path,
    /// The domain they are of.
    pub domain: &'a Domain,
    /// `params.alpha` is used when `auto` is `None`.
    pub params: LearnParams,
    /// Choose alpha by cross-validation over this grid.
    pub auto: Option<AlphaSearch>,
    /// The model's name.
    pub name: String,
}

/// Learns one rule set per action of the experiences (no clustering; ExplainExamples
/// with [`LearnParams::retrim_unused_refs`], whatever `args.params` says) and returns the
/// model, its header saying how (`:strategy rules`, alpha, folds, validation likelihood).
pub fn learn_rules_model(args: &LearnRulesOptions<'_>) -> Result<Model, Diagnostics> {
    let domain = args.domain;
    let mut symbols = Symbols::from_domain(domain).map_err(|e| {
        problem(
            "capel::learn::domain",
            e.to_string(),
            "check the domain with `capel check`",
        )
    })?;
    let data = read_examples(args.data, &mut symbols)?;
    if data.examples.is_empty() {
        return Err(problem(
            "capel::learn::empty",
            format!("`{}` holds no experiences", args.data.display()),
            "collect some with `capel collect SCENARIO -o DATA.jsonl`",
        ));
    }
    let refs: Vec<&Example> = data.examples.iter().collect();
    let weights = vec![1.0; refs.len()];
    // One rule set per action, the learner's own use: both trims of ExplainExamples.
    let params = LearnParams {
        retrim_unused_refs: true,
        ..args.params
    };
    let action_ids: Vec<_> = symbols
        .actions()
        .map(|(a, _)| a)
        .filter(|&a| refs.iter().any(|e| e.action == a))
        .collect();
    let mut alpha = params.alpha;
    let mut cost = params.default_cost;
    let mut validation = None;
    let mut folds = None;
    let reports = match &args.auto {
        Some(search) => {
            let shared =
                learn_rule_sets_auto(&refs, &weights, &action_ids, &symbols, &params, search);
            alpha = shared.alpha;
            cost = shared.default_cost;
            validation = shared.validation_ll;
            folds = (shared.folds > 0).then_some(shared.folds as u64);
            shared.reports
        }
        None => action_ids
            .iter()
            .map(|&a| learn_rule_set(&refs, &weights, a, &symbols, &params))
            .collect(),
    };
    let mut actions = Vec::new();
    let (mut ll, mut penalty) = (0.0, 0.0);
    for (&action, report) in action_ids.iter().zip(&reports) {
        let count = refs.iter().filter(|e| e.action == action).count();
        ll += report.score.log_likelihood;
        penalty += alpha * report.score.literals as f64;
        let rs = &report.rule_set;
        let support = rs.support(&refs, &weights);
        let mut la = rs.to_ast_supported(
            &symbols,
            symbols.action_name(rs.action),
            None,
            Some(&support),
        );
        la.experiences = Some(Spanned::unspanned(count as u64));
        actions.push(la);
    }
    let name = args.name.clone();
    let real = |x: f64| Some(Spanned::unspanned(Real(x)));
    Ok(Model {
        name: Spanned::unspanned(name),
        header: ModelHeader {
            domain: domain.name.clone(),
            coverage: (args.params.semantics != Semantics::Pasula)
                .then(|| Spanned::unspanned(args.params.semantics.name().to_string())),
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

/// What to sample.
#[derive(Clone, Debug)]
pub struct SampleOptions<'a> {
    /// The model to sample from.
    pub model: &'a Path,
    /// The experiences whose before-states and actions are sampled.
    pub from: &'a Path,
    /// The model's domain file (otherwise found by name next to the model).
    pub domain: Option<&'a Path>,
    /// Seeds the sampling.
    pub seed: u64,
}

/// A model file's rule sets, with its domain's symbols; `codes` name the problems of a
/// domain and of a model that do not convert. `before` runs on the domain's symbols
/// before the model's actions are interned (experiences read there may leave out their
/// action when the domain declares one).
fn model_rule_sets<T>(
    path: &Path,
    domain: Option<&Path>,
    [domain_code, model_code]: [&'static str; 2],
    before: impl FnOnce(&mut Symbols) -> Result<T, Diagnostics>,
) -> Result<(Model, Symbols, Vec<RuleSet>, T), Diagnostics> {
    let (model, domain) = load_model(path, domain)?;
    let mut symbols = Symbols::from_domain(&domain)
        .map_err(|e| problem(domain_code, e.to_string(), "fix the domain"))?;
    let first = before(&mut symbols)?;
    let mut sets = Vec::with_capacity(model.actions.len());
    for la in &model.actions {
        let mut rs = RuleSet::from_ast(la, &mut symbols).map_err(|e| {
            problem(
                model_code,
                format!("{}: action `{}`: {e}", path.display(), la.name.node),
                "run `capel check` on the model",
            )
        })?;
        rs.semantics = model.header.semantics();
        sets.push(rs);
    }
    Ok((model, symbols, sets, first))
}

/// The resampled experiences, in input order.
pub fn sample_experiences(args: &SampleOptions<'_>) -> Result<Vec<Experience>, Diagnostics> {
    let (_, symbols, sets, data) = model_rule_sets(
        args.model,
        args.domain,
        ["capel::sample::domain", "capel::sample::model"],
        |symbols| read_examples(args.from, symbols),
    )?;
    let sets: HashMap<ActionId, RuleSet> = sets.into_iter().map(|rs| (rs.action, rs)).collect();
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

/// Every action's direction, when every action has a template and a direction (a model
/// `capel learn` wrote).
fn learned_directions(model: &Model) -> Option<Vec<[f64; 3]>> {
    model
        .actions
        .iter()
        .map(|a| {
            a.template.as_ref()?;
            a.direction.as_ref().map(|d| d.node.map(|r| r.get()))
        })
        .collect::<Option<Vec<_>>>()
        .filter(|d| !d.is_empty())
}

/// What to score and how.
#[derive(Clone, Debug)]
pub struct ScoreOptions<'a> {
    /// The model to score.
    pub model: &'a Path,
    /// The experiences to score it on.
    pub data: &'a Path,
    /// The model's domain file (otherwise found by name next to the model).
    pub domain: Option<&'a Path>,
    /// Penalty per literal (default: the model's `:alpha`, else 0.5).
    pub alpha: Option<f64>,
    /// Noise probability scale (default: the model's `:p-min`, else 1e-10).
    pub p_min: Option<f64>,
    /// How deictic references bind.
    pub binding: Binding,
    /// How the default rule's experiences are priced.
    pub default: DefaultPricing,
}

/// Scores the model on the experiences.
pub fn score_files(args: &ScoreOptions<'_>) -> Result<ModelScore, Diagnostics> {
    let (model, symbols, sets, mut data) = model_rule_sets(
        args.model,
        args.domain,
        ["capel::score::domain", "capel::score::model"],
        |symbols| read_examples(args.data, symbols),
    )?;
    let matches = |data: &crate::experience::Dataset| {
        data.examples
            .iter()
            .any(|e| sets.iter().any(|s| s.action == e.action))
    };
    // A CAPEL model's actions (`c1`.. with a template and a direction) predict the
    // template's experiences: each is scored by the action whose direction is nearest its
    // commanded one, as the printed models were learned (`--final nearest`).
    if !matches(&data)
        && let Some(directions) = learned_directions(&model)
    {
        for (ex, e) in data.examples.iter_mut().zip(&data.experiences) {
            let nearest = crate::direction::nearest(&directions, e.direction);
            if model.actions[nearest]
                .template
                .as_ref()
                .map(|t| t.node.as_str())
                == Some(symbols.action_name(ex.action))
            {
                ex.action = sets[nearest].action;
            }
        }
    }
    let refs: Vec<&Example> = data.examples.iter().collect();
    if !refs.is_empty() && !matches(&data) {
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
