//! The score of a rule set: the weighted log-likelihood of the examples minus
//! `alpha` times the number of context and deictic literals.

/// CAPEL's regularisation weight (paper Sec. VII-2).
pub const DEFAULT_ALPHA: f64 = 1e-5;

/// The probability the noise outcome assigns to any successor state.
pub const DEFAULT_P_MIN: f64 = 1e-6;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScoreParams {
    pub alpha: f64,
    pub p_min: f64,
}

impl Default for ScoreParams {
    fn default() -> Self {
        ScoreParams {
            alpha: DEFAULT_ALPHA,
            p_min: DEFAULT_P_MIN,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Score {
    /// `sum_e w_e log P(s'_e | s_e, a_e)`.
    pub log_likelihood: f64,
    /// Literals in contexts and deictic restrictions.
    pub literals: usize,
    /// `log_likelihood - alpha * literals`.
    pub total: f64,
}

impl Score {
    pub fn new(log_likelihood: f64, literals: usize, alpha: f64) -> Self {
        Score {
            log_likelihood,
            literals,
            total: log_likelihood - alpha * literals as f64,
        }
    }
}
