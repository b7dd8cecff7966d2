//! The loss of capel-simul never rises from one iteration to the next, and the model
//! it ends with carries the loss of its last iteration.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::capel_world;

use capel::cluster::{Params, Strategy};
use capel_world::*;

#[test]
fn capel_simul_loss_is_non_increasing() {
    for (data, k) in [
        (box_world(300, 4), 4),
        (latch_world(400, 5), 5),
        (box_world(300, 6), 7),
    ] {
        let w = world(&data);
        for seed in 0..4 {
            let c = w.run(
                Strategy::CapelSimul,
                &Params {
                    k,
                    seed,
                    ..Params::default()
                },
            );
            assert!(!c.trace.is_empty());
            for pair in c.trace.windows(2) {
                assert!(
                    pair[1] <= pair[0] + 1e-9,
                    "seed {seed}: loss rose {:.6} -> {:.6} in {:?}",
                    pair[0],
                    pair[1],
                    c.trace
                );
            }
            let last = *c.trace.last().unwrap();
            assert!(
                (c.loss.total() - last).abs() < 1e-6 * last.abs().max(1.0),
                "final loss {} vs trace {last}",
                c.loss.total()
            );
            assert!(
                c.trace[0] > last,
                "seed {seed}: the assignment step never improved the loss: {:?}",
                c.trace
            );
        }
    }
}
