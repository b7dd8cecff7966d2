//! One probabilistic model for the sampler, the scorer and the learner under change
//! semantics: experiences drawn from a model score, by `capel score`'s function, exactly
//! the log-probabilities the sampler drew; under Pasula semantics they do not (an
//! outcome whose literals already hold "explains" the unchanged state as well); and the
//! learner recovers the drawing model's probabilities from its own samples.

#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

use capel::logic::{ActionId, Example, GroundAtom, Lit, ObjId, PredId, Semantics, State, Symbols};
use capel::rules::learn::{LearnParams, learn_rule_set};
use capel::rules::{EvalOptions, Outcome, Rule, RuleSet, score_model};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const BOX: PredId = PredId(0);
const BLOCKING: PredId = PredId(1);
const PUSH: ActionId = ActionId(0);

fn symbols() -> Symbols {
    let mut s = Symbols::new();
    s.add_predicate("box", 1).unwrap();
    s.add_predicate("blocking", 1).unwrap();
    s.add_action("push", 1).unwrap();
    s.intern_object("o1").unwrap();
    s
}

/// A push on a box: from a blocking box, it stops blocking (0.5) or stays (0.3); from a
/// free box, it starts blocking (0.2) or stays. Noise `noise`.
fn model(sem: Semantics, noise: f64) -> RuleSet {
    let x = |p| Lit::vars(p, &[0]);
    let mut rule = Rule::new(PUSH, 1, vec![], vec![x(BOX)]);
    rule.outcomes = vec![
        Outcome::new(vec![x(BLOCKING).negated()], 0.5 * (1.0 - noise)),
        Outcome::new(vec![x(BLOCKING)], 0.2 * (1.0 - noise)),
        Outcome::new(vec![], 0.3 * (1.0 - noise)),
    ];
    rule.noise = noise;
    RuleSet {
        rules: vec![rule],
        semantics: sem,
        ..RuleSet::new(PUSH)
    }
}

/// `n` experiences drawn from `rs` on random before-states, and the probability the
/// sampler drew for each.
fn draw_each(rs: &RuleSet, n: usize, seed: u64) -> (Vec<Example>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let o = ObjId(0);
    let mut drawn = Vec::with_capacity(n);
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let mut atoms = vec![GroundAtom::new(BOX, &[o])];
        if rng.random_bool(0.5) {
            atoms.push(GroundAtom::new(BLOCKING, &[o]));
        }
        let before = State::new(atoms);
        let probe = Example::new(PUSH, vec![o], before.clone(), before.clone());
        let (after, p) = rs.sample_outcome(&probe, &mut rng);
        drawn.push(p);
        out.push(Example::new(PUSH, vec![o], before, after));
    }
    (out, drawn)
}

/// [`draw_each`] with the summed log of the drawn probabilities.
fn draw(rs: &RuleSet, n: usize, seed: u64) -> (Vec<Example>, f64) {
    let (out, drawn) = draw_each(rs, n, seed);
    (out, drawn.iter().map(|p| p.ln()).sum())
}

fn scored(rs: &RuleSet, examples: &[Example]) -> f64 {
    let refs: Vec<&Example> = examples.iter().collect();
    let opts = EvalOptions {
        p_min: 1e-6,
        ..EvalOptions::default()
    };
    score_model(std::slice::from_ref(rs), &refs, &symbols(), &opts)
        .total
        .total_ll
}

#[test]
fn a_sample_scores_as_drawn_under_change_semantics_only() {
    // Without noise the two are the same number.
    let changes = model(Semantics::Changes, 0.0);
    let (data, drawn) = draw(&changes, 2_000, 7);
    let ll = scored(&changes, &data);
    assert!((ll - drawn).abs() <= 1e-9 * drawn.abs(), "{ll} vs {drawn}");
    // With noise, every draw of an outcome scores its drawn probability plus the noise
    // outcome's p_min share. (A noise draw leaves the state as it is, which the model
    // scores by the no-change outcome: noise's p_min is a density over states it does
    // not name, so no sampler draws from it.)
    let noisy = model(Semantics::Changes, 0.01);
    let (data, drawn) = draw_each(&noisy, 2_000, 8);
    let mut outcomes = 0;
    for (ex, &p) in data.iter().zip(&drawn) {
        let noise_share = if ex.before.len() == 2 {
            0.01 / (0.8 * 0.99 + 0.01)
        } else {
            0.01 / (0.5 * 0.99 + 0.01)
        };
        if (p - noise_share).abs() < 1e-12 {
            continue;
        }
        outcomes += 1;
        let lik = noisy.likelihood(ex, 1e-6);
        assert!(
            lik >= p && lik - p <= noise_share * 1e-6 + 1e-15,
            "{lik} vs {p}"
        );
    }
    assert!(outcomes > 1_900, "{outcomes}");
    // Pasula semantics: the unblocking outcome also "explains" the unchanged push on a
    // free box, and the starting-to-block one the unchanged push on a blocking box, so
    // the score is not what was drawn.
    let pasula = model(Semantics::Pasula, 0.0);
    let (data, drawn) = draw(&pasula, 2_000, 7);
    let ll = scored(&pasula, &data);
    assert!(ll - drawn > 100.0, "{ll} vs {drawn}");
}

#[test]
fn the_learner_recovers_the_sampling_model_under_change_semantics() {
    let truth = model(Semantics::Changes, 0.0);
    let (data, _) = draw(&truth, 4_000, 11);
    let refs: Vec<&Example> = data.iter().collect();
    let params = LearnParams {
        alpha: 1.0,
        semantics: Semantics::Changes,
        ..LearnParams::default()
    };
    let learned = learn_rule_set(&refs, &[], PUSH, &symbols(), &params).rule_set;
    assert_eq!(learned.semantics, Semantics::Changes);
    // P(stops blocking | blocking) = 0.5 / 0.8 and P(starts | free) = 0.2 / 0.5 under
    // the truth; the learned model must predict both within sampling error (n = 2,000
    // per state: standard error about 0.011).
    let o = ObjId(0);
    let blocking = State::new(vec![
        GroundAtom::new(BOX, &[o]),
        GroundAtom::new(BLOCKING, &[o]),
    ]);
    let free = State::new(vec![GroundAtom::new(BOX, &[o])]);
    let p = |before: &State, after: &State| {
        learned.likelihood(
            &Example::new(PUSH, vec![o], before.clone(), after.clone()),
            1e-6,
        )
    };
    let stops = p(&blocking, &free);
    let starts = p(&free, &blocking);
    assert!((stops - 0.625).abs() < 0.04, "P(stops blocking) = {stops}");
    assert!((starts - 0.4).abs() < 0.04, "P(starts blocking) = {starts}");
    assert!((p(&blocking, &blocking) + stops - 1.0).abs() < 0.01);
}
