//! Evaluation (paper Sec. VII-3): the centroid, distribution and planning tests of one
//! learned model on its scenario ([`evaluate`]), and the sweep over scenarios, datasets,
//! strategies, K and initialisations ([`run_sweep`]) that hands run files to the report
//! ([`write_reports`]).
//!
//! # Protocol
//!
//! **Cases** ([`cases`]). For every configuration (settled, as the simulator starts it),
//! every object with a joint and every blocked object:
//! - a joint that is `jointClosed`, not held by a lock whose condition holds and not
//!   `blocked`: the case "`(jointOpen o)` becomes true";
//! - a joint that is `jointOpen` and not `blocked`: "`(jointClosed o)` becomes true";
//! - a `blocked` object: "`(blocked o)` becomes false".
//!
//! Handles and latches are joints, so unlocking and locking are their opening and
//! closing cases.
//!
//! **Centroid test (ii)**. In every configuration c, every learned action k (in model
//! order) is executed once on every graspable object g from a fresh settled copy of c,
//! with the scenario's direction noise drawn from `experience_rng(seed, ((c·K + k)·G + g))`.
//! A case of c succeeds when one of these executions produces its change. The score is
//! the fraction of cases that succeed. Cost: configurations · K · graspable actions.
//!
//! **Distribution test (iii)**. The same, but execution (c, k, g) first draws one member
//! of cluster k uniformly (with `experience_rng(seed, 2^62 + ((c·K + k)·G + g))`) and
//! executes that experience's commanded direction instead of the centroid; empty
//! clusters are skipped.
//!
//! **Planning test (iv)**. Every task whose goal opens a joint (`(jointOpen o)`) is
//! planned with PRADA (default settings) and executed from its configuration, at most
//! its `:max-actions`; the task whose goal closes the same joint (`(jointClosed o)`)
//! then runs in the world the first left behind (opening, then closing and locking the
//! same door, as in the paper). A closing task after a failed opening counts as failed;
//! a task in no such pair runs alone from its configuration. This is repeated
//! `planning_reps` times, each repetition with its own PRADA seed and noise stream (see
//! [`prada_seed`] and [`noise_stream`]); the score is the fraction of tasks reached over all
//! repetitions, i.e. the mean of the repetitions' scores.
//!
//! **Calibration** (see [`Calibration`] and [`predicted_change`]). For every centroid-test execution and every
//! case of its configuration: the model's probability of the case's change against
//! whether it happened; Brier score and expected calibration error over 10 bins.

// Files, each using only those before it: calibration, cases, episode, record, tables,
// planning, measure, plots, report, sweep.
mod calibration;
mod cases;
mod episode;
mod measure;
mod planning;
mod plots;
mod record;
mod report;
mod sweep;
mod tables;

pub use calibration::{BINS, Bin, Calibration, bin_of, predicted_change};
pub use cases::{Case, CaseResult, case_name, cases, task_sequences};
pub use episode::{
    Episode, PradaSettings, Replay, StepRecord, TaskRecord, noise_stream, prada_seed,
};
pub use measure::{EvalParams, Scores, evaluate};
pub use planning::{ReplayError, Replayed, read_run, replay};
pub use plots::{Fig6Point, azimuth_centre, plot_fig4, plot_fig5, plot_fig6, plot_reliability};
pub use record::RunRecord;
pub use report::{BestInit, best_inits, pooled_calibration, read_runs, summarise, write_reports};
pub use sweep::{SweepArgs, merge, run_sweep};
pub use tables::{Pooled, Summary};
