//! `capel sample` then `capel learn-rules`: identical inputs and seed give byte-identical
//! files, and the learned model reads back and checks against its domain.

#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::learner as common;

use std::path::Path;

use capel::experience::write_experiences;
use capel::load::load_domain;
use capel::rules::files::{
    LearnRulesOptions, SampleOptions, learn_rules_model, sample_experiences,
};
use capel::rules::learn::{AlphaSearch, LearnParams};
use capel::syntax::ast::File;
use capel::syntax::print_checked;

/// The model name `capel learn-rules -o OUT` gives: OUT's stem.
fn stem(out: &Path) -> String {
    out.file_stem().unwrap().to_str().unwrap().to_string()
}

/// What `capel learn-rules DATA -o OUT` writes.
fn learn(data: &Path, out: &Path, seed: u64) -> Vec<u8> {
    let model = learn_rules_model(&LearnRulesOptions {
        data,
        domain: &load_domain(&common::fixture("furniture-lite.capel")).unwrap(),
        params: LearnParams {
            seed,
            ..LearnParams::default()
        },
        auto: Some(AlphaSearch::default()),
        name: stem(out),
    })
    .unwrap();
    let text = print_checked(&File::Model(model), &out.display().to_string()).unwrap();
    capel::io::write_atomic(out, text.as_bytes()).unwrap();
    std::fs::read(out).unwrap()
}

fn sampled(dir: &Path, name: &str, seed: u64) -> Vec<u8> {
    let from = dir.join("random.jsonl");
    let out = dir.join(name);
    let sampled = sample_experiences(&SampleOptions {
        model: &common::fixture("three-contexts.rules"),
        from: &from,
        domain: Some(&common::fixture("furniture-lite.capel")),
        seed,
    })
    .unwrap();
    let text = capel::experience::to_jsonl(&sampled).unwrap();
    capel::io::write_atomic(&out, text.as_bytes()).unwrap();
    std::fs::read(out).unwrap()
}

#[test]
fn same_inputs_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    write_experiences(
        &dir.path().join("random.jsonl"),
        &common::random_experiences(600, 5),
    )
    .unwrap();

    let s1 = sampled(dir.path(), "a.jsonl", 9);
    let s2 = sampled(dir.path(), "b.jsonl", 9);
    assert_eq!(s1, s2, "sampling is not deterministic");
    assert_ne!(
        s1,
        sampled(dir.path(), "c.jsonl", 10),
        "the seed has no effect"
    );

    let data = dir.path().join("a.jsonl");
    let m1 = learn(&data, &dir.path().join("m.rules"), 4);
    let m2 = learn(&data, &dir.path().join("m.rules"), 4);
    assert_eq!(m1, m2, "learning is not deterministic");

    let text = String::from_utf8(m1).unwrap();
    assert!(text.contains("(action push"), "{text}");
    let (model, _) = capel::load::load_model(
        &dir.path().join("m.rules"),
        Some(&common::fixture("furniture-lite.capel")),
    )
    .unwrap();
    assert_eq!(model.actions.len(), 1);
    assert_eq!(
        model.actions[0].experiences.as_ref().map(|e| e.node),
        Some(600)
    );
    assert!(!model.actions[0].rules.is_empty());
    // The chosen alpha is a grid value or half or twice one, with its validation
    // likelihood and pricing.
    let alpha = model.header.alpha.as_ref().unwrap().node.0;
    let grid = AlphaSearch::default().grid;
    assert!(
        grid.iter().any(|&g| [g / 2.0, g, g * 2.0].contains(&alpha)),
        "{alpha}"
    );
    assert_eq!(
        model.header.folds.as_ref().map(|f| f.node),
        Some(AlphaSearch::default().folds as u64)
    );
    assert!(model.header.default_cost.is_some());
    assert!(model.header.validation_ll.as_ref().unwrap().node.0 < 0.0);
}

#[test]
fn bad_lines_are_diagnostics_not_panics() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("bad.jsonl");
    std::fs::write(
        &data,
        "{\"object\":\"o1\",\"direction\":[1,0,0],\"before\":[\"(plane o1)\"],\"after\":[]}\n{\"object\":\"o1\",\"direction\":[1,0,0],\"before\":[\"(door o1)\"],\"after\":[]}\n{ nope\n",
    )
    .unwrap();
    let err = learn_rules_model(&LearnRulesOptions {
        data: &data,
        domain: &load_domain(&common::fixture("furniture-lite.capel")).unwrap(),
        params: LearnParams::default(),
        auto: None,
        name: "m".into(),
    })
    .unwrap_err();
    let text = format!("{:?}", miette::Report::new(err));
    assert!(text.contains("bad.jsonl:3"), "{text}");
}

#[test]
fn the_cross_validation_scores_alike_on_any_number_of_threads() {
    // Each thread of the alpha search keeps its own caches and scores the pairs it
    // happens to take: the curve, the choice and the rule set must not depend on that.
    let (mut symbols, truth, _) = common::truth("three-contexts.rules");
    let examples = common::sampled_examples(&truth, &mut symbols, 400, 3);
    let refs: Vec<&capel::logic::Example> = examples.iter().collect();
    let weights = vec![1.0; refs.len()];
    let run = |threads: usize| {
        let search = AlphaSearch {
            threads,
            ..AlphaSearch::default()
        };
        capel::rules::learn::learn_rule_set_auto(
            &refs,
            &weights,
            truth.action,
            &symbols,
            &LearnParams::default(),
            &search,
        )
    };
    let one = run(1);
    assert_eq!(one.folds, 3);
    assert!(one.curve.len() >= 8, "{:?}", one.curve);
    for threads in [2, 3, 8] {
        assert_eq!(run(threads), one, "{threads} threads");
    }
}
