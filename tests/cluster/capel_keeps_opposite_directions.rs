//! Pushing a box left or right has the same relational effect. Action-only and
//! capel-simul keep the two directions as two actions; effect-only merges them.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::capel_world;

use capel::cluster::{Clustering, Params, Strategy};
use capel_world::*;

/// Non-void experiences on the box (they all unblock the door), per cluster.
fn unblocking(w: &World, c: &Clustering) -> Vec<usize> {
    let box_id = w.symbols.object("o4").unwrap();
    c.partition
        .members()
        .iter()
        .map(|m| {
            m.iter()
                .filter(|&&e| !w.examples[e].is_void() && w.examples[e].args[0] == box_id)
                .count()
        })
        .collect()
}

/// Whether some cluster within 20 degrees of `dir` holds at least `min` unblockings.
fn has_action(w: &World, c: &Clustering, dir: capel::cluster::V3, min: usize) -> bool {
    let counts = unblocking(w, c);
    (0..c.partition.k())
        .any(|k| angle_deg(c.partition.centroids[k], dir) < 20.0 && counts[k] >= min)
}

#[test]
fn action_only_and_capel_keep_left_and_right_effect_only_merges_them() {
    let w = world(&box_world(400, 1));
    let total: usize = {
        let box_id = w.symbols.object("o4").unwrap();
        w.examples
            .iter()
            .filter(|e| !e.is_void() && e.args[0] == box_id)
            .count()
    };
    assert!(total >= 40, "the world has {total} unblockings");
    for seed in 0..3 {
        let params = Params {
            k: 4,
            seed,
            ..Params::default()
        };
        for s in [Strategy::CapelSimul, Strategy::ActionOnly] {
            let c = w.run(s, &params);
            assert!(
                has_action(&w, &c, LEFT, 10),
                "{} seed {seed}: no push-left action",
                s.name()
            );
            assert!(
                has_action(&w, &c, RIGHT, 10),
                "{} seed {seed}: no push-right action",
                s.name()
            );
        }
        let c = w.run(Strategy::EffectOnly, &params);
        let most = unblocking(&w, &c).into_iter().max().unwrap();
        assert!(
            most * 10 >= total * 9,
            "effect-only seed {seed}: the largest unblocking cluster holds {most} of {total}"
        );
        assert!(
            !(has_action(&w, &c, LEFT, 10) && has_action(&w, &c, RIGHT, 10)),
            "effect-only seed {seed} kept both"
        );
    }
}

#[test]
fn capel_has_the_lowest_loss_on_the_box_world() {
    let w = world(&box_world(400, 1));
    for seed in 0..3 {
        let params = Params {
            k: 4,
            seed,
            ..Params::default()
        };
        let capel = w.run(Strategy::CapelSimul, &params).loss.total();
        for s in [Strategy::ActionOnly, Strategy::EffectOnly, Strategy::Random] {
            let other = w.run(s, &params).loss.total();
            assert!(
                capel <= other + 1e-9,
                "seed {seed}: capel-simul {capel:.3} > {} {other:.3}",
                s.name()
            );
        }
    }
}
