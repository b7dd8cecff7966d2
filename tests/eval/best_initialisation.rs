//! `summary.md`'s best-initialisation table: per dataset the best init's planning, a
//! dataset counted as solved only when some init reached the goal in every episode.

#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

use capel::eval::{RunRecord, best_inits};

fn run(strategy: &str, k: usize, dataset: u64, init: u64, planning: f64) -> RunRecord {
    let bin = serde_json::json!({"n": 0, "predicted": 0.0, "observed": 0});
    let json = serde_json::json!({
        "scenario": "box-handle", "dataset": dataset, "strategy": strategy, "k": k,
        "init": init, "loss": 0.0, "loss_action": 0.0, "loss_likelihood": 0.0,
        "loss_penalty": 0.0, "loss_eff": 0.0, "iterations": 0, "centroid": 1.0,
        "distribution": 1.0, "planning": planning, "planning_reps": 4, "brier": 0.0,
        "ece": 0.0, "calibration": {"bins": vec![bin; 10], "squared_error": 0.0},
        "learn_seconds": 0.0, "eval_seconds": 0.0,
        "replay": {"scenario": "s", "domain": null, "model": "", "seed": 1,
                   "prada": {"discount": 0.95, "horizon": 5, "samples": 500, "shorten": false},
                   "episodes": []}
    });
    serde_json::from_value(json).unwrap()
}

#[test]
fn best_initialisation_per_dataset() {
    let runs = vec![
        run("capel-simul", 9, 1, 1, 0.5),
        run("capel-simul", 9, 1, 2, 1.0),
        run("capel-simul", 9, 2, 1, 0.75),
        run("capel-simul", 9, 2, 2, 0.25),
        run("capel-simul", 5, 1, 1, 0.875),
        run("random", 9, 1, 1, 1.0),
    ];
    let best = best_inits(&runs);
    let row = |s: &str, k: usize| best.iter().find(|b| b.strategy == s && b.k == k).unwrap();
    let simul9 = row("capel-simul", 9);
    assert_eq!((simul9.datasets, simul9.solved), (2, 1));
    assert!((simul9.best_planning - 0.875).abs() < 1e-12);
    let simul5 = row("capel-simul", 5);
    assert_eq!((simul5.datasets, simul5.solved), (1, 0));
    assert!((simul5.best_planning - 0.875).abs() < 1e-12);
    assert_eq!(row("random", 9).solved, 1);
    assert_eq!(best.len(), 3);
}
