//! ExplainExamples (Pasula et al. 2007, Sec. 5.2): a rule built from one example (its
//! action arguments, deictic references to the other objects that changed, and every
//! literal over those variables as context), then trimmed greedily in the context of
//! the rules learned so far.

use std::rc::Rc;

use crate::logic::{Example, Lit, ObjId, resolve_reference};

use super::bits::Bits;
use super::outcomes::Fit;
use super::search::{Base, Cand, RuleKey, drop_ref};
use super::workspace::{Workspace, tuples};

/// References and context of the most specific rule that covers `ex`, and the objects
/// its variables name in `ex` (arguments, then references). References go
/// first to the objects that changed (restricted by every positive literal over them
/// and the variables bound before), then to objects reached through a relation (a true
/// atom of arity two or more) from a bound object: the action's argument, a changed
/// object or an earlier such reference (knob -> its door -> the door's latch). A reached
/// object is restricted by the relations that reach it, plus its positive unary
/// literals, then its negative ones, as far as needed to pick it out; its other
/// literals go to the context, where the search can test them.
pub(crate) fn most_specific(
    ex: &Example,
    preds: &[(crate::logic::PredId, usize)],
    max_refs: usize,
) -> (RuleKey, Vec<ObjId>) {
    let mut sub: Vec<ObjId> = ex.args.clone();
    let mut changed: Vec<ObjId> = ex
        .added
        .iter()
        .chain(&ex.removed)
        .flat_map(|a| a.args())
        .collect();
    changed.sort_unstable();
    changed.dedup();
    let mut refs: Vec<Vec<Lit>> = Vec::new();
    for o in changed {
        if refs.len() >= max_refs || sub.contains(&o) {
            continue;
        }
        let (pos, neg) = literals_of(ex, preds, &sub, o);
        let mut restriction = pos;
        if restriction.is_empty() || resolve_reference(&restriction, ex, &mut sub) != Some(o) {
            restriction.extend(neg);
            if resolve_reference(&restriction, ex, &mut sub) != Some(o) {
                continue;
            }
        }
        restriction.sort_unstable();
        refs.push(restriction);
        sub.push(o);
    }
    // Objects reached through relations, breadth first from the bound variables.
    let mut from = 0;
    while from < sub.len() && refs.len() < max_refs {
        let anchor = sub[from];
        from += 1;
        let mut reached: Vec<ObjId> = ex
            .before
            .atoms()
            .iter()
            .filter(|a| a.args().count() >= 2 && a.args().any(|o| o == anchor))
            .flat_map(|a| a.args())
            .filter(|o| !sub.contains(o))
            .collect();
        reached.sort_unstable();
        reached.dedup();
        for o in reached {
            if refs.len() >= max_refs || sub.contains(&o) {
                continue;
            }
            if let Some(r) = relational_restriction(ex, preds, &mut sub, o) {
                refs.push(r);
                sub.push(o);
            }
        }
    }
    let in_refs = |l: Lit| {
        refs.iter()
            .any(|r| r.contains(&l) || r.contains(&l.negated()))
    };
    let mut context = Vec::new();
    for &(p, arity) in preds {
        for t in tuples(sub.len(), arity) {
            let l = Lit::vars(p, &t);
            if in_refs(l) {
                continue;
            }
            context.push(if l.holds(&ex.before, &sub) {
                l
            } else {
                l.negated()
            });
        }
    }
    context.sort_unstable();
    ((refs, context), sub)
}

/// The literals over a new variable bound to `o` (and the variables of `sub`) that
/// hold in `ex`'s before-state, and the negations of those that do not.
fn literals_of(
    ex: &Example,
    preds: &[(crate::logic::PredId, usize)],
    sub: &[ObjId],
    o: ObjId,
) -> (Vec<Lit>, Vec<Lit>) {
    let new_var = sub.len();
    let mut bound = sub.to_vec();
    bound.push(o);
    let mut pos = Vec::new();
    let mut neg = Vec::new();
    for &(p, arity) in preds {
        for t in tuples(new_var + 1, arity) {
            if !t.contains(&(new_var as u8)) {
                continue;
            }
            let l = Lit::vars(p, &t);
            if l.holds(&ex.before, &bound) {
                pos.push(l);
            } else {
                neg.push(l.negated());
            }
        }
    }
    (pos, neg)
}

