//! The score of a rule set: the weighted log-likelihood of the examples minus
//! `alpha` times the number of literals.
//!
//! **Units of alpha.** `alpha` is charged per literal against the *summed* (weighted)
//! log-likelihood in nats: a literal is worth adding when it raises the log-likelihood
//! of the whole training set by more than `alpha`. The learner's search charges every
//! context, deictic-restriction and outcome literal (Pasula et al.'s and libPRADA's
//! count); [`Score::literals`] holds that count. The paper's `alpha = 1e-5` (Eq. 5, also
//! a summed log-likelihood) then means almost no regularisation: a literal pays for
//! itself with a gain of 1e-5 nats, so every split that fits sampling noise is taken.
//! Had the likelihood been normalised by the number of experiences `n` (a mean), 1e-5
//! would be `1e-5 n` here (0.01 at n = 1,000), still two orders below what held-out
//! likelihood selects on the push world (see `learn::auto_alpha`).
//!
//! **Noise floor.** Every fitted noise probability, of rules and of the default rule, is
//! at least [`NOISE_FLOOR`]: a rule fitted to examples it explains without noise would
//! otherwise give probability 0 to any change it has not seen, and one such held-out
//! experience makes the likelihood of a whole data set 0.

use crate::logic::Semantics;

/// CAPEL's regularisation weight (paper Sec. VII-2).
pub const DEFAULT_ALPHA: f64 = 1e-5;

/// The probability the noise outcome assigns to any successor state.
pub const DEFAULT_P_MIN: f64 = 1e-6;

/// The least noise probability of a fitted rule or default rule.
pub const NOISE_FLOOR: f64 = 1e-3;

/// How the learner prices the examples the default rule takes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DefaultCost {
    /// By the fitted default rule (no change, or noise times `p_min`): the likelihood
    /// the learned model gives them.
    #[default]
    Fitted,
    /// As libPRADA's learner: an unchanged example costs `ln(p_no_change * 100 *
    /// p_min / 10)`, a changed one `ln(p_noise * p_min / 10)`, so leaving even unchanged
    /// examples to the default rule is expensive and the search covers them with rules.
    Prada,
}

impl DefaultCost {
    /// The pricing named `s` (`fitted`, `prada`).
    pub fn parse(s: &str) -> Option<DefaultCost> {
        match s {
            "fitted" => Some(DefaultCost::Fitted),
            "prada" => Some(DefaultCost::Prada),
            _ => None,
        }
    }

    /// The pricing's name, as [`DefaultCost::parse`] reads it.
    pub fn name(self) -> &'static str {
        match self {
            DefaultCost::Fitted => "fitted",
            DefaultCost::Prada => "prada",
        }
    }
}

/// How a rule set is scored while learning.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScoreParams {
    /// The penalty per literal.
    pub alpha: f64,
    /// The probability the noise outcome gives any successor state.
    pub p_min: f64,
    /// The least fitted noise probability.
    pub noise_floor: f64,
    /// How the default rule's examples are priced while learning.
    pub default_cost: DefaultCost,
    /// What an outcome explains, and where it is an option.
    pub semantics: Semantics,
}

impl Default for ScoreParams {
    fn default() -> Self {
        ScoreParams {
            alpha: DEFAULT_ALPHA,
            p_min: DEFAULT_P_MIN,
            noise_floor: NOISE_FLOOR,
            default_cost: DefaultCost::Fitted,
            semantics: Semantics::Pasula,
        }
    }
}

/// A rule set's score: the weighted log-likelihood minus `alpha` per literal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Score {
    /// `sum_e w_e log P(s'_e | s_e, a_e)`.
    pub log_likelihood: f64,
    /// Literals counted by the penalty.
    pub literals: usize,
    /// `log_likelihood - alpha * literals`.
    pub total: f64,
}

impl Score {
    /// The score of `log_likelihood` and `literals` at `alpha`.
    pub fn new(log_likelihood: f64, literals: usize, alpha: f64) -> Self {
        Score {
            log_likelihood,
            literals,
            total: log_likelihood - alpha * literals as f64,
        }
    }
}
