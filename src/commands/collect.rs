//! `capel collect SCENARIO [-n N] [--seed S] -o DATA.jsonl`: random experience, written
//! atomically as JSON Lines, with the collection's own timing on standard error.

use std::path::Path;

use crate::experience::effect_counts;
use crate::io::write_atomic;
use crate::sim::{SimError, collect};

use super::scene::load_scene;

/// Collects `n` experiences (default: the scenario's `:experiences`) of dataset `seed`
/// (default: the scenario's `:seed`) into `out`.
pub fn run(
    scenario: &Path,
    domain: Option<&Path>,
    n: Option<u64>,
    seed: Option<u64>,
    out: &Path,
) -> miette::Result<()> {
    let scene = load_scene(scenario, domain)?;
    let n = n.unwrap_or(scene.experiences);
    let seed = seed.unwrap_or(scene.seed);
    let data = collect(&scene, n, seed)?;
    let text = data.to_jsonl()?;
    write_atomic(out, text.as_bytes()).map_err(|source| SimError::Io {
        path: out.to_path_buf(),
        source,
    })?;
    let secs = data.elapsed.as_secs_f64().max(1e-9);
    let changed = data
        .experiences
        .iter()
        .filter(|e| e.before != e.after)
        .count();
    eprintln!(
        "collected {n} experiences of `{}` (seed {seed}) in {secs:.2} s on {} threads: \
         {:.0} experiences/s, {:.0} physics steps/s; {changed} changed the state; wrote `{}`",
        scene.name,
        rayon::current_num_threads(),
        n as f64 / secs,
        data.steps as f64 / secs,
        out.display()
    );
    eprintln!("effects (experiences, effect):");
    for (effect, count) in effect_counts(&data.experiences) {
        eprintln!("{count:>7}  {effect}");
    }
    Ok(())
}
