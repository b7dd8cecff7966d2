//! `capel render SCENARIO [--config NAME] -o scene.png|svg`: front and top views of the
//! scene's colliders, so a person can see the cabinet they wrote.

use std::path::PathBuf;

use crate::sim::render;

use super::scene::load_scene;

/// Draw the scene's colliders (front and top views) to a `.png` or `.svg`.
#[derive(clap::Args)]
#[command(
    after_help = "Example: capel render domains/furniture/latches.scenario --config closed -o latches.svg"
)]
pub struct Args {
    /// The scenario to draw.
    pub scenario: PathBuf,
    /// The configuration to draw (default: the scenario's first).
    #[arg(long)]
    pub config: Option<String>,
    /// The image to write; its extension (`.png` or `.svg`) chooses the format.
    #[arg(short = 'o', long)]
    pub output: PathBuf,
    /// The scenario's domain (otherwise found by name, see README).
    #[arg(long)]
    pub domain: Option<PathBuf>,
}

/// Draws the configuration to `--output`.
pub fn run(args: &Args) -> miette::Result<()> {
    let (_, scene) = load_scene(&args.scenario, args.domain.as_deref())?;
    let c = match &args.config {
        Some(name) => scene.config_index(name)?,
        None => 0,
    };
    let world = scene.world(c)?;
    let name = scene.configs.get(c).map_or("", String::as_str);
    render(&world, &format!("{} — {name}", scene.name), &args.output)?;
    eprintln!("wrote `{}`", args.output.display());
    Ok(())
}
