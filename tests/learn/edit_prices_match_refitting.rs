//! The edit engine CAPEL's assignment step runs on (`rules::learn::edits`) prices adding
//! or removing one experience exactly: on random small worlds, every priced edit equals
//! the score change that applying it and refitting the whole rule set gives.

#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::learner as common;

use capel::logic::{Example, Symbols};
use capel::rules::learn::edits::{Addition, CoverageKind, Indexed, Pool, coverage_groups};
use capel::rules::learn::{LearnParams, explain_example, learn_rule_set};
use capel::rules::{DefaultCost, RuleSet, ScoreParams};
use rand::Rng;
use rand::seq::SliceRandom;

/// The score CAPEL's ΔL uses: log-likelihood of the refitted rule set on `members`
/// (the default rule fitted, not priced as libPRADA does) minus `alpha` per context and
/// restriction literal.
fn refitted_score(rs: &RuleSet, examples: &[&Example], weights: &[f64], alpha: f64) -> f64 {
    let mut rs = rs.clone();
    let p_min = LearnParams::default().p_min;
    rs.refit(examples, weights, p_min);
    let params = ScoreParams {
        alpha: 0.0,
        p_min,
        default_cost: DefaultCost::Fitted,
        ..ScoreParams::default()
    };
    rs.score(examples, weights, &params).log_likelihood - alpha * rs.literal_count() as f64
}

/// A random world: experiences sampled from a hand-written model, some with a random
/// atom of the after-state flipped (changes no rule predicts, on objects a rule may not
/// name), and a rule set learned on a random two thirds of them.
struct World {
    symbols: Symbols,
    examples: Vec<Example>,
    members: Vec<usize>,
    weights: Vec<f64>,
    rule_set: RuleSet,
    alpha: f64,
}

fn world(seed: u64) -> World {
    let (symbols, rs, examples, mut rng) = common::noisy_sampled_world(seed, 30..80);
    let mut order: Vec<usize> = (0..examples.len()).collect();
    order.shuffle(&mut rng);
    let mut members: Vec<usize> = order[..examples.len() * 2 / 3].to_vec();
    members.sort_unstable();
    let weights: Vec<f64> = members.iter().map(|_| rng.random_range(0.2..1.0)).collect();
    let alpha = [1e-5, 0.3, 2.0][rng.random_range(0..3)];
    let params = LearnParams {
        alpha,
        ..LearnParams::default()
    };
    let refs: Vec<&Example> = members.iter().map(|&e| &examples[e]).collect();
    let rule_set = learn_rule_set(&refs, &weights, rs.action, &symbols, &params).rule_set;
    World {
        symbols,
        examples,
        members,
        weights,
        rule_set,
        alpha,
    }
}

