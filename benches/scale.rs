//! CAPEL and the rule learner at scale, on experiences collected in the simulator as
//! `capel collect SCENARIO -n N --seed 1` collects them (`capel learn` and
//! `capel learn-rules` on that file learn the same models):
//!
//! - `capel_latches/10000`: CAPEL (capel-simul), K = 9, on 10,000 latch experiences;
//! - `capel_kitchen/10000`: CAPEL, K = 12, on 10,000 experiences of the kitchen;
//! - `learn_rules_latches/100000`: one rule set, alpha by 3-fold cross-validation, on
//!   100,000 latch experiences.
//!
//! With `CAPEL_BENCH_LARGE=1`, also `capel_latches/100000`. Before timing, each case
//! runs once and prints its time and peak memory (the process's peak resident set,
//! reset before the run through `/proc/self/clear_refs`; Linux only, `?` elsewhere).

#![allow(
    clippy::unwrap_used,
    reason = "bench code: a failure should stop the run"
)]

use std::time::Instant;

#[path = "../tests/support/sim.rs"]
mod sim_support;

use capel::cluster::{LearnData, ModelName, Params, Strategy, learn_model};
use capel::logic::Example;
use capel::rules::learn::{AlphaSearch, LearnParams, learn_rule_sets_auto};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

use sim_support::Collected;

/// The allocator of the `capel` binary, so that the bench times what the CLI runs.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Resets the peak resident set (Linux: `5` to `/proc/self/clear_refs`).
fn reset_peak() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// The peak resident set since the last [`reset_peak`], in MiB, or `?`.
fn peak_mib() -> String {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        })
        .map_or_else(|| "?".to_string(), |kb| format!("{}", kb / 1024))
}

/// Runs `f` once, printing its time and peak memory under `label`.
fn once<T>(label: &str, f: impl FnOnce() -> T) -> T {
    reset_peak();
    let start = Instant::now();
    let out = f();
    eprintln!(
        "{label}: {:.2} s, peak resident {} MiB",
        start.elapsed().as_secs_f64(),
        peak_mib()
    );
    out
}

/// CAPEL (capel-simul) with `k` actions on `data`, as `capel learn --k K --seed 1`.
fn capel(data: &Collected, k: usize) -> usize {
    let input = LearnData {
        domain: &data.domain,
        symbols: &data.symbols,
        examples: &data.examples,
        directions: &data.directions,
    };
    let params = Params {
        k,
        seed: 1,
        learn: Params::learn_params(1),
        ..Params::default()
    };
    let name = ModelName {
        name: "bench",
        data: None,
    };
    let (model, _) = learn_model(&input, Strategy::CapelSimul, &params, name).unwrap();
    model.actions.len()
}

fn bench_capel(c: &mut Criterion, scene: &str, k: usize, sizes: &[u64]) {
    let mut group = c.benchmark_group(format!("capel_{scene}"));
    group.sample_size(10);
    for &n in sizes {
        let data = sim_support::collected(scene, n, 1);
        once(&format!("capel {scene} K = {k}, n = {n}"), || {
            capel(&data, k)
        });
        group.bench_with_input(BenchmarkId::from_parameter(n), &data, |b, d| {
            b.iter(|| capel(d, k))
        });
    }
    group.finish();
}

fn bench_capel_latches(c: &mut Criterion) {
    let large = std::env::var_os("CAPEL_BENCH_LARGE").is_some();
    let sizes: &[u64] = if large { &[10_000, 100_000] } else { &[10_000] };
    bench_capel(c, "latches", 9, sizes);
}

fn bench_capel_kitchen(c: &mut Criterion) {
    bench_capel(c, "kitchen", 12, &[10_000]);
}

fn bench_learn_rules_latches(c: &mut Criterion) {
    const N: u64 = 100_000;
    let data = sim_support::collected("latches", N, 1);
    let refs: Vec<&Example> = data.examples.iter().collect();
    let weights = vec![1.0; refs.len()];
    let params = LearnParams::learn_rules();
    let search = AlphaSearch::default();
    let learn = || {
        learn_rule_sets_auto(
            &refs,
            &weights,
            &[data.action],
            &data.symbols,
            &params,
            &search,
        )
    };
    once(&format!("learn-rules latches, n = {N}"), learn);
    let mut group = c.benchmark_group("learn_rules_latches");
    group.sample_size(10);
    group.bench_function(BenchmarkId::from_parameter(N), |b| b.iter(learn));
    group.finish();
}

criterion_group!(
    benches,
    bench_capel_latches,
    bench_capel_kitchen,
    bench_learn_rules_latches
);
criterion_main!(benches);
