//! `capel export --ppddl MODEL.rules [--scenario S --task T] -o DIR`: the model as a
//! PPDDL domain (`DIR/domain.pddl`) and, with a task, its problem (`DIR/problem.pddl`).

use std::path::Path;

use crate::export::{ppddl_domain, ppddl_domain_name, ppddl_problem};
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
    match (scenario, task) {
        (Some(s), Some(t)) => {
            let (sc, _, _) = load_scenario(s, domain)?;
            let (config, goal, _) = task_of(&sc, Some(t), None, None)?;
            let scene = Scene::load(&sc, s)?;
            let world = scene.world(scene.config_index(&config)?)?;
            let objects: Vec<&str> = scene.objects.iter().map(|o| o.name.as_str()).collect();
            let text = ppddl_problem(
                t,
                &ppddl_domain_name(&m, &d),
                &objects,
                &relational_state(&world),
                &goal,
            );
            write("problem.pddl", &text)?;
        }
        (None, None) => {}
        _ => {
            return Err(miette::miette!(
                help = "give both `--scenario S` and `--task T`, or neither",
                "a problem needs a scenario and a task"
            ));
        }
    }
    Ok(())
}
