//! Learning NID rule sets from 100, 300, 1,000 and 3,000 experiences of a synthetic push
//! world (6 objects, 12 unary and binary predicates, 2 actions), sampled from four
//! hand-written rules, two of them with deictic references. The scores are printed once
//! per size, before timing.

#![allow(
    clippy::unwrap_used,
    reason = "bench code: a failure should stop the run"
)]

use capel::logic::{Example, State, Symbols};
use capel::rules::RuleSet;
use capel::rules::learn::{LearnParams, learn_rule_set};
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

/// Learns both actions' rule sets; returns the summed score and rule count.
fn learn_all(w: &World, examples: &[Example], params: &LearnParams) -> (f64, usize) {
    let refs: Vec<&Example> = examples.iter().collect();
    let weights = vec![1.0; refs.len()];
    let mut score = 0.0;
    let mut rules = 0;
    for rs in &w.truth {
        let r = learn_rule_set(&refs, &weights, rs.action, &w.symbols, params);
        score += r.score.total;
        rules += r.rule_set.rules.len();
    }
    (score, rules)
}

fn bench(c: &mut Criterion) {
    let mut w = world();
    let params = LearnParams::default();
    let mut group = c.benchmark_group("learn_push_world");
    group.sample_size(10);
    for n in [100usize, 300, 1000, 3000] {
        let examples = experiences(&mut w, n, n as u64);
        let refs: Vec<&Example> = examples.iter().collect();
        let weights = vec![1.0; refs.len()];
        let mut truth_score = 0.0;
        for rs in &w.truth {
            let mut t = rs.clone();
            t.refit(&refs, &weights, params.p_min);
            truth_score += t.score(&refs, &weights, &params.score_params()).total;
        }
        let start = std::time::Instant::now();
        let (score, rules) = learn_all(&w, &examples, &params);
        eprintln!(
            "n = {n}: learned score {score:.2} ({rules} rules) in {:.3} s; refitted truth {truth_score:.2}",
            start.elapsed().as_secs_f64()
        );
        group.bench_with_input(BenchmarkId::from_parameter(n), &examples, |b, ex| {
            b.iter(|| learn_all(&w, ex, &params))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
