//! The physics-backed executor, above `plan`, `ppddl` and `sim` (it uses them): plans
//! executed in the simulator: plan with PRADA, execute the first action `ck(o)` as
//! centroid k applied to o (with the scenario's direction noise), abstract the observed
//! state, replan, until the goal holds or the action limit is reached. Also the bridges
//! from a simulated scene to a planner ([`planner_for`]) and to a PPDDL task
//! ([`scene_task`]).

use nalgebra::Vector3;
use rand::Rng;

use crate::plan::{GLit, Planner, PradaParams, plan};
use crate::ppddl::PpddlTask;
use crate::sim::{Scene, SimError, World, effect, execute, relational_state};
use crate::syntax::Diagnostics;
use crate::syntax::ast::{Conjunction, Domain, Model};

/// A planner for `model` over the scene's objects; actions apply to its graspable ones.
pub fn planner_for(model: &Model, domain: &Domain, scene: &Scene) -> Result<Planner, Diagnostics> {
    let objects: Vec<&str> = scene.objects.iter().map(|o| o.name.as_str()).collect();
    let graspable: Vec<&str> = scene
        .graspable()
        .into_iter()
        .map(|i| scene.objects[i].name.as_str())
        .collect();
    Planner::new(model, domain, &objects, &graspable)
}

/// The learned directions by rule-set index (`None`: an action without a direction).
pub fn directions(model: &Model) -> Vec<Option<Vector3<f64>>> {
    model
        .actions
        .iter()
        .map(|a| {
            a.direction
                .as_ref()
                .map(|d| Vector3::from(d.node.map(|r| r.get())))
        })
        .collect()
}

/// One executed step.
#[derive(Clone, Debug, PartialEq)]
pub struct Executed {
    /// `c3(o3)`.
    pub action: String,
    /// The planner's probability that the goal holds after this step.
    pub predicted_goal: f64,
    /// The plan's value when this step was chosen.
    pub value: f64,
    /// Atoms that became true and false.
    pub added: Vec<String>,
    /// Atoms that became false.
    pub removed: Vec<String>,
}

/// A task planned and executed step by step.
#[derive(Clone, Debug, PartialEq)]
pub struct Execution {
    /// The executed steps.
    pub steps: Vec<Executed>,
    /// Whether the goal held at the end.
    pub reached: bool,
    /// Whether planning stopped because no plan had any value.
    pub gave_up: bool,
}

/// Plans and acts in `world` until `goal` holds, at most `max_actions` actions.
/// `directions[k]` is learned action k's direction (`None`: it cannot be executed).
pub fn plan_and_execute(
    planner: &mut Planner,
    world: &mut World<'_>,
    goal: &[GLit],
    directions: &[Option<Vector3<f64>>],
    max_actions: usize,
    params: &PradaParams,
    rng: &mut impl Rng,
) -> Result<Execution, crate::sim::SimError> {
    let mut out = Execution {
        steps: Vec::new(),
        reached: false,
        gave_up: false,
    };
    for step in 0..max_actions {
        let atoms = relational_state(world);
        let Ok(state) = planner.state(&atoms) else {
            break;
        };
        if goal
            .iter()
            .all(|&(a, positive)| state.holds(planner.grounding.atoms[a]) == positive)
        {
            out.reached = true;
            return Ok(out);
        }
        let horizon = params.horizon.min(max_actions - step).max(1);
        let p = plan(
            &planner.grounding,
            &planner.belief(&state),
            goal,
            &PradaParams {
                horizon,
                seed: params.seed.wrapping_add(step as u64),
                ..*params
            },
        );
        let Some(first) = p.steps.first() else {
            out.gave_up = true;
            break;
        };
        let ga = &planner.grounding.actions[first.action];
        let Some(dir) = directions.get(ga.action).copied().flatten() else {
            out.gave_up = true;
            break;
        };
        let name = planner.symbols.object_name(ga.object).to_string();
        let obj = world.scene().object_index(&name)?;
        let trace = execute(world, obj, dir, &world.scene().settings.clone(), rng)?;
        let (added, removed) = effect(&trace.before, &trace.after);
        out.steps.push(Executed {
            action: planner.describe(first.action),
            predicted_goal: first.goal,
            value: p.value,
            added,
            removed,
        });
    }
    let atoms = relational_state(world);
    if let Ok(state) = planner.state(&atoms) {
        out.reached = goal
            .iter()
            .all(|&(a, positive)| state.holds(planner.grounding.atoms[a]) == positive);
    }
    Ok(out)
}

/// Scenario task `name` of `scene` as a PPDDL task: its objects, the graspable ones and
/// the settled state of configuration `config` (an index into the scene's
/// configurations).
pub fn scene_task(
    scene: &Scene,
    name: &str,
    config: usize,
    goal: Conjunction,
    max_actions: usize,
) -> Result<PpddlTask, SimError> {
    let world = scene.world(config)?;
    Ok(PpddlTask {
        name: name.to_string(),
        objects: scene.objects.iter().map(|o| o.name.clone()).collect(),
        graspable: scene
            .graspable()
            .into_iter()
            .map(|i| scene.objects[i].name.clone())
            .collect(),
        atoms: relational_state(&world),
        goal,
        max_actions,
    })
}
