//! `capel demo`: the whole pipeline on the embedded box-handle scenario. Collect
//! experience in the simulator, learn K actions with CAPEL, print the learned rules, then
//! plan and execute opening the locked, blocked door and closing and locking it again.

use std::path::{Path, PathBuf};
use std::time::Instant;

use capel::cluster::{self, LearnData, ModelName, Params, Strategy};
use capel::execute::{Execution, directions, plan_and_execute, planner_for};
use capel::experience::to_example;
use capel::load::load_domain;
use capel::logic::Symbols;
use capel::plan::{PradaParams, task_of};
use capel::sim::{Collection, Scene, collect, experience_rng};
use capel::syntax::ast::{Domain, File, Model, Scenario};
use capel::syntax::{Diagnostics, print_checked, print_conjunction};

use super::parse;
use super::shared::ModelArgs;
use super::support::write_file;

/// The files of the embedded scenario, by their path in the repository.
const FILES: &[(&str, &str)] = &[
    (
        "domains/furniture/domain.capel",
        include_str!("../../domains/furniture/domain.capel"),
    ),
    (
        "domains/furniture/box-handle.scenario",
        include_str!("../../domains/furniture/box-handle.scenario"),
    ),
    (
        "urdf/cabinet_handle.urdf",
        include_str!("../../urdf/cabinet_handle.urdf"),
    ),
    ("urdf/box.urdf", include_str!("../../urdf/box.urdf")),
    // The scenario's `plan` expectations name it; `capel check` wants it present.
    (
        "tests/fixtures/rules/box-handle-hand.rules",
        include_str!("../../tests/fixtures/rules/box-handle-hand.rules"),
    ),
    // So do the expectations that plan with the demo's own model.
    (
        "domains/furniture/snapshots/box-handle-demo.rules",
        include_str!("../../domains/furniture/snapshots/box-handle-demo.rules"),
    ),
];

/// The main job on the embedded box-handle scenario.
///
/// Collects experience, learns with CAPEL, prints the rules, plans and executes opening,
/// then closing and locking the door.
#[derive(clap::Args)]
#[command(after_help = "Example: capel demo --seed 2 -o demo-out\n\
                        Exit status: 0 the demo ran (it reports which goals were reached), 2 an error.")]
pub struct Args {
    /// Seed of the collection, the clustering and the planner.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// How many actions to learn.
    #[arg(long, default_value_t = 9)]
    pub k: usize,
    /// Experiences to collect, at least 1 (default: the scenario's 500).
    #[arg(short = 'n', long)]
    pub experiences: Option<u64>,
    /// Keep the dataset and the model in this directory (`data.jsonl`, `model.rules`).
    #[arg(short = 'o', long)]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub model: ModelArgs,
}

fn io_error(path: &Path, e: std::io::Error) -> miette::Report {
    miette::miette!(
        help = "check that the directory is writable",
        "cannot write `{}`: {e}",
        path.display()
    )
}

/// Runs the demo. Goals the learned model does not reach are reported, not an error: the
/// demo shows what the method learns, `capel test` holds expectations.
pub fn run(args: &Args) -> miette::Result<()> {
    let start = Instant::now();
    parse::positive("--k", args.k as u64)?;
    if let Some(n) = args.experiences {
        parse::positive("-n", n)?;
    }
    let dir = tempfile::tempdir().map_err(|e| io_error(Path::new("temporary directory"), e))?;
    for (rel, text) in FILES {
        let path = dir.path().join(rel);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| io_error(parent, e))?;
        }
        std::fs::write(&path, text).map_err(|e| io_error(&path, e))?;
    }
    let domain_path = dir.path().join(FILES[0].0);
    let scenario_path = dir.path().join(FILES[1].0);
    let domain = load_domain(&domain_path)?;
    let (checked, scene) = super::scene::load_scene(&scenario_path, Some(&domain_path))?;

    // 1. Experience.
    let n = args.experiences.unwrap_or(scene.experiences);
    let data = collect(&scene, n, args.seed)?;
    let changed = data
        .experiences
        .iter()
        .filter(|e| e.before != e.after)
        .count();
    outln!(
        "collected {n} experiences in the simulated box-handle scene in {:.2} s ({changed} changed the relational state)",
        data.elapsed.as_secs_f64()
    );
    // 2. CAPEL.
    let model = learn(args, &domain, &data)?;
    // 3. Plan and act.
    let (reached, tasks) = plan_and_act(args, &model, &domain, &checked.scenario, &scene)?;
    outln!(
        "demo finished in {:.1} s: {reached} of {tasks} goals reached",
        start.elapsed().as_secs_f64(),
    );
    Ok(())
}

