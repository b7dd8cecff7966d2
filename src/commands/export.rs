//! `capel export --ppddl MODEL.rules [--scenario S [--task T]] -o DIR`: the model as a
//! PPDDL domain (`DIR/domain.pddl`) and, with a scenario, the problem of `--task`
//! (`DIR/problem.pddl`) or of every task (`DIR/problem-<task>.pddl`).

use std::path::Path;

use crate::export::{Task, ppddl_domain, ppddl_domain_name, ppddl_problem};
use crate::io::write_atomic;
use crate::load::{load_model, load_scenario};
use crate::sim::{Scene, relational_state};

use super::plan::task_of;

pub fn run(
    model: &Path,
    domain: Option<&Path>,
    scenario: Option<&Path>,
    task: Option<&str>,
    out: &Path,
) -> miette::Result<()> {
    let (m, d) = load_model(model, domain)?;
    std::fs::create_dir_all(out).map_err(|e| {
        miette::miette!(
            help = "check the path",
            "cannot create `{}`: {e}",
            out.display()
        )
    })?;
    let write = |name: &str, text: &str| {
        let path = out.join(name);
        write_atomic(&path, text.as_bytes()).map_err(|e| {
            miette::miette!(
                help = "check that the directory is writable",
                "cannot write `{}`: {e}",
                path.display()
            )
        })?;
        eprintln!("wrote {}", path.display());
        Ok::<(), miette::Report>(())
    };
    write("domain.pddl", &ppddl_domain(&m, &d))?;
    let Some(s) = scenario else {
        if task.is_some() {
            return Err(miette::miette!(
                help = "give the scenario that defines the task: `--scenario S --task T`",
                "a problem needs a scenario"
            ));
        }
        return Ok(());
    };
    let (sc, _, _) = load_scenario(s, domain)?;
    let scene = Scene::load(&sc, s)?;
    let names: Vec<String> = match task {
        Some(t) => vec![t.to_string()],
        None => sc.tasks.iter().map(|t| t.name.node.clone()).collect(),
    };
    for t in &names {
        let (config, goal, max_actions) = task_of(&sc, Some(t), None, None)?;
        let world = scene.world(scene.config_index(&config)?)?;
        let exported = Task {
            name: t.clone(),
            objects: scene.objects.iter().map(|o| o.name.clone()).collect(),
            graspable: scene
                .graspable()
                .into_iter()
                .map(|i| scene.objects[i].name.clone())
                .collect(),
            atoms: relational_state(&world),
            goal,
            max_actions,
        };
        let file = if task.is_some() {
            "problem.pddl".to_string()
        } else {
            format!("problem-{t}.pddl")
        };
        write(
            &file,
            &ppddl_problem(&exported, &d, &ppddl_domain_name(&m, &d)),
        )?;
    }
    Ok(())
}
