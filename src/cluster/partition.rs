//! A clustering of experiences: assignment, centroids, one rule set per cluster, and the
//! loss of Eq. 2 with its terms. The update step lives here.

use std::sync::Arc;

use rayon::prelude::*;

use crate::logic::Example;
use crate::rules::RuleSet;
use crate::rules::learn::edits::GroupCoverages;
use crate::rules::learn::{LearnParams, learn_rule_set_ids};

use super::effect::EffCounts;
use crate::direction::{V3, dot, normalise, sim_action};

use super::setup::{Input, Params};

/// How the experiences of a cluster are weighted in its forward model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Weighting {
    /// `w_e = sim_action(centroid, a_e)` (paper Sec. V-D).
    Action,
    /// `w_e = 1`: the effect-only objective, blind to actions.
    Uniform,
}

/// The loss of Eq. 2 and its terms (all "lower is better").
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Loss {
    /// `L_action = -sum_e w_e sim_action(a_c, a_e)`, `w_e = 1{Δe != ∅}` (Eq. 4).
    pub action: f64,
    /// `-sum_e [w̄_e log p(T_c |= e) + 1{Δe != ∅} (1 - w̄_e) log p(T_0 |= e)]`: Eq. 5's
    /// first term, with the share of each non-void experience that its cluster's weight
    /// leaves unexplained priced by the action-blind model `T_0`
    /// ([`Partition::reference`]); equal to Eq. 5's term when every weight is 1.
    pub likelihood: f64,
    /// `alpha * PEN(T_c)`.
    pub penalty: f64,
    /// `beta * EFF(E_c)`.
    pub eff: f64,
}

impl Loss {
    /// The effect part of the loss: likelihood, penalty and EFF.
    pub fn effect(&self) -> f64 {
        self.likelihood + self.penalty + self.eff
    }

    /// The whole loss of Eq. 2: `L_action + L_effect`.
    pub fn total(&self) -> f64 {
        self.action + self.effect()
    }

    fn add(&mut self, o: &Loss) {
        self.action += o.action;
        self.likelihood += o.likelihood;
        self.penalty += o.penalty;
        self.eff += o.eff;
    }
}

/// A clustering of the experiences into K actions: assignments, centroids and rule sets.
#[derive(Clone, Debug)]
pub struct Partition {
    /// `assign[e]`: the cluster of experience e.
    pub assign: Vec<usize>,
    /// The direction of each cluster's action (unit vectors).
    pub centroids: Vec<V3>,
    /// The NID rule set of each cluster.
    pub rule_sets: Vec<RuleSet>,
    /// How experiences weigh in the rule sets' likelihood (Eq. 5's `w̄_e`).
    pub weighting: Weighting,
    /// What each of `rule_sets` was learned from, so that an update step relearns only
    /// the clusters whose members, weights or settings changed (the learner is a
    /// deterministic function of them); `None` for a set from elsewhere.
    pub learned_from: Vec<Option<LearnedFrom>>,
    /// Each cluster's rule set learned before its current one, with what it was learned
    /// from. The joint phase learns a cluster at its members' mean and again at its
    /// fitted centroid, so a cluster whose members stay asks for the one before the
    /// current one first in the next update.
    pub earlier: Vec<Option<(LearnedFrom, RuleSet)>>,
    /// `1{Δe != ∅} (-log p(T_0 |= e))` per experience: a non-void experience's cost under
    /// the action-blind model `T_0`, the rule set learned from every experience with
    /// weight 1 (CAPEL with K = 1: what is known of `push(o)` without its direction); 0
    /// for a void one. A non-void experience with weight `w̄_e` in its cluster is
    /// explained by the cluster's rule set for that share and by `T_0` for the rest, so
    /// in a cluster that points away from it (`w̄_e = 0`) it still costs what `T_0` says.
    /// Without this, such a member costs nothing but its `sim_action` (at most 1), and
    /// the assignment step parks there every effect a rule set predicts poorly: a latch
    /// opened by 4 of 111 pushes ends up in the cluster that closes the latch, at weight
    /// 0, and no centroid is drawn to it. A void experience may be an illegal variation
    /// of its action (the reason Eq. 4 gives it `w_e = 0`), so its action's model may
    /// disown it at no cost, as Eq. 5 has it; that is how the failures at a latch's
    /// cone leave the latch's action.
    pub reference: Arc<[f64]>,
}

