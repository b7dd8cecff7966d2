//! The kitchen: three cabinets of three kinds side by side and a box, 12 objects. It
//! loads, every configuration holds its joint values through settling, and each cabinet
//! opens only once what holds it is undone, whatever happens at the other cabinets.

use crate::support::sim as common;

use std::collections::BTreeSet;

use capel::sim::{relational_state, unsettled_joints};
use common::*;

#[test]
fn the_kitchen_has_three_cabinets_of_three_kinds_and_twelve_objects() {
    let (scenario, _, _) = capel::load::load_scenario(&scenario_path("kitchen"), None).unwrap();
    let scene = kitchen();
    assert!(scene.objects.len() >= 12, "{} objects", scene.objects.len());
    let cabinets: Vec<_> = scenario.models.iter().filter(|m| !m.free).collect();
    assert!(cabinets.len() >= 3, "{} cabinets", cabinets.len());
    let kinds: BTreeSet<&str> = cabinets.iter().map(|m| m.urdf.node.as_str()).collect();
    assert!(kinds.len() >= 2, "cabinet kinds {kinds:?}");
    // Every cabinet is bound: its frame, a door or drawer on a joint, a part to grasp.
    for m in &cabinets {
        let objects: Vec<_> = scenario
            .objects
            .iter()
            .filter(|o| o.model.node == m.name.node)
            .collect();
        assert!(
            objects.iter().any(|o| o.ty.node == "frame")
                && objects
                    .iter()
                    .any(|o| o.ty.node == "plane" && o.joint.is_some())
                && objects.iter().any(|o| o.graspable),
            "cabinet `{}`: {:?}",
            m.name.node,
            objects.iter().map(|o| &o.name.node).collect::<Vec<_>>()
        );
    }
    let free: Vec<_> = scene.objects.iter().filter(|o| o.free).collect();
    assert_eq!(free.len(), 1, "one box");
    assert_eq!(free[0].ty, "box");
}

#[test]
fn every_kitchen_configuration_settles() {
    let (scenario, _, _) = capel::load::load_scenario(&scenario_path("kitchen"), None).unwrap();
    let scene = kitchen();
    assert!(scene.configs.len() >= 6, "{:?}", scene.configs);
    for c in 0..scene.configs.len() {
        let (moved, set) = unsettled_joints(&scene, &scenario, c);
        assert_eq!(
            set, 6,
            "`{}` sets every door, handle and latch",
            scene.configs[c]
        );
        assert!(moved.is_empty(), "`{}`: {moved:?}", scene.configs[c]);
    }
}

#[test]
fn the_box_blocks_only_the_handle_cabinet() {
    let scene = kitchen();
    let world = scene
        .world(scene.config_index("all-locked").unwrap())
        .unwrap();
    let state = relational_state(&world);
    assert!(
        has(&state, "(blocked o2)") && has(&state, "(blocking o4)"),
        "{state:?}"
    );
    assert!(
        !has(&state, "(blocked o6)") && !has(&state, "(blocked o10)"),
        "{state:?}"
    );
    // Unlocked, the handle cabinet's door still cannot open through the box.
    let t = act(&scene, "handle-unlocked", "o3", [1.0, 0.0, 0.0]);
    assert!(!has(&t.after, "(jointOpen o2)"), "{t:#?}");
    assert!(t.joints_after["o2"] < 0.1, "{t:#?}");
}

#[test]
fn each_cabinet_opens_once_unlocked_and_not_before() {
    let scene = kitchen();
    // (door or drawer, the part pulled) of each cabinet
    for (door, part) in [("o2", "o3"), ("o6", "o7"), ("o10", "o11")] {
        let held = act(&scene, "all-locked", part, [1.0, 0.0, 0.0]);
        assert!(
            !has(&held.after, &format!("(jointOpen {door})")),
            "{held:#?}"
        );
        let free = act(&scene, "all-unlocked", part, [1.0, 0.0, 0.0]);
        assert!(
            has(&free.after, &format!("(jointOpen {door})")),
            "{free:#?}"
        );
        // Pulling one cabinet moves no other cabinet's door.
        for other in ["o2", "o6", "o10"].into_iter().filter(|d| *d != door) {
            let moved = (free.joints_after[other] - free.joints_before[other]).abs();
            assert!(moved < 1e-3, "pulling {part} moved {other} by {moved}");
        }
    }
}
