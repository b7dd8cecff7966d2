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

// Files, each using only those before it: effect, setup, partition, moves, algorithm,
// model, learn.
mod algorithm;
mod effect;
mod learn;
mod model;
mod moves;
mod partition;
mod setup;

pub use algorithm::{Clustering, run};
pub use effect::{EffCounts, EffMode, EffectClass, effect_class};
pub use learn::{LearnData, LearnError, ModelName, action_template, input, learn_model};
pub use model::{canonical_order, to_model};
pub use partition::{Loss, Partition, Weighting};
pub use setup::{DEFAULT_PRIOR, DEFAULT_SEMANTICS, FinalModels, Input, Params, Strategy};

pub use crate::direction::{V3, dot, nearest, normalise, sim_action};
