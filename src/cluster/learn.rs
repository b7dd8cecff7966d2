//! The whole learning step as one call, the one entry `capel learn`, `capel demo`,
//! `capel eval` and `capel test` share: a domain's action template, interned experiences
//! and a strategy in, a model (and the clustering behind it) out.

use crate::logic::{ActionId, Example, PredId, Symbols};
use crate::syntax::ast::{Domain, Model};

use crate::direction::V3;

use super::algorithm::{Clustering, run};
use super::model::to_model;
use super::setup::{Input, Params, Strategy};

/// Why a model could not be learned.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum LearnError {
    #[error("domain `{domain}` declares {count} action templates; CAPEL learns actions for one")]
    #[diagnostic(
        code(capel::learn::template),
        help(
            "give the domain exactly one `(:action ...)`, the template the learned actions c1..cK instantiate"
        )
    )]
    /// The domain declares `count` action templates, not one.
    Template {
        /// The domain's name.
        domain: String,
        /// Its action templates.
        count: usize,
    },
    #[error("there are no experiences to learn from")]
    #[diagnostic(
        code(capel::learn::empty),
        help("collect some with `capel collect SCENARIO -o DATA.jsonl`")
    )]
    /// No experiences were given.
    Empty,
    #[error("K = {k} actions cannot be learned from {n} experiences")]
    #[diagnostic(
        code(capel::learn::k),
        help("pass a K from 1 to the number of experiences, or collect more")
    )]
    /// More actions (`k`) than experiences (`n`).
    K {
        /// The actions asked for.
        k: usize,
        /// The experiences given.
        n: usize,
    },
}

/// What CAPEL learns from: a checked domain, the symbols the experiences were interned
/// with, and the experiences with their commanded directions (one per example).
#[derive(Clone, Copy)]
pub struct LearnData<'a> {
    /// The domain whose one action template the learned actions instantiate.
    pub domain: &'a Domain,
    /// The symbols the examples were interned with.
    pub symbols: &'a Symbols,
    /// The experiences in relational form.
    pub examples: &'a [Example],
    /// The commanded direction of each example, in the object's frame.
    pub directions: &'a [V3],
}

/// How the learned model is named: `name`, and `data` as its `:data` header.
#[derive(Clone, Copy, Debug)]
pub struct ModelName<'a> {
    /// The model's name (`(define (model NAME) ...)`).
    pub name: &'a str,
    /// The experience file the model was learned from, for its `:data` header.
    pub data: Option<&'a str>,
}

/// The action template the learned actions c1..cK instantiate: the domain's only one.
pub fn action_template<'d>(
    domain: &'d Domain,
    symbols: &Symbols,
) -> Result<(&'d str, ActionId), LearnError> {
    let template = match domain.actions.as_slice() {
        [one] => one.name.node.as_str(),
        _ => {
            return Err(LearnError::Template {
                domain: domain.name.node.clone(),
                count: domain.actions.len(),
            });
        }
    };
    let action = symbols.action(template).ok_or(LearnError::Template {
        domain: domain.name.node.clone(),
        count: 0,
    })?;
    Ok((template, action))
}

/// The clustering input of `data`: its experiences for the domain's action template,
/// with effect classes by the domain's types.
pub fn input<'a>(data: &LearnData<'a>) -> Result<Input<'a>, LearnError> {
    let (_, action) = action_template(data.domain, data.symbols)?;
    if data.examples.is_empty() {
        return Err(LearnError::Empty);
    }
    let types: Vec<PredId> = data
        .domain
        .types
        .iter()
        .filter_map(|t| data.symbols.predicate(&t.node))
        .collect();
    Ok(Input::new(
        data.examples,
        data.directions,
        data.symbols,
        action,
        &types,
    ))
}

/// Clusters `data` with `strategy` and returns the model, named by `name`, and the
/// clustering behind it.
pub fn learn_model(
    data: &LearnData<'_>,
    strategy: Strategy,
    params: &Params,
    name: ModelName<'_>,
) -> Result<(Model, Clustering), LearnError> {
    let (template, _) = action_template(data.domain, data.symbols)?;
    let input = input(data)?;
    let n = data.examples.len();
    if params.k == 0 || params.k > n {
        return Err(LearnError::K { k: params.k, n });
    }
    let c = run(&input, params, strategy);
    let model = to_model(
        &c,
        &input,
        params,
        strategy,
        name.name,
        &data.domain.name,
        template,
        name.data,
    );
    Ok((model, c))
}
