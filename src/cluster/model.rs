//! A clustering as a model file: one learned action `c1..cK` per cluster, in canonical
//! order (most experiences first, ties by centroid), each with its centroid, experience
//! count and rule set.

use std::collections::HashMap;

use rayon::prelude::*;

use crate::logic::Semantics;
use crate::rules::Coverage;
use crate::syntax::ast::{Comments, Ident, LearnedAction, Model, ModelHeader};
use crate::syntax::{Loc, Real, Spanned};

use super::algorithm::Clustering;
use super::setup::{Input, Params, Strategy};

/// Cluster indices in canonical order.
pub fn canonical_order(c: &Clustering) -> Vec<usize> {
    let members = c.partition.members();
    let mut order: Vec<usize> = (0..c.partition.k()).collect();
    order.sort_by(|&a, &b| {
        members[b].len().cmp(&members[a].len()).then_with(|| {
            let (x, y) = (c.partition.centroids[a], c.partition.centroids[b]);
            x.iter()
                .zip(y.iter())
                .map(|(p, q)| q.total_cmp(p))
                .find(|o| o.is_ne())
                .unwrap_or(std::cmp::Ordering::Equal)
        })
    });
    order
}

/// Builds the model. `name` names it, `domain` and `template` are the domain and the
/// action template the clusters instantiate, `data` the experience file.
#[expect(clippy::too_many_arguments, reason = "the model header's fields")]
pub fn to_model(
    c: &Clustering,
    input: &Input<'_>,
    params: &Params,
    strategy: Strategy,
    name: &str,
    domain: &Ident,
    template: &str,
    data: Option<&str>,
) -> Model {
    let members = c.partition.members();
    let trained = super::algorithm::final_assignment(c, input, params);
    let examples: Vec<&crate::logic::Example> = input.examples.iter().collect();
    let order = canonical_order(c);
    let action = |(i, &k): (usize, &usize)| {
        let action_name = format!("c{}", i + 1);
        let rs = &c.partition.rule_sets[k];
        // The support counts the experiences the rule set was learned from (positive
        // weight).
        let weights: Vec<f64> = (0..examples.len())
            .map(|e| {
                if trained[e] == k {
                    c.partition.weight(input, k, e)
                } else {
                    0.0
                }
            })
            .collect();
        // Equal before-states, arguments and objects are covered alike: once per group.
        let mut by_group: HashMap<usize, Coverage> = HashMap::new();
        let mut coverage = |i: usize| {
            by_group
                .entry(input.groups[i])
                .or_insert_with(|| rs.coverage(examples[i]))
                .clone()
        };
        let support = rs.support_covered(&examples, &weights, &mut coverage);
        let smoothed;
        let rs = if params.prior > 0.0 {
            let mut s = rs.clone();
            s.refit_with_prior_covered(
                &examples,
                &weights,
                coverage,
                params.learn.p_min,
                params.prior,
            );
            smoothed = s;
            &smoothed
        } else {
            rs
        };
        let name = input.symbols.action_name(rs.action);
        let mut la: LearnedAction = rs.to_ast_supported(input.symbols, name, None, Some(&support));
        la.name = Spanned::unspanned(action_name.clone());
        for r in &mut la.rules {
            r.action.predicate = Spanned::unspanned(action_name.clone());
        }
        la.template = Some(Spanned::unspanned(template.to_string()));
        let d = c.partition.centroids[k];
        la.direction = Some(Spanned::unspanned([Real(d[0]), Real(d[1]), Real(d[2])]));
        la.experiences = Some(Spanned::unspanned(members[k].len() as u64));
        la
    };
    let actions: Vec<LearnedAction> = order.par_iter().enumerate().map(action).collect();
    let real = |x: f64| Some(Spanned::unspanned(Real(x)));
    let int = |x: u64| Some(Spanned::unspanned(x));
    let word = |s: &str| Some(Spanned::unspanned(s.to_string()));
    Model {
        name: Spanned::unspanned(name.to_string()),
        header: ModelHeader {
            domain: domain.clone(),
            coverage: (params.learn.semantics != Semantics::Pasula)
                .then(|| Spanned::unspanned(params.learn.semantics.name().to_string())),
            data: data.map(|d| Spanned::unspanned(d.to_string())),
            strategy: word(strategy.name()),
            k: int(params.k as u64),
            seed: int(params.seed),
            iterations: int(c.iterations as u64),
            alpha: real(params.learn.alpha),
            beta: real(params.beta),
            p_min: real(params.learn.p_min),
            eff: word(params.eff.name()),
            loss: real(c.loss.total()),
            loss_action: real(c.loss.action),
            loss_likelihood: real(c.loss.likelihood),
            loss_penalty: real(c.loss.penalty),
            loss_eff: real(c.loss.eff),
            final_models: word(params.final_models.name()),
            prior: (params.prior > 0.0).then(|| Spanned::unspanned(Real(params.prior))),
            final_loss: real(c.final_loss.total()),
            final_loss_likelihood: real(c.final_loss.likelihood),
            final_alpha: (c.final_alpha != params.learn.alpha)
                .then(|| Spanned::unspanned(Real(c.final_alpha))),
            folds: c.final_selection.map(|s| Spanned::unspanned(s.0 as u64)),
            validation_ll: c.final_selection.map(|s| Spanned::unspanned(Real(s.1))),
            default_cost: c
                .final_selection
                .map(|s| Spanned::unspanned(s.2.name().to_string())),
        },
        actions,
        comments: Comments::default(),
        loc: Loc::default(),
    }
}
