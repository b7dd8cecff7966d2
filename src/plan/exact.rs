//! Exact expectimax over true relational states, for problems small enough to
//! enumerate: the reference PRADA is tested against.
//!
//! `V_T(s) = max_a sum_{s'} P(s' | s, a) ([goal(s')] + discount * V_{T-1}(s'))`, with the
//! rules' exact semantics (unique coverage, deictic references that pick out exactly one
//! object, the model's outcome semantics); the noise outcome and the default rule leave
//! the state unchanged.

use std::collections::HashMap;

use crate::logic::{Example, GroundAtom, ObjId, State};
use crate::rules::{Coverage, RuleSet};

/// A ground goal literal.
pub type Goal = Vec<(GroundAtom, bool)>;

fn holds(goal: &Goal, s: &State) -> bool {
    goal.iter().all(|&(a, positive)| s.holds(a) == positive)
}

/// The successor distribution of `action(object)` in `s`.
pub fn successors(rs: &RuleSet, object: ObjId, s: &State) -> Vec<(f64, State)> {
    let ex = Example::new(rs.action, vec![object], s.clone(), s.clone());
    match rs.coverage(&ex) {
        Coverage::Default { .. } => vec![(1.0, s.clone())],
        Coverage::Rule { index, sub } => {
            let rule = &rs.rules[index];
            let (probs, _) = rule.options(s, sub.objects(), rs.semantics);
            let mut out = Vec::new();
            let mut rest = 1.0;
            for (o, &p) in rule.outcomes.iter().zip(&probs) {
                let mut add = Vec::new();
                let mut del = Vec::new();
                for l in &o.changes {
                    if let Some(a) = l.ground(sub.objects()) {
                        if l.positive() {
                            add.push(a)
                        } else {
                            del.push(a)
                        }
                    }
                }
                out.push((p, s.apply(&add, &del)));
                rest -= p;
            }
            if rest > 1e-12 {
                out.push((rest, s.clone()));
            }
            out
        }
    }
}

/// The optimal value and first action (`(rule set index, object)`) within `horizon`.
pub fn expectimax(
    rule_sets: &[RuleSet],
    objects: &[ObjId],
    start: &State,
    goal: &Goal,
    horizon: usize,
    discount: f64,
) -> (f64, Option<(usize, ObjId)>) {
    let mut memo: HashMap<(State, usize), f64> = HashMap::new();
    let mut best = (0.0, None);
    if horizon == 0 {
        return best;
    }
    for (ai, rs) in rule_sets.iter().enumerate() {
        for &o in objects {
            let v = q_value(
                rule_sets, objects, rs, o, start, goal, horizon, discount, &mut memo,
            );
            if v > best.0 + 1e-12 {
                best = (v, Some((ai, o)));
            }
        }
    }
    best
}

/// The exact value of taking `rule_sets[action](object)` first, then acting optimally.
#[expect(clippy::too_many_arguments, reason = "the problem's fixed context")]
pub fn first_action_value(
    rule_sets: &[RuleSet],
    objects: &[ObjId],
    action: usize,
    object: ObjId,
    start: &State,
    goal: &Goal,
    horizon: usize,
    discount: f64,
) -> f64 {
    if horizon == 0 {
        return 0.0;
    }
    let mut memo = HashMap::new();
    q_value(
        rule_sets,
        objects,
        &rule_sets[action],
        object,
        start,
        goal,
        horizon,
        discount,
        &mut memo,
    )
}

#[expect(clippy::too_many_arguments, reason = "the recursion's fixed context")]
fn q_value(
    rule_sets: &[RuleSet],
    objects: &[ObjId],
    rs: &RuleSet,
    o: ObjId,
    s: &State,
    goal: &Goal,
    depth: usize,
    discount: f64,
    memo: &mut HashMap<(State, usize), f64>,
) -> f64 {
    successors(rs, o, s)
        .into_iter()
        .map(|(p, next)| {
            let r = f64::from(u8::from(holds(goal, &next)));
            p * (r + discount * value(rule_sets, objects, &next, goal, depth - 1, discount, memo))
        })
        .sum()
}

fn value(
    rule_sets: &[RuleSet],
    objects: &[ObjId],
    s: &State,
    goal: &Goal,
    depth: usize,
    discount: f64,
    memo: &mut HashMap<(State, usize), f64>,
) -> f64 {
    if depth == 0 {
        return 0.0;
    }
    if let Some(&v) = memo.get(&(s.clone(), depth)) {
        return v;
    }
    let mut best = 0.0f64;
    for rs in rule_sets {
        for &o in objects {
            best = best.max(q_value(
                rule_sets, objects, rs, o, s, goal, depth, discount, memo,
            ));
        }
    }
    memo.insert((s.clone(), depth), best);
    best
}