/// Calls `f` on each of 24 random worlds with its pool, its rule set indexed on its
/// members, and the learner's settings at its alpha.
fn for_each_world(mut f: impl FnMut(u64, &World, Pool<'_>, &Indexed<'_>, &LearnParams)) {
    for seed in 0..24 {
        let w = world(seed);
        let groups = coverage_groups(&w.examples);
        let pool = Pool {
            examples: &w.examples,
            groups: &groups,
        };
        let params = LearnParams {
            alpha: w.alpha,
            ..LearnParams::default()
        };
        let indexed = Indexed::new(
            &w.rule_set,
            pool,
            &w.members,
            w.weights.clone(),
            params.p_min,
        );
        f(seed, &w, pool, &indexed, &params);
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-7 * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn every_priced_edit_equals_the_change_of_a_full_refit() {
    let (mut priced, mut coverage_edits, mut new_outcomes, mut removals) = (0, 0, 0, 0);
    for_each_world(|seed, w, pool, indexed, params| {
        let refs: Vec<&Example> = w.members.iter().map(|&e| &w.examples[e]).collect();
        let base = refitted_score(&w.rule_set, &refs, &w.weights, w.alpha);

        for (i, &e) in w.members.iter().enumerate() {
            let dll = indexed.removal(e, pool).unwrap();
            let mut rest = refs.clone();
            let mut rest_w = w.weights.clone();
            rest.remove(i);
            rest_w.remove(i);
            let refit = refitted_score(&w.rule_set, &rest, &rest_w, w.alpha);
            assert!(
                close(dll, refit - base),
                "seed {seed}, remove {e}: {dll} vs {}",
                refit - base
            );
            removals += 1;
        }

        for e in (0..w.examples.len()).filter(|e| !w.members.contains(e)) {
            let explained = explain_example(&w.examples[e], &w.symbols, params);
            let edits = indexed.coverage_edits(e, Some(&explained), pool);
            let weight = 0.7;
            let mut more = refs.clone();
            more.push(&w.examples[e]);
            let mut more_w = w.weights.clone();
            more_w.push(weight);
            for p in indexed.additions(e, weight, &edits, pool, w.alpha) {
                let edited = indexed.apply(&p.addition, e, pool);
                let refit = refitted_score(&edited, &more, &more_w, w.alpha);
                assert!(
                    close(-p.cost, refit - base),
                    "seed {seed}, add {e} by {:?}: priced {} vs refit {}",
                    p.addition,
                    -p.cost,
                    refit - base
                );
                priced += 1;
                match p.addition {
                    Addition::Coverage(_) => coverage_edits += 1,
                    Addition::NewOutcome { .. } => new_outcomes += 1,
                    _ => {}
                }
            }
        }
    });
    // The worlds exercise every kind of edit, not only refits.
    assert!(
        removals > 500 && priced > 500,
        "{removals} removals, {priced} additions"
    );
    assert!(coverage_edits > 20, "{coverage_edits} coverage edits");
    assert!(new_outcomes > 5, "{new_outcomes} new outcomes");
}

#[test]
fn an_unpredicted_change_gets_an_outcome_or_a_rule() {
    // A changed experience the rule set leaves to the default rule is cheaper as a new
    // rule than as noise; one its covering rule does not predict is cheaper as an outcome.
    let (mut symbols, truth, _) = common::truth("eq1.rules");
    let examples = common::sampled_examples(&truth, &mut symbols, 300, 42);
    let voids: Vec<usize> = (0..examples.len())
        .filter(|&e| examples[e].is_void())
        .collect();
    let mut empty = RuleSet::new(truth.action);
    let weights = vec![1.0; voids.len()];
    let refs: Vec<&Example> = voids.iter().map(|&e| &examples[e]).collect();
    let p_min = LearnParams::default().p_min;
    empty.refit(&refs, &weights, p_min);
    let groups = coverage_groups(&examples);
    let pool = Pool {
        examples: &examples,
        groups: &groups,
    };
    let indexed = Indexed::new(&empty, pool, &voids, weights, p_min);
    let opened = (0..examples.len())
        .find(|&e| !examples[e].is_void())
        .unwrap();
    let params = LearnParams::default();
    let explained = explain_example(&examples[opened], &symbols, &params);
    let edits = indexed.coverage_edits(opened, Some(&explained), pool);
    let options = indexed.additions(opened, 1.0, &edits, pool, params.alpha);
    let best = options
        .iter()
        .min_by(|a, b| a.cost.total_cmp(&b.cost))
        .unwrap();
    assert!(
        matches!(&best.addition, Addition::Coverage(e) if matches!(e.kind, CoverageKind::NewRule { .. })),
        "{:?}",
        best.addition
    );
    let noise = options
        .iter()
        .find(|p| matches!(p.addition, Addition::Default))
        .unwrap();
    assert!(
        noise.cost > best.cost + 5.0,
        "noise {} vs rule {}",
        noise.cost,
        best.cost
    );
}

#[test]
fn the_cheapest_addition_is_priced_unless_its_bound_shows_it_too_dear() {
    // `cheapest_below` prunes a cluster by a chord of the concave cost in the weight: at
    // every weight it must price the cheapest addition exactly whenever that is below
    // the limit, and at weight 1 (the chord's end) the bound is the price itself, so a
    // limit just under it prunes.
    let (mut exact, mut pruned_at_one, mut pruned_inside) = (0, 0, 0);
    for_each_world(|seed, w, pool, indexed, params| {
        for e in (0..w.examples.len()).filter(|e| !w.members.contains(e)) {
            let explained = explain_example(&w.examples[e], &w.symbols, params);
            let edits = indexed.coverage_edits(e, Some(&explained), pool);
            for weight in [0.0, 0.05, 0.3, 0.7, 1.0] {
                let cheapest = indexed
                    .additions(e, weight, &edits, pool, w.alpha)
                    .iter()
                    .map(|p| p.cost)
                    .fold(f64::INFINITY, f64::min);
                let slack = 1e-6 * (1.0 + cheapest.abs());
                let priced =
                    indexed.cheapest_below(e, weight, &edits, pool, w.alpha, cheapest + slack);
                assert_eq!(priced, Some(cheapest), "seed {seed}, add {e} at {weight}");
                assert_eq!(
                    indexed.cheapest_below(e, weight, &edits, pool, w.alpha, f64::INFINITY),
                    Some(cheapest)
                );
                exact += 1;
                let under =
                    indexed.cheapest_below(e, weight, &edits, pool, w.alpha, cheapest - slack);
                match (under, weight) {
                    (None, 1.0) => pruned_at_one += 1,
                    (None, _) => pruned_inside += 1,
                    (Some(_), 1.0) => panic!("seed {seed}, add {e}: not pruned at weight 1"),
                    (Some(c), _) => assert_eq!(c, cheapest),
                }
            }
        }
    });
    assert!(exact > 1000, "{exact} prices");
    assert!(pruned_at_one > 200, "{pruned_at_one} pruned at weight 1");
    eprintln!("{exact} prices, {pruned_at_one} pruned at 1, {pruned_inside} inside");
}
