//! `capel export [--format ppddl] [--form actions|rules] MODEL.rules [--scenario S [--task T]] -o DIR`: the model as a
//! PPDDL domain (`DIR/domain.pddl`) and, with a scenario, the problem of `--task`
//! (`DIR/problem.pddl`) or of every task (`DIR/problem-<task>.pddl`).

use std::path::PathBuf;

use capel::execute::scene_task;
use capel::load::load_model;
use capel::plan::task_of;
use capel::ppddl::{PpddlForm, ppddl_domain, ppddl_domain_name, ppddl_problem};

use super::shared::DomainArg;
use super::support::write_file;

/// The formats `capel export` writes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// A PPDDL domain and problems (capel's grounding semantics, see docs/src/interop.md#interop).
    #[default]
    Ppddl,
}

/// How the PPDDL domain writes the rules (see docs/src/interop.md#ppddl-export).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportForm {
    /// One action per learned action, its rules as conditional effects (`when`).
    #[default]
    Actions,
    /// One action per rule, capel's semantics as quantified preconditions (for readers
    /// without conditional effects, such as pddlgym; large for learned models).
    Rules,
}

impl From<ExportForm> for PpddlForm {
    fn from(f: ExportForm) -> Self {
        match f {
            ExportForm::Actions => PpddlForm::Actions,
            ExportForm::Rules => PpddlForm::Rules,
        }
    }
}

/// Export a model as a PPDDL domain and problems.
///
/// With a scenario, also a problem per task, or for `--task`.
#[derive(clap::Args)]
#[command(
    after_help = "Example: capel export latches.rules --scenario domains/furniture/latches.scenario -o latches-pddl/"
)]
pub struct Args {
    /// The model to export (`-`: standard input).
    pub model: PathBuf,
    /// The format to write (PPDDL is the only one).
    #[arg(long, value_enum, default_value_t)]
    pub format: ExportFormat,
    /// How the domain writes the rules.
    #[arg(long, value_enum, default_value_t)]
    pub form: ExportForm,
    /// A scenario: also write its tasks' problems.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Only this task's problem (`DIR/problem.pddl`).
    #[arg(long, requires = "scenario")]
    pub task: Option<String>,
    /// The directory to write `domain.pddl` and the problems to.
    #[arg(short = 'o', long)]
    pub output: PathBuf,
    #[command(flatten)]
    pub domain: DomainArg,
}

/// Writes the domain and the problems.
pub fn run(args: &Args) -> miette::Result<()> {
    let (model, domain, scenario, task, out) = (
        &args.model,
        args.domain.path(),
        args.scenario.as_deref(),
        args.task.as_deref(),
        &args.output,
    );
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
        write_file(&path, text)?;
        eprintln!("wrote {}", path.display());
        Ok::<(), miette::Report>(())
    };
    write("domain.pddl", &ppddl_domain(&m, &d, args.form.into()))?;
    let Some(s) = scenario else {
        if task.is_some() {
            return Err(miette::miette!(
                help = "give the scenario that defines the task: `--scenario S --task T`",
                "a problem needs a scenario"
            ));
        }
        return Ok(());
    };
    let (checked, scene) = super::scene::load_scene(s, domain)?;
    let sc = checked.scenario;
    let names: Vec<String> = match task {
        Some(t) => vec![t.to_string()],
        None => sc.tasks.iter().map(|t| t.name.node.clone()).collect(),
    };
    for t in &names {
        let (config, goal, max_actions) = task_of(&sc, Some(t), None, None)?;
        let exported = scene_task(&scene, t, scene.config_index(&config)?, goal, max_actions)?;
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
