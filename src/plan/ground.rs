//! Grounding: a model's rule sets over a scenario's objects become ground actions
//! `ck(o)`, each with its rule instances (one per binding of the deictic variables).

use crate::fx::FxMap;
use crate::logic::{GroundAtom, Lit, ObjId, Semantics};
use crate::rules::RuleSet;

/// A ground literal: an atom (its index in [`Grounding::atoms`]) and its sign.
pub type GLit = (usize, bool);

/// One rule under one binding of all its variables.
#[derive(Clone, Debug)]
pub struct Instance {
    /// The rule's index in its rule set (instances of one rule exclude each other).
    pub rule: usize,
    /// Context and deictic restrictions, ground.
    pub pre: Vec<GLit>,
    /// For each deictic reference, the restriction grounded at every other candidate
    /// object: none of them may hold, or the reference is ambiguous.
    pub exclusive: Vec<Vec<GLit>>,
    /// Outcomes: probability and ground changes.
    pub outcomes: Vec<(f64, Vec<GLit>)>,
    /// The noise outcome's probability.
    pub noise: f64,
    /// Change semantics: an outcome is an option only where all its changes are false,
    /// and the options renormalise ([`crate::logic::Semantics`]).
    pub renormalise: bool,
}

/// `ck(o)`: a learned action applied to one object.
#[derive(Clone, Debug)]
pub struct GroundAction {
    /// Index of the rule set (learned action) in the model.
    pub action: usize,
    /// The object it is applied to (its argument).
    pub object: ObjId,
    /// Its rules, grounded for every binding of their deictic references.
    pub instances: Vec<Instance>,
    /// How many rules the action's rule set has.
    pub rules: usize,
}

/// Every ground action of a model over a set of objects, and the atoms they mention.
#[derive(Clone, Debug, Default)]
pub struct Grounding {
    /// The ground atoms the actions mention, by atom index.
    pub atoms: Vec<GroundAtom>,
    index: FxMap<GroundAtom, usize>,
    /// The ground actions, by rule set, then object.
    pub actions: Vec<GroundAction>,
}

impl Grounding {
    /// The index of `a`, added to the atoms when new.
    pub fn atom_index(&mut self, a: GroundAtom) -> usize {
        if let Some(&i) = self.index.get(&a) {
            return i;
        }
        self.atoms.push(a);
        self.index.insert(a, self.atoms.len() - 1);
        self.atoms.len() - 1
    }

    /// The index of `a`, if the grounding mentions it.
    pub fn find(&self, a: GroundAtom) -> Option<usize> {
        self.index.get(&a).copied()
    }

    /// Grounds every rule set for every object in `graspable` (the action's argument);
    /// deictic variables range over `objects`.
    pub fn new(rule_sets: &[RuleSet], graspable: &[ObjId], objects: &[ObjId]) -> Self {
        let mut g = Grounding::default();
        for (ai, rs) in rule_sets.iter().enumerate() {
            for &o in graspable {
                let mut instances = Vec::new();
                let renormalise = rs.semantics == Semantics::Changes;
                for (ri, rule) in rs.rules.iter().enumerate() {
                    let mut sub = vec![o];
                    g.bind_refs(
                        (ri, renormalise),
                        rule,
                        0,
                        &mut sub,
                        objects,
                        &mut instances,
                    );
                }
                g.actions.push(GroundAction {
                    action: ai,
                    object: o,
                    instances,
                    rules: rs.rules.len(),
                });
            }
        }
        g
    }

    fn ground_lits(&mut self, lits: &[Lit], sub: &[ObjId]) -> Option<Vec<GLit>> {
        let mut out = Vec::with_capacity(lits.len());
        for l in lits {
            let atom = l.ground(sub)?;
            out.push((self.atom_index(atom), l.positive()));
        }
        Some(out)
    }