/// The restriction of a reference to `o`, reached through a relation: the true
/// relations between `o` and bound variables, then `o`'s positive unary literals, then
/// its negative ones, until it picks out `o` alone. `None` when even all of them do not.
fn relational_restriction(
    ex: &Example,
    preds: &[(crate::logic::PredId, usize)],
    sub: &mut Vec<ObjId>,
    o: ObjId,
) -> Option<Vec<Lit>> {
    let (pos, neg) = literals_of(ex, preds, sub, o);
    let unary = |l: &Lit| l.args().count() == 1;
    let mut restriction: Vec<Lit> = pos.iter().copied().filter(|l| !unary(l)).collect();
    for extra in [
        pos.iter().copied().filter(unary).collect::<Vec<_>>(),
        neg.iter().copied().filter(unary).collect(),
    ] {
        if !restriction.is_empty() && resolve_reference(&restriction, ex, sub) == Some(o) {
            break;
        }
        restriction.extend(extra);
    }
    if resolve_reference(&restriction, ex, sub) != Some(o) {
        return None;
    }
    restriction.sort_unstable();
    Some(restriction)
}

/// The references of `c` nothing speaks of, highest first: a reference is used when
/// its variable appears in the context or an outcome, or in the restriction of a used
/// reference. An unused reference only narrows the coverage to examples where its
/// object is unique (trimming drops literals, never a reference), so ExplainExamples
/// also trims the most specific rule without it.
pub(crate) fn unused_refs(c: &Cand, arity: usize) -> Vec<usize> {
    let var_of = |r: usize| (arity + r) as u8;
    let mut used = vec![false; c.refs.len()];
    let outcomes = c.fit.outcomes.iter().flat_map(|o| &o.changes);
    for l in c.context.iter().chain(outcomes) {
        for (r, u) in used.iter_mut().enumerate() {
            *u |= l.mentions_var(var_of(r));
        }
    }
    // A restriction mentions only earlier variables, so one pass from the last reference
    // closes the set.
    for r in (0..c.refs.len()).rev() {
        if used[r] {
            for l in &c.refs[r] {
                for (q, u) in used.iter_mut().enumerate().take(r) {
                    *u |= l.mentions_var(var_of(q));
                }
            }
        }
    }
    (0..c.refs.len()).rev().filter(|&r| !used[r]).collect()
}

/// `refs` and `context` without the references `drop` (highest first), or `None` when
/// a kept restriction would empty.
pub(crate) fn without_refs(
    arity: usize,
    refs: &[Vec<Lit>],
    context: &[Lit],
    drop: &[usize],
) -> Option<(Vec<Vec<Lit>>, Vec<Lit>)> {
    let mut out = (refs.to_vec(), context.to_vec());
    for &r in drop {
        out = drop_ref(arity, &out.0, &out.1, r)?;
    }
    Some(out)
}

/// A context drop: its score, tie key, position, coverage and fit.
type ContextDrop = (f64, (bool, Lit), usize, Bits, Rc<Fit>);

/// The score of the current rule set with `c` integrated: `c` replaces every rule it
/// overlaps, the default rule takes what no rule covers.
fn in_context(c: &Cand, base: &Base) -> f64 {
    base.score_with(&[], &[c])
}

