//! Shared helpers for learner tests: fixtures, a random furniture-lite world, sampling
//! ground truth from hand-written rule sets, and comparing learned rules with them.

#![allow(dead_code)]
#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::{Path, PathBuf};

use capel::diff::{Tolerance, diff_models};
use capel::experience::Experience;
use capel::experience::read_examples;
use capel::load::load_domain;
use capel::logic::{Example, GroundAtom, State, Symbols};
use capel::rules::RuleSet;
use capel::syntax::ast::{Conjunction, Domain, LearnedAction, Model, ModelHeader, OutcomeEffect};
use capel::syntax::{Real, Spanned, parse_domain, parse_model};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/learner")
        .join(name)
}

pub fn domain() -> Domain {
    let path = fixture("furniture-lite.capel");
    let text = std::fs::read_to_string(&path).unwrap();
    parse_domain(&text, &path.display().to_string()).unwrap()
}

/// The one action of a hand-written model file, with the symbols it was read against.
pub fn truth(name: &str) -> (Symbols, RuleSet, LearnedAction) {
    let path = fixture(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let model = parse_model(&text, &path.display().to_string()).unwrap();
    let mut symbols = Symbols::from_domain(&domain()).unwrap();
    let la = model.actions[0].clone();
    let rs = RuleSet::from_ast(&la, &mut symbols).unwrap();
    (symbols, rs, la)
}

/// Random furniture-lite experiences (after = before): two planes, two handles, a box
/// and a knob, a random one of them pushed. Each jointed object is closed (0.4), open
/// (0.3) or in between (0.3, neither literal): with only two joint states an outcome
/// such as "opens" would explain every already-open object too, and contexts would not
/// be identifiable under NID semantics. Non-box objects are blocked with probability
/// 0.3; the box blocks with probability 0.5, a handle with 0.2.
pub fn random_experiences(n: usize, seed: u64) -> Vec<Experience> {
    let objects = [
        ("o1", "plane"),
        ("o2", "plane"),
        ("o3", "handle"),
        ("o4", "handle"),
        ("o5", "box"),
        ("o6", "knob"),
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let mut before = Vec::new();
            for (o, t) in objects {
                before.push(format!("({t} {o})"));
                if t != "box" {
                    let u: f64 = rng.random();
                    if u < 0.4 {
                        before.push(format!("(jointClosed {o})"));
                    } else if u < 0.7 {
                        before.push(format!("(jointOpen {o})"));
                    }
                    if rng.random_bool(0.3) {
                        before.push(format!("(blocked {o})"));
                    }
                }
                let blocking = match t {
                    "box" => 0.5,
                    "handle" => 0.2,
                    _ => 0.0,
                };
                if rng.random_bool(blocking) {
                    before.push(format!("(blocking {o})"));
                }
            }
            let object = objects[rng.random_range(0..objects.len())].0.to_string();
            let record = serde_json::json!({
                "object": object,
                "direction": [1.0, 0.0, 0.0],
                "before": before,
                "after": before,
            });
            serde_json::from_value(record).unwrap()
        })
        .collect()
}

/// Examples whose after-states are drawn from `rs`.
pub fn sampled_examples(rs: &RuleSet, symbols: &mut Symbols, n: usize, seed: u64) -> Vec<Example> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    random_experiences(n, seed)
        .iter()
        .map(|e| {
            let ex = capel::experience::to_example(e, symbols).unwrap();
            let after: State = rs.sample_successor(&ex, &mut rng);
            Example::new(ex.action, ex.args.clone(), ex.before.clone(), after)
        })
        .collect()
}

