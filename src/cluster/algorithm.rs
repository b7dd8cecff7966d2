//! CAPEL's optimisation (Alg. 1) and the baselines: initial centroids, k-means, the
//! coupled assignment and update steps, and the final assignment.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::direction::{V3, dot, nearest, normalise};
use crate::logic::{ActionId, Example};
use crate::rules::learn::{AlphaSearch, learn_weighted_sets_auto};

use super::moves;
use super::partition::{Loss, Partition, Weighting};
use super::setup::{FinalModels, Input, Params, Strategy};

/// The result: a partition with the final rule sets, its losses and how it got there.
#[derive(Clone, Debug)]
pub struct Clustering {
    /// The clustering (`assign`: cluster members) with its centroids and the final rule
    /// sets (see [`FinalModels`]).
    pub partition: Partition,
    /// The loss of Eq. 2 of the clustering, its rule sets learned on the members.
    pub loss: Loss,
    /// The loss of Eq. 2 of the final rule sets on the experiences they were learned from
    /// (equal to `loss` for [`FinalModels::Members`]), with `final_alpha`.
    pub final_loss: Loss,
    /// The alpha of the final rule sets, and when it was chosen by cross-validation the
    /// selection's folds, held-out log-likelihood and default-rule pricing.
    pub final_alpha: f64,
    /// The cross-validated selection of `final_alpha`, when there was one: its folds, the held-out log-likelihood and the default rule's pricing.
    pub final_selection: Option<(usize, f64, crate::rules::DefaultCost)>,
    /// Iterations run, over all phases.
    pub iterations: usize,
    /// The objective after every accepted iteration of the last phase that uses it.
    pub trace: Vec<f64>,
}

/// Runs `strategy` on the input.
pub fn run(input: &Input<'_>, params: &Params, strategy: Strategy) -> Clustering {
    let k = params.k.max(1);
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let mut part = Partition {
        assign: vec![0; input.examples.len()],
        centroids: initial_centroids(input, k, strategy, &mut rng),
        rule_sets: Vec::new(),
        weighting: Weighting::Action,
        learned_from: Vec::new(),
        earlier: Vec::new(),
        reference: Partition::reference_costs(input, &params.learn),
    };
    assign_by_action(&mut part, input);
    let mut iterations = 0;
    let mut trace = Vec::new();
    match strategy {
        Strategy::Random => {}
        Strategy::ActionOnly => iterations += kmeans(&mut part, input, params),
        Strategy::CapelSimul => {
            iterations += coupled(&mut part, input, params, Phase::Joint, &mut trace)
        }
        Strategy::EffectOnly => {
            iterations += coupled(&mut part, input, params, Phase::Effect, &mut trace)
        }
        Strategy::ActEff => {
            iterations += kmeans(&mut part, input, params);
            iterations += coupled(&mut part, input, params, Phase::Effect, &mut trace);
        }
        Strategy::EffAct => {
            iterations += coupled(&mut part, input, params, Phase::Effect, &mut trace);
            iterations += kmeans(&mut part, input, params);
        }
    }
    // Every strategy ends alike: the centroids of its own update step (the mean of the
    // non-void members; capel-simul's already minimise its loss given its rule sets, and
    // the random baseline keeps its random directions), rule sets weighted by
    // sim_action, the loss of Eq. 2.
    part.weighting = Weighting::Action;
    if strategy != Strategy::Random && strategy != Strategy::CapelSimul {
        part.update_centroids(input);
    }
    part.update_rule_sets(input, params);
    let loss = part.loss(input, params);
    let (final_loss, final_alpha, final_selection) = match params.final_models {
        FinalModels::Members => (loss, params.learn.alpha, None),
        FinalModels::Nearest => {
            let mut nearest = part.clone();
            assign_by_action(&mut nearest, input);
            let mut final_params = *params;
            let selection = match params.final_alpha {
                Some(alpha) => {
                    final_params.learn.alpha = alpha;
                    nearest.update_rule_sets(input, &final_params);
                    None
                }
                None => {
                    let exs: Vec<&Example> = input.examples.iter().collect();
                    let weights: Vec<Vec<f64>> = (0..nearest.k())
                        .map(|c| {
                            (0..exs.len())
                                .map(|e| {
                                    if nearest.assign[e] == c {
                                        nearest.weight(input, c, e)
                                    } else {
                                        0.0
                                    }
                                })
                                .collect()
                        })
                        .collect();
                    let sets: Vec<(ActionId, &[f64])> = weights
                        .iter()
                        .map(|w| (input.action, w.as_slice()))
                        .collect();
                    let shared = learn_weighted_sets_auto(
                        &exs,
                        &sets,
                        input.symbols,
                        &params.learn,
                        &AlphaSearch::default(),
                    );
                    final_params.learn.alpha = shared.alpha;
                    final_params.learn.default_cost = shared.default_cost;
                    nearest.rule_sets = shared.reports.into_iter().map(|r| r.rule_set).collect();
                    nearest.learned_from = vec![None; nearest.k()];
                    shared
                        .validation_ll
                        .map(|v| (shared.folds, v, shared.default_cost))
                }
            };
            part.rule_sets = nearest.rule_sets.clone();
            part.learned_from = vec![None; part.k()];
            (
                nearest.loss(input, &final_params),
                final_params.learn.alpha,
                selection,
            )
        }
    };
    Clustering {
        partition: part,
        loss,
        final_loss,
        final_alpha,
        final_selection,
        iterations,
        trace,
    }
}

