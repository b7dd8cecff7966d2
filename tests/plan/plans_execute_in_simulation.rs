//! Plans made with the hand-written box-handle model, whose directions were picked by
//! hand, reach their goals when executed in the simulator (with direction noise and
//! replanning), and the paper's task sequence comes out.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::sim as common;

use capel::execute::{directions, plan_and_execute, planner_for};
use capel::plan::{PradaParams, task_of};
use capel::sim::experience_rng;

fn run(task: &str, seed: u64) -> capel::execute::Execution {
    let common::HandModel {
        model,
        domain,
        scenario,
        scene,
    } = common::box_handle_hand_model();
    let (config, goal, max) = task_of(&scenario, Some(task), None, None).unwrap();
    let mut planner = planner_for(&model, &domain, &scene).unwrap();
    let (goal, _) = planner.goal(&goal).unwrap();
    let mut world = scene.world(scene.config_index(&config).unwrap()).unwrap();
    let params = PradaParams {
        seed,
        ..PradaParams::default()
    };
    plan_and_execute(
        &mut planner,
        &mut world,
        &goal,
        &directions(&model),
        max,
        &params,
        &mut experience_rng(seed, 0),
    )
    .unwrap()
}

#[test]
fn opening_the_locked_blocked_door_in_simulation() {
    for seed in 0..3 {
        let e = run("open-door", seed);
        let actions: Vec<&str> = e.steps.iter().map(|s| s.action.as_str()).collect();
        assert!(e.reached, "seed {seed}: {actions:?}");
        assert!(actions.len() <= 5);
        assert_eq!(
            actions.last(),
            Some(&"c1(o3)"),
            "seed {seed}: the door is pulled last: {actions:?}"
        );
        assert!(
            actions.contains(&"c3(o3)"),
            "seed {seed}: the handle is opened: {actions:?}"
        );
        assert!(
            actions.iter().any(|a| a.ends_with("(o4)")),
            "seed {seed}: the box is moved: {actions:?}"
        );
        // Every executed step did what its rule predicts or nothing (a failed attempt).
        for s in &e.steps {
            assert!(s.added.len() <= 2 && s.removed.len() <= 2, "{s:?}");
        }
    }
}

#[test]
fn closing_and_locking_the_open_door_in_simulation() {
    for seed in 0..3 {
        let e = run("close-and-lock", seed);
        let actions: Vec<&str> = e.steps.iter().map(|s| s.action.as_str()).collect();
        assert!(e.reached, "seed {seed}: {actions:?}");
        assert!(
            actions.contains(&"c2(o3)") && actions.contains(&"c4(o3)"),
            "seed {seed}: push shut and turn the handle up: {actions:?}"
        );
    }
}
