//! Loading a scenario file into a simulated [`Scene`], for the simulator verbs.

use std::path::Path;

use capel::load::{CheckedScenario, checked_scenario};
use capel::sim::Scene;

/// Parses, checks and binds `path` (its domain found as for `capel check`), then builds
/// and settles its scene from the binding (each URDF read once).
pub fn load_scene(path: &Path, domain: Option<&Path>) -> miette::Result<(CheckedScenario, Scene)> {
    let checked = checked_scenario(path, domain)?;
    let scene = Scene::new(&checked)?;
    Ok((checked, scene))
}

/// The settled scene of `path`, refused when a configuration does not hold through
/// settling (see `capel check --settle` and [`capel::sim::settled_scene`]).
pub fn load_settled_scene(path: &Path, domain: Option<&Path>) -> miette::Result<Scene> {
    capel::sim::settled_scene(&checked_scenario(path, domain)?)
}
