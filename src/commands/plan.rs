//! `capel plan MODEL.rules SCENARIO (--task NAME | --goal G) [--from CONFIG] [--execute]`:
//! a PRADA plan from a scenario configuration and, with `--execute`, its execution in
//! the simulator with replanning after every step; `capel plan --replay RUN.json` reruns
//! the planning episodes a `capel eval` run file recorded and checks their outcome.

use std::path::{Path, PathBuf};

use capel::eval::{Episode, StepRecord, TaskRecord, read_run, replay};
use capel::execute::{Execution, directions, plan_and_execute, planner_for};
use capel::load::load_model;
use capel::plan::{Belief, GLit, Planner, PradaParams, plan, task_of};
use capel::sim::{experience_rng, relational_state};
use capel::syntax::print_conjunction;

use super::parse;
use super::shared::{DomainArg, PlannerArg, ReportArg};
use super::support::problem;

/// Plan with a model from a scenario configuration (PRADA).
///
/// `--execute` runs the plan in the simulator, replanning after every step.
/// `--replay RUN.json` reruns the planning episodes of a `capel eval` run file.
#[derive(clap::Args)]
#[command(after_help = "Examples:\n  \
    capel plan latches.rules domains/furniture/latches.scenario --task open-first --execute\n  \
    capel plan model.rules domains/furniture/box-handle.scenario --goal \"(and (jointOpen o2))\" --from closed\n  \
    capel plan --replay sweep/runs/box-handle-d1-capel-simul-k9-i1.json --rep 0\n\
    Exit status: 0 a plan with positive value (with --execute: the goal reached; with --replay: \
    every episode reproduced), 1 not, 2 an error.")]
pub struct Args {
    /// The model to plan with (`-`: standard input).
    #[arg(required_unless_present = "replay")]
    pub model: Option<PathBuf>,
    /// The scenario whose configuration the plan starts from.
    #[arg(required_unless_present = "replay")]
    pub scenario: Option<PathBuf>,
    /// A task of the scenario (start configuration, goal, action limit).
    #[arg(long)]
    pub task: Option<String>,
    /// A goal such as "(and (jointOpen o2))" (overrides the task's).
    #[arg(long)]
    pub goal: Option<String>,
    /// The start configuration (overrides the task's).
    #[arg(long)]
    pub from: Option<String>,
    /// Execute the plan in the simulator, replanning after every step up to the task's
    /// action limit.
    #[arg(long)]
    pub execute: bool,
    /// Seed of PRADA's samples and of the direction noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// How many actions PRADA looks ahead (at least 1).
    #[arg(long, default_value_t = 5)]
    pub horizon: usize,
    /// PRADA's sampled action sequences per decision (at least 1).
    #[arg(long, default_value_t = 500)]
    pub samples: usize,
    /// Discount of later rewards, in (0, 1].
    #[arg(long, default_value_t = 0.95)]
    pub discount: f64,
    /// A-PRADA: drop actions that do not add to the plan's value.
    #[arg(long)]
    pub shorten: bool,
    #[command(flatten)]
    pub planner: PlannerArg,
    /// The direction noise's stream: noise is drawn from `experience_rng(seed, stream)`.
    #[arg(long, default_value_t = 0)]
    pub stream: u64,
    /// Rerun the planning episodes of a run file (`capel eval`'s `runs/*.json`), with
    /// its model, scenario, seeds and PRADA settings.
    #[arg(long, conflicts_with_all = ["model", "scenario", "goal", "from", "execute"])]
    pub replay: Option<PathBuf>,
    /// With `--replay`: only this repetition (0-based).
    #[arg(long, requires = "replay")]
    pub rep: Option<usize>,
    #[command(flatten)]
    pub domain: DomainArg,
    #[command(flatten)]
    pub report: ReportArg,
}

impl Args {
    /// PRADA's settings, each number checked.
    fn prada(&self) -> Result<PradaParams, capel::syntax::Diagnostics> {
        parse::require(
            "--discount",
            self.discount,
            self.discount > 0.0 && self.discount <= 1.0,
            "a number in (0, 1]",
        )?;
        parse::positive("--samples", self.samples as u64)?;
        parse::positive("--horizon", self.horizon as u64)?;
        Ok(PradaParams {
            discount: self.discount,
            horizon: self.horizon,
            samples: self.samples,
            seed: self.seed,
            shorten: self.shorten,
            planner: self.planner.planner,
        })
    }
}

