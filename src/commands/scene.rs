//! Loading a scenario file into a simulated [`Scene`], for the simulator verbs.

use std::path::Path;

use crate::load::{CheckedScenario, checked_scenario};
use crate::sim::{Scene, settle_diagnostics};

/// Parses, checks and binds `path` (its domain found as for `capel check`), then builds
/// and settles its scene from the binding (each URDF read once).
pub fn load_scene(path: &Path, domain: Option<&Path>) -> miette::Result<(CheckedScenario, Scene)> {
    let checked = checked_scenario(path, domain)?;
    let scene = Scene::new(&checked)?;
    Ok((checked, scene))
}

/// [`load_scene`], refusing a scenario with a configuration that does not hold through
/// settling (it is not what its author set; see `capel check --settle`).
pub fn load_settled_scene(path: &Path, domain: Option<&Path>) -> miette::Result<Scene> {
    let (checked, scene) = load_scene(path, domain)?;
    let settle = settle_diagnostics(&scene, &checked);
    if settle.has_errors() {
        return Err(settle.into());
    }
    Ok(scene)
}
