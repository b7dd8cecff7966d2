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

mod calibration;
mod planning;
mod plots;
mod report;
mod sweep;

use nalgebra::Vector3;
use rand::Rng;

use crate::execute::{directions, planner_for};
use crate::plan::Planner;
use crate::sim::{Scene, SimError, SimPredicate, effect, execute, experience_rng};
use crate::syntax::ast::{Conjunction, Domain, Model, Scenario, Term};

pub use calibration::{BINS, Bin, Calibration, bin_of, predicted_change};
pub use planning::{
    Episode, PradaSettings, Replay, ReplayError, Replayed, StepRecord, TaskRecord, noise_stream,
    prada_seed, read_run, replay,
};
pub use plots::{Fig6Point, azimuth_centre, plot_fig4, plot_fig5, plot_fig6, plot_reliability};
pub use report::{
    BestInit, Pooled, Summary, best_inits, pooled_calibration, read_runs, summarise, write_reports,
};
pub use sweep::{RunRecord, SweepArgs, merge, run_sweep};

/// One state change to cause with a single action.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Case {
    /// The scenario configuration the case starts from (an index into its `:configs`).
    pub config: usize,
    /// The atom that changes, as text (`"(jointOpen o2)"`).
    pub atom: String,
    /// Whether it becomes true (or false).
    pub becomes: bool,
}

/// How to evaluate: the run's seed, the planning repetitions and PRADA's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EvalParams {
    /// The run's seed: PRADA's seeds and the noise streams derive from it.
    pub seed: u64,
    /// Repetitions of the planning test, each with its own noise stream.
    pub planning_reps: usize,
    /// PRADA's settings for the planning test.
    pub prada: PradaSettings,
}

impl Default for EvalParams {
    fn default() -> Self {
        EvalParams {
            seed: 1,
            planning_reps: 4,
            prada: PradaSettings::default(),
        }
    }
}

/// One case of the centroid test and whether some centroid caused it (paper Fig. 4).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct CaseResult {
    /// `CONFIG: +(atom)` for an atom that becomes true, `CONFIG: -(atom)` for one that
    /// becomes false (`locked-blocked: -(blocked o2)`).
    pub case: String,
    /// Whether some centroid, executed, caused the change.
    pub success: bool,
}

/// Success rates of one model (all in [0, 1]), its calibration and planning episodes.
#[derive(Clone, Debug, PartialEq)]
pub struct Scores {
    /// The fraction of centroid test cases some centroid caused.
    pub centroid: f64,
    /// The centroid test case by case.
    pub centroid_cases: Vec<CaseResult>,
    /// `None` when no clusters were given (a hand-written model).
    pub distribution: Option<f64>,
    /// The mean over the repetitions.
    pub planning: f64,
    /// The centroid test's cases.
    pub cases: usize,
    /// Tasks per repetition.
    pub tasks: usize,
    /// Repetitions of the planning test.
    pub planning_reps: usize,
    /// Over the centroid test's executions.
    pub calibration: Calibration,
    /// The planning episodes, for replay.
    pub episodes: Vec<Episode>,
}

/// The cases of the scenario, by configuration (see the module documentation).
pub fn cases(scene: &Scene) -> Result<Vec<Case>, SimError> {
    let mut out = Vec::new();
    for config in 0..scene.configs.len() {
        let world = scene.world(config)?;
        for (i, o) in scene.objects_with_ids() {
            let blocked = SimPredicate::Blocked.holds(&world, i);
            let case = |pred: SimPredicate, becomes: bool| Case {
                config,
                atom: format!("({} {})", pred.name(), o.name),
                becomes,
            };
            if o.has_joint() && !blocked {
                if SimPredicate::JointClosed.holds(&world, i) && !world.locked(i) {
                    out.push(case(SimPredicate::JointOpen, true));
                } else if SimPredicate::JointOpen.holds(&world, i) {
                    out.push(case(SimPredicate::JointClosed, true));
                }
            }
            if blocked {
                out.push(case(SimPredicate::Blocked, false));
            }
        }
    }
    Ok(out)
}

