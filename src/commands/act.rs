//! `capel act SCENARIO --config NAME --object O --direction X Y Z [--seed S]`: one action
//! in the simulator, its relational effect and a summary of how it ran.

use std::path::Path;

use nalgebra::Vector3;

use crate::sim::{effect, execute, experience_rng};

use super::scene::load_scene;

/// Runs one action from configuration `config` on `object`, direction in the object's
/// frame; `seed` draws the direction noise.
pub fn run(
    scenario: &Path,
    domain: Option<&Path>,
    config: &str,
    object: &str,
    direction: [f64; 3],
    seed: u64,
) -> miette::Result<()> {
    let scene = load_scene(scenario, domain)?;
    let c = scene.config_index(config)?;
    let o = scene.object_index(object)?;
    let mut world = scene.world(c)?;
    let mut rng = experience_rng(seed, 0);
    let [x, y, z] = direction;
    let trace = execute(
        &mut world,
        o,
        Vector3::new(x, y, z),
        &scene.settings,
        &mut rng,
    )?;
    let (added, removed) = effect(&trace.before, &trace.after);
    let v = |d: [f64; 3]| format!("({:.3} {:.3} {:.3})", d[0], d[1], d[2]);
    println!("scenario {}  config {config}  object {object}", scene.name);
    println!(
        "direction {}  executed {}  (object frame, noise {:.1} deg)",
        v(trace.commanded),
        v(trace.executed),
        scene.settings.noise_deg
    );
    println!(
        "ended {:?} after {:.2} s: peak force {:.1} N, grasp point travelled {:.3} m, {} physics steps",
        trace.termination, trace.duration, trace.peak_force, trace.travel, trace.steps
    );
    for (name, q0) in &trace.joints_before {
        let q1 = trace.joints_after.get(name).copied().unwrap_or(*q0);
        println!("joint {name}: {q0:.3} -> {q1:.3}");
    }
    if added.is_empty() && removed.is_empty() {
        println!("effect: none");
    } else {
        let mut parts: Vec<String> = added;
        parts.extend(removed.iter().map(|a| format!("(not {a})")));
        println!("effect: (and {})", parts.join(" "));
    }
    Ok(())
}
