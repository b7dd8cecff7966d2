//! Shared helpers for learner tests: fixtures, a random furniture-lite world, sampling
//! ground truth from hand-written rule sets, and comparing learned rules with them.

#![allow(dead_code)]
#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::{Path, PathBuf};

use capel::experience::Experience;
use capel::logic::{Example, State, Symbols};
use capel::rules::RuleSet;
use capel::syntax::ast::{Conjunction, Domain, LearnedAction, OutcomeEffect};
use capel::syntax::{parse_domain, parse_model, print_literal};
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

/// `(context, deictic restrictions, [(changes, probability)])` of each rule, printed;
/// noise is folded into the no-change outcome (sampling's noise changes nothing).
pub type RuleShape = (String, Vec<String>, Vec<(String, f64)>);

/// A conjunction's literals, printed and sorted.
fn sorted(c: &Conjunction) -> String {
    let mut lits: Vec<String> = c.literals.iter().map(print_literal).collect();
    lits.sort();
    lits.join(" ")
}

pub fn shapes(la: &LearnedAction) -> Vec<RuleShape> {
    let mut out: Vec<RuleShape> = la
        .rules
        .iter()
        .map(|r| {
            let mut outcomes: Vec<(String, f64)> = Vec::new();
            let mut noise = 0.0;
            for o in &r.outcomes {
                match &o.effect {
                    OutcomeEffect::Noise => noise += o.probability.get(),
                    OutcomeEffect::Changes(c) => outcomes.push((sorted(c), o.probability.get())),
                }
            }
            match outcomes.iter_mut().find(|(c, _)| c.is_empty()) {
                Some(o) => o.1 += noise,
                None => outcomes.push((String::new(), noise)),
            }
            outcomes.retain(|(_, p)| *p > 0.0);
            outcomes.sort_by(|a, b| a.0.cmp(&b.0));
            let mut refs: Vec<String> = r.deictic.iter().map(|d| sorted(&d.restriction)).collect();
            refs.sort();
            (sorted(&r.context), refs, outcomes)
        })
        .collect();
    out.sort_by(|a, b| (&a.0, &a.1).cmp(&(&b.0, &b.1)));
    out
}

/// Asserts the learned action has the same rules (contexts, references, outcomes) as
/// the ground truth, with every probability within `tol`.
pub fn assert_same_rules(learned: &LearnedAction, truth: &LearnedAction, tol: f64) {
    let l = shapes(learned);
    let t = shapes(truth);
    let text = |s: &[RuleShape]| format!("{s:#?}");
    assert_eq!(
        l.len(),
        t.len(),
        "rule count differs:\nlearned {}\ntruth {}",
        text(&l),
        text(&t)
    );
    for (lr, tr) in l.iter().zip(&t) {
        assert_eq!(
            (&lr.0, &lr.1),
            (&tr.0, &tr.1),
            "contexts differ:\nlearned {}\ntruth {}",
            text(&l),
            text(&t)
        );
        let names = |r: &RuleShape| r.2.iter().map(|o| o.0.clone()).collect::<Vec<_>>();
        assert_eq!(
            names(lr),
            names(tr),
            "outcomes differ:\nlearned {}\ntruth {}",
            text(&l),
            text(&t)
        );
        for (lo, to) in lr.2.iter().zip(&tr.2) {
            assert!(
                (lo.1 - to.1).abs() <= tol,
                "probability of {} is {}, truth {}",
                lo.0,
                lo.1,
                to.1
            );
        }
    }
}