/// Learns the demo's model with CAPEL (simul.), prints it and keeps it (with the data)
/// under `--output`.
fn learn(args: &Args, domain: &Domain, data: &Collection) -> miette::Result<Model> {
    let t = Instant::now();
    let mut symbols = Symbols::from_domain(domain)?;
    let mut examples = Vec::with_capacity(data.experiences.len());
    for e in &data.experiences {
        examples.push(to_example(e, &mut symbols)?);
    }
    let dirs: Vec<[f64; 3]> = data.experiences.iter().map(|e| e.direction).collect();
    let mut params = Params {
        k: args.k,
        seed: args.seed,
        learn: capel::rules::learn::LearnParams {
            seed: args.seed,
            ..Default::default()
        },
        ..Params::default()
    };
    args.model.apply(&mut params)?;
    let input = LearnData {
        domain,
        symbols: &symbols,
        examples: &examples,
        directions: &dirs,
    };
    let (model, c) = cluster::learn_model(
        &input,
        Strategy::CapelSimul,
        &params,
        ModelName {
            name: "box-handle-demo",
            data: None,
        },
    )?;
    let text =
        print_checked(&File::Model(model.clone()), "model.rules").map_err(Diagnostics::from)?;
    outln!(
        "learned {} actions with CAPEL (simul.) in {:.2} s, {} iterations, loss {:.3}:\n",
        args.k,
        t.elapsed().as_secs_f64(),
        c.iterations,
        c.loss.total()
    );
    outln!("{text}");
    if let Some(out) = &args.output {
        std::fs::create_dir_all(out).map_err(|e| io_error(out, e))?;
        let data_path = out.join("data.jsonl");
        write_file(&data_path, &data.to_jsonl()?)?;
        let model_path = out.join("model.rules");
        write_file(&model_path, &text)?;
        outln!(
            "kept {} and {}\n",
            data_path.display(),
            model_path.display()
        );
    }
    Ok(model)
}

/// Plans and acts: opens the door, then closes and locks it, in one simulated world.
/// The second task goes on from where the first left the door; when the first did not
/// reach its goal, the world is set to the second task's own start instead, so that its
/// goal is not reached by doing nothing. Returns the goals reached and the tasks run.
fn plan_and_act(
    args: &Args,
    model: &Model,
    domain: &Domain,
    scenario: &Scenario,
    scene: &Scene,
) -> miette::Result<(usize, usize)> {
    let mut planner = planner_for(model, domain, scene)?;
    let (config, _, _) = task_of(scenario, Some("open-door"), None, None)?;
    let mut world = scene.world(scene.config_index(&config)?)?;
    let mut rng = experience_rng(args.seed, u64::MAX);
    let prada = PradaParams {
        seed: args.seed,
        ..PradaParams::default()
    };
    let mut reached = 0;
    let tasks = ["open-door", "close-and-lock"];
    let mut previous_reached = true;
    for task in tasks {
        let (from, goal_conj, max) = task_of(scenario, Some(task), None, None)?;
        let (goal, _) = planner.goal(&goal_conj)?;
        outln!(
            "task {task}: goal {} (at most {max} actions)",
            print_conjunction(&goal_conj)
        );
        if !previous_reached {
            world = scene.world(scene.config_index(&from)?)?;
            outln!("  (the previous task did not reach its goal: starting from `{from}`)");
        }
        let e = plan_and_execute(
            &mut planner,
            &mut world,
            &goal,
            &directions(model),
            max,
            &prada,
            &mut rng,
        )?;
        print_steps(&e);
        previous_reached = e.reached;
        reached += usize::from(e.reached);
    }
    Ok((reached, tasks.len()))
}

/// One task's executed steps and whether it reached its goal.
fn print_steps(e: &Execution) {
    for (i, s) in e.steps.iter().enumerate() {
        let mut effect: Vec<String> = s.added.clone();
        effect.extend(s.removed.iter().map(|a| format!("(not {a})")));
        let effect = if effect.is_empty() {
            "nothing changed".to_string()
        } else {
            effect.join(" ")
        };
        outln!(
            "  {}. {:<8} planned P(goal) {:.2}   observed: {effect}",
            i + 1,
            s.action,
            s.predicted_goal
        );
    }
    outln!(
        "  {}\n",
        if e.reached {
            format!("reached after {} actions", e.steps.len())
        } else if e.gave_up {
            "not reached: no plan reaches the goal in the actions left".to_string()
        } else {
            "not reached".to_string()
        }
    );
}
