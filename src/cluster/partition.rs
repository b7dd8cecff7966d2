//! A clustering of experiences: assignment, centroids, one rule set per cluster, and the
//! loss of Eq. 2 with its terms. The update step lives here.

use rayon::prelude::*;

use crate::logic::Example;
use crate::rules::RuleSet;
use crate::rules::learn::{LearnParams, learn_rule_set};

use super::effect::EffCounts;
use super::{Input, Params, V3, dot, normalise, sim_action};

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
    /// `-sum_e w̄_e log p(T_c |= e)` (Eq. 5, first term).
    pub likelihood: f64,
    /// `alpha * PEN(T_c)`.
    pub penalty: f64,
    /// `beta * EFF(E_c)`.
    pub eff: f64,
}

impl Loss {
    pub fn effect(&self) -> f64 {
        self.likelihood + self.penalty + self.eff
    }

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

#[derive(Clone, Debug)]
pub struct Partition {
    /// `assign[e]`: the cluster of experience e.
    pub assign: Vec<usize>,
    pub centroids: Vec<V3>,
    pub rule_sets: Vec<RuleSet>,
    pub weighting: Weighting,
    /// What each of `rule_sets` was learned from, so that an update step relearns only
    /// the clusters whose members, weights or settings changed (the learner is a
    /// deterministic function of them); `None` for a set from elsewhere.
    pub learned_from: Vec<Option<LearnedFrom>>,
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
        let sets: Vec<RuleSet> = (0..k)
            .into_par_iter()
            .map(|c| {
                if current(c) {
                    return self.rule_sets[c].clone();
                }
                let from = &inputs[c];
                let exs: Vec<&Example> = from.members.iter().map(|&e| &input.examples[e]).collect();
                let ws: Vec<f64> = from.weights.iter().map(|&w| f64::from_bits(w)).collect();
                learn_rule_set(&exs, &ws, input.action, input.symbols, &from.params).rule_set
            })
            .collect();
        self.rule_sets = sets;
        self.learned_from = inputs.into_iter().map(Some).collect();
    }

    /// The loss of Eq. 2 per cluster.
    pub fn cluster_losses(&self, input: &Input<'_>, params: &Params) -> Vec<Loss> {
        let members = self.members();
        (0..self.k())
            .map(|c| {
                let mut l = Loss::default();
                let mut eff = EffCounts::default();
                for &e in &members[c] {
                    let ex = &input.examples[e];
                    if !ex.is_void() {
                        l.action -= dot(self.centroids[c], input.directions[e]).max(0.0);
                    }
                    let w = self.weight(input, c, e);
                    if w > 0.0 {
                        l.likelihood -=
                            w * self.rule_sets[c].log_likelihood(ex, params.learn.p_min);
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

    pub fn loss(&self, input: &Input<'_>, params: &Params) -> Loss {
        let mut total = Loss::default();
        for l in self.cluster_losses(input, params) {
            total.add(&l);
        }
        total
    }
}
