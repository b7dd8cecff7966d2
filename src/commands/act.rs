//! `capel act SCENARIO --config NAME --object O --direction X Y Z [--seed S]`: one action
//! in the simulator, its relational effect and a summary of how it ran.

use std::path::PathBuf;

use nalgebra::Vector3;

use capel::sim::{effect, execute, experience_rng};

use super::parse;
use super::scene::load_scene;
use super::shared::{DomainArg, ReportArg};
use super::support::problem;

/// Run one push/pull action in the simulator and print its effect.
#[derive(clap::Args)]
#[command(
    after_help = "Example: capel act domains/furniture/box-handle.scenario --config closed --object o3 --direction 0 0 1"
)]
pub struct Args {
    /// The scenario to act in.
    pub scenario: PathBuf,
    /// The configuration the action starts from.
    #[arg(long)]
    pub config: String,
    /// The graspable object to push or pull.
    #[arg(long)]
    pub object: String,
    /// The direction in the object's frame, e.g. `--direction 1 0 0` (finite, not zero).
    #[arg(long, required = true, num_args = 3, allow_negative_numbers = true, value_names = ["X", "Y", "Z"])]
    pub direction: Vec<f64>,
    /// Seed of the direction noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[command(flatten)]
    pub domain: DomainArg,
    #[command(flatten)]
    pub report: ReportArg,
}

/// Runs the action from `--config` on `--object`.
pub fn run(args: &Args) -> miette::Result<()> {
    let &[x, y, z] = args.direction.as_slice() else {
        return Err(problem(
            "capel::args::direction",
            format!(
                "`--direction` takes 3 numbers, not {}",
                args.direction.len()
            ),
            "pass `--direction X Y Z`, e.g. `--direction 1 0 0`",
        )
        .into());
    };
    let norm = (x * x + y * y + z * z).sqrt();
    parse::require(
        "--direction",
        format!("{x} {y} {z}"),
        norm.is_finite() && norm > 1e-9,
        "three finite numbers, not all zero",
    )?;
    let (_, scene) = load_scene(&args.scenario, args.domain.path())?;
    let c = scene.config_index(&args.config)?;
    let o = scene.object_index(&args.object)?;
    if !scene.objects[o].graspable {
        let names: Vec<&str> = scene
            .graspable()
            .into_iter()
            .map(|i| scene.objects[i].name.as_str())
            .collect();
        return Err(problem(
            "capel::act::not-graspable",
            format!(
                "object `{}` of scenario `{}` is not graspable",
                args.object, scene.name
            ),
            &format!("act on a graspable object: {}", names.join(", ")),
        )
        .into());
    }
    let mut world = scene.world(c)?;
    let mut rng = experience_rng(args.seed, 0);
    let trace = execute(
        &mut world,
        o,
        Vector3::new(x, y, z),
        &scene.settings,
        &mut rng,
    )?;
    let (added, removed) = effect(&trace.before, &trace.after);
    if args.report.json() {
        let joints: serde_json::Map<String, serde_json::Value> = trace
            .joints_before
            .iter()
            .map(|(name, &q0)| {
                let q1 = trace.joints_after.get(name).copied().unwrap_or(q0);
                (
                    name.clone(),
                    serde_json::json!({ "before": q0, "after": q1 }),
                )
            })
            .collect();
        let v = serde_json::json!({
            "scenario": scene.name,
            "config": args.config,
            "object": args.object,
            "commanded": trace.commanded,
            "executed": trace.executed,
            "noise_deg": scene.settings.noise_deg,
            "termination": trace.termination,
            "duration": trace.duration,
            "peak_force": trace.peak_force,
            "travel": trace.travel,
            "steps": trace.steps,
            "joints": joints,
            "added": added,
            "removed": removed,
        });
        outln!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
        return Ok(());
    }
    let v = |d: [f64; 3]| format!("({:.3} {:.3} {:.3})", d[0], d[1], d[2]);
    outln!(
        "scenario {}  config {}  object {}",
        scene.name,
        args.config,
        args.object
    );
    outln!(
        "direction {}  executed {}  (object frame, noise {:.1} deg)",
        v(trace.commanded),
        v(trace.executed),
        scene.settings.noise_deg
    );
    outln!(
        "ended {:?} after {:.2} s: peak force {:.1} N, grasp point travelled {:.3} m, {} physics steps",
        trace.termination,
        trace.duration,
        trace.peak_force,
        trace.travel,
        trace.steps
    );
    for (name, q0) in &trace.joints_before {
        let q1 = trace.joints_after.get(name).copied().unwrap_or(*q0);
        outln!("joint {name}: {q0:.3} -> {q1:.3}");
    }
    if added.is_empty() && removed.is_empty() {
        outln!("effect: none");
    } else {
        let mut parts: Vec<String> = added;
        parts.extend(removed.iter().map(|a| format!("(not {a})")));
        outln!("effect: (and {})", parts.join(" "));
    }
    Ok(())
}
