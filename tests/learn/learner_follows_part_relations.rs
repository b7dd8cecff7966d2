//! Two cabinets in one scene, each a frame with a door, a knob and a latch, tied by
//! `(partOf ?part ?whole)`. Pulling a knob opens its own door only while that door's
//! latch is open. With both doors closed no unary restriction picks out the knob's door,
//! so the learner must reach it through the relation (knob -> door) and the latch
//! through another (door -> latch), and the learned model must predict both cabinets.

#![allow(
    clippy::unwrap_used,
    clippy::panic,
    reason = "test code: a failure should stop the run"
)]

use capel::logic::{ActionId, Example, GroundAtom, ObjId, State, Symbols};
use capel::rules::learn::{AlphaSearch, LearnParams, learn_rule_set_auto};
use capel::rules::{Coverage, RuleSet};
use capel::syntax::ast::{Model, ModelHeader};
use capel::syntax::{Spanned, parse_domain, print_model};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const DOMAIN: &str = "
(domain cabinets
  (:types frame door knob latch)
  (:predicates (jointOpen ?o) (jointClosed ?o) (partOf ?part ?whole))
  (:action pull ?o))";

struct World {
    symbols: Symbols,
    action: ActionId,
    /// Per cabinet: frame, door, knob, latch.
    cabinets: Vec<[ObjId; 4]>,
}

fn world() -> World {
    let domain = parse_domain(DOMAIN, "cabinets.capel").unwrap();
    let mut symbols = Symbols::from_domain(&domain).unwrap();
    let action = symbols.action("pull").unwrap();
    let mut cabinets = Vec::new();
    for c in 1..=2 {
        let mut ids = [ObjId(0); 4];
        for (k, part) in ["frame", "door", "knob", "latch"].iter().enumerate() {
            ids[k] = symbols.intern_object(&format!("{part}{c}")).unwrap();
        }
        cabinets.push(ids);
    }
    World {
        symbols,
        action,
        cabinets,
    }
}

impl World {
    fn atom(&self, pred: &str, args: &[ObjId]) -> GroundAtom {
        GroundAtom::new(self.symbols.predicate(pred).unwrap(), args)
    }

    /// The state with each cabinet's door and latch open or closed.
    fn state(&self, open: &[(bool, bool)]) -> State {
        let mut atoms = Vec::new();
        for (&[frame, door, knob, latch], &(door_open, latch_open)) in
            self.cabinets.iter().zip(open)
        {
            for (o, t) in [
                (frame, "frame"),
                (door, "door"),
                (knob, "knob"),
                (latch, "latch"),
            ] {
                atoms.push(self.atom(t, &[o]));
            }
            atoms.push(self.atom("partOf", &[knob, door]));
            atoms.push(self.atom("partOf", &[latch, door]));
            atoms.push(self.atom("partOf", &[door, frame]));
            for (o, is_open) in [(door, door_open), (latch, latch_open)] {
                atoms.push(self.atom(if is_open { "jointOpen" } else { "jointClosed" }, &[o]));
            }
        }
        State::new(atoms)
    }

    /// Pulling knob `c` opens door `c` (probability 0.9) when it is closed and latch `c`
    /// is open; pulling latch `c` toggles it (probability 0.5).
    fn experience(&self, open: &[(bool, bool)], c: usize, knob: bool, happens: bool) -> Example {
        let before = self.state(open);
        let mut after = open.to_vec();
        let (door_open, latch_open) = open[c];
        if happens {
            if knob && !door_open && latch_open {
                after[c].0 = true;
            } else if !knob {
                after[c].1 = !latch_open;
            }
        }
        let [_, _, k, l] = self.cabinets[c];
        Example::new(
            self.action,
            vec![if knob { k } else { l }],
            before,
            self.state(&after),
        )
    }

    fn random(&self, n: usize, seed: u64) -> Vec<Example> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let open: Vec<(bool, bool)> = (0..2)
                    .map(|_| (rng.random_bool(0.3), rng.random_bool(0.5)))
                    .collect();
                let c = rng.random_range(0..2);
                let knob = rng.random_bool(0.6);
                let happens = rng.random_bool(if knob { 0.9 } else { 0.5 });
                self.experience(&open, c, knob, happens)
            })
            .collect()
    }
}

/// The probability the rule set gives the experience's after-state.
fn probability(rs: &RuleSet, ex: &Example) -> f64 {
    rs.likelihood(ex, 1e-6)
}

#[test]
fn the_learned_model_names_the_knobs_door_through_part_of() {
    // Both ways ExplainExamples may treat references nothing speaks of: the latch's
    // reference must survive either.
    for retrim_unused_refs in [false, true] {
        learns_the_part_of_model(LearnParams {
            seed: 3,
            retrim_unused_refs,
            ..LearnParams::default()
        });
    }
}

fn learns_the_part_of_model(params: LearnParams) {
    let w = world();
    let examples = w.random(800, 11);
    let refs: Vec<&Example> = examples.iter().collect();
    let weights = vec![1.0; refs.len()];
    let auto = learn_rule_set_auto(
        &refs,
        &weights,
        w.action,
        &w.symbols,
        &params,
        &AlphaSearch::default(),
    );
    let rs = &auto.report.rule_set;
    let printed = print_model(&Model {
        name: Spanned::unspanned("learned".to_string()),
        header: ModelHeader {
            domain: Spanned::unspanned("cabinets".to_string()),
            ..ModelHeader::default()
        },
        actions: vec![rs.to_ast(&w.symbols)],
        comments: Default::default(),
        loc: Default::default(),
    });
    let part_of = w.symbols.predicate("partOf").unwrap();

    for c in 0..2 {
        let other = 1 - c;
        // Both doors closed; this cabinet's latch open, the other's closed.
        let mut open = vec![(false, false); 2];
        open[c].1 = true;
        let opens = w.experience(&open, c, true, true);
        let stays = w.experience(&open, c, true, false);
        let p_open = probability(rs, &opens);
        assert!(
            (0.8..=0.98).contains(&p_open),
            "cabinet {c}: P(door opens) = {p_open} ({params:?})\n{printed}"
        );
        assert!(probability(rs, &stays) > 0.02 && probability(rs, &stays) < 0.2);
        // The rule that predicts it reaches the door through `partOf`.
        let Coverage::Rule { index, sub } = rs.coverage(&opens) else {
            panic!("cabinet {c}: no unique rule\n{printed}");
        };
        let rule = &rs.rules[index];
        let door = w.cabinets[c][1];
        let door_var = sub.var_of(door).unwrap();
        assert!(
            rule.deictic
                .iter()
                .flatten()
                .any(|l| l.pred() == part_of && l.mentions_var(0) && l.mentions_var(door_var)),
            "cabinet {c}: the door is not reached through partOf\n{printed}"
        );

        // This cabinet's latch closed, the other's open: pulling this knob does nothing.
        let mut open = vec![(false, false); 2];
        open[other].1 = true;
        let blocked = w.experience(&open, c, true, false);
        // The after-state in which this door opened although its latch was closed.
        let mut after_open = open.clone();
        after_open[c].0 = true;
        let wrongly = Example::new(
            w.action,
            vec![w.cabinets[c][2]],
            w.state(&open),
            w.state(&after_open),
        );
        assert!(
            probability(rs, &blocked) > 0.9,
            "cabinet {c}: P(no change | latch closed) = {}\n{printed}",
            probability(rs, &blocked)
        );
        assert!(
            probability(rs, &wrongly) < 0.01,
            "cabinet {c}: P(door opens | latch closed) = {}\n{printed}",
            probability(rs, &wrongly)
        );
    }
}
