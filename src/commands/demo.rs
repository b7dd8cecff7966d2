//! `capel demo`: the whole pipeline on the embedded box-handle scenario. Collect
//! experience in the simulator, learn K actions with CAPEL, print the learned rules, then
//! plan and execute opening the locked, blocked door and closing and locking it again.

use std::path::Path;
use std::time::Instant;

use crate::cluster::{self, Input, Params, Strategy};
use crate::execute::plan_and_execute;
use crate::experience::to_example;
use crate::io::write_atomic;
use crate::load::{load_domain, load_scenario};
use crate::logic::{PredId, Symbols};
use crate::plan::PradaParams;
use crate::sim::{Scene, collect, experience_rng};
use crate::syntax::ast::File;
use crate::syntax::{Diagnostics, print_checked, print_conjunction};

use super::plan::{directions, planner_for, task_of};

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
];

#[derive(Clone, Debug)]
pub struct DemoArgs<'a> {
    pub seed: u64,
    pub k: usize,
    pub experiences: Option<u64>,
    /// Where to keep the dataset and the model (`data.jsonl`, `model.rules`).
    pub out: Option<&'a Path>,
}

fn io_error(path: &Path, e: std::io::Error) -> miette::Report {
    miette::miette!(
        help = "check that the directory is writable",
        "cannot write `{}`: {e}",
        path.display()
    )
}

pub fn run(args: &DemoArgs<'_>) -> miette::Result<bool> {
    let start = Instant::now();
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
    let (scenario, _, _) = load_scenario(&scenario_path, Some(&domain_path))?;
    let scene = Scene::load(&scenario, &scenario_path)?;

    // 1. Experience.
    let n = args.experiences.unwrap_or(scene.experiences);
    let data = collect(&scene, n, args.seed)?;
    let changed = data
        .experiences
        .iter()
        .filter(|e| e.before != e.after)
        .count();
    println!(
        "collected {n} experiences in the simulated box-handle scene in {:.2} s ({changed} changed the relational state)",
        data.elapsed.as_secs_f64()
    );

    // 2. CAPEL.
    let t = Instant::now();
    let mut symbols = Symbols::from_domain(&domain).map_err(|e| miette::miette!("{e}"))?;
    let mut examples = Vec::with_capacity(data.experiences.len());
    for e in &data.experiences {
        examples.push(to_example(e, &mut symbols).map_err(|e| miette::miette!("{e}"))?);
    }
    let dirs: Vec<[f64; 3]> = data.experiences.iter().map(|e| e.direction).collect();
    let types: Vec<PredId> = domain
        .types
        .iter()
        .filter_map(|t| symbols.predicate(&t.node))
        .collect();
    let template = domain
        .actions
        .first()
        .map(|a| a.name.node.clone())
        .unwrap_or_else(|| "push".into());
    let action = symbols
        .action(&template)
        .ok_or_else(|| miette::miette!("the domain has no action template"))?;
    let input = Input::new(&examples, &dirs, &symbols, action, &types);
    let params = Params {
        k: args.k,
        seed: args.seed,
        learn: crate::rules::learn::LearnParams {
            seed: args.seed,
            ..Default::default()
        },
        ..Params::default()
    };
    let c = cluster::run(&input, &params, Strategy::CapelSimul);
    let model = cluster::to_model(
        &c,
        &input,
        &params,
        Strategy::CapelSimul,
        "box-handle-demo",
        &domain.name,
        &template,
        None,
    );
    let text =
        print_checked(&File::Model(model.clone()), "model.rules").map_err(Diagnostics::from)?;
    println!(
        "learned {} actions with CAPEL (simul.) in {:.2} s, {} iterations, loss {:.3}:\n",
        args.k,
        t.elapsed().as_secs_f64(),
        c.iterations,
        c.loss.total()
    );
    println!("{text}");
    if let Some(out) = args.out {
        std::fs::create_dir_all(out).map_err(|e| io_error(out, e))?;
        let data_path = out.join("data.jsonl");
        write_atomic(&data_path, data.to_jsonl()?.as_bytes())
            .map_err(|e| io_error(&data_path, e))?;
        let model_path = out.join("model.rules");
        write_atomic(&model_path, text.as_bytes()).map_err(|e| io_error(&model_path, e))?;
        println!(
            "kept {} and {}\n",
            data_path.display(),
            model_path.display()
        );
    }

    // 3. Plan and act: open the door, then close and lock it, in one simulated world.
    let mut planner = planner_for(&model, &domain, &scene)?;
    let (config, _, _) = task_of(&scenario, Some("open-door"), None, None)?;
    let mut world = scene.world(scene.config_index(&config)?)?;
    let mut rng = experience_rng(args.seed, u64::MAX);
    let prada = PradaParams {
        seed: args.seed,
        ..PradaParams::default()
    };
    let mut all = true;
    for task in ["open-door", "close-and-lock"] {
        let (_, goal_conj, max) = task_of(&scenario, Some(task), None, None)?;
        let (goal, _) = planner.goal(&goal_conj)?;
        println!(
            "task {task}: goal {} (at most {max} actions)",
            print_conjunction(&goal_conj)
        );
        let e = plan_and_execute(
            &mut planner,
            &mut world,
            &goal,
            &directions(&model),
            max,
            &prada,
            &mut rng,
        )?;
        for (i, s) in e.steps.iter().enumerate() {
            let mut effect: Vec<String> = s.added.clone();
            effect.extend(s.removed.iter().map(|a| format!("(not {a})")));
            let effect = if effect.is_empty() {
                "nothing changed".to_string()
            } else {
                effect.join(" ")
            };
            println!(
                "  {}. {:<8} planned P(goal) {:.2}   observed: {effect}",
                i + 1,
                s.action,
                s.predicted_goal
            );
        }
        println!(
            "  {}\n",
            if e.reached {
                format!("reached after {} actions", e.steps.len())
            } else {
                "not reached".to_string()
            }
        );
        all &= e.reached;
    }
    println!("demo finished in {:.1} s", start.elapsed().as_secs_f64());
    Ok(all)
}
