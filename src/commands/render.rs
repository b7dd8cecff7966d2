//! `capel render SCENARIO [--config NAME] -o scene.png|svg`: front and top views of the
//! scene's colliders, so a person can see the cabinet they wrote.

use std::path::Path;

use crate::sim::render;

use super::scene::load_scene;

/// Draws configuration `config` (default: the scenario's first) to `out`.
pub fn run(
    scenario: &Path,
    domain: Option<&Path>,
    config: Option<&str>,
    out: &Path,
) -> miette::Result<()> {
    let scene = load_scene(scenario, domain)?;
    let c = match config {
        Some(name) => scene.config_index(name)?,
        None => 0,
    };
    let world = scene.world(c)?;
    let name = scene.configs.get(c).map_or("", String::as_str);
    render(&world, &format!("{} — {name}", scene.name), out)?;
    eprintln!("wrote `{}`", out.display());
    Ok(())
}