/// Runs `capel plan` or `capel plan --replay`.
pub fn run(args: &Args) -> miette::Result<bool> {
    if let Some(path) = &args.replay {
        return run_replay(path, args.rep, args.task.as_deref());
    }
    let (Some(model), Some(scenario)) = (&args.model, &args.scenario) else {
        return Err(problem(
            "capel::plan::args",
            "`capel plan` needs a model and a scenario".into(),
            "pass `MODEL SCENARIO`, or `--replay RUN.json`",
        )
        .into());
    };
    let params = args.prada()?;
    let (model_ast, domain) = load_model(model, args.domain.path())?;
    let (checked, scene) = super::scene::load_scene(scenario, args.domain.path())?;
    let scenario_ast = checked.scenario;
    let (config, goal_conj, max_actions) = task_of(
        &scenario_ast,
        args.task.as_deref(),
        args.goal.as_deref(),
        args.from.as_deref(),
    )?;
    let mut planner = planner_for(&model_ast, &domain, &scene)?;
    let (goal, _) = planner.goal(&goal_conj)?;
    let mut world = scene.world(scene.config_index(&config)?)?;
    let state = planner.state(&relational_state(&world))?;
    let mut report = Report {
        json: args.report.json(),
        value: serde_json::json!({
            "goal": print_conjunction(&goal_conj),
            "from": config,
            "max_actions": max_actions,
        }),
    };
    report.line(format!(
        "goal {}  from {config}  at most {max_actions} actions",
        print_conjunction(&goal_conj)
    ));
    if !planner.goal_reachable(&goal, &state) {
        report.line("no rule of the model can reach the goal: value 0".into());
        report.set("reachable", false.into());
        report.set("value", 0.0.into());
        return Ok(report.finish(false));
    }
    report.set("reachable", true.into());
    if !args.execute {
        let belief = planner.belief(&state);
        return Ok(plan_only(&planner, &belief, &goal, &params, report));
    }
    let dirs = directions(&model_ast);
    let mut rng = experience_rng(params.seed, args.stream);
    let exec = plan_and_execute(
        &mut planner,
        &mut world,
        &goal,
        &dirs,
        max_actions,
        &params,
        &mut rng,
    )?;
    Ok(report_execution(&exec, max_actions, report))
}

/// `capel plan` without `--execute`: the first plan from `belief`, and how many ground
/// actions can matter to the goal.
fn plan_only(
    planner: &Planner,
    belief: &Belief,
    goal: &[GLit],
    params: &PradaParams,
    mut report: Report,
) -> bool {
    let horizon = params.horizon;
    let live = planner.grounding.live(&belief.0);
    let relevant = capel::plan::relevant(&live, belief, goal)
        .iter()
        .filter(|&&r| r)
        .count();
    report.line(format!(
        "{relevant} of {} ground actions can matter to the goal; planner {}",
        live.actions.len(),
        params.planner.name()
    ));
    report.set("relevant_actions", relevant.into());
    report.set("ground_actions", live.actions.len().into());
    let p = plan(&planner.grounding, belief, goal, params);
    if p.steps.is_empty() {
        report.line(format!(
            "no plan reaches the goal with positive probability within {horizon} actions: value 0"
        ));
        report.set("steps", serde_json::json!([]));
        report.set("value", 0.0.into());
        return report.finish(false);
    }
    let mut steps = Vec::new();
    for (i, s) in p.steps.iter().enumerate() {
        let action = planner.describe(s.action);
        report.line(format!(
            "{:>2}. {:<10} rule applies {:.3}  P(goal) {:.3}",
            i + 1,
            action,
            s.applies,
            s.goal
        ));
        steps.push(serde_json::json!({ "action": action, "applies": s.applies, "goal": s.goal }));
    }
    report.line(format!("value {:.4}", p.value));
    report.set("steps", steps.into());
    report.set("value", p.value.into());
    report.finish(true)
}

/// `capel plan --execute`: the executed steps and whether the goal was reached.
fn report_execution(exec: &Execution, max_actions: usize, mut report: Report) -> bool {
    let mut steps = Vec::new();
    for (i, s) in exec.steps.iter().enumerate() {
        report.line(format!(
            "{:>2}. {:<10} predicted P(goal) {:.3}  effect: {}",
            i + 1,
            s.action,
            s.predicted_goal,
            effect_text(&s.added, &s.removed)
        ));
        steps.push(serde_json::json!({
            "action": s.action,
            "predicted_goal": s.predicted_goal,
            "added": s.added,
            "removed": s.removed,
        }));
    }
    report.line(if exec.reached {
        format!(
            "goal reached after {} action{}",
            exec.steps.len(),
            if exec.steps.len() == 1 { "" } else { "s" }
        )
    } else if exec.gave_up {
        "goal not reached: no plan with positive value from the state reached".into()
    } else {
        format!("goal not reached within {max_actions} actions")
    });
    report.set("steps", steps.into());
    report.set("reached", exec.reached.into());
    report.set("gave_up", exec.gave_up.into());
    report.finish(exec.reached)
}

/// `capel plan`'s report: lines as they come (text) or one JSON object at the end.
struct Report {
    json: bool,
    value: serde_json::Value,
}

impl Report {
    fn line(&self, text: String) {
        if !self.json {
            outln!("{text}");
        }
    }

    fn set(&mut self, key: &str, v: serde_json::Value) {
        if let Some(o) = self.value.as_object_mut() {
            o.insert(key.to_string(), v);
        }
    }

    fn finish(mut self, ok: bool) -> bool {
        if self.json {
            self.set("ok", ok.into());
            outln!(
                "{}",
                serde_json::to_string_pretty(&self.value).unwrap_or_default()
            );
        }
        ok
    }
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
        outln!(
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
    outln!(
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
        outln!(
            "repetition {} from {} (--seed {} --stream {}):",
            e.rep,
            e.from,
            e.prada_seed,
            e.stream
        );
        for t in &e.tasks {
            outln!("  {}: {}", t.task, status(t));
            print_steps(&t.steps);
        }
        if r.same() {
            same += 1;
            outln!("  reproduces the recorded outcome");
        } else {
            outln!(
                "  DIFFERS from the recorded outcome: {}",
                outcome(&r.recorded)
            );
        }
    }
    outln!(
        "{same} of {} episodes reproduced their recorded outcome",
        replayed.len()
    );
    Ok(same == replayed.len())
}
