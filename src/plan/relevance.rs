//! What can matter to a goal, and search over it.
//!
//! [`relevant`] regresses the goal over the model's ground rules: a ground action is
//! relevant when some instance of it has an outcome that makes a needed literal true, and
//! the literals such an instance needs (its context and deictic restrictions, and the
//! other candidates' restrictions false) are needed in turn, to a fixed point. A literal
//! that holds for certain in the start belief is not needed, and an instance that needs a
//! literal that cannot hold (false at the start, and no outcome makes it true) is none. [`bounded`] is a
//! depth-bounded expectimax over a set of ground actions in a known state, with the
//! planner's own probabilities ([`Belief::options`], [`Belief::unique_probabilities`]).

use std::collections::HashMap;

use super::belief::Belief;
use super::ground::{GLit, Grounding, Instance};
use super::value::{Plan, evaluate};

/// The ground actions that can matter to `goal` from `start`, by index in `g.actions`.
pub fn relevant(g: &Grounding, start: &Belief, goal: &[GLit]) -> Vec<bool> {
    let certain = |(atom, positive): GLit| {
        let q = start.0.get(atom).copied().unwrap_or(0.0);
        if positive { q >= 1.0 } else { q <= 0.0 }
    };
    let atoms = g.atoms.len();
    // needed[atom][sign]
    let mut needed = vec![[false; 2]; atoms];
    let mut queue: Vec<GLit> = Vec::new();
    let need = |l: GLit, needed: &mut Vec<[bool; 2]>, queue: &mut Vec<GLit>| {
        if l.0 < atoms && !certain(l) && !needed[l.0][usize::from(l.1)] {
            needed[l.0][usize::from(l.1)] = true;
            queue.push(l);
        }
    };
    for &l in goal {
        need(l, &mut needed, &mut queue);
    }
    // The instances whose outcomes make each literal true.
    let mut makers: HashMap<GLit, Vec<(usize, usize)>> = HashMap::new();
    for (a, action) in g.actions.iter().enumerate() {
        for (i, inst) in action.instances.iter().enumerate() {
            for (p, ch) in &inst.outcomes {
                if *p > 0.0 {
                    for &l in ch {
                        makers.entry(l).or_default().push((a, i));
                    }
                }
            }
        }
    }
    // A literal can hold: it may hold at the start, or some outcome makes it true. An
    // instance that needs a literal that cannot hold never applies.
    let possible = |(atom, positive): GLit| {
        let q = start.0.get(atom).copied().unwrap_or(0.0);
        (if positive { q > 0.0 } else { q < 1.0 }) || makers.contains_key(&(atom, positive))
    };
    let mut out = vec![false; g.actions.len()];
    let mut used: Vec<Vec<bool>> = g
        .actions
        .iter()
        .map(|a| vec![false; a.instances.len()])
        .collect();
    while let Some(l) = queue.pop() {
        let Some(list) = makers.get(&l) else { continue };
        for &(a, i) in list {
            let inst: &Instance = &g.actions[a].instances[i];
            if !inst.pre.iter().all(|&p| possible(p)) {
                continue;
            }
            out[a] = true;
            if std::mem::replace(&mut used[a][i], true) {
                continue;
            }
            for &p in &inst.pre {
                need(p, &mut needed, &mut queue);
            }
            for ex in &inst.exclusive {
                // The other candidate must fail its restriction: one literal of it false.
                for &(atom, positive) in ex {
                    need((atom, !positive), &mut needed, &mut queue);
                }
            }
        }
    }
    out
}

/// How much work [`bounded`] may do: successor expansions (one action in one state at
/// one depth), a count, so the cut-off is the same on every machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// The most successor expansions before [`bounded`] gives up.
    pub expansions: usize,
}

impl Default for Budget {
    fn default() -> Self {
        Budget {
            expansions: 200_000,
        }
    }
}

