//! Two latched cabinets share one scene. A hand-written model that reaches a knob's door
//! and the door's latch through `partOf` (derived from the URDF trees) plans and executes,
//! in the simulator, opening and then closing and locking either door.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::Path;

use capel::execute::{directions, plan_and_execute, planner_for};
use capel::load::{load_model, load_scenario};
use capel::plan::{PradaParams, task_of};
use capel::sim::{Scene, World, experience_rng, relational_state};

fn execute(
    scene: &Scene,
    scenario: &capel::syntax::ast::Scenario,
    world: &mut World<'_>,
    task: &str,
    seed: u64,
) -> capel::execute::Execution {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (model, domain) =
        load_model(&root.join("tests/fixtures/rules/latches-hand.rules"), None).unwrap();
    let (_, goal, max) = task_of(scenario, Some(task), None, None).unwrap();
    let mut planner = planner_for(&model, &domain, scene).unwrap();
    let (goal, _) = planner.goal(&goal).unwrap();
    let params = PradaParams {
        seed,
        ..PradaParams::default()
    };
    plan_and_execute(
        &mut planner,
        world,
        &goal,
        &directions(&model),
        max,
        &params,
        &mut experience_rng(seed, 1),
    )
    .unwrap()
}

#[test]
fn the_abstraction_says_which_door_each_part_belongs_to() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/furniture/latches.scenario");
    let (scenario, _, _) = load_scenario(&path, None).unwrap();
    let scene = Scene::load(&scenario, &path).unwrap();
    let atoms = relational_state(&scene.world(0).unwrap());
    for rel in [
        "(partOf o2 o1)",
        "(partOf o3 o2)",
        "(partOf o4 o2)",
        "(partOf o6 o5)",
        "(partOf o7 o6)",
        "(partOf o8 o6)",
    ] {
        assert!(atoms.contains(&rel.to_string()), "{rel} missing: {atoms:?}");
    }
    assert_eq!(atoms.iter().filter(|a| a.starts_with("(partOf")).count(), 6);
}

#[test]
fn a_relational_model_opens_closes_and_locks_both_doors() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/furniture/latches.scenario");
    let (scenario, _, _) = load_scenario(&path, None).unwrap();
    let scene = Scene::load(&scenario, &path).unwrap();
    for (open, close) in [
        ("open-first", "close-and-lock-first"),
        ("open-second", "close-and-lock-second"),
    ] {
        let mut reached = 0;
        for seed in 0..10 {
            let from = task_of(&scenario, Some(open), None, None).unwrap().0;
            let mut world = scene.world(scene.config_index(&from).unwrap()).unwrap();
            let e = execute(&scene, &scenario, &mut world, open, seed);
            let actions: Vec<&str> = e.steps.iter().map(|s| s.action.as_str()).collect();
            assert!(e.reached, "{open} seed {seed}: {actions:?}");
            reached += 1;
            // Closing and locking continues in the world the opening left.
            let e = execute(&scene, &scenario, &mut world, close, seed);
            let actions: Vec<&str> = e.steps.iter().map(|s| s.action.as_str()).collect();
            assert!(e.reached, "{close} seed {seed}: {actions:?}");
            reached += 1;
        }
        assert_eq!(reached, 20);
    }
}
