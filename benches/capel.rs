//! One CAPEL run per strategy, K = 9, on 1,000 synthetic latch-world experiences.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "bench code: a failure should stop the run"
)]

#[path = "../tests/support/capel_world.rs"]
mod capel_world;

use capel::cluster::{Params, Strategy};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let w = capel_world::world(&capel_world::latch_world(1000, 7));
    let mut g = c.benchmark_group("capel_k9_1000");
    g.sample_size(10);
    for s in Strategy::ALL {
        let params = Params {
            k: 9,
            seed: 1,
            ..Params::default()
        };
        g.bench_function(s.name(), |b| b.iter(|| w.run(s, &params)));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