/// The input of one cluster's rule learning: its members, their weights (as bits) and
/// the learner's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct LearnedFrom {
    members: Vec<usize>,
    weights: Vec<u64>,
    params: LearnParams,
}

impl Partition {
    /// The number of clusters K.
    pub fn k(&self) -> usize {
        self.centroids.len()
    }

    /// Members of every cluster, in experience order.
    pub fn members(&self) -> Vec<Vec<usize>> {
        let mut m = vec![Vec::new(); self.k()];
        for (e, &c) in self.assign.iter().enumerate() {
            m[c].push(e);
        }
        m
    }

    /// [`Partition::reference`] for every experience: the action-blind rule set is
    /// learned with `learn` from all of them with weight 1.
    pub fn reference_costs(input: &Input<'_>, learn: &LearnParams) -> Arc<[f64]> {
        let exs: Vec<&Example> = input.examples.iter().collect();
        let ws = vec![1.0; exs.len()];
        let t0 =
            learn_rule_set_ids(&exs, &input.rows, &ws, input.action, input.symbols, learn).rule_set;
        let t0 = Covered::new(&t0);
        (0..input.examples.len())
            .map(|e| {
                if input.examples[e].is_void() {
                    0.0
                } else {
                    -t0.log_likelihood(input, e, learn.p_min)
                }
            })
            .collect()
    }

    /// The forward-model weight of experience `e` in cluster `c`.
    pub fn weight(&self, input: &Input<'_>, c: usize, e: usize) -> f64 {
        match self.weighting {
            Weighting::Action => sim_action(self.centroids[c], input.directions[e]),
            Weighting::Uniform => 1.0,
        }
    }

    /// Centroids: the renormalised mean of each cluster's non-void actions (a cluster
    /// without one keeps its centroid).
    pub fn update_centroids(&mut self, input: &Input<'_>) {
        let mut sums = vec![[0.0; 3]; self.k()];
        let mut any = vec![false; self.k()];
        for (e, &c) in self.assign.iter().enumerate() {
            if !input.examples[e].is_void() {
                for (s, d) in sums[c].iter_mut().zip(input.directions[e]) {
                    *s += d;
                }
                any[c] = true;
            }
        }
        for c in 0..self.k() {
            if any[c]
                && let Some(n) = normalise(sums[c])
            {
                self.centroids[c] = n;
            }
        }
    }

    /// Learns every cluster's rule set on its members with this partition's weights;
    /// a cluster whose learning input is the one its current set was learned from keeps
    /// that set.
    pub fn update_rule_sets(&mut self, input: &Input<'_>, params: &Params) {
        let members = self.members();
        let k = self.k();
        let inputs: Vec<LearnedFrom> = members
            .into_iter()
            .enumerate()
            .map(|(c, members)| LearnedFrom {
                weights: members
                    .iter()
                    .map(|&e| self.weight(input, c, e).to_bits())
                    .collect(),
                members,
                params: params.learn,
            })
            .collect();
        let current = |c: usize| {
            self.rule_sets.len() == k
                && self.learned_from.get(c).and_then(Option::as_ref) == Some(&inputs[c])
        };
        let earlier = |c: usize| {
            self.earlier
                .get(c)
                .and_then(Option::as_ref)
                .filter(|(from, _)| *from == inputs[c])
        };
        let sets: Vec<RuleSet> = (0..k)
            .into_par_iter()
            .map(|c| {
                if current(c) {
                    return self.rule_sets[c].clone();
                }
                if let Some((_, rule_set)) = earlier(c) {
                    return rule_set.clone();
                }
                let from = &inputs[c];
                let exs: Vec<&Example> = from.members.iter().map(|&e| &input.examples[e]).collect();
                let ids: Vec<usize> = from.members.iter().map(|&e| input.rows[e]).collect();
                let ws: Vec<f64> = from.weights.iter().map(|&w| f64::from_bits(w)).collect();
                learn_rule_set_ids(&exs, &ids, &ws, input.action, input.symbols, &from.params)
                    .rule_set
            })
            .collect();
        // A replaced rule set becomes the earlier one; an unchanged cluster keeps both.
        let replaced = std::mem::replace(&mut self.rule_sets, sets);
        let learned_from = std::mem::take(&mut self.learned_from);
        let mut earlier = std::mem::take(&mut self.earlier);
        earlier.resize(k, None);
        if replaced.len() == k {
            for (c, (rule_set, from)) in replaced.into_iter().zip(learned_from).enumerate() {
                if let Some(from) = from
                    && from != inputs[c]
                {
                    earlier[c] = Some((from, rule_set));
                }
            }
        }
        self.earlier = earlier;
        self.learned_from = inputs.into_iter().map(Some).collect();
    }

