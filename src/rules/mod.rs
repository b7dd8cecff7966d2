//! NID rules (Pasula, Zettlemoyer & Kaelbling 2007): rules, outcomes, rule sets with the
//! default rule, unique coverage, the noisy likelihood and the penalised score; [`learn`]
//! is the greedy rule-set learner. Rule sets convert to and from the model AST.

mod convert;
mod error;
mod evaluate;
pub mod files;
mod fit;
pub mod learn;
mod outcome;
mod rule;
mod rule_set;
mod sample;
mod score;

pub use convert::var_name;
pub use error::RuleError;
pub use evaluate::{
    ActionScore, DefaultPricing, EvalOptions, ModelScore, experience_likelihood, score_model,
};
pub use fit::{
    MAX_OUTCOMES, Pattern, fit_mixture, fit_mixture_floor, fit_mixture_reference,
    mixture_log_likelihood,
};
pub use outcome::Outcome;
pub use rule::Rule;
pub use rule_set::{Coverage, DefaultRule, RuleSet, Support};
pub use score::{DEFAULT_ALPHA, DEFAULT_P_MIN, DefaultCost, NOISE_FLOOR, Score, ScoreParams};