/// Executes `pick(config, k, rng)`'s direction for every configuration, action and
/// graspable object and returns the fraction of `cases` some execution caused. With
/// `calibrate`, every execution's prediction of every case of its configuration is
/// recorded.
fn one_action_test(
    scene: &Scene,
    cases: &[Case],
    k: usize,
    seed: u64,
    stream: u64,
    mut calibrate: Option<(&mut Planner, &mut Calibration)>,
    mut pick: impl FnMut(usize, &mut rand_chacha::ChaCha12Rng) -> Option<[f64; 3]>,
) -> miette::Result<Vec<bool>> {
    if cases.is_empty() {
        return Ok(Vec::new());
    }
    let graspable = scene.graspable();
    let g_n = graspable.len() as u64;
    let mut done = vec![false; cases.len()];
    for config in 0..scene.configs.len() {
        for a in 0..k {
            for (g, &obj) in graspable.iter().enumerate() {
                let index = (config as u64 * k as u64 + a as u64) * g_n + g as u64;
                let mut rng = experience_rng(seed, stream + index);
                let Some(d) = pick(a, &mut rng) else {
                    continue;
                };
                let mut world = scene.world(config)?;
                let trace = execute(
                    &mut world,
                    obj,
                    Vector3::new(d[0], d[1], d[2]),
                    &scene.settings,
                    &mut rng,
                )?;
                let (added, removed) = effect(&trace.before, &trace.after);
                let mut predict = match calibrate.as_mut() {
                    Some((planner, cal)) => {
                        let state = planner.state(&trace.before)?;
                        let ga = planner
                            .symbols
                            .object(&scene.objects[obj].name)
                            .and_then(|o| planner.grounding.action_of(a, o));
                        Some((planner, cal, state, ga))
                    }
                    None => None,
                };
                for (c, case) in cases.iter().enumerate() {
                    if case.config == config {
                        let list = if case.becomes { &added } else { &removed };
                        let happened = list.contains(&case.atom);
                        done[c] |= happened;
                        if let Some((planner, cal, state, ga)) = predict.as_mut() {
                            let p = match *ga {
                                Some(ga) => {
                                    predicted_change(planner, state, ga, &case.atom, case.becomes)
                                }
                                None => 0.0,
                            };
                            cal.push(p, happened);
                        }
                    }
                }
            }
        }
    }
    Ok(done)
}

/// The fraction of cases done (0 without cases).
fn success(done: &[bool]) -> f64 {
    if done.is_empty() {
        return 0.0;
    }
    done.iter().filter(|&&d| d).count() as f64 / done.len() as f64
}

/// A case as [`CaseResult::case`] names it.
pub fn case_name(scene: &Scene, case: &Case) -> String {
    let config = scene.configs.get(case.config).map_or("?", String::as_str);
    let sign = if case.becomes { '+' } else { '-' };
    format!("{config}: {sign}{}", case.atom)
}

/// The joint a goal opens (`Some(("jointOpen", "o2"))`-style) or closes.
fn goal_joint(goal: &Conjunction, pred: SimPredicate) -> Option<String> {
    goal.literals.iter().find_map(|l| {
        (l.positive && l.atom.predicate.node == pred.name())
            .then(|| match l.atom.args.first() {
                Some(Term::Const(o)) => Some(o.node.clone()),
                _ => None,
            })
            .flatten()
    })
}

/// The planning test's task sequences, as indices into `scenario.tasks`.
pub fn task_sequences(scenario: &Scenario) -> Vec<Vec<usize>> {
    let mut used = vec![false; scenario.tasks.len()];
    let mut out = Vec::new();
    for (i, t) in scenario.tasks.iter().enumerate() {
        if used[i] {
            continue;
        }
        used[i] = true;
        let mut seq = vec![i];
        if let Some(o) = goal_joint(&t.goal, SimPredicate::JointOpen) {
            let partner = scenario.tasks.iter().enumerate().find(|(j, u)| {
                !used[*j]
                    && goal_joint(&u.goal, SimPredicate::JointClosed).as_deref() == Some(o.as_str())
            });
            if let Some((j, _)) = partner {
                used[j] = true;
                seq.push(j);
            }
        }
        out.push(seq);
    }
    out
}

/// The tests of `model` on its scenario. `clusters[k]`: the commanded directions of the
/// experiences of model action k (model order), for the distribution test.
pub fn evaluate(
    scene: &Scene,
    scenario: &Scenario,
    domain: &Domain,
    model: &Model,
    clusters: Option<&[Vec<[f64; 3]>]>,
    params: &EvalParams,
) -> miette::Result<Scores> {
    let seed = params.seed;
    let cases = cases(scene)?;
    let k = model.actions.len();
    let planner = planner_for(model, domain, scene)?;
    let mut calibration = Calibration::default();
    let mut predictor = planner.clone();
    let centroid_done = one_action_test(
        scene,
        &cases,
        k,
        seed,
        0,
        Some((&mut predictor, &mut calibration)),
        |a, _| {
            model.actions[a]
                .direction
                .as_ref()
                .map(|d| d.node.map(|r| r.get()))
        },
    )?;
    let centroid = success(&centroid_done);
    let centroid_cases = cases
        .iter()
        .zip(&centroid_done)
        .map(|(c, &success)| CaseResult {
            case: case_name(scene, c),
            success,
        })
        .collect();
    let distribution = match clusters {
        Some(cl) => Some(
            one_action_test(scene, &cases, k, seed, 1 << 62, None, |a, rng| {
                let members = cl.get(a)?;
                (!members.is_empty()).then(|| members[rng.random_range(0..members.len())])
            })
            .map(|done| success(&done))?,
        ),
        None => None,
    };
    let dirs = directions(model);
    let setting = planning::Setting {
        scene,
        scenario,
        planner: &planner,
        directions: &dirs,
        prada: params.prada,
    };
    let (planning, tasks, episodes) =
        planning::planning_test(&setting, seed, params.planning_reps)?;
    Ok(Scores {
        centroid,
        centroid_cases,
        distribution,
        planning,
        cases: cases.len(),
        tasks,
        planning_reps: params.planning_reps,
        calibration,
        episodes,
    })
}
