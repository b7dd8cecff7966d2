//! Same seed, same dataset, byte for byte, whatever the number of threads.

#![allow(clippy::unwrap_used, reason = "tests fail loudly")]

use crate::support::sim as common;

use capel::sim::collect;

fn jsonl(threads: usize) -> String {
    let scene = common::latches();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| collect(&scene, 24, 5))
        .unwrap()
        .to_jsonl()
        .unwrap()
}

#[test]
fn same_seed_same_dataset_with_one_and_two_threads() {
    let one = jsonl(1);
    let two = jsonl(2);
    assert_eq!(one.lines().count(), 24);
    assert_eq!(one, two);
}

#[test]
fn different_seeds_give_different_datasets() {
    let scene = common::box_handle();
    let a = collect(&scene, 8, 1).unwrap().to_jsonl().unwrap();
    let b = collect(&scene, 8, 2).unwrap().to_jsonl().unwrap();
    assert_ne!(a, b);
}