/// The value of acting optimally for `horizon` steps from the known state `start`, with
/// the ground actions `actions` only, and the first action of an optimal policy:
/// `V_t(s) = max(idle, max_a sum_{s'} P(s' | s, a) (P_goal(s') + discount V_{t-1}(s')))`,
/// the value PRADA estimates (its reward is the goal's probability after each step;
/// `idle` keeps the goal's probability for the steps that remain). Ties go to the first
/// of `actions`. `None` when `start` is not known (a marginal strictly between 0 and 1)
/// or the search needs more than `budget`.
pub fn bounded(
    g: &Grounding,
    start: &Belief,
    goal: &[GLit],
    actions: &[usize],
    horizon: usize,
    discount: f64,
    budget: Budget,
) -> Option<Plan> {
    if start.0.iter().any(|&q| q > 0.0 && q < 1.0) {
        return None;
    }
    let mut search = Search {
        g,
        goal,
        actions,
        discount,
        memo: HashMap::new(),
        left: budget.expansions,
    };
    // The policy's first action, then the plan it follows along each step's most likely
    // outcome (for the report; execution replans after every step).
    let mut seq = Vec::new();
    let mut value = 0.0;
    let mut s = start.clone();
    for depth in (1..=horizon).rev() {
        if s.all(goal) >= 1.0 {
            break;
        }
        let mut best: Option<(f64, usize)> = None;
        for &a in actions {
            let q = search.q(&s, a, depth)?;
            if q > best.map_or(0.0, |b| b.0) + 1e-12 {
                best = Some((q, a));
            }
        }
        let Some((q, a)) = best else { break };
        if seq.is_empty() {
            value = q;
        }
        seq.push(a);
        let next = successors(g, &s, a).into_iter().fold(
            None,
            |m: Option<(f64, Belief)>, (p, n)| match m {
                Some((q, _)) if q >= p => m,
                _ => Some((p, n)),
            },
        );
        match next {
            Some((_, n)) if n != s => s = n,
            _ => break,
        }
    }
    if seq.is_empty() {
        return Some(Plan {
            steps: Vec::new(),
            value: 0.0,
        });
    }
    // The steps as PRADA reports them (applies, P(goal) after), with the exact value.
    let mut plan = evaluate(g, start, goal, &seq, discount, horizon);
    plan.value = value;
    Some(plan)
}

struct Search<'a> {
    g: &'a Grounding,
    goal: &'a [GLit],
    actions: &'a [usize],
    discount: f64,
    memo: HashMap<(Vec<u64>, usize), f64>,
    /// Expansions left; the search gives up (`None`) at 0.
    left: usize,
}

/// A known state's atoms as bits.
fn key(b: &Belief) -> Vec<u64> {
    let mut bits = vec![0u64; b.0.len().div_ceil(64)];
    for (i, &q) in b.0.iter().enumerate() {
        if q >= 1.0 {
            bits[i / 64] |= 1 << (i % 64);
        }
    }
    bits
}

impl Search<'_> {
    fn value(&mut self, s: &Belief, depth: usize) -> Option<f64> {
        if depth == 0 {
            return Some(0.0);
        }
        let k = (key(s), depth);
        if let Some(&v) = self.memo.get(&k) {
            return Some(v);
        }
        // Doing nothing keeps the goal's probability for the steps that remain.
        let stay = s.all(self.goal);
        let mut best = 0.0;
        let mut w = 1.0;
        for _ in 0..depth {
            best += w * stay;
            w *= self.discount;
        }
        for i in 0..self.actions.len() {
            best = f64::max(best, self.q(s, self.actions[i], depth)?);
        }
        self.memo.insert(k, best);
        Some(best)
    }

    fn q(&mut self, s: &Belief, a: usize, depth: usize) -> Option<f64> {
        self.left = self.left.checked_sub(1)?;
        let mut total = 0.0;
        for (p, next) in successors(self.g, s, a) {
            let r = next.all(self.goal);
            total += p * (r + self.discount * self.value(&next, depth - 1)?);
        }
        Some(total)
    }
}

/// The successor distribution of ground action `a` in the known state `s`: the instance
/// that uniquely applies, each of its outcomes (under the model's semantics) and noise
/// (the state stays); the state stays when none applies.
fn successors(g: &Grounding, s: &Belief, a: usize) -> Vec<(f64, Belief)> {
    let action = &g.actions[a];
    let unique = s.unique_probabilities(action);
    let Some(i) = unique.iter().position(|&u| u >= 1.0) else {
        return vec![(1.0, s.clone())];
    };
    let inst = &action.instances[i];
    let (options, noise) = if inst.renormalise {
        s.options(inst)
    } else {
        let q: Vec<f64> = inst.outcomes.iter().map(|(p, _)| *p).collect();
        let rest = (1.0 - q.iter().sum::<f64>()).max(0.0);
        (q, rest)
    };
    let mut out = Vec::with_capacity(options.len() + 1);
    let mut stay = noise;
    for (q, (_, ch)) in options.iter().zip(&inst.outcomes) {
        if *q <= 0.0 {
            continue;
        }
        let mut next = s.clone();
        for &(atom, positive) in ch {
            if let Some(slot) = next.0.get_mut(atom) {
                *slot = f64::from(u8::from(positive));
            }
        }
        if next == *s {
            stay += q;
        } else {
            out.push((*q, next));
        }
    }
    if stay > 0.0 {
        out.push((stay, s.clone()));
    }
    out
}