    /// The update step for the centroids when the weights are `w̄_e = sim_action`: each
    /// centroid moves, its members and rule set fixed, to lower the cluster's loss of
    /// Eq. 2, which depends on it through `L_action` and, by the weights, through the
    /// likelihood term. Both are sums of `sim_action(a_c, a_e) = max(0, a_c . a_e)` times
    /// a per-member factor: the cluster's loss is `const + sum_e g_e max(0, a_c . a_e)`
    /// with `g_e = -(1{Δe ≠ ∅} + log p(T_c |= e) + r_e)`, `r_e` the member's
    /// [`Partition::reference`] (`-log p(T_0 |= e)`, 0 when void). On the members in
    /// front of `a_c` that is linear in `a_c`, minimised on the sphere by `-sum g_e a_e`,
    /// normalised; that step is repeated while it lowers the loss. Starting from the mean
    /// of the non-void members (the minimiser of `L_action` alone), the centroid moves
    /// towards the effects its rule set explains better than `T_0` and away from those
    /// it explains worse and from the failures it predicts poorly. With uniform weights
    /// the likelihood does not depend on the centroid and the mean is the minimiser: this
    /// step is not taken.
    pub fn fit_centroids(&mut self, input: &Input<'_>, params: &Params) {
        if self.weighting != Weighting::Action || self.rule_sets.len() != self.k() {
            return;
        }
        let members = self.members();
        let fitted: Vec<V3> = (0..self.k())
            .into_par_iter()
            .map(|c| {
                let rs = Covered::new(&self.rule_sets[c]);
                let factors: Vec<(V3, f64)> = members[c]
                    .iter()
                    .map(|&e| {
                        let ex = &input.examples[e];
                        let gain =
                            rs.log_likelihood(input, e, params.learn.p_min) + self.reference[e];
                        let action = if ex.is_void() { 0.0 } else { 1.0 };
                        (input.directions[e], -(action + gain))
                    })
                    .collect();
                let cost =
                    |a: V3| -> f64 { factors.iter().map(|&(d, g)| g * sim_action(a, d)).sum() };
                let mut centroid = self.centroids[c];
                let mut value = cost(centroid);
                // Each accepted step strictly lowers the cost; the cap only bounds the
                // work should it creep down by rounding.
                for _ in 0..100 {
                    let mut sum = [0.0; 3];
                    for &(d, g) in &factors {
                        if dot(centroid, d) > 0.0 {
                            for (s, x) in sum.iter_mut().zip(d) {
                                *s -= g * x;
                            }
                        }
                    }
                    let Some(next) = normalise(sum) else { break };
                    let next_value = cost(next);
                    if next_value >= value - 1e-12 * value.abs().max(1.0) {
                        break;
                    }
                    centroid = next;
                    value = next_value;
                }
                centroid
            })
            .collect();
        self.centroids = fitted;
    }

    /// The loss of Eq. 2 per cluster.
    pub fn cluster_losses(&self, input: &Input<'_>, params: &Params) -> Vec<Loss> {
        let members = self.members();
        (0..self.k())
            .into_par_iter()
            .map(|c| {
                let mut l = Loss::default();
                let mut eff = EffCounts::default();
                let rs = Covered::new(&self.rule_sets[c]);
                for &e in &members[c] {
                    let ex = &input.examples[e];
                    if !ex.is_void() {
                        l.action -= dot(self.centroids[c], input.directions[e]).max(0.0);
                    }
                    let w = self.weight(input, c, e);
                    if w > 0.0 {
                        l.likelihood -= w * rs.log_likelihood(input, e, params.learn.p_min);
                    }
                    if w < 1.0 {
                        l.likelihood += (1.0 - w) * self.reference[e];
                    }
                    if let Some(class) = &input.classes[e] {
                        eff.add(class);
                    }
                }
                l.penalty = params.learn.alpha * self.rule_sets[c].literal_count() as f64;
                l.eff = params.beta * eff.value(params.eff);
                l
            })
            .collect()
    }