    fn bind_refs(
        &mut self,
        (ri, renormalise): (usize, bool),
        rule: &crate::rules::Rule,
        depth: usize,
        sub: &mut Vec<ObjId>,
        objects: &[ObjId],
        out: &mut Vec<Instance>,
    ) {
        if depth == rule.deictic.len() {
            let mut pre = Vec::new();
            for r in &rule.deictic {
                match self.ground_lits(r, sub) {
                    Some(l) => pre.extend(l),
                    None => return,
                }
            }
            let Some(ctx) = self.ground_lits(&rule.context, sub) else {
                return;
            };
            pre.extend(ctx);
            pre.sort_unstable();
            pre.dedup();
            // A literal and its negation: the instance can never apply.
            if pre.windows(2).any(|w| w[0].0 == w[1].0) {
                return;
            }
            let mut exclusive = Vec::new();
            for (i, r) in rule.deictic.iter().enumerate() {
                let chosen = sub[rule.arity + i];
                for &other in objects {
                    if other == chosen || sub[..rule.arity + i].contains(&other) {
                        continue;
                    }
                    let mut alt: Vec<ObjId> = sub[..rule.arity + i].to_vec();
                    alt.push(other);
                    if let Some(l) = self.ground_lits(r, &alt) {
                        exclusive.push(l);
                    }
                }
            }
            let mut outcomes = Vec::new();
            for o in &rule.outcomes {
                if let Some(ch) = self.ground_lits(&o.changes, sub) {
                    outcomes.push((o.probability, ch));
                }
            }
            out.push(Instance {
                rule: ri,
                pre,
                exclusive,
                outcomes,
                noise: rule.noise,
                renormalise,
            });
            return;
        }
        for &o in objects {
            if sub.contains(&o) {
                continue;
            }
            sub.push(o);
            self.bind_refs((ri, renormalise), rule, depth + 1, sub, objects, out);
            sub.pop();
        }
    }

    /// Every change some outcome of some rule instance makes.
    pub fn outcome_literals(&self) -> impl Iterator<Item = GLit> + '_ {
        self.actions
            .iter()
            .flat_map(|a| &a.instances)
            .flat_map(|i| &i.outcomes)
            .flat_map(|(_, ch)| ch.iter().copied())
    }

    /// The same grounding without what can never matter from `start`: an atom that is
    /// false in `start` and that no outcome makes true keeps a marginal of exactly 0.0
    /// through every [`Belief::step`](super::belief::Belief::step), so an instance that
    /// needs it is dropped (it would apply with probability exactly 0), and so is an
    /// exclusivity test that needs it (its factor is exactly 1); the negative literals of
    /// such atoms (probability exactly 1) leave the literal lists. Every probability the
    /// planner computes on the result is bit-identical to the full grounding's; the
    /// ground actions keep their indices.
    pub fn live(&self, start: &[f64]) -> Grounding {
        let mut can_become_true = vec![false; self.atoms.len()];
        for (atom, positive) in self.outcome_literals() {
            if positive && let Some(slot) = can_become_true.get_mut(atom) {
                *slot = true;
            }
        }
        let never: Vec<bool> = (0..self.atoms.len())
            .map(|atom| !can_become_true[atom] && start.get(atom).copied().unwrap_or(0.0) == 0.0)
            .collect();
        let never = |atom: usize| never.get(atom).copied().unwrap_or(true);
        // `None` when a literal can never hold; otherwise the literals that can fail.
        let keep = |lits: &[GLit]| -> Option<Vec<GLit>> {
            if lits.iter().any(|&(atom, positive)| positive && never(atom)) {
                return None;
            }
            Some(
                lits.iter()
                    .copied()
                    .filter(|&(atom, positive)| positive || !never(atom))
                    .collect(),
            )
        };
        let actions = self
            .actions
            .iter()
            .map(|a| GroundAction {
                action: a.action,
                object: a.object,
                rules: a.rules,
                instances: a
                    .instances
                    .iter()
                    .filter_map(|i| {
                        Some(Instance {
                            rule: i.rule,
                            pre: keep(&i.pre)?,
                            exclusive: i.exclusive.iter().filter_map(|ex| keep(ex)).collect(),
                            outcomes: i.outcomes.clone(),
                            noise: i.noise,
                            renormalise: i.renormalise,
                        })
                    })
                    .collect(),
            })
            .collect();
        Grounding {
            atoms: self.atoms.clone(),
            index: self.index.clone(),
            actions,
        }
    }

    /// The index of ground action `action(object)`.
    pub fn action_of(&self, action: usize, object: ObjId) -> Option<usize> {
        self.actions
            .iter()
            .position(|a| a.action == action && a.object == object)
    }
}