/// Drops context literals, then restriction literals, one at a time while the score of
/// the current rule set `base` with the rule integrated improves (best drop first;
/// ties drop negative literals first). Pasula et al. trim against the default rule
/// alone; trimming in context keeps a new rule from swallowing rules already learned.
pub(crate) fn trim(
    ws: &mut Workspace<'_>,
    refs: Vec<Vec<Lit>>,
    context: Vec<Lit>,
    base: &Base,
) -> Option<Cand> {
    let mut cur = Cand::build(ws, refs, context)?;
    let mut score = in_context(&cur, base);
    // Scratch bit sets, reused by every round (the context only shrinks).
    let mut suffix: Vec<Bits> = Vec::new();
    let mut prefix = Bits::zeros(ws.n());
    let mut cov = Bits::zeros(ws.n());
    // The context literals' bits, kept in step with `cur.context` while the table stays.
    let mut bits: Vec<Rc<Bits>> = Vec::new();
    let mut bits_of = usize::MAX;
    loop {
        let mut best: Option<(f64, (bool, Lit), Cand)> = None;
        // Context drops: coverage without literal j via prefix and suffix intersections.
        let t = cur.t;
        if bits_of != t {
            bits = cur.context.iter().map(|&l| ws.lit_bits(t, l)).collect();
            bits_of = t;
        }
        let n = cur.context.len();
        let valid = ws.valid_active(t);
        suffix.truncate(n + 1);
        suffix.resize(n + 1, Bits::zeros(ws.n()));
        suffix[n].assign(&valid);
        for j in (0..n).rev() {
            let (lo, hi) = suffix.split_at_mut(j + 1);
            lo[j].assign_and(&hi[0], &bits[j]);
        }
        // The best drop so far: score, tie key, position, coverage and fit; the
        // candidate is built only for the one taken.
        let mut best_drop: Option<ContextDrop> = None;
        let ref_lits: usize = cur.refs.iter().map(Vec::len).sum();
        // A drop that leaves the coverage as it is keeps the fit: one price for all.
        let same = {
            let fit = ws.fit(t, &cur.cov);
            let lits = n.saturating_sub(1) + ref_lits + fit.literal_count();
            (base.score_with_parts(&[], &[(&cur.cov, &fit, lits)]), fit)
        };
        prefix.assign(&valid);
        for j in 0..n {
            cov.assign_and(&prefix, &suffix[j + 1]);
            let lit = cur.context[j];
            let (s, fit) = if cov == cur.cov {
                (same.0, same.1.clone())
            } else {
                let fit = ws.fit(t, &cov);
                let lits = n - 1 + ref_lits + fit.literal_count();
                (base.score_with_parts(&[], &[(&cov, &fit, lits)]), fit)
            };
            let key = (lit.positive(), lit);
            if s > score + 1e-12
                && best_drop
                    .as_ref()
                    .is_none_or(|b| s > b.0 + 1e-12 || (s > b.0 - 1e-12 && key < b.1))
            {
                best_drop = Some((s, key, j, cov.clone(), fit));
            }
            prefix.and_with(&bits[j]);
        }
        if let Some((s, key, j, cov, fit)) = best_drop {
            let mut context = cur.context.clone();
            context.remove(j);
            bits.remove(j);
            let cand = Cand {
                t,
                refs: cur.refs.clone(),
                context,
                cov,
                fit,
            };
            best = Some((s, key, cand));
        }
        if best.is_none() {
            for r in 0..cur.refs.len() {
                for j in 0..cur.refs[r].len() {
                    if cur.refs[r].len() == 1 {
                        continue;
                    }
                    let lit = cur.refs[r][j];
                    let mut refs = cur.refs.clone();
                    refs[r].remove(j);
                    let t = ws.table_of(&refs);
                    let cov = ws.coverage(t, &cur.context);
                    // A reference with fewer restriction literals that is still unique
                    // names the same object, so on the same coverage the substitutions,
                    // and with them the fit, are the ones of `cur`.
                    let cand = if cov == cur.cov {
                        Cand {
                            t,
                            refs,
                            context: cur.context.clone(),
                            cov,
                            fit: cur.fit.clone(),
                        }
                    } else {
                        let Some(cand) = Cand::with_cov(ws, t, refs, cur.context.clone(), cov)
                        else {
                            continue;
                        };
                        cand
                    };
                    let s = in_context(&cand, base);
                    let key = (lit.positive(), lit);
                    if s > score + 1e-12
                        && best
                            .as_ref()
                            .is_none_or(|b| s > b.0 + 1e-12 || (s > b.0 - 1e-12 && key < b.1))
                    {
                        best = Some((s, key, cand));
                    }
                }
            }
        }
        match best {
            Some((s, _, cand)) => {
                cur = cand;
                score = s;
            }
            None => return Some(cur),
        }
    }
}