/// Asserts the learned action has the same rules (contexts, references, outcomes) as
/// the ground truth, with every probability within `tol`, by `capel diff`'s semantics.
/// Noise is folded into the no-change outcome first: sampled ground truth's noise
/// changes nothing, so the two are indistinguishable in the data.
pub fn assert_same_rules(learned: &LearnedAction, truth: &LearnedAction, tol: f64) {
    let model = |la: &LearnedAction| Model {
        name: la.name.clone(),
        header: ModelHeader::default(),
        actions: vec![noise_as_no_change(la)],
        comments: Default::default(),
        loc: Default::default(),
    };
    let tol = Tolerance {
        probability: tol,
        ..Tolerance::default()
    };
    let d = diff_models(&model(learned), &model(truth), tol);
    assert!(d.is_empty(), "learned rules differ from the truth:\n{d}");
}

fn noise_as_no_change(la: &LearnedAction) -> LearnedAction {
    let mut la = la.clone();
    for r in &mut la.rules {
        let noise: f64 = r
            .outcomes
            .iter()
            .filter(|o| matches!(o.effect, OutcomeEffect::Noise))
            .map(|o| o.probability.get())
            .sum();
        r.outcomes
            .retain(|o| !matches!(o.effect, OutcomeEffect::Noise));
        match r
            .outcomes
            .iter_mut()
            .find(|o| matches!(&o.effect, OutcomeEffect::Changes(c) if c.literals.is_empty()))
        {
            Some(o) => o.probability = Spanned::unspanned(Real(o.probability.get() + noise)),
            None if noise > 0.0 => {
                let mut o = r.outcomes[0].clone();
                o.effect = OutcomeEffect::Changes(Conjunction::default());
                o.probability = Spanned::unspanned(Real(noise));
                r.outcomes.push(o);
            }
            None => {}
        }
        r.outcomes.retain(|o| o.probability.get() > 0.0);
    }
    la
}

/// The push world's first 100 training experiences (tests/fixtures/push), with its
/// symbols.
pub fn push_train100() -> (Symbols, Vec<Example>) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/push");
    let domain = load_domain(&dir.join("push.capel")).unwrap();
    let mut symbols = Symbols::from_domain(&domain).unwrap();
    let data = read_examples(&dir.join("train100.jsonl"), &mut symbols).unwrap();
    (symbols, data.examples)
}

/// Flips a random unary atom of the after-state in a quarter of `examples`: changes no
/// rule predicts, on objects a rule may not name.
pub fn flip_random_unary(examples: &mut [Example], symbols: &Symbols, rng: &mut ChaCha8Rng) {
    let unary: Vec<_> = symbols
        .predicates()
        .filter(|&(_, arity)| arity == 1)
        .map(|(p, _)| p)
        .collect();
    for ex in examples {
        if !rng.random_bool(0.25) {
            continue;
        }
        let p = unary[rng.random_range(0..unary.len())];
        let objects = ex.before.objects();
        let o = objects[rng.random_range(0..objects.len())];
        let atom = GroundAtom::new(p, &[o]);
        let mut after: Vec<_> = ex.after.atoms().to_vec();
        if ex.after.holds(atom) {
            after.retain(|a| *a != atom);
        } else {
            after.push(atom);
        }
        *ex = Example::new(
            ex.action,
            ex.args.clone(),
            ex.before.clone(),
            State::new(after),
        );
    }
}

/// A random world for learner tests: experiences sampled from one of three fixtures'
/// rules (by `seed`), as many as a draw from `sizes`, with [`flip_random_unary`]
/// applied; returns the fixture's rule set and the random stream too, for further
/// draws.
pub fn noisy_sampled_world(
    seed: u64,
    sizes: std::ops::Range<usize>,
) -> (Symbols, RuleSet, Vec<Example>, ChaCha8Rng) {
    let name = ["three-contexts.rules", "eq1.rules", "deictic-effect.rules"][seed as usize % 3];
    let (mut symbols, rs, _) = truth(name);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = rng.random_range(sizes);
    let mut examples = sampled_examples(&rs, &mut symbols, n, seed);
    flip_random_unary(&mut examples, &symbols, &mut rng);
    (symbols, rs, examples, rng)
}
