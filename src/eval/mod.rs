//! Evaluation (paper Sec. VII-3): the centroid, distribution and planning tests of one
//! learned model on its scenario ([`evaluate`]), and the sweep over scenarios, datasets,
//! strategies, K and initialisations ([`sweep`]) that hands run files to [`report`].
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
//! planned with PRADA (default settings, seed `seed`) and executed from its
//! configuration, at most its `:max-actions`; the task whose goal closes the same joint
//! (`(jointClosed o)`) then runs in the world the first left behind (opening, then
//! closing and locking the same door, as in the paper). A closing task after a failed
//! opening counts as failed; a task in no such pair runs alone from its configuration.
//! The score is the fraction of tasks whose goal was reached.

mod report;
mod sweep;

use nalgebra::Vector3;
use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::plan::{Planner, PradaParams, plan_and_execute};
use crate::sim::{Scene, SimError, World, effect, execute, experience_rng, holds};
use crate::syntax::ast::{Conjunction, Domain, Model, Scenario, Term};

pub use report::{Summary, plot_fig5, read_runs, summarise, write_reports};
pub use sweep::{RunRecord, SweepArgs, merge, run_sweep};

/// One state change to cause with a single action.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Case {
    pub config: usize,
    /// The atom that changes, as text (`"(jointOpen o2)"`).
    pub atom: String,
    /// Whether it becomes true (or false).
    pub becomes: bool,
}

/// Success rates of one model (all in [0, 1]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scores {
    pub centroid: f64,
    /// `None` when no clusters were given (a hand-written model).
    pub distribution: Option<f64>,
    pub planning: f64,
    pub cases: usize,
    pub tasks: usize,
}

fn locked(world: &World<'_>, obj: usize) -> bool {
    world.scene().locks.iter().any(|l| {
        l.object == obj
            && l.condition
                .iter()
                .all(|(positive, pred, o)| holds(world, pred, *o) == *positive)
    })
}

/// The cases of the scenario, by configuration (see the module documentation).
pub fn cases(scene: &Scene) -> Result<Vec<Case>, SimError> {
    let mut out = Vec::new();
    for config in 0..scene.configs.len() {
        let world = scene.world(config)?;
        for (i, o) in scene.objects.iter().enumerate() {
            let blocked = holds(&world, "blocked", i);
            let case = |pred: &str, becomes: bool| Case {
                config,
                atom: format!("({pred} {})", o.name),
                becomes,
            };
            if o.has_joint() && !blocked {
                if holds(&world, "jointClosed", i) && !locked(&world, i) {
                    out.push(case("jointOpen", true));
                } else if holds(&world, "jointOpen", i) {
                    out.push(case("jointClosed", true));
                }
            }
            if blocked {
                out.push(case("blocked", false));
            }
        }
    }
    Ok(out)
}

/// Executes `pick(config, k, rng)`'s direction for every configuration, action and
/// graspable object and returns the fraction of `cases` some execution caused.
fn one_action_test(
    scene: &Scene,
    cases: &[Case],
    k: usize,
    seed: u64,
    stream: u64,
    mut pick: impl FnMut(usize, &mut rand_chacha::ChaCha12Rng) -> Option<[f64; 3]>,
) -> Result<f64, SimError> {
    if cases.is_empty() {
        return Ok(0.0);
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
                for (c, case) in cases.iter().enumerate() {
                    if case.config == config {
                        let list = if case.becomes { &added } else { &removed };
                        done[c] |= list.contains(&case.atom);
                    }
                }
            }
        }
    }
    Ok(done.iter().filter(|&&d| d).count() as f64 / cases.len() as f64)
}

/// The joint a goal opens (`Some(("jointOpen", "o2"))`-style) or closes.
fn goal_joint(goal: &Conjunction, pred: &str) -> Option<String> {
    goal.literals.iter().find_map(|l| {
        (l.positive && l.atom.predicate.node == pred)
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
        if let Some(o) = goal_joint(&t.goal, "jointOpen") {
            let partner = scenario.tasks.iter().enumerate().find(|(j, u)| {
                !used[*j] && goal_joint(&u.goal, "jointClosed").as_deref() == Some(o.as_str())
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

fn planning_test(
    scene: &Scene,
    scenario: &Scenario,
    domain: &Domain,
    model: &Model,
    seed: u64,
) -> miette::Result<(f64, usize)> {
    let objects: Vec<&str> = scene.objects.iter().map(|o| o.name.as_str()).collect();
    let graspable: Vec<&str> = scene
        .graspable()
        .into_iter()
        .map(|i| scene.objects[i].name.as_str())
        .collect();
    let mut planner = Planner::new(model, domain, &objects, &graspable)?;
    let directions: Vec<Option<[f64; 3]>> = model
        .actions
        .iter()
        .map(|a| a.direction.as_ref().map(|d| d.node.map(|r| r.get())))
        .collect();
    let prada = PradaParams {
        seed,
        ..PradaParams::default()
    };
    let (mut reached, mut tasks) = (0, 0);
    for (s, seq) in task_sequences(scenario).iter().enumerate() {
        let Some(first) = seq.first().map(|&i| &scenario.tasks[i]) else {
            continue;
        };
        let mut world = scene.world(scene.config_index(&first.from.node)?)?;
        let mut rng = experience_rng(seed, u64::MAX - s as u64);
        let mut ok = true;
        for &i in seq {
            let task = &scenario.tasks[i];
            tasks += 1;
            if !ok {
                continue;
            }
            let (goal, _) = planner.goal(&task.goal)?;
            let e = plan_and_execute(
                &mut planner,
                &mut world,
                &goal,
                &directions,
                task.max_actions.node as usize,
                &prada,
                &mut rng,
            )?;
            ok = e.reached;
            reached += usize::from(ok);
        }
    }
    let rate = if tasks == 0 {
        0.0
    } else {
        reached as f64 / tasks as f64
    };
    Ok((rate, tasks))
}

/// The three tests of `model` on its scenario. `clusters[k]`: the commanded directions
/// of the experiences of model action k (model order), for the distribution test.
pub fn evaluate(
    scene: &Scene,
    scenario: &Scenario,
    domain: &Domain,
    model: &Model,
    clusters: Option<&[Vec<[f64; 3]>]>,
    seed: u64,
) -> miette::Result<Scores> {
    let cases = cases(scene)?;
    let k = model.actions.len();
    let centroid = one_action_test(scene, &cases, k, seed, 0, |a, _| {
        model.actions[a]
            .direction
            .as_ref()
            .map(|d| d.node.map(|r| r.get()))
    })?;
    let distribution = match clusters {
        Some(cl) => Some(one_action_test(
            scene,
            &cases,
            k,
            seed,
            1 << 62,
            |a, rng| {
                let members = cl.get(a)?;
                (!members.is_empty()).then(|| members[rng.random_range(0..members.len())])
            },
        )?),
        None => None,
    };
    let (planning, tasks) = planning_test(scene, scenario, domain, model, seed)?;
    Ok(Scores {
        centroid,
        distribution,
        planning,
        cases: cases.len(),
        tasks,
    })
}
