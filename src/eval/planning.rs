//! The planning test (iv) with repetitions, and its replay: every episode (one task
//! sequence in one repetition) is recorded with the seeds that reproduce it, and
//! [`replay`] reruns recorded episodes from a run file and compares the outcomes.
//!
//! Repetition `r` of a run with seed `seed` plans with PRADA seed
//! `P = seed + r·2^32` ([`prada_seed`]) and draws the direction noise of sequence `s`
//! from `experience_rng(P, 2^64 - 1 - s)` ([`noise_stream`]); the first task of a
//! sequence is therefore `capel plan MODEL SCENARIO --task T --execute --seed P
//! --stream (2^64 - 1 - s)` with the run's PRADA settings.

use std::path::{Path, PathBuf};

use miette::Diagnostic;
use nalgebra::Vector3;
use thiserror::Error;

use crate::execute::{directions, plan_and_execute, planner_for};
use crate::load::{CheckedScenario, checked_scenario};
use crate::plan::Planner;
use crate::sim::{Scene, experience_rng};
use crate::syntax::ast::Scenario;
use crate::syntax::parse_model;

use super::cases::task_sequences;
use super::episode::{
    Episode, PradaSettings, Replay, StepRecord, TaskRecord, noise_stream, prada_seed,
};
use super::record::RunRecord;

/// What one episode needs besides its indices.
pub(super) struct Setting<'a> {
    pub scene: &'a Scene,
    pub scenario: &'a Scenario,
    pub planner: &'a Planner,
    pub directions: &'a [Option<Vector3<f64>>],
    pub prada: PradaSettings,
}

/// Plans and executes task sequence `sequence` (`tasks`, indices into the scenario's
/// tasks) in repetition `rep`, from a fresh copy of the planner.
pub(super) fn run_episode(
    s: &Setting<'_>,
    seed: u64,
    rep: usize,
    sequence: usize,
    tasks: &[usize],
) -> miette::Result<Episode> {
    let mut planner = s.planner.clone();
    let from = tasks
        .first()
        .map(|&i| s.scenario.tasks[i].from.node.clone())
        .unwrap_or_default();
    let mut world = s.scene.world(s.scene.config_index(&from)?)?;
    let ps = prada_seed(seed, rep);
    let stream = noise_stream(sequence);
    let mut rng = experience_rng(ps, stream);
    let params = s.prada.params(ps);
    let mut ok = true;
    let mut out = Vec::with_capacity(tasks.len());
    for &i in tasks {
        let task = &s.scenario.tasks[i];
        if !ok {
            out.push(TaskRecord {
                task: task.name.node.clone(),
                ran: false,
                steps: Vec::new(),
                reached: false,
            });
            continue;
        }
        let (goal, _) = planner.goal(&task.goal)?;
        let e = plan_and_execute(
            &mut planner,
            &mut world,
            &goal,
            s.directions,
            task.max_actions.node as usize,
            &params,
            &mut rng,
        )?;
        ok = e.reached;
        out.push(TaskRecord {
            task: task.name.node.clone(),
            ran: true,
            steps: e
                .steps
                .into_iter()
                .map(|x| StepRecord {
                    action: x.action,
                    added: x.added,
                    removed: x.removed,
                })
                .collect(),
            reached: e.reached,
        });
    }
    Ok(Episode {
        rep,
        sequence,
        from,
        prada_seed: ps,
        stream,
        tasks: out,
    })
}

/// The planning test: every task sequence in `reps` repetitions. Returns the fraction of
/// tasks reached over all repetitions (the mean of the repetitions' scores), the tasks
/// per repetition and the episodes.
pub(super) fn planning_test(
    s: &Setting<'_>,
    seed: u64,
    reps: usize,
) -> miette::Result<(f64, usize, Vec<Episode>)> {
    let sequences = task_sequences(s.scenario);
    let mut episodes = Vec::with_capacity(reps * sequences.len());
    for rep in 0..reps {
        for (i, seq) in sequences.iter().enumerate() {
            if !seq.is_empty() {
                episodes.push(run_episode(s, seed, rep, i, seq)?);
            }
        }
    }
    let tasks: usize = sequences.iter().map(Vec::len).sum();
    let reached = episodes
        .iter()
        .flat_map(|e| &e.tasks)
        .filter(|t| t.reached)
        .count();
    let rate = if tasks == 0 || reps == 0 {
        0.0
    } else {
        reached as f64 / (tasks * reps) as f64
    };
    Ok((rate, tasks, episodes))
}

