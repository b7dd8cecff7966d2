//! The tests of one learned model on its scenario (see the module documentation of
//! `eval`): the centroid and distribution tests, the planning test, and calibration.

use nalgebra::Vector3;
use rand::Rng;

use crate::execute::{directions, planner_for};
use crate::plan::Planner;
use crate::sim::{Scene, effect, execute, experience_rng};
use crate::syntax::ast::{Domain, Model, Scenario};

use super::calibration::{Calibration, predicted_change};
use super::cases::{Case, CaseResult, case_name, cases};
use super::episode::{Episode, PradaSettings};
use super::planning;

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
