//! `capel render SCENARIO [--config NAME] [--model M.rules] -o scene.png|svg`: front and
//! top views of the scene's colliders, so a person can see the cabinet they wrote, and
//! with a model each learned action's direction as an arrow at every graspable object.

use std::path::PathBuf;

use capel::load::load_model;
use capel::sim::{Arrow, render};

use super::scene::load_scene;
use super::shared::DomainArg;

/// Draw the scene's colliders (front and top views) to a `.png` or `.svg`.
#[derive(clap::Args)]
#[command(
    after_help = "Examples:\n  capel render domains/furniture/latches.scenario --config closed -o latches.svg\n  capel render domains/furniture/latches.scenario --model latches.rules -o actions.png"
)]
pub struct Args {
    /// The scenario to draw.
    pub scenario: PathBuf,
    /// The configuration to draw (default: the scenario's first).
    #[arg(long)]
    pub config: Option<String>,
    /// A model whose learned directions are drawn as labelled arrows (`c3`) at each
    /// graspable object, each in that object's frame.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// The image to write; its extension (`.png` or `.svg`) chooses the format.
    #[arg(short = 'o', long)]
    pub output: PathBuf,
    #[command(flatten)]
    pub domain: DomainArg,
}

/// Draws the configuration to `--output`.
pub fn run(args: &Args) -> miette::Result<()> {
    let (_, scene) = load_scene(&args.scenario, args.domain.path())?;
    let c = match &args.config {
        Some(name) => scene.config_index(name)?,
        None => 0,
    };
    let world = scene.world(c)?;
    let mut arrows = Vec::new();
    if let Some(path) = &args.model {
        let (model, _) = load_model(path, args.domain.path())?;
        for obj in scene.graspable() {
            let from = world.grasp_point(obj);
            let rotation = world.object_rotation(obj);
            for a in &model.actions {
                let Some(d) = &a.direction else { continue };
                let d = nalgebra::Vector3::new(d.node[0].get(), d.node[1].get(), d.node[2].get());
                let w = rotation * d.normalize();
                arrows.push(Arrow {
                    from: [from.x, from.y, from.z],
                    direction: [w.x, w.y, w.z],
                    label: a.name.node.clone(),
                });
            }
        }
    }
    let name = scene.configs.get(c).map_or("", String::as_str);
    render(
        &world,
        &format!("{} — {name}", scene.name),
        &arrows,
        &args.output,
    )?;
    eprintln!("wrote `{}`", args.output.display());
    Ok(())
}