/// Why a run file cannot be replayed.
#[derive(Debug, Error, Diagnostic)]
pub enum ReplayError {
    #[error("cannot read run file `{}`", path.display())]
    #[diagnostic(
        code(capel::replay::read),
        help("pass a file from the `runs/` folder of a `capel eval` directory")
    )]
    /// The run file cannot be read.
    Read {
        /// The run file.
        path: PathBuf,
        /// The reading error.
        #[source]
        source: std::io::Error,
    },

    #[error("`{}` is not a run file: {message}", path.display())]
    #[diagnostic(
        code(capel::replay::format),
        help("rerun the sweep: run files of older versions hold no replay")
    )]
    /// The file is no run file; `message` says why.
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },

    /// No episode matches the repetition or task asked for.
    #[error("run file `{}` has no episode for {which}", path.display())]
    #[diagnostic(code(capel::replay::episode), help("{known}"))]
    NoEpisode {
        /// The run file.
        path: PathBuf,
        /// What was asked for (`--rep`, `--task`).
        which: String,
        /// The episodes there are, as help.
        known: String,
    },

    #[error("scenario `{}` no longer has the tasks of episode {sequence} ({expected})", path.display())]
    #[diagnostic(
        code(capel::replay::scenario),
        help("replay with the scenario files the sweep ran on")
    )]
    /// The scenario's tasks no longer match the recorded episode.
    Tasks {
        /// The scenario file.
        path: PathBuf,
        /// The episode's task sequence.
        sequence: usize,
        /// The tasks the episode recorded.
        expected: String,
    },
}

/// Reads a run file.
pub fn read_run(path: &Path) -> Result<RunRecord, ReplayError> {
    let bytes = std::fs::read(path).map_err(|source| ReplayError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    serde_json::from_slice(&bytes).map_err(|e| ReplayError::Format {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// A recorded episode and its rerun.
#[derive(Clone, Debug, PartialEq)]
pub struct Replayed {
    /// The episode as the run file recorded it.
    pub recorded: Episode,
    /// The episode planned and executed again.
    pub replayed: Episode,
}

impl Replayed {
    /// Whether the rerun executed the same actions with the same effects and reached
    /// the same goals.
    pub fn same(&self) -> bool {
        self.recorded == self.replayed
    }
}

/// Reruns the recorded episodes of `r` (read from `path`, named in messages), those of
/// repetition `rep` and of the sequence holding task `task` when given. Scenario and
/// domain paths are read relative to the working directory.
pub fn replay(
    path: &Path,
    r: &Replay,
    rep: Option<usize>,
    task: Option<&str>,
) -> miette::Result<Vec<Replayed>> {
    let chosen: Vec<&Episode> = r
        .episodes
        .iter()
        .filter(|e| rep.is_none_or(|x| e.rep == x))
        .filter(|e| task.is_none_or(|t| e.tasks.iter().any(|x| x.task == t)))
        .collect();
    if chosen.is_empty() {
        let mut names: Vec<&str> = r
            .episodes
            .iter()
            .flat_map(|e| e.tasks.iter().map(|t| t.task.as_str()))
            .collect();
        names.sort_unstable();
        names.dedup();
        let reps = r.episodes.iter().map(|e| e.rep + 1).max().unwrap_or(0);
        return Err(ReplayError::NoEpisode {
            path: path.to_path_buf(),
            which: match (rep, task) {
                (Some(i), Some(t)) => format!("repetition {i} and task `{t}`"),
                (Some(i), None) => format!("repetition {i}"),
                (None, Some(t)) => format!("task `{t}`"),
                (None, None) => "any repetition".into(),
            },
            known: format!(
                "its repetitions are 0..{reps}, its tasks {}",
                if names.is_empty() {
                    "none".to_string()
                } else {
                    names.join(", ")
                }
            ),
        }
        .into());
    }
    let checked = checked_scenario(&r.scenario, r.domain.as_deref())?;
    let scene = Scene::new(&checked)?;
    let CheckedScenario {
        scenario, domain, ..
    } = checked;
    let model = parse_model(&r.model, &format!("{} (model)", path.display()))?;
    let planner = planner_for(&model, &domain, &scene)?;
    let dirs = directions(&model);
    let setting = Setting {
        scene: &scene,
        scenario: &scenario,
        planner: &planner,
        directions: &dirs,
        prada: r.prada,
    };
    let sequences = task_sequences(&scenario);
    let mut out = Vec::with_capacity(chosen.len());
    for e in chosen {
        let seq = sequences.get(e.sequence).filter(|seq| {
            seq.len() == e.tasks.len()
                && seq
                    .iter()
                    .zip(&e.tasks)
                    .all(|(&i, t)| scenario.tasks[i].name.node == t.task)
        });
        let Some(seq) = seq else {
            return Err(ReplayError::Tasks {
                path: r.scenario.clone(),
                sequence: e.sequence,
                expected: e
                    .tasks
                    .iter()
                    .map(|t| format!("`{}`", t.task))
                    .collect::<Vec<_>>()
                    .join(", "),
            }
            .into());
        };
        let replayed = run_episode(&setting, r.seed, e.rep, e.sequence, seq)?;
        out.push(Replayed {
            recorded: e.clone(),
            replayed,
        });
    }
    Ok(out)
}
