//! `Grounding::live` drops what can never matter from a start belief; PRADA plans on
//! it. Along random action sequences from every task's start, every action's
//! probability of applying and every belief must be the same bits as on the full
//! grounding, for a learned latches model (thousands of instances, most never live)
//! and the hand-written box-handle model.

use std::path::PathBuf;

use capel::execute::planner_for;
use capel::plan::{Belief, Grounding};
use capel::sim::relational_state;
use rand::{Rng, SeedableRng};

use crate::support::sim;

fn bits(b: &Belief) -> Vec<u64> {
    b.0.iter().map(|p| p.to_bits()).collect()
}

/// Steps both groundings along `walks` random sequences of `len` actions from `start`;
/// returns how many instances the live grounding kept and the full one has.
fn compare(
    full: &Grounding,
    start: &Belief,
    walks: usize,
    len: usize,
    seed: u64,
) -> (usize, usize) {
    let live = full.live(&start.0);
    assert_eq!(live.actions.len(), full.actions.len());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    for _ in 0..walks {
        let (mut a, mut b) = (start.clone(), start.clone());
        for _ in 0..len {
            for (fa, la) in full.actions.iter().zip(&live.actions) {
                assert_eq!(a.applies(fa).to_bits(), b.applies(la).to_bits());
            }
            let i = rng.random_range(0..full.actions.len());
            a = a.step(&full.actions[i]);
            b = b.step(&live.actions[i]);
            assert_eq!(bits(&a), bits(&b));
        }
    }
    let count = |g: &Grounding| g.actions.iter().map(|a| a.instances.len()).sum();
    (count(&live), count(full))
}

#[test]
fn live_grounding_plans_with_the_same_bits() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let (latch_model, domain) = capel::load::load_model(
        &root.join("benches/fixtures/latches-learned-k9.rules"),
        None,
    )
    .unwrap();
    let latches = sim::latches();
    let hand = sim::box_handle_hand_model();
    let cases = [
        (&latch_model, &domain, &latches, sim::scenario("latches")),
        (
            &hand.model,
            &hand.domain,
            &hand.scene,
            hand.scenario.clone(),
        ),
    ];
    let mut pruned = false;
    for (model, domain, scene, scenario) in cases {
        let mut planner = planner_for(model, domain, scene).unwrap();
        for (t, task) in scenario.tasks.iter().enumerate() {
            let world = scene
                .world(scene.config_index(&task.from.node).unwrap())
                .unwrap();
            let state = planner.state(&relational_state(&world)).unwrap();
            let start = planner.belief(&state);
            let (kept, all) = compare(&planner.grounding, &start, 20, 6, t as u64);
            eprintln!("{}: {kept} of {all} instances live", task.name.node);
            assert!(kept <= all);
            pruned |= kept < all;
        }
    }
    // The learned model's types rule out most bindings: the test compares real pruning.
    assert!(pruned);
}
