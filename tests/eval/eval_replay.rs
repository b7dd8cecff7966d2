//! Planning repetitions and their replay: the hand-written box-handle model's episodes
//! (repetitions with their own seeds and noise) rerun to the same steps and outcomes; a
//! tampered record is told apart; a sweep's run file replays through
//! `capel plan --replay`, and a sequence's first task through `capel plan --execute
//! --seed --stream` with the model text the run file holds.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::Path;
use std::process::Command;

use capel::cluster::Strategy;
use capel::eval::{
    EvalParams, PradaSettings, Replay, SweepArgs, evaluate, read_run, replay, run_sweep,
};
use capel::load::{load_model, load_scenario};
use capel::sim::Scene;
use capel::syntax::{parse_model, print_model};

use crate::support::root;

#[test]
fn hand_model_episodes_replay_to_the_recorded_outcome() {
    let (model, domain) = load_model(
        &root().join("tests/fixtures/rules/box-handle-hand.rules"),
        None,
    )
    .unwrap();
    let text = print_model(&model);
    let model = parse_model(&text, "hand").unwrap();
    let path = root().join("domains/furniture/box-handle.scenario");
    let (scenario, _, _) = load_scenario(&path, None).unwrap();
    let scene = Scene::load(&scenario, &path).unwrap();
    let params = EvalParams {
        seed: 7,
        planning_reps: 3,
        prada: PradaSettings::default(),
    };
    let s = evaluate(&scene, &scenario, &domain, &model, None, &params).unwrap();
    // One episode (open, then close and lock) per repetition, each with its own seeds.
    assert_eq!(s.episodes.len(), 3);
    let seeds: Vec<(u64, u64)> = s
        .episodes
        .iter()
        .map(|e| (e.prada_seed, e.stream))
        .collect();
    assert_eq!(seeds[0], (7, u64::MAX));
    assert_eq!(seeds[1], (7 + (1 << 32), u64::MAX));
    let steps: usize = s
        .episodes
        .iter()
        .flat_map(|e| &e.tasks)
        .map(|t| t.steps.len())
        .sum();
    assert!(steps >= 3 * 2, "the hand model acts in every task: {s:?}");
    let reached = s
        .episodes
        .iter()
        .flat_map(|e| &e.tasks)
        .filter(|t| t.reached)
        .count();
    assert!((s.planning - reached as f64 / 6.0).abs() < 1e-12);

    let mut r = Replay {
        scenario: path.clone(),
        domain: None,
        model: text,
        seed: 7,
        prada: PradaSettings::default(),
        episodes: s.episodes.clone(),
    };
    let again = replay(Path::new("hand"), &r, None, None).unwrap();
    assert_eq!(again.len(), 3);
    for x in &again {
        assert!(x.same(), "{x:?}");
    }
    // Only repetition 1, selected by a task of its sequence.
    let one = replay(Path::new("hand"), &r, Some(1), Some("close-and-lock")).unwrap();
    assert_eq!(one.len(), 1);
    assert_eq!(one[0].recorded, s.episodes[1]);
    // A record that does not match what the episode does is reported as different.
    r.episodes[0].tasks[0].reached = !r.episodes[0].tasks[0].reached;
    let tampered = replay(Path::new("hand"), &r, Some(0), None).unwrap();
    assert!(!tampered[0].same());
    // An episode that does not exist is an error that names what does.
    let err = replay(Path::new("hand"), &r, Some(9), None).unwrap_err();
    assert!(format!("{err:?}").contains("repetition 9"), "{err:?}");
}

#[test]
fn a_sweep_run_file_replays_through_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let args = SweepArgs {
        scenarios: vec![root().join("domains/furniture/box-handle.scenario")],
        domain: None,
        out: out.clone(),
        datasets: 1,
        ks: vec![6],
        inits: 1,
        strategies: vec![Strategy::ActionOnly],
        experiences: Some(150),
        jobs: Some(2),
        shard: None,
        planning_reps: 2,
        final_models: capel::cluster::FinalModels::Nearest,
        final_alpha: Some(1e-5),
        semantics: capel::logic::Semantics::Pasula,
        prior: 0.0,
        planner: capel::plan::PlannerKind::default(),
    };
    assert_eq!(run_sweep(&args).unwrap(), 1);
    let file = out.join("runs/box-handle-d1-action-only-k6-i1.json");
    let run = read_run(&file).unwrap();
    assert_eq!(run.planning_reps, 2);
    assert_eq!(run.replay.episodes.len(), 2);
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert!(
        csv.lines()
            .next()
            .unwrap()
            .ends_with(",planning,planning_reps,brier,ece,calibration_n"),
        "{csv}"
    );

    let capel = env!("CARGO_BIN_EXE_capel");
    let o = Command::new(capel)
        .args(["plan", "--replay"])
        .arg(&file)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        stdout.contains("2 of 2 episodes reproduced their recorded outcome"),
        "{stdout}"
    );

    // The first task of a sequence is one `capel plan --execute` with the recorded seeds.
    let model = dir.path().join("model.rules");
    std::fs::write(&model, &run.replay.model).unwrap();
    for e in &run.replay.episodes {
        let first = &e.tasks[0];
        let o = Command::new(capel)
            .arg("plan")
            .arg(&model)
            .arg(&run.replay.scenario)
            .args(["--task", &first.task, "--execute"])
            .args(["--seed", &e.prada_seed.to_string()])
            .args(["--stream", &e.stream.to_string()])
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert_eq!(o.status.success(), first.reached, "{stdout}");
        for (i, s) in first.steps.iter().enumerate() {
            let line = format!("{:>2}. {:<10}", i + 1, s.action);
            assert!(stdout.contains(&line), "step {line:?} missing in\n{stdout}");
        }
        assert!(
            !stdout.contains(&format!("{:>2}. ", first.steps.len() + 1)),
            "more steps than recorded:\n{stdout}"
        );
    }
}
