//! One finished run of a sweep, as `DIR/runs/*.json` stores it.

use serde::{Deserialize, Serialize};

use super::calibration::Calibration;
use super::cases::CaseResult;
use super::episode::Replay;

/// One finished run, as stored in `DIR/runs/*.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The scenario's name.
    pub scenario: String,
    /// The dataset (its collection seed).
    pub dataset: u64,
    /// The strategy's name.
    pub strategy: String,
    /// The number of actions K.
    pub k: usize,
    /// The initialisation (the clustering seed).
    pub init: u64,
    /// The final loss of Eq. 2, and its terms below.
    pub loss: f64,
    /// `L_action`.
    pub loss_action: f64,
    /// The likelihood term of `L_effect`.
    pub loss_likelihood: f64,
    /// The literal-count penalty `alpha * PEN`.
    pub loss_penalty: f64,
    /// The multi-effect penalty `beta * EFF`.
    pub loss_eff: f64,
    /// Clustering iterations, over all phases.
    pub iterations: usize,
    /// Centroid test success rate (paper Fig. 4).
    pub centroid: f64,
    /// The centroid test case by case (paper Fig. 4); empty in run files written before
    /// it was recorded.
    #[serde(default)]
    pub centroid_cases: Vec<CaseResult>,
    /// Distribution test success rate.
    pub distribution: f64,
    /// The mean over `planning_reps` repetitions.
    pub planning: f64,
    /// Repetitions of the planning test.
    pub planning_reps: usize,
    /// Brier score and expected calibration error over the centroid test's executions.
    pub brier: f64,
    /// Expected calibration error.
    pub ece: f64,
    /// The calibration's running sums, for pooling.
    pub calibration: Calibration,
    /// Seconds spent learning (varies from run to run; kept out of `runs.csv`).
    pub learn_seconds: f64,
    /// Seconds spent evaluating (as `learn_seconds`).
    pub eval_seconds: f64,
    /// The evaluated model and the planning episodes, for `capel plan --replay`.
    pub replay: Replay,
}

impl RunRecord {
    /// The run file's name for a scenario, dataset, strategy, K and initialisation.
    pub fn file_name(scenario: &str, dataset: u64, strategy: &str, k: usize, init: u64) -> String {
        format!("{scenario}-d{dataset}-{strategy}-k{k}-i{init}.json")
    }
}
