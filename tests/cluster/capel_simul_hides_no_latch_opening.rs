//! On the latch scenario a latch opens only when pushed within 24 degrees of its axis, a
//! handful of times in 1,000 experiences. capel-simul used to park those openings in a
//! cluster pointing away from them (`w̄ = sim_action = 0`), where the likelihood term no
//! longer saw them and no centroid was drawn to them: of 693 openings in 20 datasets x 3
//! initialisations, 275 were members of such a cluster. With the share of a non-void
//! experience that its cluster's weight leaves unexplained priced by the action-blind
//! model (`Partition::reference`), every opening stays with a cluster in front of it.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::sim;

use capel::cluster::{self, Params, Strategy, sim_action};

#[test]
fn every_latch_opening_stays_in_a_cluster_in_front_of_it() {
    // The scenario's own collection seed.
    let collected = sim::collected("latches", 1000, 1);
    let (data, directions) = (&collected.experiences, &collected.directions);
    let input = collected.input();
    let openings: Vec<usize> = (0..data.len())
        .filter(|&e| {
            ["o4", "o8"].iter().any(|latch| {
                let open = format!("(jointOpen {latch})");
                data[e].object == *latch
                    && !data[e].before.contains(&open)
                    && data[e].after.contains(&open)
            })
        })
        .collect();
    assert!(
        openings.len() >= 5,
        "the data should open the latches a few times: {}",
        openings.len()
    );
    for seed in [1, 2] {
        let params = Params {
            k: 9,
            seed,
            ..Params::default()
        };
        let c = cluster::run(&input, &params, Strategy::CapelSimul);
        let p = &c.partition;
        let hidden: Vec<(usize, usize)> = openings
            .iter()
            .filter(|&&e| sim_action(p.centroids[p.assign[e]], directions[e]) == 0.0)
            .map(|&e| (e, p.assign[e]))
            .collect();
        assert!(
            hidden.is_empty(),
            "seed {seed}: {} of {} latch openings are members of a cluster that points away \
             from them (experience, cluster): {hidden:?}",
            hidden.len(),
            openings.len()
        );
    }
}
