//! CAPEL (paper Sec. V, Alg. 1): cluster experiences in action space and in relational
//! effect space at once; hands K (direction, NID rule set) pairs to the model printer.
//!
//! Strategies: `capel-simul` optimises L = L_action + L_effect jointly; `act-eff` and
//! `eff-act` optimise one term to convergence, then the other; the baselines are
//! `action-only` (k-means on directions), `effect-only` and `random` (K uniformly random
//! directions). Every strategy ends the same way: the centroids of its update step (the
//! mean of the non-void members; capel-simul's are fitted to its whole loss, see
//! [`Partition::fit_centroids`]), one rule set per cluster learned with
//! `w_e = sim_action(centroid, a_e)`, and the loss of Eq. 2, so all can be compared. The
//! printed forward model of each action is then learned from every experience whose
//! nearest centroid it is ([`FinalModels::Nearest`]), so that it predicts what executing
//! the direction does, failures included.

mod effect;
mod learn;
mod model;
mod moves;
mod partition;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub use effect::{EffCounts, EffMode, EffectClass, effect_class};
pub use learn::{LearnData, LearnError, ModelName, action_template, input, learn_model};
pub use model::{canonical_order, to_model};
pub use partition::{Loss, Partition, Weighting};

use crate::logic::{ActionId, Example, PredId, Symbols};
use crate::rules::learn::{AlphaSearch, LearnParams, learn_weighted_sets_auto};

pub use crate::direction::{V3, dot, nearest, normalise, sim_action};

/// How the actions are found: CAPEL or one of the paper's baselines (Sec. V).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Strategy {
    /// CAPEL: action and effect space clustered at once (Alg. 1).
    CapelSimul,
    /// k-means in action space, then the effect-only optimisation from there.
    ActEff,
    /// The effect-only optimisation, then k-means in action space from there.
    EffAct,
    /// k-means on the directions alone (`L_action`).
    ActionOnly,
    /// The coupled optimisation of `L_effect` alone.
    EffectOnly,
    /// The random initial clustering, not optimised.
    Random,
}

impl Strategy {
    /// Every strategy, in the order of the paper's tables.
    pub const ALL: [Strategy; 6] = [
        Strategy::CapelSimul,
        Strategy::ActEff,
        Strategy::EffAct,
        Strategy::ActionOnly,
        Strategy::EffectOnly,
        Strategy::Random,
    ];

    /// The strategy's name on the command line and in run files.
    pub fn name(self) -> &'static str {
        match self {
            Strategy::CapelSimul => "capel-simul",
            Strategy::ActEff => "act-eff",
            Strategy::EffAct => "eff-act",
            Strategy::ActionOnly => "action-only",
            Strategy::EffectOnly => "effect-only",
            Strategy::Random => "random",
        }
    }

    /// The strategy named `s`.
    pub fn parse(s: &str) -> Option<Self> {
        Strategy::ALL.into_iter().find(|x| x.name() == s)
    }
}

/// Which experiences the printed rule set of each action is learned from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FinalModels {
    /// Every experience whose nearest centroid (highest sim_action) is the action's, void
    /// or not, weighted by sim_action: the model predicts what executing the direction
    /// does, failures included.
    Nearest,
    /// The cluster's members, as Alg. 1 returns them. The loss of Eq. 2 can be lowered by
    /// moving the experiences an action fails on to a cluster that gives them weight 0, so
    /// these rule sets may describe only successes.
    Members,
}

impl FinalModels {
    /// Both choices, the default first.
    pub const ALL: [FinalModels; 2] = [FinalModels::Nearest, FinalModels::Members];

    /// The choice's name on the command line and in run files.
    pub fn name(self) -> &'static str {
        match self {
            FinalModels::Nearest => "nearest",
            FinalModels::Members => "members",
        }
    }

    /// The choice named `s`.
    pub fn parse(s: &str) -> Option<Self> {
        FinalModels::ALL.into_iter().find(|x| x.name() == s)
    }
}

