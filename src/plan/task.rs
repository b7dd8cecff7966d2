//! What a plan starts from: a scenario's task (start configuration, goal, action limit).
//! The planner over a simulated scene and a model's directions are the executor's
//! ([`crate::execute`]), which sits above `plan` and `sim`.

use crate::syntax::ast::{Conjunction, Scenario};
use crate::syntax::{DEFAULT_MAX_ACTIONS, Diagnostics, Problem, Span, parse_formula};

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
