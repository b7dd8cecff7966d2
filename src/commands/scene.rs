//! Loading a scenario file into a simulated [`Scene`], for the simulator verbs.

use std::path::Path;

use crate::load::load_scenario;
use crate::sim::Scene;

/// Parses and checks `path` (its domain found as for `capel check`), then builds and
/// settles its scene.
pub fn load_scene(path: &Path, domain: Option<&Path>) -> miette::Result<Scene> {
    let (scenario, _, _) = load_scenario(path, domain)?;
    Ok(Scene::load(&scenario, path)?)
}
