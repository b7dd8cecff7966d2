//! `capel plan MODEL.rules SCENARIO (--task NAME | --goal G) [--from CONFIG] [--execute]`:
//! a PRADA plan from a scenario configuration and, with `--execute`, its execution in
//! the simulator with replanning after every step; `capel plan --replay RUN.json` reruns
//! the planning episodes a `capel eval` run file recorded and checks their outcome.

use std::path::Path;

use crate::eval::{Episode, StepRecord, TaskRecord, read_run, replay};
use crate::execute::plan_and_execute;
use crate::load::{load_model, load_scenario};
use crate::plan::{GLit, Planner, PradaParams, plan};
use crate::sim::{Scene, experience_rng, relational_state};
use crate::syntax::ast::{Conjunction, Scenario};
use crate::syntax::{
    DEFAULT_MAX_ACTIONS, Diagnostics, Problem, Span, parse_formula, print_conjunction,
};

#[derive(Clone, Debug)]
pub struct PlanArgs<'a> {
    pub model: &'a Path,
    pub scenario: &'a Path,
    pub domain: Option<&'a Path>,
    pub task: Option<&'a str>,
    pub goal: Option<&'a str>,
    pub from: Option<&'a str>,
    pub execute: bool,
    pub params: PradaParams,
    /// The direction noise is drawn from `experience_rng(params.seed, stream)`.
    pub stream: u64,
}

fn problem(code: &'static str, message: String, help: &str) -> Diagnostics {
    Problem::error(code, message, Span::default())
        .help(help)
        .into()
}

/// The start configuration, goal and action limit of a task or of `--goal`/`--from`.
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

pub use crate::eval::{directions, planner_for};

/// Runs `capel plan`; `Ok(true)` when a plan with positive value exists (or, with
/// `--execute`, when the goal was reached).
pub fn run(args: &PlanArgs<'_>) -> miette::Result<bool> {
    let (model, domain) = load_model(args.model, args.domain)?;
    let (scenario, _, _) = load_scenario(args.scenario, args.domain)?;
    let scene = Scene::load(&scenario, args.scenario)?;
    let (config, goal_conj, max_actions) = task_of(&scenario, args.task, args.goal, args.from)?;
    let mut planner = planner_for(&model, &domain, &scene)?;
    let (goal, _) = planner.goal(&goal_conj)?;
    let mut world = scene.world(scene.config_index(&config)?)?;
    let state = planner.state(&relational_state(&world))?;
    println!(
        "goal {}  from {config}  at most {max_actions} actions",
        print_conjunction(&goal_conj)
    );
    if !planner.goal_reachable(&goal, &state) {
        println!("no rule of the model can reach the goal: value 0");
        return Ok(false);
    }
    if !args.execute {
        let horizon = args.params.horizon;
        let p = plan(
            &planner.grounding,
            &planner.belief(&state),
            &goal,
            &PradaParams {
                horizon,
                ..args.params
            },
        );
        if p.steps.is_empty() {
            println!(
                "no plan reaches the goal with positive probability within {horizon} actions: value 0"
            );
            return Ok(false);
        }
        for (i, s) in p.steps.iter().enumerate() {
            println!(
                "{:>2}. {:<10} rule applies {:.3}  P(goal) {:.3}",
                i + 1,
                planner.describe(s.action),
                s.applies,
                s.goal
            );
        }
        println!("value {:.4}", p.value);
        return Ok(true);
    }
    let dirs = directions(&model);
    let mut rng = experience_rng(args.params.seed, args.stream);
    let exec = plan_and_execute(
        &mut planner,
        &mut world,
        &goal,
        &dirs,
        max_actions,
        &args.params,
        &mut rng,
    )?;
    for (i, s) in exec.steps.iter().enumerate() {
        let effect = effect_text(&s.added, &s.removed);
        println!(
            "{:>2}. {:<10} predicted P(goal) {:.3}  effect: {effect}",
            i + 1,
            s.action,
            s.predicted_goal
        );
    }
    if exec.reached {
        println!(
            "goal reached after {} action{}",
            exec.steps.len(),
            if exec.steps.len() == 1 { "" } else { "s" }
        );
    } else if exec.gave_up {
        println!("goal not reached: no plan with positive value from the state reached");
    } else {
        println!("goal not reached within {max_actions} actions");
    }
    Ok(exec.reached)
}

/// The goal literals as planner literals, for callers that build their own planner.
pub fn goal_literals(planner: &mut Planner, goal: &Conjunction) -> Result<Vec<GLit>, Diagnostics> {
    Ok(planner.goal(goal)?.0)
}

fn effect_text(added: &[String], removed: &[String]) -> String {
    let mut effect: Vec<String> = added.to_vec();
    effect.extend(removed.iter().map(|a| format!("(not {a})")));
    if effect.is_empty() {
        "none".to_string()
    } else {
        effect.join(" ")
    }
}

fn print_steps(steps: &[StepRecord]) {
    for (i, s) in steps.iter().enumerate() {
        println!(
            "      {:>2}. {:<10} effect: {}",
            i + 1,
            s.action,
            effect_text(&s.added, &s.removed)
        );
    }
}

fn status(t: &TaskRecord) -> String {
    if !t.ran {
        "not run (an earlier task failed)".to_string()
    } else if t.reached {
        format!("reached after {} actions", t.steps.len())
    } else {
        format!("not reached after {} actions", t.steps.len())
    }
}

fn outcome(e: &Episode) -> String {
    e.tasks
        .iter()
        .map(|t| format!("{} {}", t.task, status(t)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `capel plan --replay RUN.json [--rep I] [--task NAME]`: reruns the recorded planning
/// episodes (those of repetition `rep` and of the sequence holding `task`, when given),
/// prints each replayed task's steps and whether the outcome is the recorded one.
/// `Ok(true)` when every replayed episode reproduced its record.
pub fn run_replay(path: &Path, rep: Option<usize>, task: Option<&str>) -> miette::Result<bool> {
    let run = read_run(path)?;
    let replayed = replay(path, &run.replay, rep, task)?;
    println!(
        "{}: {} dataset {} {} K = {} init {}, planning {:.3} over {} repetitions",
        path.display(),
        run.scenario,
        run.dataset,
        run.strategy,
        run.k,
        run.init,
        run.planning,
        run.planning_reps
    );
    let mut same = 0;
    for r in &replayed {
        let e = &r.replayed;
        println!(
            "repetition {} from {} (--seed {} --stream {}):",
            e.rep, e.from, e.prada_seed, e.stream
        );
        for t in &e.tasks {
            println!("  {}: {}", t.task, status(t));
            print_steps(&t.steps);
        }
        if r.same() {
            same += 1;
            println!("  reproduces the recorded outcome");
        } else {
            println!(
                "  DIFFERS from the recorded outcome: {}",
                outcome(&r.recorded)
            );
        }
    }
    println!(
        "{same} of {} episodes reproduced their recorded outcome",
        replayed.len()
    );
    Ok(same == replayed.len())
}
