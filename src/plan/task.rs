//! What a plan starts from: a scenario's task (start configuration, goal, action limit),
//! a planner grounded over a scene's objects, and a model's learned directions.

use crate::sim::Scene;
use crate::syntax::ast::{Conjunction, Domain, Model, Scenario};
use crate::syntax::{DEFAULT_MAX_ACTIONS, Diagnostics, Problem, Span, parse_formula};

use super::Planner;

fn problem(code: &'static str, message: String, help: &str) -> Diagnostics {
    Problem::error(code, message, Span::default())
        .help(help)
        .into()
}

/// The start configuration, goal and action limit of scenario task `task`, with `goal`
/// (formula text) and `from` (a configuration) overriding the task's. Without a task
/// the limit is [`DEFAULT_MAX_ACTIONS`] and the start the scenario's first configuration.
pub fn task_of(
    s: &Scenario,
    task: Option<&str>,
    goal: Option<&str>,
    from: Option<&str>,
) -> Result<(String, Conjunction, usize), Diagnostics> {
    let (mut config, mut g, mut max) = (None, None, DEFAULT_MAX_ACTIONS as usize);
    if let Some(name) = task {
        let t = s.task(name).ok_or_else(|| {
            let names: Vec<&str> = s.tasks.iter().map(|t| t.name.node.as_str()).collect();
            problem(
                "capel::plan::task",
                format!("scenario `{}` has no task `{name}`", s.name.node),
                &format!("its tasks are {}", names.join(", ")),
            )
        })?;
        config = Some(t.from.node.clone());
        g = Some(t.goal.clone());
        max = t.max_actions.node as usize;
    }
    if let Some(text) = goal {
        g = Some(parse_formula(text, "--goal")?);
    }
    if let Some(f) = from {
        config = Some(f.to_string());
    }
    let g = g.ok_or_else(|| {
        problem(
            "capel::plan::goal",
            "no goal given".into(),
            "pass `--task NAME` or `--goal \"(and (jointOpen o2))\"`",
        )
    })?;
    let config = config
        .or_else(|| s.configs.first().map(|c| c.name.node.clone()))
        .ok_or_else(|| {
            problem(
                "capel::plan::config",
                "no start configuration".into(),
                "pass `--from CONFIG`",
            )
        })?;
    Ok((config, g, max))
}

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

/// The learned directions by rule-set index.
pub fn directions(model: &Model) -> Vec<Option<[f64; 3]>> {
    model
        .actions
        .iter()
        .map(|a| a.direction.as_ref().map(|d| d.node.map(|r| r.get())))
        .collect()
}
