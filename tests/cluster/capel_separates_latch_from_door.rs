//! A latch axis 20 degrees from the door-pulling direction: the directions overlap but
//! the effects differ. capel-simul learns a latch action of its own, aimed along the
//! axis; action-only lumps latch pushes in with door pulls.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::capel_world;

use capel::cluster::{Clustering, Params, Strategy};
use capel_world::*;

/// For the cluster holding the most latch openings: its share of latch openings among
/// its non-void members, and its angle to the latch axis.
fn latch_cluster(w: &World, c: &Clustering) -> (f64, f64, usize) {
    let latch = w.symbols.object("o4").unwrap();
    let members = c.partition.members();
    let count = |k: usize, f: &dyn Fn(usize) -> bool| members[k].iter().filter(|&&e| f(e)).count();
    let opens_latch = |e: usize| !w.examples[e].is_void() && w.examples[e].args[0] == latch;
    let nonvoid = |e: usize| !w.examples[e].is_void();
    let k = (0..c.partition.k())
        .max_by_key(|&k| (count(k, &opens_latch), std::cmp::Reverse(k)))
        .unwrap();
    let purity = count(k, &opens_latch) as f64 / count(k, &nonvoid).max(1) as f64;
    (
        purity,
        angle_deg(c.partition.centroids[k], latch_axis()),
        count(k, &opens_latch),
    )
}

#[test]
fn capel_separates_the_latch_action_and_action_only_does_not() {
    let w = world(&latch_world(600, 2));
    for seed in 0..3 {
        let params = Params {
            k: 4,
            seed,
            ..Params::default()
        };
        let (purity, angle, n) = latch_cluster(&w, &w.run(Strategy::CapelSimul, &params));
        assert!(
            purity >= 0.9,
            "capel-simul seed {seed}: latch cluster purity {purity:.2}"
        );
        assert!(
            angle < 5.0,
            "capel-simul seed {seed}: latch action {angle:.1} degrees off the axis"
        );
        assert!(
            n >= 8,
            "capel-simul seed {seed}: only {n} latch openings in the latch cluster"
        );
        let (purity, _, _) = latch_cluster(&w, &w.run(Strategy::ActionOnly, &params));
        assert!(
            purity <= 0.5,
            "action-only seed {seed}: latch cluster purity {purity:.2}"
        );
    }
}