/// CAPEL's settings.
#[derive(Clone, Copy, Debug)]
pub struct Params {
    /// The number of actions K.
    pub k: usize,
    /// Seed of the initialisation and of the rule learner's random choices.
    pub seed: u64,
    /// Weight of the multi-effect penalty (paper: 1).
    pub beta: f64,
    /// Which form of the multi-effect penalty EFF (Eq. 6) is used.
    pub eff: EffMode,
    /// An experience moves only when its similarity gain exceeds this (paper: 0.05).
    pub threshold: f64,
    /// At most this many iterations per optimisation phase.
    pub max_iterations: usize,
    /// The rule learner's settings (alpha = 1e-5 in the paper).
    pub learn: LearnParams,
    /// Which experiences the final (printed) rule sets are learned from.
    pub final_models: FinalModels,
    /// The rule learner's alpha for the final [`FinalModels::Nearest`] rule sets: `None`
    /// chooses one alpha (and default-rule pricing) for all of them by cross-validated
    /// held-out likelihood (`rules::learn::learn_weighted_sets_auto`). By default the
    /// clustering's alpha: on box-handle (K = 9, 15 runs) the cross-validated alpha (4)
    /// gave rules whose contexts name no state, and planning success fell from 0.68 to
    /// 0.03.
    pub final_alpha: Option<f64>,
    /// A symmetric Dirichlet prior on the printed rules' outcome distributions: this
    /// pseudo-count for every outcome and noise, and for both of the default rule's
    /// (0: maximum likelihood). See [`crate::rules::RuleSet::refit_with_prior`].
    pub prior: f64,
}

/// The outcome semantics of CAPEL's models (docs/src/learning.md#coverage-semantics: on the
/// reduced sweep, change semantics planned better on box-handle for every strategy).
pub const DEFAULT_SEMANTICS: crate::logic::Semantics = crate::logic::Semantics::Changes;

/// The Dirichlet pseudo-count of CAPEL's printed models (docs/src/learning.md#support-that-shows: Laplace's,
/// which planned better than maximum likelihood for capel-simul on both scenarios).
pub const DEFAULT_PRIOR: f64 = 1.0;

impl Params {
    /// The rule learner's settings CAPEL uses by default: [`DEFAULT_SEMANTICS`], `seed`.
    pub fn learn_params(seed: u64) -> LearnParams {
        LearnParams {
            seed,
            semantics: DEFAULT_SEMANTICS,
            ..LearnParams::default()
        }
    }
}

impl Default for Params {
    fn default() -> Self {
        Params {
            k: 9,
            seed: 0,
            beta: 1.0,
            eff: EffMode::Specialise,
            threshold: 0.05,
            max_iterations: 30,
            learn: Params::learn_params(0),
            final_models: FinalModels::Nearest,
            final_alpha: Some(LearnParams::default().alpha),
            prior: DEFAULT_PRIOR,
        }
    }
}

/// The experiences to cluster, in relational form with their (commanded) directions.
pub struct Input<'a> {
    /// The experiences in relational form.
    pub examples: &'a [Example],
    /// The commanded direction of each example, in the object's frame.
    pub directions: &'a [V3],
    /// The symbols the examples were interned with.
    pub symbols: &'a Symbols,
    /// The action template every example instantiates.
    pub action: ActionId,
    /// Effect class per example (`None`: void).
    classes: Vec<Option<EffectClass>>,
    /// Coverage group per example: equal before-states and arguments share a group.
    groups: Vec<usize>,
}

impl Input<'_> {
    /// The experiences with their coverage groups, for the edit engine.
    pub(crate) fn pool(&self) -> crate::rules::learn::edits::Pool<'_> {
        crate::rules::learn::edits::Pool {
            examples: self.examples,
            groups: &self.groups,
        }
    }
}

impl<'a> Input<'a> {
    /// `types` are the domain's type predicates (they define effect classes).
    pub fn new(
        examples: &'a [Example],
        directions: &'a [V3],
        symbols: &'a Symbols,
        action: ActionId,
        types: &[PredId],
    ) -> Self {
        let classes = examples.iter().map(|ex| effect_class(ex, types)).collect();
        let groups = crate::rules::learn::edits::coverage_groups(examples);
        Input {
            examples,
            directions,
            symbols,
            action,
            classes,
            groups,
        }
    }
}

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
