//! What CAPEL runs with: the strategy, the final models, the settings and the input.

use crate::direction::V3;
use crate::logic::{ActionId, Example, PredId, Symbols};
use crate::rules::learn::LearnParams;

use super::effect::{EffMode, EffectClass, effect_class};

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
    pub(super) classes: Vec<Option<EffectClass>>,
    /// Coverage group per example: equal before-states and arguments share a group.
    pub(super) groups: Vec<usize>,
    /// Row per example: equal examples (after-states too) share a row
    /// ([`crate::rules::learn::edits::distinct_rows`]).
    pub(super) rows: Vec<usize>,
    /// The first example of each row.
    pub(super) row_reps: Vec<usize>,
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
        let rows = crate::rules::learn::edits::distinct_rows(examples);
        let mut row_reps = Vec::new();
        for (e, &r) in rows.iter().enumerate() {
            if r == row_reps.len() {
                row_reps.push(e);
            }
        }
        Input {
            examples,
            directions,
            symbols,
            action,
            classes,
            groups,
            rows,
            row_reps,
        }
    }
}
