//! Learning NID rule sets with `alpha` chosen by k-fold cross-validation (3 folds, what
//! `capel learn-rules` does by default):
//!
//! - `learn_push_world`: the push world of libPRADA's comparison (the first 100, 300 and
//!   1,000 experiences of `train1000/data.jsonl` in the directory `$CAPEL_PUSH_WORLD`,
//!   default `../shared/peer-push`; skipped when it is missing). Printed once per size
//!   before timing: the time, rules, chosen alpha, cross-validated held-out
//!   log-likelihood, and the log-likelihood (p_min 1e-10) of the experiences of
//!   `train1000` not learned from.
//! - `learn_synthetic`: 1,000 and 10,000 experiences of a synthetic push world (6
//!   objects, 12 unary and binary predicates, 2 actions) sampled from four hand-written
//!   rules, two with deictic references; the learned and refitted ground-truth scores
//!   are printed (and the learned rules when `$CAPEL_BENCH_RULES` is set).
//! - `learn_latches`: 10,000 experiences of the latches scenario, collected in the
//!   simulator as `capel collect domains/furniture/latches.scenario -n 10000 --seed 3`
//!   collects them (so the same model as `capel learn-rules` on that file).

#![allow(
    clippy::unwrap_used,
    reason = "bench code: a failure should stop the run"
)]

use std::path::PathBuf;

#[path = "../tests/support/sim.rs"]
mod sim_support;

use capel::experience::read_examples;
use capel::load::load_domain;
use capel::logic::{ActionId, Example, State, Symbols};
use capel::rules::learn::{AlphaSearch, LearnParams, SharedAlpha, learn_rule_sets_auto};
use capel::rules::{EvalOptions, RuleSet, score_model};
use capel::syntax::{parse_domain, parse_model};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const DOMAIN: &str = "
(domain push-world
  (:types block ball box)
  (:predicates (clear ?a) (heavy ?a) (red ?a) (moving ?a) (fallen ?a)
               (on ?a ?b) (near ?a ?b) (leftOf ?a ?b) (touching ?a ?b))
  (:action push ?a)
  (:action pull ?a))";

const TRUTH: &str = "
(model truth :domain push-world
  (action push
    (rule :action (push ?x)
      :context (and (block ?x) (clear ?x) (not (heavy ?x)))
      :outcomes ((0.7 (and (fallen ?x) (not (clear ?x)))) (0.25 (and)) (0.05 noise)))
    (rule :action (push ?x)
      :deictic ((?y (and (on ?y ?x))))
      :context (and (heavy ?x))
      :outcomes ((0.6 (and (not (on ?y ?x)) (moving ?y))) (0.4 (and)))))
  (action pull
    (rule :action (pull ?x)
      :context (and (ball ?x))
      :outcomes ((0.8 (and (moving ?x))) (0.2 (and))))
    (rule :action (pull ?x)
      :deictic ((?y (and (touching ?y ?x))))
      :context (and (box ?x) (red ?x))
      :outcomes ((0.5 (and (not (touching ?y ?x)) (near ?y ?x))) (0.5 (and))))))";

struct World {
    symbols: Symbols,
    truth: Vec<RuleSet>,
}

fn world() -> World {
    let domain = parse_domain(DOMAIN, "push-world.capel").unwrap();
    let model = parse_model(TRUTH, "truth.rules").unwrap();
    let mut symbols = Symbols::from_domain(&domain).unwrap();
    let truth = model
        .actions
        .iter()
        .map(|a| RuleSet::from_ast(a, &mut symbols).unwrap())
        .collect();
    World { symbols, truth }
}

fn experiences(w: &mut World, n: usize, seed: u64) -> Vec<Example> {
    let names = ["o1", "o2", "o3", "o4", "o5", "o6"];
    let types = ["block", "block", "ball", "ball", "box", "box"];
    let objs: Vec<_> = names
        .iter()
        .map(|o| w.symbols.intern_object(o).unwrap())
        .collect();
    let p = |s: &Symbols, name: &str| s.predicate(name).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let mut atoms = Vec::new();
        for (i, &o) in objs.iter().enumerate() {
            atoms.push(capel::logic::GroundAtom::new(p(&w.symbols, types[i]), &[o]));
            for (name, prob) in [
                ("clear", 0.5),
                ("heavy", 0.4),
                ("red", 0.5),
                ("moving", 0.1),
                ("fallen", 0.1),
            ] {
                if rng.random_bool(prob) {
                    atoms.push(capel::logic::GroundAtom::new(p(&w.symbols, name), &[o]));
                }
            }
            for &o2 in &objs {
                if o2 == o {
                    continue;
                }
                for (name, prob) in [
                    ("on", 0.08),
                    ("near", 0.15),
                    ("leftOf", 0.2),
                    ("touching", 0.08),
                ] {
                    if rng.random_bool(prob) {
                        atoms.push(capel::logic::GroundAtom::new(p(&w.symbols, name), &[o, o2]));
                    }
                }
            }
        }
        let before = State::new(atoms);
        let rs = &w.truth[rng.random_range(0..w.truth.len())];
        let x = objs[rng.random_range(0..objs.len())];
        let probe = Example::new(rs.action, vec![x], before.clone(), before.clone());
        let after = rs.sample_successor(&probe, &mut rng);
        out.push(Example::new(rs.action, vec![x], before, after));
    }
    out
}

/// Learns every action's rule set with a shared, cross-validated alpha.
fn learn_all(
    symbols: &Symbols,
    actions: &[ActionId],
    examples: &[Example],
    params: &LearnParams,
) -> SharedAlpha {
    let refs: Vec<&Example> = examples.iter().collect();
    let weights = vec![1.0; refs.len()];
    learn_rule_sets_auto(
        &refs,
        &weights,
        actions,
        symbols,
        params,
        &AlphaSearch::default(),
    )
}

