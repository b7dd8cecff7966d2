//! The effect similarity of Eq. 7, from priced edits of the fixed rule sets.
//!
//! `sim_effect(k, e) = -(ΔL_effect of adding e to cluster k + ΔL_effect of removing e from
//! its cluster l)`. Each ΔL is the best of a few edits of the cluster's rule set, never a
//! relearning, priced by the rule learner's edit engine ([`crate::rules::learn::edits`]:
//! a refit, a new outcome, the default rule, a new rule or a generalised one), plus the
//! share of a non-void `e` the cluster's weight leaves to the action-blind model
//! ([`Partition::reference`]), plus `beta` times the change of EFF, which is exact (see
//! [`super::effect`]). The coverage-changing edits are prepared once per (coverage
//! group, cluster), and the chords of the bound that prunes clusters once per (distinct
//! experience, cluster) ([`Bound`]).

use std::collections::{BTreeMap, HashMap};

use rayon::prelude::*;

use crate::rules::learn::edits::{Bound, CoverageEdit, Indexed, Pool};
use crate::rules::learn::explain_example;

use super::effect::EffCounts;
use super::partition::Partition;
use super::setup::{Input, Params};

/// One cluster's rule set indexed on its members, with their effect counts.
pub(super) struct View<'a> {
    indexed: Indexed<'a>,
    eff: EffCounts,
    /// The lower bound of adding each row ([`View::bound_rows`]).
    bounds: Vec<Bound>,
}

impl<'a> View<'a> {
    pub(super) fn new(
        part: &'a Partition,
        c: usize,
        members: &[usize],
        input: &Input<'_>,
        p_min: f64,
    ) -> Self {
        let weights = members.iter().map(|&e| part.weight(input, c, e)).collect();
        let indexed = Indexed::new(&part.rule_sets[c], input.pool(), members, weights, p_min);
        let mut eff = EffCounts::default();
        for &e in members {
            if let Some(class) = &input.classes[e] {
                eff.add(class);
            }
        }
        View {
            indexed,
            eff,
            bounds: Vec::new(),
        }
    }

    /// Prices the lower bound of adding each row's first experience (with its group's
    /// coverage edits from `cache`), which is the bound of every experience of the row:
    /// equal experiences differ only in their weight, at which the bound is read.
    fn bound_rows(&mut self, k: usize, cache: &EditCache, input: &Input<'_>, alpha: f64) {
        let pool = input.pool();
        self.bounds = input
            .row_reps
            .iter()
            .map(|&e| {
                self.indexed
                    .bound(e, cache.edits(input.groups[e], k), pool, alpha)
            })
            .collect();
    }

    /// ΔL_effect of removing member `e`, whose weight here is `w` and whose
    /// [`Partition::reference`] is `reference`: refit what covered it, the share `1 - w`
    /// the action-blind model explained, and EFF without it.
    pub(super) fn remove_cost(
        &self,
        e: usize,
        w: f64,
        reference: f64,
        input: &Input<'_>,
        params: &Params,
    ) -> f64 {
        let Some(dll) = self.indexed.removal(e, input.pool()) else {
            return 0.0;
        };
        let deff = self
            .eff
            .value_without(input.classes[e].as_ref(), params.eff)
            - self.eff.value(params.eff);
        -dll - (1.0 - w) * reference + params.beta * deff
    }

    /// ΔL_effect of adding experience `e` (not a member) with weight `w`: the best edit,
    /// and the share `1 - w` the action-blind model explains at `reference`
    /// ([`Partition::reference`]); `None` when it is provably at least `limit` (see
    /// [`Indexed::cheapest_below`]).
    #[allow(
        clippy::too_many_arguments,
        reason = "one price, of one experience in one cluster"
    )]
    fn add_cost_below(
        &self,
        e: usize,
        w: f64,
        reference: f64,
        cache: &EditCache,
        k: usize,
        input: &Input<'_>,
        params: &Params,
        limit: f64,
    ) -> Option<f64> {
        let deff = params.beta
            * (self.eff.value_with(input.classes[e].as_ref(), params.eff)
                - self.eff.value(params.eff));
        let fixed = (1.0 - w) * reference + deff;
        let edits = cache.edits(input.groups[e], k);
        let best = self.indexed.cheapest_below_bound(
            e,
            w,
            &self.bounds[input.rows[e]],
            edits,
            input.pool(),
            params.learn.alpha,
            limit - fixed,
        )?;
        // Summed in this order, as every price before the bound was.
        Some(best + (1.0 - w) * reference + deff)
    }
}

