//! Two latched cabinets in one scene, learned from simulated experience: the learned model
//! of pulling a knob opens that knob's door, which only a reference through `partOf` can
//! name when both doors are closed.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::Path;

use capel::cluster::{self, Params, Strategy};
use capel::experience::{Experience, to_example};
use capel::load::load_scenario;
use capel::sim::{Scene, relational_state};

#[test]
fn the_learned_knob_action_opens_the_knobs_own_door() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = root.join("domains/furniture/latches.scenario");
    let (scenario, _, _) = load_scenario(&path, None).unwrap();
    let scene = Scene::load(&scenario, &path).unwrap();
    let collected = crate::support::sim::collected("latches", 1000, 1);
    let symbols = &collected.symbols;
    let input = collected.input();
    let c = cluster::run(
        &input,
        &Params {
            k: 9,
            seed: 1,
            ..Params::default()
        },
        Strategy::CapelSimul,
    );

    // Both doors closed and unlatched: pulling a knob may open its own door, never the other.
    let config = scene.config_index("both-unlocked").unwrap();
    let before = relational_state(&scene.world(config).unwrap());
    let opened = |door: &str| -> Vec<String> {
        let mut after: Vec<String> = before
            .iter()
            .filter(|a| **a != format!("(jointClosed {door})"))
            .cloned()
            .collect();
        after.push(format!("(jointOpen {door})"));
        after.sort();
        after
    };
    let mut symbols = symbols.clone();
    let mut p = |k: usize, knob: &str, door: &str| {
        let e = Experience {
            scenario: None,
            dataset_seed: None,
            index: None,
            action: None,
            object: knob.to_string(),
            direction: c.partition.centroids[k],
            executed_direction: None,
            before: before.clone(),
            after: opened(door),
            joints_before: None,
            joints_after: None,
            termination: None,
            peak_force: None,
            extra: Default::default(),
        };
        let ex = to_example(&e, &mut symbols).unwrap();
        c.partition.rule_sets[k].likelihood(&ex, 1e-9)
    };
    // The action that most likely opens door o2 by its knob o3.
    let k = (0..c.partition.k())
        .max_by(|&a, &b| p(a, "o3", "o2").total_cmp(&p(b, "o3", "o2")))
        .unwrap();
    let (own1, other1) = (p(k, "o3", "o2"), p(k, "o3", "o6"));
    let (own2, other2) = (p(k, "o7", "o6"), p(k, "o7", "o2"));
    assert!(own1 > 0.3, "the knob action opens door o2 with {own1:.3}");
    assert!(
        own2 > 0.3,
        "the same action opens door o6 by knob o7 with {own2:.3}"
    );
    assert!(
        other1 < 1e-6 && other2 < 1e-6,
        "a knob opens the other cabinet's door: {other1:e} {other2:e}"
    );
}
