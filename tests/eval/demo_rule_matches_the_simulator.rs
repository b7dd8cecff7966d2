//! The model `capel demo` learns and prints (kept as
//! `domains/furniture/snapshots/box-handle-demo.rules`) says how likely each learned
//! action frees the door from the box. The action the planner would push the box with,
//! the one the model rates highest from `locked-blocked`, must free it in 20 simulated
//! executions (as `capel act --seed 0..19` runs them) about as often as its rule says:
//! within twice the standard deviation of the difference between two estimates, the
//! rule's share from the `n` experiences its outcomes' `:support` counts and the share of
//! 20 executions, `2 sqrt(p (1 - p) / n + q (1 - q) / 20)`. The relational state cannot
//! tell where in the door's swing the box stands, so the rule's experiences (many from
//! states a previous push left) and a box in the middle differ by more than sampling
//! alone. Before change semantics and the prior, the demo's unblocking rule said 0.999
//! from 2 experiences, one of them a free box that did not move.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::PathBuf;

use crate::support::sim as common;

use capel::eval::predicted_change;
use capel::execute::{directions, planner_for};
use capel::logic::Example;
use capel::rules::Coverage;
use capel::sim::{effect, execute, experience_rng, relational_state};

const EXECUTIONS: u64 = 20;

#[test]
fn the_demo_models_unblocking_rule_predicts_what_the_simulator_does() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("domains/furniture/snapshots/box-handle-demo.rules");
    // The kept file is the demo's model, byte for byte.
    let dir = tempfile::tempdir().unwrap();
    crate::support::capel_ok(&["demo", "-o", dir.path().to_str().unwrap()]);
    let printed = std::fs::read_to_string(dir.path().join("model.rules")).unwrap();
    assert_eq!(
        printed,
        std::fs::read_to_string(&path).unwrap(),
        "the demo's model changed: update {}",
        path.display()
    );

    let (model, domain) = capel::load::load_model(&path, None).unwrap();
    let scene = common::box_handle();
    let mut planner = planner_for(&model, &domain, &scene).unwrap();
    let config = scene.config_index("locked-blocked").unwrap();
    let world = scene.world(config).unwrap();
    let state = planner.state(&relational_state(&world)).unwrap();
    let o4 = planner.symbols.object("o4").unwrap();
    let predicted: Vec<f64> = (0..model.actions.len())
        .map(|k| {
            let ga = planner.grounding.action_of(k, o4).unwrap();
            predicted_change(&mut planner, &state, ga, "(blocking o4)", false)
        })
        .collect();
    let (best, p) = predicted
        .iter()
        .copied()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert!(p > 0.0, "no action frees the box: {predicted:?}");

    let d = directions(&model)[best].unwrap();
    let box_index =
        capel::sim::SceneObjectId(scene.objects.iter().position(|o| o.name == "o4").unwrap());
    let freed = (0..EXECUTIONS)
        .filter(|&seed| {
            let mut world = scene.world(config).unwrap();
            let mut rng = experience_rng(seed, 0);
            let trace = execute(&mut world, box_index, d, &scene.settings, &mut rng).unwrap();
            let (_, removed) = effect(&trace.before, &trace.after);
            removed.iter().any(|a| a == "(blocking o4)")
        })
        .count();
    let q = freed as f64 / EXECUTIONS as f64;

    // The rule that covers the push, and the experiences behind its outcomes.
    let rule_set = &planner.rule_sets[best];
    let push = Example::new(rule_set.action, vec![o4], state.clone(), state.clone());
    let Coverage::Rule { index, .. } = rule_set.coverage(&push) else {
        panic!("c{}(o4) frees the box by its default rule", best + 1);
    };
    let n: u64 = model.actions[best].rules[index]
        .outcomes
        .iter()
        .map(|o| o.support.as_ref().expect("the demo prints support").node)
        .sum();
    let tolerance = 2.0 * (p * (1.0 - p) / n as f64 + q * (1.0 - q) / EXECUTIONS as f64).sqrt();
    println!(
        "c{}(o4): the model predicts {p:.3} from {n} experiences, {freed} of {EXECUTIONS} \
         executions free the box; tolerance {tolerance:.3}",
        best + 1
    );
    assert!(
        (p - q).abs() <= tolerance,
        "c{} frees the box with {p:.3} by its rule ({n} experiences), in {freed} of \
         {EXECUTIONS} executions (direction {:?}; all predictions {predicted:?})",
        best + 1,
        d
    );
}
