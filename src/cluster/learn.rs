//! The whole learning step as one call: a domain's action template, interned experiences
//! and a strategy in, a model (and the clustering behind it) out.

use crate::logic::{Example, PredId, Symbols};
use crate::syntax::ast::{Domain, Model};

use super::{Clustering, Input, Params, Strategy, V3, run, to_model};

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
    Template { domain: String, count: usize },
    #[error("there are no experiences to learn from")]
    #[diagnostic(
        code(capel::learn::empty),
        help("collect some with `capel collect SCENARIO -o DATA.jsonl`")
    )]
    Empty,
}

/// Clusters `examples` (with their commanded `directions`) for the domain's only action
/// template and returns the model, named `name`, with `data` as its `:data`.
#[expect(clippy::too_many_arguments, reason = "the model header's fields")]
pub fn learn_model(
    domain: &Domain,
    symbols: &Symbols,
    examples: &[Example],
    directions: &[V3],
    strategy: Strategy,
    params: &Params,
    name: &str,
    data: Option<&str>,
) -> Result<(Model, Clustering), LearnError> {
    let template = match domain.actions.as_slice() {
        [one] => one,
        _ => {
            return Err(LearnError::Template {
                domain: domain.name.node.clone(),
                count: domain.actions.len(),
            });
        }
    };
    let action = symbols
        .action(&template.name.node)
        .ok_or(LearnError::Template {
            domain: domain.name.node.clone(),
            count: 0,
        })?;
    if examples.is_empty() {
        return Err(LearnError::Empty);
    }
    let types: Vec<PredId> = domain
        .types
        .iter()
        .filter_map(|t| symbols.predicate(&t.node))
        .collect();
    let input = Input::new(examples, directions, symbols, action, &types);
    let c = run(&input, params, strategy);
    let model = to_model(
        &c,
        &input,
        params,
        strategy,
        name,
        &domain.name,
        &template.name.node,
        data,
    );
    Ok((model, c))
}