fn rules_of(r: &SharedAlpha) -> usize {
    r.reports.iter().map(|x| x.rule_set.rules.len()).sum()
}

fn bench_push_world(c: &mut Criterion) {
    let dir = std::env::var_os("CAPEL_PUSH_WORLD")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/peer-push"));
    let path = dir.join("train1000/data.jsonl");
    if !path.exists() {
        eprintln!("{}: missing, push world skipped", path.display());
        return;
    }
    let domain = load_domain(&dir.join("push.capel")).unwrap();
    let mut symbols = Symbols::from_domain(&domain).unwrap();
    let all = read_examples(&path, &mut symbols).unwrap().examples;
    let actions: Vec<ActionId> = symbols.actions().map(|(a, _)| a).collect();
    let params = LearnParams::learn_rules();
    let mut group = c.benchmark_group("learn_push_world");
    group.sample_size(10);
    for n in [100usize, 300, 1000] {
        let train = all[..n].to_vec();
        let start = std::time::Instant::now();
        let r = learn_all(&symbols, &actions, &train, &params);
        let secs = start.elapsed().as_secs_f64();
        let rest: Vec<&Example> = all[n..].iter().collect();
        let held = if rest.is_empty() {
            "none left".to_string()
        } else {
            let sets: Vec<RuleSet> = r.reports.iter().map(|x| x.rule_set.clone()).collect();
            let s = score_model(&sets, &rest, &symbols, &EvalOptions::default());
            format!(
                "{:.1} on {} (zero {}, default {:.3})",
                s.total.total_ll, s.total.experiences, s.total.zero, s.total.default_share
            )
        };
        eprintln!(
            "push n = {n}: {secs:.3} s, {} rules, alpha {}, cv held-out ll {:.1}, later experiences {held}",
            rules_of(&r),
            r.alpha,
            r.validation_ll.unwrap_or(f64::NAN)
        );
        group.bench_with_input(BenchmarkId::from_parameter(n), &train, |b, ex| {
            b.iter(|| learn_all(&symbols, &actions, ex, &params))
        });
    }
    group.finish();
}

fn bench_synthetic(c: &mut Criterion) {
    let mut w = world();
    let params = LearnParams::learn_rules();
    let actions: Vec<ActionId> = w.truth.iter().map(|r| r.action).collect();
    let mut group = c.benchmark_group("learn_synthetic");
    group.sample_size(10);
    for n in [1000usize, 10_000] {
        let examples = experiences(&mut w, n, n as u64);
        let refs: Vec<&Example> = examples.iter().collect();
        let weights = vec![1.0; refs.len()];
        let start = std::time::Instant::now();
        let r = learn_all(&w.symbols, &actions, &examples, &params);
        let secs = start.elapsed().as_secs_f64();
        let score: f64 = r.reports.iter().map(|x| x.score.total).sum();
        let mut truth_score = 0.0;
        for rs in &w.truth {
            let mut t = rs.clone();
            t.refit(&refs, &weights, params.p_min);
            let sp = capel::rules::ScoreParams {
                alpha: r.alpha,
                ..params.score_params()
            };
            truth_score += t.score(&refs, &weights, &sp).total;
        }
        eprintln!(
            "synthetic n = {n}: {secs:.3} s, {} rules, alpha {}, score {score:.2}; refitted truth {truth_score:.2}",
            rules_of(&r),
            r.alpha
        );
        if std::env::var_os("CAPEL_BENCH_RULES").is_some() {
            let model = capel::syntax::ast::Model {
                name: capel::syntax::Spanned::unspanned(format!("synthetic-{n}")),
                header: Default::default(),
                actions: r
                    .reports
                    .iter()
                    .map(|x| x.rule_set.to_ast(&w.symbols))
                    .collect(),
                comments: Default::default(),
                loc: Default::default(),
            };
            eprintln!("{}", capel::syntax::print_model(&model));
        }
        group.bench_with_input(BenchmarkId::from_parameter(n), &examples, |b, ex| {
            b.iter(|| learn_all(&w.symbols, &actions, ex, &params))
        });
    }
    group.finish();
}

fn bench_latches(c: &mut Criterion) {
    const N: u64 = 10_000;
    let data = capel::sim::collect(&sim_support::latches(), N, 3).unwrap();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let domain = load_domain(&root.join("domains/furniture/domain.capel")).unwrap();
    let mut symbols = Symbols::from_domain(&domain).unwrap();
    let examples: Vec<Example> = data
        .experiences
        .iter()
        .map(|e| capel::experience::to_example(e, &mut symbols).unwrap())
        .collect();
    let actions: Vec<ActionId> = symbols.actions().map(|(a, _)| a).collect();
    let params = LearnParams::learn_rules();
    let start = std::time::Instant::now();
    let r = learn_all(&symbols, &actions, &examples, &params);
    eprintln!(
        "latches n = {N}: {:.3} s, {} rules, alpha {}, cv held-out ll {:.1}",
        start.elapsed().as_secs_f64(),
        rules_of(&r),
        r.alpha,
        r.validation_ll.unwrap_or(f64::NAN)
    );
    let mut group = c.benchmark_group("learn_latches");
    group.sample_size(10);
    group.bench_with_input(BenchmarkId::from_parameter(N), &examples, |b, ex| {
        b.iter(|| learn_all(&symbols, &actions, ex, &params))
    });
    group.finish();
}

criterion_group!(benches, bench_push_world, bench_synthetic, bench_latches);
criterion_main!(benches);