/// K distinct directions of random experiences (Forgy), or K uniformly random unit
/// vectors for the random baseline (or when there are fewer experiences than K).
fn initial_centroids(
    input: &Input<'_>,
    k: usize,
    strategy: Strategy,
    rng: &mut ChaCha8Rng,
) -> Vec<V3> {
    let n = input.directions.len();
    let mut out: Vec<V3> = Vec::with_capacity(k);
    if strategy != Strategy::Random {
        let mut order: Vec<usize> = (0..n).collect();
        for i in 0..n {
            let j = rng.random_range(i..n);
            order.swap(i, j);
        }
        for &e in &order {
            if out.len() == k {
                break;
            }
            let d = input.directions[e];
            if let Some(d) = normalise(d)
                && !out.iter().any(|c| dot(*c, d) > 1.0 - 1e-9)
            {
                out.push(d);
            }
        }
    }
    while out.len() < k {
        // Uniform on the sphere: normalised Gaussian vectors.
        let g: V3 = [gauss(rng), gauss(rng), gauss(rng)];
        if let Some(d) = normalise(g) {
            out.push(d);
        }
    }
    out
}

fn gauss(rng: &mut ChaCha8Rng) -> f64 {
    // Box-Muller from two uniforms in (0, 1].
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Alg. 1 lines 2-3: each experience to the centroid of highest sim_action (ties: the
/// lower index). Returns how many experiences changed cluster.
/// Which action's printed rule set each experience was learned from: its nearest
/// centroid's ([`FinalModels::Nearest`]) or its cluster's.
pub(crate) fn final_assignment(c: &Clustering, input: &Input<'_>, params: &Params) -> Vec<usize> {
    let mut part = c.partition.clone();
    if params.final_models == FinalModels::Nearest {
        assign_by_action(&mut part, input);
    }
    part.assign
}

fn assign_by_action(part: &mut Partition, input: &Input<'_>) -> usize {
    let mut moved = 0;
    for e in 0..input.examples.len() {
        let best = nearest(&part.centroids, input.directions[e]);
        if part.assign[e] != best {
            moved += 1;
            part.assign[e] = best;
        }
    }
    moved
}

/// k-means on directions (L_action alone): centroids from non-void members, assignment
/// by sim_action, until no experience moves.
fn kmeans(part: &mut Partition, input: &Input<'_>, params: &Params) -> usize {
    let mut it = 0;
    while it < params.max_iterations {
        it += 1;
        part.update_centroids(input);
        if assign_by_action(part, input) == 0 {
            break;
        }
    }
    it
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    /// L_action + L_effect with w̄ = sim_action: CAPEL (simul.).
    Joint,
    /// L_effect alone with uniform weights.
    Effect,
}

/// Alternates the update step and the assignment step until the objective stops
/// changing. Moves whose joint effect would raise the objective are not taken (then the
/// best-gaining half of them is tried, and so on; when even one move would raise it the
/// phase ends), so the objective never rises from one iteration to the next.
fn coupled(
    part: &mut Partition,
    input: &Input<'_>,
    params: &Params,
    phase: Phase,
    trace: &mut Vec<f64>,
) -> usize {
    part.weighting = match phase {
        Phase::Joint => Weighting::Action,
        Phase::Effect => Weighting::Uniform,
    };
    let objective = |p: &Partition| {
        let l = p.loss(input, params);
        match phase {
            Phase::Joint => l.total(),
            Phase::Effect => l.effect(),
        }
    };
    trace.clear();
    update(part, input, params);
    let mut last = objective(part);
    trace.push(last);
    let mut it = 0;
    while it < params.max_iterations {
        it += 1;
        let moves = moves::assignment_step(part, input, params, phase == Phase::Joint);
        if moves.is_empty() {
            break;
        }
        // All moves at once; should the loss rise (moves chosen against fixed models can
        // conflict), the best-gaining half, quarter, ... of them.
        let mut accepted = None;
        let mut take = moves.len();
        while take > 0 {
            let mut next = part.clone();
            for m in &moves[..take] {
                next.assign[m.e] = m.to;
            }
            update(&mut next, input, params);
            let value = objective(&next);
            if value <= last + 1e-9 * last.abs().max(1.0) {
                accepted = Some((next, value));
                break;
            }
            take /= 2;
        }
        let Some((next, value)) = accepted else { break };
        *part = next;
        trace.push(value);
        if (last - value).abs() <= 1e-9 * last.abs().max(1.0) {
            break;
        }
        last = value;
    }
    it
}

/// The update step: centroids and rule sets that lower the loss for the assignment.
/// The mean of the non-void members minimises `L_action`; when the weights are
/// `w̄ = sim_action` the likelihood depends on the centroids too, so they are then fitted
/// to the whole loss with the rule sets learned at the mean, and the rule sets learned
/// again for the fitted centroids.
fn update(part: &mut Partition, input: &Input<'_>, params: &Params) {
    part.update_centroids(input);
    part.update_rule_sets(input, params);
    if part.weighting == Weighting::Action {
        part.fit_centroids(input, params);
        part.update_rule_sets(input, params);
    }
}
