//! Data collection speed: experiences per second and physics steps per second, for the
//! shipped scenarios (the kitchen has three cabinets and a box, 12 objects), on rayon's
//! default pool (all cores).

#![allow(clippy::unwrap_used, reason = "a bench fails loudly")]

#[path = "../tests/support/sim.rs"]
mod common;

use std::time::Instant;

use capel::sim::collect;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

const N: u64 = 200;

fn bench(c: &mut Criterion) {
    for (name, scene) in [
        ("latches", common::latches()),
        ("box-handle", common::box_handle()),
        ("kitchen", common::kitchen()),
    ] {
        // Steps per experience, to turn experiences/s into steps/s.
        let start = Instant::now();
        let probe = collect(&scene, N, 1).map(|d| d.steps).unwrap_or(0);
        let secs = start.elapsed().as_secs_f64();
        eprintln!(
            "{name}: {N} experiences in {secs:.2} s = {:.0} experiences/s, {:.0} physics steps/s ({:.1} steps/experience)",
            N as f64 / secs,
            probe as f64 / secs,
            probe as f64 / N as f64
        );
        let mut group = c.benchmark_group(format!("collect-{name}"));
        group.sample_size(10);
        group.throughput(Throughput::Elements(N));
        group.bench_function("experiences", |b| b.iter(|| collect(&scene, N, 1)));
        group.throughput(Throughput::Elements(probe));
        group.bench_function("physics-steps", |b| b.iter(|| collect(&scene, N, 1)));
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
