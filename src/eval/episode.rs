//! What a run file keeps of the planning test: PRADA's settings, the episodes (each
//! task's executed steps) and the seeds and noise streams they ran with.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::plan::{PlannerKind, PradaParams};

/// PRADA's settings, as a run file keeps them (the seed is per repetition).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PradaSettings {
    /// PRADA's discount of later rewards.
    pub discount: f64,
    /// Actions per sampled plan.
    pub horizon: usize,
    /// Sampled plans per decision.
    pub samples: usize,
    /// A-PRADA: actions that do not add to a plan's value are dropped.
    pub shorten: bool,
    /// A run file without it was planned with PRADA over every action.
    #[serde(default = "prada")]
    pub planner: PlannerKind,
}

fn prada() -> PlannerKind {
    PlannerKind::Prada
}

impl Default for PradaSettings {
    fn default() -> Self {
        let p = PradaParams::default();
        PradaSettings {
            discount: p.discount,
            horizon: p.horizon,
            samples: p.samples,
            shorten: p.shorten,
            planner: p.planner,
        }
    }
}

impl PradaSettings {
    /// The planner's parameters with PRADA's `seed`.
    pub fn params(self, seed: u64) -> PradaParams {
        PradaParams {
            discount: self.discount,
            horizon: self.horizon,
            samples: self.samples,
            seed,
            shorten: self.shorten,
            planner: self.planner,
        }
    }
}

/// One executed action of an episode.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct StepRecord {
    /// `c3(o3)`.
    pub action: String,
    /// Atoms that became true.
    pub added: Vec<String>,
    /// Atoms that became false.
    pub removed: Vec<String>,
}

/// One task of an episode.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct TaskRecord {
    /// The task's name in the scenario.
    pub task: String,
    /// False when an earlier task of the sequence failed (the task counts as failed).
    pub ran: bool,
    /// The executed actions.
    pub steps: Vec<StepRecord>,
    /// Whether the task's goal held at the end.
    pub reached: bool,
}

/// One task sequence planned and executed in one repetition.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Episode {
    /// The repetition (its noise stream).
    pub rep: usize,
    /// Index into [`crate::eval::task_sequences`].
    pub sequence: usize,
    /// The start configuration (the first task's).
    pub from: String,
    /// PRADA's seed (`capel plan --seed`), also the noise generator's seed.
    pub prada_seed: u64,
    /// The direction noise's stream (`capel plan --stream`).
    pub stream: u64,
    /// The sequence's tasks, in order.
    pub tasks: Vec<TaskRecord>,
}

/// PRADA's seed in repetition `rep` of a run with seed `seed`.
pub fn prada_seed(seed: u64, rep: usize) -> u64 {
    seed.wrapping_add((rep as u64) << 32)
}

/// The noise stream of task sequence `sequence`.
pub fn noise_stream(sequence: usize) -> u64 {
    u64::MAX - sequence as u64
}

/// What a run file keeps to replay its planning episodes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Replay {
    /// The scenario file as the sweep was given it.
    pub scenario: PathBuf,
    /// The sweep's `--domain`, if any.
    pub domain: Option<PathBuf>,
    /// The evaluated model, in model-file syntax (every test ran on this text).
    pub model: String,
    /// The run's evaluation seed (its initialisation).
    pub seed: u64,
    /// PRADA's settings of the planning test.
    pub prada: PradaSettings,
    /// The planning test's episodes.
    pub episodes: Vec<Episode>,
}