    /// The loss of Eq. 2, summed over the clusters.
    pub fn loss(&self, input: &Input<'_>, params: &Params) -> Loss {
        let mut total = Loss::default();
        for l in self.cluster_losses(input, params) {
            total.add(&l);
        }
        total
    }
}

/// A rule set's log-likelihood of the experiences, its coverage of each coverage group
/// (equal before-states, arguments and objects: covered alike) computed once.
struct Covered<'r> {
    rule_set: &'r RuleSet,
    by_group: GroupCoverages,
}

impl<'r> Covered<'r> {
    fn new(rule_set: &'r RuleSet) -> Self {
        Covered {
            rule_set,
            by_group: GroupCoverages::default(),
        }
    }

    /// [`RuleSet::log_likelihood`] of experience `e`.
    fn log_likelihood(&self, input: &Input<'_>, e: usize, p_min: f64) -> f64 {
        let rs = self.rule_set;
        let coverage = self.by_group.coverage(rs, e, input.pool());
        rs.likelihood_covered(&input.examples[e], &coverage, p_min)
            .ln()
    }
}

#[cfg(test)]
mod tests {
    #![allow(
        clippy::unwrap_used,
        reason = "test code: a failure should stop the run"
    )]

    use super::*;
    use crate::logic::Symbols;

    /// The push world's `push` experiences, each with a direction of its own.
    fn push_world() -> (Symbols, Vec<Example>, Vec<V3>) {
        let (symbols, all) = crate::rules::learn::tests::push_world();
        let push = symbols.action("push").unwrap();
        let examples: Vec<Example> = all.into_iter().filter(|ex| ex.action == push).collect();
        let directions = (0..examples.len())
            .map(|i| {
                let t = i as f64;
                normalise([t.cos(), t.sin(), 0.3]).unwrap()
            })
            .collect();
        (symbols, examples, directions)
    }

    /// An update step that finds a cluster's input among its earlier ones answers with
    /// the rule set that input learned, and keeps the one it replaced: the joint phase's
    /// alternation of centroids (A, B, A, B) gets each from memory after the first two.
    #[test]
    fn an_earlier_rule_set_is_the_one_its_input_learned() {
        let (symbols, examples, directions) = push_world();
        let push = examples[0].action;
        let input = Input::new(&examples, &directions, &symbols, push, &[]);
        let params = Params {
            k: 2,
            ..Params::default()
        };
        let a = vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let b = vec![[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]];
        let mut part = Partition {
            assign: (0..examples.len()).map(|e| e % 2).collect(),
            centroids: a.clone(),
            rule_sets: Vec::new(),
            weighting: Weighting::Action,
            learned_from: Vec::new(),
            earlier: Vec::new(),
            reference: Partition::reference_costs(&input, &params.learn),
        };
        let mut learn_at = |centroids: &[V3]| {
            part.centroids = centroids.to_vec();
            part.update_rule_sets(&input, &params);
            (part.rule_sets.clone(), part.earlier.clone())
        };
        let (at_a, _) = learn_at(&a);
        let (at_b, earlier) = learn_at(&b);
        assert_ne!(at_a, at_b, "the two inputs must learn different rule sets");
        assert!(earlier.iter().all(Option::is_some));
        let (again_a, earlier) = learn_at(&a);
        assert_eq!(again_a, at_a);
        let kept: Vec<&RuleSet> = earlier.iter().map(|e| &e.as_ref().unwrap().1).collect();
        assert_eq!(kept, at_b.iter().collect::<Vec<_>>());
        let (again_b, _) = learn_at(&b);
        assert_eq!(again_b, at_b);
    }
}
