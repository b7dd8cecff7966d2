//! A forward model predicts what executing its action does, failures included. In a world
//! where each of two primitives succeeds with a known rate, CAPEL's clusters may shed the
//! failures (a cluster pointing away gives them weight 0), but the final models learned
//! from the experiences nearest each centroid recover the true success rates.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::capel_world;

use capel::cluster::{Clustering, FinalModels, Params, Strategy, V3};
use capel::experience::{Experience, to_example};
use capel_world::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const DOWN: V3 = [0.0, 0.0, -1.0];
/// Turning the handle down unlocks it this often; pulling the door opens it this often.
const HANDLE_RATE: f64 = 0.6;
const DOOR_RATE: f64 = 0.8;

const HANDLE_CLOSED: [&str; 4] = ["(plane o2)", "(joint o2)", "(handle o3)", "(joint o3)"];

/// Handle o3 and door o2 (unlocked). The robot executes two primitives only, within 5
/// degrees of DOWN (the handle turns open with HANDLE_RATE) and of PULL (the door opens
/// with DOOR_RATE), on either object; every other pairing changes nothing.
fn two_primitive_world(n: usize, seed: u64) -> Vec<Experience> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let down = rng.random_bool(0.5);
            let d = near(&mut rng, if down { DOWN } else { PULL }, 5.0);
            let on_handle = rng.random_bool(0.5);
            let mut before: Vec<&str> = HANDLE_CLOSED.to_vec();
            before.extend(["(jointClosed o2)", "(jointClosed o3)"]);
            let mut after = before.clone();
            if on_handle && down && rng.random_bool(HANDLE_RATE) {
                after.retain(|a| *a != "(jointClosed o3)");
                after.push("(jointOpen o3)");
            } else if !on_handle && !down && rng.random_bool(DOOR_RATE) {
                after.retain(|a| *a != "(jointClosed o2)");
                after.push("(jointOpen o2)");
            }
            exp(if on_handle { "o3" } else { "o2" }, d, &before, &after)
        })
        .collect()
}

/// The probability the model of the action nearest `dir` gives to `success`.
fn predicted(w: &World, c: &Clustering, dir: V3, success: &Experience) -> f64 {
    let k = (0..c.partition.k())
        .max_by(|&a, &b| {
            capel::cluster::dot(c.partition.centroids[a], dir)
                .total_cmp(&capel::cluster::dot(c.partition.centroids[b], dir))
        })
        .unwrap();
    assert!(angle_deg(c.partition.centroids[k], dir) < 5.0);
    let mut symbols = w.symbols.clone();
    let ex = to_example(success, &mut symbols).unwrap();
    c.partition.rule_sets[k].likelihood(&ex, 1e-9)
}

#[test]
fn final_models_of_the_nearest_experiences_keep_each_directions_failure_rate() {
    let w = world(&two_primitive_world(1000, 7));
    let mut closed: Vec<&str> = HANDLE_CLOSED.to_vec();
    closed.extend(["(jointClosed o2)", "(jointClosed o3)"]);
    let mut unlocked: Vec<&str> = HANDLE_CLOSED.to_vec();
    unlocked.extend(["(jointClosed o2)", "(jointOpen o3)"]);
    let mut opened: Vec<&str> = HANDLE_CLOSED.to_vec();
    opened.extend(["(jointOpen o2)", "(jointClosed o3)"]);
    let turn = exp("o3", DOWN, &closed, &unlocked);
    let pull = exp("o2", PULL, &closed, &opened);
    for seed in 0..3 {
        let run = |final_models| {
            let params = Params {
                k: 2,
                seed,
                final_models,
                ..Params::default()
            };
            w.run(Strategy::CapelSimul, &params)
        };
        let honest = run(FinalModels::Nearest);
        let mut hidden = false;
        let members = run(FinalModels::Members);
        // The clustering is the same; only the printed rule sets differ.
        assert_eq!(honest.partition.assign, members.partition.assign);
        assert_eq!(honest.loss, members.loss);
        for (dir, success, rate) in [(DOWN, &turn, HANDLE_RATE), (PULL, &pull, DOOR_RATE)] {
            let p = predicted(&w, &honest, dir, success);
            assert!(
                (p - rate).abs() < 0.05,
                "seed {seed}: honest model predicts {p:.3}, true rate {rate}"
            );
            let q = predicted(&w, &members, dir, success);
            // Where a cluster hides nothing, both rule sets are learned from nearly the
            // same experiences and agree to a few thousandths (0.576 and 0.578 here).
            assert!(
                (q - rate).abs() >= (p - rate).abs() - 0.005,
                "seed {seed}: the members' model ({q:.3}) is closer to {rate} than the honest one ({p:.3})"
            );
            hidden |= q - rate > 0.1;
        }
        // The premise: the members' model of some action describes only its successes.
        assert!(hidden, "seed {seed}: no cluster hid its failures");
    }
}
