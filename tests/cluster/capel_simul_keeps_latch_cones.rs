//! A latch of the latch scenario opens only when pushed within 24 degrees of its axis, 4
//! to 9 times in 1,000 experiences. A strategy can work the latch only if one of its
//! centroids lies in that cone. capel-simul, which clusters action and effect at once,
//! must find the cones at least as often as act-eff, which clusters by action first:
//! before the action-blind model priced the share of an experience its cluster's weight
//! leaves unexplained, and before the centroids were fitted to the whole loss, it found
//! 52 of these 120 cases against act-eff's 84.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use rayon::prelude::*;

use crate::support::sim;

use capel::cluster::{self, Params, Strategy};
use capel::direction::{dot, normalise};
use capel::experience::Experience;

/// Half-angle of a latch's cone, the scenario's latch tolerance.
const CONE_DEG: f64 = 24.0;
/// The latches of the scenario, by object.
const LATCHES: [&str; 2] = ["o4", "o8"];

fn angle(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = dot(normalise(a).unwrap(), normalise(b).unwrap());
    d.clamp(-1.0, 1.0).acos().to_degrees()
}

/// The latch's axis in one dataset: the mean executed direction of the pushes that
/// opened it; `None` when none did.
fn axis(data: &[Experience], latch: &str) -> Option<[f64; 3]> {
    let open = format!("(jointOpen {latch})");
    let mut sum = [0.0; 3];
    let mut any = false;
    for e in data {
        if e.object == latch && !e.before.contains(&open) && e.after.contains(&open) {
            for (s, x) in sum
                .iter_mut()
                .zip(e.executed_direction.expect("collection records it"))
            {
                *s += x;
            }
            any = true;
        }
    }
    any.then_some(sum)
}

#[test]
#[ignore = "minutes: 120 CAPEL runs; CI runs it: `cargo test --test cluster -- --ignored cones`"]
fn capel_simul_finds_the_latch_cones_at_least_as_often_as_act_eff() {
    // 20 datasets (collection seeds 1-20) x 3 initialisations x 2 latches.
    let cases: Vec<(usize, usize)> = (1..=20u64)
        .into_par_iter()
        .map(|seed| {
            let collected = sim::collected("latches", 1000, seed);
            let data = &collected.experiences;
            let input = collected.input();
            let axes: Vec<_> = LATCHES.iter().filter_map(|l| axis(data, l)).collect();
            let found = |strategy: Strategy| -> usize {
                (1..=3)
                    .map(|init| {
                        let params = Params {
                            k: 9,
                            seed: init,
                            ..Params::default()
                        };
                        let c = cluster::run(&input, &params, strategy);
                        axes.iter()
                            .filter(|&&a| {
                                c.partition
                                    .centroids
                                    .iter()
                                    .any(|&m| angle(m, a) <= CONE_DEG)
                            })
                            .count()
                    })
                    .sum()
            };
            (found(Strategy::CapelSimul), found(Strategy::ActEff))
        })
        .collect();
    let simul: usize = cases.iter().map(|c| c.0).sum();
    let act_eff: usize = cases.iter().map(|c| c.1).sum();
    eprintln!("latch cones found: capel-simul {simul}, act-eff {act_eff} (of 120)");
    assert!(
        simul >= act_eff,
        "capel-simul finds {simul} latch cones, act-eff {act_eff} (per dataset: {cases:?})"
    );
}