/// Coverage-changing edits per (coverage group of the added experience, cluster).
pub(super) struct EditCache {
    edits: HashMap<(usize, usize), Vec<CoverageEdit>>,
}

impl EditCache {
    fn edits(&self, group: usize, k: usize) -> &[CoverageEdit] {
        self.edits
            .get(&(group, k))
            .map(Vec::as_slice)
            .unwrap_or(&[])
    }

    /// Builds the edits for every group that occurs and every cluster.
    pub(super) fn build(
        views: &[View<'_>],
        input: &Input<'_>,
        learn: &crate::rules::learn::LearnParams,
    ) -> Self {
        let mut reps: BTreeMap<usize, usize> = BTreeMap::new();
        for (e, &g) in input.groups.iter().enumerate() {
            reps.entry(g).or_insert(e);
        }
        let jobs: Vec<(usize, usize, usize)> = reps
            .iter()
            .flat_map(|(&g, &e)| (0..views.len()).map(move |k| (g, e, k)))
            .collect();
        let explained: HashMap<usize, crate::rules::Rule> = reps
            .par_iter()
            .map(|(&g, &e)| (g, explain_example(&input.examples[e], input.symbols, learn)))
            .collect::<Vec<_>>()
            .into_iter()
            .collect();
        let pool: Pool<'_> = input.pool();
        let built: Vec<((usize, usize), Vec<CoverageEdit>)> = jobs
            .par_iter()
            .map(|&(g, e, k)| {
                let edits = views[k].indexed.coverage_edits(e, explained.get(&g), pool);
                ((g, k), edits)
            })
            .collect();
        EditCache {
            edits: built.into_iter().collect(),
        }
    }
}

/// A proposed move: experience, target cluster, similarity gain over staying.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Move {
    pub e: usize,
    pub to: usize,
    pub gain: f64,
}

/// The assignment step: every experience goes to the cluster of highest similarity
/// (`with_action`: sim_action + sim_effect; otherwise sim_effect alone) when that beats
/// staying by more than the threshold. Models are fixed while the moves are chosen.
/// Returns the moves, largest gain first (ties by experience).
pub(super) fn assignment_step(
    part: &Partition,
    input: &Input<'_>,
    params: &Params,
    with_action: bool,
) -> Vec<Move> {
    let members = part.members();
    let mut views: Vec<View<'_>> = (0..part.k())
        .into_par_iter()
        .map(|c| View::new(part, c, &members[c], input, params.learn.p_min))
        .collect();
    let cache = EditCache::build(&views, input, &params.learn);
    views
        .par_iter_mut()
        .enumerate()
        .for_each(|(k, view)| view.bound_rows(k, &cache, input, params.learn.alpha));
    let moves = (0..input.examples.len())
        .into_par_iter()
        .map(|e| {
            let l = part.assign[e];
            let reference = part.reference[e];
            let remove =
                views[l].remove_cost(e, part.weight(input, l, e), reference, input, params);
            let sim_a = |c: usize| {
                if with_action {
                    crate::direction::sim_action(part.centroids[c], input.directions[e])
                } else {
                    0.0
                }
            };
            let stay = sim_a(l);
            let mut best = (l, stay);
            for (k, view) in views.iter().enumerate() {
                if k == l {
                    continue;
                }
                let w = part.weight(input, k, e);
                // Only a cluster of similarity above the best so far, and above staying
                // by the threshold, can be the move: it must cost less than `limit`.
                let bar = best.1.max(stay + params.threshold);
                let limit = sim_a(k) - remove - bar;
                let Some(add) =
                    view.add_cost_below(e, w, reference, &cache, k, input, params, limit)
                else {
                    continue;
                };
                let sim = sim_a(k) - (add + remove);
                if sim > best.1 {
                    best = (k, sim);
                }
            }
            (best.0 != l && best.1 - stay > params.threshold).then_some(Move {
                e,
                to: best.0,
                gain: best.1 - stay,
            })
        })
        .collect::<Vec<Option<Move>>>()
        .into_iter()
        .flatten()
        .collect::<Vec<Move>>()
        .tap_sort();
    // The edits and views are many small allocations: freed on the pool's threads,
    // not one by one on the caller's.
    rayon::join(
        || cache.edits.into_par_iter().for_each(drop),
        || views.into_par_iter().for_each(drop),
    );
    moves
}

trait TapSort {
    fn tap_sort(self) -> Self;
}

impl TapSort for Vec<Move> {
    fn tap_sort(mut self) -> Self {
        self.sort_by(|a, b| b.gain.total_cmp(&a.gain).then(a.e.cmp(&b.e)));
        self
    }
}
