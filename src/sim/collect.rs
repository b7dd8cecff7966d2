//! Step three of the simulator: random data collection (paper Sec. VII-1). Each
//! experience draws a configuration, a graspable object and a direction uniform on the
//! sphere from its own ChaCha stream (seed, index), so a dataset is the same byte for byte
//! whatever the number of threads. With `:chain p` in the scenario's `(:collect ...)`, an
//! experience continues, with probability p, from the state the previous one left, so
//! intermediate states (a door left ajar) are seen as start states too. Hands
//! [`Experience`] records to the learner.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha12Rng;
use rand_distr::{Distribution, UnitSphere};
use rayon::prelude::*;

use super::controller::{Trace, execute};
use super::error::SimError;
use super::scene::Scene;
use crate::experience::Experience;

/// A collected dataset and what it cost.
#[derive(Clone, Debug)]
pub struct Collection {
    /// The experiences, in index order.
    pub experiences: Vec<Experience>,
    /// Physics steps taken by the actions (settling of configurations excluded).
    pub steps: u64,
    /// Wall time of the collection.
    pub elapsed: Duration,
}

impl Collection {
    /// One JSON object per line, in index order.
    pub fn to_jsonl(&self) -> Result<String, SimError> {
        let mut out = String::new();
        for e in &self.experiences {
            let line = serde_json::to_string(e).map_err(|e| SimError::Io {
                path: "<dataset>".into(),
                source: std::io::Error::other(e),
            })?;
            out.push_str(&line);
            out.push('\n');
        }
        Ok(out)
    }
}

/// The random stream of experience `index` of dataset `seed`.
pub fn experience_rng(seed: u64, index: u64) -> ChaCha12Rng {
    let mut rng = ChaCha12Rng::seed_from_u64(seed);
    rng.set_stream(index);
    rng
}

fn round6(x: f64) -> f64 {
    let r = (x * 1e6).round() / 1e6;
    if r == 0.0 { 0.0 } else { r }
}

/// Turns a trace into the experience record.
pub fn record(scene: &Scene, seed: u64, index: u64, trace: &Trace) -> Experience {
    let round3 = |v: [f64; 3]| v.map(round6);
    let round_map = |m: &std::collections::BTreeMap<String, f64>| {
        m.iter().map(|(k, v)| (k.clone(), round6(*v))).collect()
    };
    Experience {
        scenario: Some(scene.name.clone()),
        dataset_seed: Some(seed),
        index: Some(index),
        action: None,
        object: trace.object.clone(),
        direction: round3(trace.commanded),
        executed_direction: Some(round3(trace.executed)),
        before: trace.before.clone(),
        after: trace.after.clone(),
        joints_before: Some(round_map(&trace.joints_before)),
        joints_after: Some(round_map(&trace.joints_after)),
        termination: Some(trace.termination),
        peak_force: Some(round6(trace.peak_force)),
        extra: Default::default(),
    }
}

/// Runs experience `index` of dataset `seed`: random configuration, random graspable
/// object, direction uniform on the sphere.
pub fn run_experience(scene: &Scene, seed: u64, index: u64) -> Result<(Experience, u64), SimError> {
    let mut out = run_chain(scene, seed, index, 1)?;
    out.pop().ok_or(SimError::NoConfigs {
        scenario: scene.name.clone(),
    })
}

/// Runs experiences `start..start + len` in one world: the first from its random
/// configuration, each later one from the state the one before it left. Every experience
/// draws its configuration (used only by the first), object and direction from its own
/// stream, so its draws do not depend on where chains begin.
fn run_chain(
    scene: &Scene,
    seed: u64,
    start: u64,
    len: u64,
) -> Result<Vec<(Experience, u64)>, SimError> {
    if scene.configs.is_empty() {
        return Err(SimError::NoConfigs {
            scenario: scene.name.clone(),
        });
    }
    let graspable = scene.graspable();
    if graspable.is_empty() {
        return Err(SimError::NoGraspable {
            scenario: scene.name.clone(),
        });
    }
    let mut world = None;
    let mut out = Vec::new();
    for index in start..start + len {
        let mut rng = experience_rng(seed, index);
        let config = rng.random_range(0..scene.configs.len());
        let obj = graspable[rng.random_range(0..graspable.len())];
        let [x, y, z]: [f64; 3] = UnitSphere.sample(&mut rng);
        let world = match &mut world {
            Some(w) => w,
            None => world.insert(scene.world(config)?),
        };
        let trace = execute(world, obj, Vector3::new(x, y, z), &scene.settings, &mut rng)?;
        out.push((record(scene, seed, index, &trace), trace.steps));
    }
    Ok(out)
}

/// The chains of a dataset of `n` experiences, as (first index, length): experience i > 0
/// continues the chain of i - 1 with probability `chain`, drawn from a stream of its own
/// (`u64::MAX`), so chains are the same whatever the number of threads.
pub fn chains(n: u64, seed: u64, chain: f64) -> Vec<(u64, u64)> {
    let mut rng = experience_rng(seed, u64::MAX);
    let mut out: Vec<(u64, u64)> = Vec::new();
    for i in 0..n {
        match out.last_mut() {
            Some((_, len)) if chain > 0.0 && rng.random::<f64>() < chain => *len += 1,
            _ => out.push((i, 1)),
        }
    }
    out
}

/// Collects `n` experiences of dataset `seed` in parallel (chain by chain, see
/// `chains`) on rayon's current pool; a progress bar shows on a terminal.
pub fn collect(scene: &Scene, n: u64, seed: u64) -> Result<Collection, SimError> {
    let start = Instant::now();
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::with_draw_target(Some(n), ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    if let Ok(style) =
        ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} {per_sec} eta {eta}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_prefix(format!("collect {}", scene.name));
    let chunks: Vec<Vec<(Experience, u64)>> = chains(n, seed, scene.chain)
        .into_par_iter()
        .map(|(first, len)| {
            let r = run_chain(scene, seed, first, len);
            bar.inc(len);
            r
        })
        .collect::<Result<_, _>>()?;
    bar.finish_and_clear();
    let results: Vec<(Experience, u64)> = chunks.into_iter().flatten().collect();
    let steps = results.iter().map(|(_, s)| s).sum();
    Ok(Collection {
        experiences: results.into_iter().map(|(e, _)| e).collect(),
        steps,
        elapsed: start.elapsed(),
    })
}
