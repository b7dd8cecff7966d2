//! `capel learn`: same data and seed give a byte-identical model file, with one thread
//! or two; the file checks clean, is canonical, and a learned model is snapshotted.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::capel_world;

use std::path::Path;

use capel::cluster::{LearnData, ModelName, Params, Strategy, learn_model};
use capel::experience::read_examples;
use capel::load::load_domain;
use capel::logic::Symbols;
use capel::syntax::ast::File;
use capel::syntax::{parse_model, print_checked};
use capel_world::*;

fn learn_text(data: &Path, strategy: Strategy, k: usize, seed: u64) -> String {
    let domain =
        load_domain(&Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/furniture/domain.capel"))
            .unwrap();
    let mut symbols = Symbols::from_domain(&domain).unwrap();
    let set = read_examples(data, &mut symbols).unwrap();
    let directions: Vec<[f64; 3]> = set.experiences.iter().map(|e| e.direction).collect();
    let params = Params {
        k,
        seed,
        ..Params::default()
    };
    let input = LearnData {
        domain: &domain,
        symbols: &symbols,
        examples: &set.examples,
        directions: &directions,
    };
    let name = data.file_stem().unwrap().to_str().unwrap();
    let source = data.display().to_string();
    let (model, _) = learn_model(
        &input,
        strategy,
        &params,
        ModelName {
            name,
            data: Some(&source),
        },
    )
    .unwrap();
    print_checked(&File::Model(model), "learned.rules").unwrap()
}

fn write_data(
    dir: &Path,
    name: &str,
    data: &[capel::experience::Experience],
) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, capel::experience::to_jsonl(data).unwrap()).unwrap();
    path
}

#[test]
fn same_seed_same_bytes_with_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let data = write_data(dir.path(), "latch.jsonl", &latch_world(300, 9));
    for strategy in Strategy::ALL {
        let pool = |n| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .unwrap()
        };
        let one = pool(1).install(|| learn_text(&data, strategy, 5, 3));
        let two = pool(2).install(|| learn_text(&data, strategy, 5, 3));
        assert_eq!(
            one,
            two,
            "{}: thread count changed the output",
            strategy.name()
        );
        assert_eq!(
            one,
            learn_text(&data, strategy, 5, 3),
            "{}: a second run differs",
            strategy.name()
        );
        assert!(parse_model(&one, "learned.rules").is_ok());
    }
    assert_ne!(
        learn_text(&data, Strategy::CapelSimul, 5, 3),
        learn_text(&data, Strategy::CapelSimul, 5, 4),
        "the seed matters"
    );
}

#[test]
fn learned_box_model_snapshot() {
    let dir = tempfile::tempdir().unwrap();
    let data = write_data(dir.path(), "box.jsonl", &box_world(200, 3));
    let text = learn_text(&data, Strategy::CapelSimul, 3, 1);
    // The data path is a temporary directory: keep it out of the snapshot.
    let text: String = text
        .lines()
        .filter(|l| !l.trim_start().starts_with(":data"))
        .collect::<Vec<_>>()
        .join("\n");
    insta::assert_snapshot!(text);
}
