//! The learner's settings ([`LearnParams`]), its search operators and what it reports:
//! the bottom of `learn/`, shared by the search, the alpha selection and the API.

use crate::logic::Semantics;
use crate::rules::rule_set::RuleSet;
use crate::rules::score::{
    DEFAULT_ALPHA, DEFAULT_P_MIN, DefaultCost, NOISE_FLOOR, Score, ScoreParams,
};

/// Learner settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LearnParams {
    /// Weight of the literal-count penalty, per literal against the summed weighted
    /// log-likelihood (see [`crate::rules::ScoreParams`]);
    /// [`learn_rule_set_auto`](super::learn_rule_set_auto) chooses it instead.
    pub alpha: f64,
    /// Probability the noise outcome gives any successor state.
    pub p_min: f64,
    /// The least noise probability of a learned rule or default rule.
    pub noise_floor: f64,
    /// How the search prices the examples left to the default rule.
    pub default_cost: DefaultCost,
    /// Orders the examples ExplainExamples visits (which decides ties).
    pub seed: u64,
    /// At most this many deictic references per rule.
    pub max_refs: usize,
    /// At most this many accepted search steps.
    pub max_steps: usize,
    /// ExplainExamples also trims each most specific rule without the references its
    /// trimmed form leaves unused, and keeps the better when the coverages differ
    /// (docs/src/learning.md#references-through-relations). `capel learn-rules` turns it on; CAPEL's
    /// clustering and final models leave it off (it changes the furniture models).
    pub retrim_unused_refs: bool,
    /// In one round, ExplainExamples trims at most this many most specific rules per
    /// lifted change, going on where the change's last round stopped; a step runs
    /// further rounds only while no operator improves the score, so the search still
    /// stops only where no example's rule improves it. `usize::MAX` (the default):
    /// every example in one round, as Pasula et al. `capel learn-rules` uses 1
    /// (docs/src/learning.md#explainexamples-budget: the same models at a fraction of the
    /// time); CAPEL keeps
    /// `usize::MAX`, because at its alpha of 1e-5 the many near-ties between rules fall
    /// otherwise in 25 of 425 sweep runs.
    pub explain_budget: usize,
    /// What an outcome explains, and where it is an option ([`Semantics`]).
    pub semantics: Semantics,
}

impl Default for LearnParams {
    fn default() -> Self {
        LearnParams {
            alpha: DEFAULT_ALPHA,
            p_min: DEFAULT_P_MIN,
            noise_floor: NOISE_FLOOR,
            default_cost: DefaultCost::Fitted,
            seed: 0,
            max_refs: 3,
            max_steps: 200,
            retrim_unused_refs: false,
            explain_budget: usize::MAX,
            semantics: Semantics::Pasula,
        }
    }
}

impl LearnParams {
    /// What `capel learn-rules` learns with: both trims of ExplainExamples and an
    /// explain budget of 1 (CAPEL's clustering and final models use the default).
    pub fn learn_rules() -> Self {
        LearnParams {
            retrim_unused_refs: true,
            explain_budget: 1,
            ..LearnParams::default()
        }
    }

    /// The settings of the rule-set score these learner settings price with.
    pub fn score_params(&self) -> ScoreParams {
        ScoreParams {
            alpha: self.alpha,
            p_min: self.p_min,
            noise_floor: self.noise_floor,
            default_cost: self.default_cost,
            semantics: self.semantics,
        }
    }
}

/// The search operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Operator {
    /// A new rule from an example only the default rule predicts, trimmed.
    ExplainExamples,
    /// Remove a rule.
    DropRules,
    /// Remove a context or restriction literal.
    DropLits,
    /// Remove a deictic reference.
    DropRefs,
    /// Add a context literal.
    AddLits,
    /// Add a deictic reference restricted by one literal.
    AddRefs,
    /// Replace a rule by two, with a literal and with its negation.
    SplitOnLits,
}

/// What the learner found.
#[derive(Clone, Debug, PartialEq)]
pub struct LearnReport {
    /// The learned rule set.
    pub rule_set: RuleSet,
    /// Its score.
    pub score: Score,
    /// The operator and the score after every accepted step, starting after the first.
    pub trace: Vec<(Operator, f64)>,
    /// The score of the default rule alone.
    pub initial_score: f64,
}
