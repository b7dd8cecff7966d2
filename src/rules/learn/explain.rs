//! ExplainExamples (Pasula et al. 2007, Sec. 5.2): a rule built from one example (its
//! action arguments, deictic references to the other objects that changed, and every
//! literal over those variables as context), then trimmed greedily in the context of
//! the rules learned so far. [`Explanations`] remembers every example's most specific
//! rule for the search.

use std::rc::Rc;

use crate::logic::{Example, GroundAtom, Lit, ObjId, PredId, resolve_reference};

use super::base::{Added, Base};
use super::bits::Bits;
use super::outcomes::Fits;
use super::types::{Cand, Fit, FxMap, RuleKey, lifted_change, tuples};
use super::workspace::Workspace;

/// Which most specific rule an example explains by, and how it changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct ExplainId {
    /// The number of the example's most specific rule (examples with the same rule
    /// share it).
    pub rule: usize,
    /// The number of its change lifted onto that rule's variables (examples that change
    /// alike in terms of their most specific rules' variables share it).
    pub change: usize,
}

/// The most specific rule ExplainExamples builds from each example of a workspace,
/// computed on demand and kept for every search on it.
pub(crate) struct Explanations {
    ids: Vec<Option<ExplainId>>,
    /// By before-state class ([`Workspace::class_of`]) and change (added, then removed
    /// atoms): examples that agree on both have the same most specific rule and lifted
    /// change.
    by_class: FxMap<(u32, Vec<GroundAtom>, Vec<GroundAtom>), ExplainId>,
    change_index: FxMap<Option<Vec<Lit>>, usize>,
    rules: Vec<RuleKey>,
    rule_index: FxMap<RuleKey, usize>,
}

impl Explanations {
    /// Nothing computed yet, for a workspace of `n` examples.
    pub fn new(n: usize) -> Self {
        Explanations {
            ids: vec![None; n],
            by_class: FxMap::default(),
            change_index: FxMap::default(),
            rules: Vec::new(),
            rule_index: FxMap::default(),
        }
    }

    /// The numbers of example `i`'s most specific rule (with at most `max_refs`
    /// references) and lifted change.
    pub fn id(&mut self, ws: &Workspace<'_>, i: usize, max_refs: usize) -> ExplainId {
        if let Some(id) = self.ids[i] {
            return id;
        }
        let ex = ws.exs[i];
        let alike = (ws.class_of(i), ex.added.clone(), ex.removed.clone());
        if let Some(&id) = self.by_class.get(&alike) {
            self.ids[i] = Some(id);
            return id;
        }
        let (key, sub) = most_specific(ex, &ws.preds, max_refs);
        let next = self.rules.len();
        let rule = *self.rule_index.entry(key.clone()).or_insert(next);
        if rule == next {
            self.rules.push(key);
        }
        let next = self.change_index.len();
        let change = *self
            .change_index
            .entry(lifted_change(ws.exs[i], &sub))
            .or_insert(next);
        let id = ExplainId { rule, change };
        self.ids[i] = Some(id);
        self.by_class.insert(alike, id);
        id
    }

    /// Most specific rule number `rule`.
    pub fn rule(&self, rule: usize) -> &RuleKey {
        &self.rules[rule]
    }

    /// The number of distinct most specific rules so far.
    pub fn rule_count(&self) -> usize {
        self.rules.len()
    }
}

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
    preds: &[(PredId, usize)],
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
    (RuleKey { refs, context }, sub)
}

/// The literals over a new variable bound to `o` (and the variables of `sub`) that
/// hold in `ex`'s before-state, and the negations of those that do not.
fn literals_of(
    ex: &Example,
    preds: &[(PredId, usize)],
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
    preds: &[(PredId, usize)],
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
) -> Option<RuleKey> {
    let mut out = RuleKey {
        refs: refs.to_vec(),
        context: context.to_vec(),
    };
    for &r in drop {
        out = drop_ref(arity, &out.refs, &out.context, r)?;
    }
    Some(out)
}

/// The references and context without reference `r`: literals that mention its
/// variable go, later variables shift down. `None` when a later restriction empties.
pub(crate) fn drop_ref(
    arity: usize,
    refs: &[Vec<Lit>],
    context: &[Lit],
    r: usize,
) -> Option<RuleKey> {
    let var = (arity + r) as u8;
    let shift = |l: Lit| l.map_vars(|v| if v > var { v - 1 } else { v });
    let keep = |lits: &[Lit]| -> Vec<Lit> {
        let mut out: Vec<Lit> = lits
            .iter()
            .filter(|l| !l.mentions_var(var))
            .map(|&l| shift(l))
            .collect();
        out.sort_unstable();
        out
    };
    let mut new_refs = Vec::with_capacity(refs.len() - 1);
    for (i, restriction) in refs.iter().enumerate() {
        if i == r {
            continue;
        }
        let kept = keep(restriction);
        if kept.is_empty() {
            return None;
        }
        new_refs.push(kept);
    }
    Some(RuleKey {
        refs: new_refs,
        context: keep(context),
    })
}

/// The score of the current rule set with `c` integrated: `c` replaces every rule it
/// overlaps, the default rule takes what no rule covers.
fn in_context(c: &Cand, base: &Base) -> f64 {
    base.score_with(&[], &[c])
}

/// How good a drop is: the score after it, and the tie key of the literal dropped
/// (negative literals first, then literal order).
#[derive(Clone, Copy)]
struct Rank {
    score: f64,
    key: (bool, Lit),
}

impl Rank {
    fn new(score: f64, lit: Lit) -> Self {
        Rank {
            score,
            key: (lit.positive(), lit),
        }
    }

    /// Whether this drop raises `score` and beats `best`.
    fn beats(&self, score: f64, best: Option<Rank>) -> bool {
        let s = self.score;
        s > score + 1e-12
            && best.is_none_or(|b| s > b.score + 1e-12 || (s > b.score - 1e-12 && self.key < b.key))
    }
}

/// A trimmed candidate and its rank.
struct Trimmed {
    rank: Rank,
    cand: Cand,
}

/// Drops context literals, then restriction literals, one at a time while the score of
/// the current rule set `base` with the rule integrated improves (best drop first;
/// ties drop negative literals first). Pasula et al. trim against the default rule
/// alone; trimming in context keeps a new rule from swallowing rules already learned.
pub(crate) fn trim(
    fits: &mut Fits<'_>,
    refs: Vec<Vec<Lit>>,
    context: Vec<Lit>,
    base: &Base,
) -> Option<Cand> {
    let mut cur = fits.cand(refs, context)?;
    let mut score = in_context(&cur, base);
    let mut scratch = DropScratch::new(fits.ws.n());
    loop {
        let best = match best_context_drop(fits, &cur, score, base, &mut scratch) {
            Some(best) => Some(best),
            None => best_restriction_drop(fits, &cur, score, base),
        };
        match best {
            Some(b) => {
                cur = b.cand;
                score = b.rank.score;
            }
            None => return Some(cur),
        }
    }
}

/// The scratch of context drops, reused by every round of one trim (the context only
/// shrinks).
struct DropScratch {
    suffix: Vec<Bits>,
    prefix: Bits,
    cov: Bits,
    /// The context literals' bits, kept in step with the context while the table
    /// (`bits_of`) stays.
    bits: Vec<Rc<Bits>>,
    bits_of: usize,
}

impl DropScratch {
    fn new(n: usize) -> Self {
        DropScratch {
            suffix: Vec::new(),
            prefix: Bits::zeros(n),
            cov: Bits::zeros(n),
            bits: Vec::new(),
            bits_of: usize::MAX,
        }
    }
}

/// The best context drop so far: its rank, position, coverage and fit; the candidate
/// is built only for the one taken.
struct ContextDrop {
    rank: Rank,
    at: usize,
    cov: Bits,
    fit: Rc<Fit>,
}

/// The best context literal of `cur` to drop, if one raises `score`: the coverage
/// without literal `j` via prefix and suffix intersections.
fn best_context_drop(
    fits: &mut Fits<'_>,
    cur: &Cand,
    score: f64,
    base: &Base,
    scratch: &mut DropScratch,
) -> Option<Trimmed> {
    let t = cur.t;
    let DropScratch {
        suffix,
        prefix,
        cov,
        bits,
        bits_of,
    } = scratch;
    if *bits_of != t {
        *bits = cur
            .context
            .iter()
            .map(|&l| fits.ws.lit_bits(t, l))
            .collect();
        *bits_of = t;
    }
    let n = cur.context.len();
    let valid = fits.ws.valid_active(t);
    suffix.truncate(n + 1);
    suffix.resize(n + 1, Bits::zeros(fits.ws.n()));
    suffix[n].assign(&valid);
    for j in (0..n).rev() {
        let (lo, hi) = suffix.split_at_mut(j + 1);
        lo[j].assign_and(&hi[0], &bits[j]);
    }
    let mut best_drop: Option<ContextDrop> = None;
    let ref_lits: usize = cur.refs.iter().map(Vec::len).sum();
    let price = |cov: &Bits, fit: &Fit| {
        let lits = n.saturating_sub(1) + ref_lits + fit.literal_count();
        base.score_with_parts(&[], &[Added { cov, fit, lits }])
    };
    // A drop that leaves the coverage as it is keeps the fit: one price for all.
    let same_fit = fits.fit(t, &cur.cov);
    let same = price(&cur.cov, &same_fit);
    prefix.assign(&valid);
    for j in 0..n {
        cov.assign_and(prefix, &suffix[j + 1]);
        let (s, fit) = if *cov == cur.cov {
            (same, same_fit.clone())
        } else {
            let fit = fits.fit(t, cov);
            (price(cov, &fit), fit)
        };
        let rank = Rank::new(s, cur.context[j]);
        if rank.beats(score, best_drop.as_ref().map(|b| b.rank)) {
            best_drop = Some(ContextDrop {
                rank,
                at: j,
                cov: cov.clone(),
                fit,
            });
        }
        prefix.and_with(&bits[j]);
    }
    let drop = best_drop?;
    let mut context = cur.context.clone();
    context.remove(drop.at);
    bits.remove(drop.at);
    let cand = Cand {
        t,
        refs: cur.refs.clone(),
        context,
        cov: drop.cov,
        fit: drop.fit,
    };
    Some(Trimmed {
        rank: drop.rank,
        cand,
    })
}

/// The best restriction literal of `cur` to drop (a reference keeps at least one), if
/// one raises `score`.
fn best_restriction_drop(
    fits: &mut Fits<'_>,
    cur: &Cand,
    score: f64,
    base: &Base,
) -> Option<Trimmed> {
    let mut best: Option<Trimmed> = None;
    for r in 0..cur.refs.len() {
        for j in 0..cur.refs[r].len() {
            if cur.refs[r].len() == 1 {
                continue;
            }
            let lit = cur.refs[r][j];
            let mut refs = cur.refs.clone();
            refs[r].remove(j);
            let t = fits.ws.table_of(&refs);
            let cov = fits.ws.coverage(t, &cur.context);
            // A reference with fewer restriction literals that is still unique names the
            // same object, so on the same coverage the substitutions, and with them the
            // fit, are the ones of `cur`.
            let cand = if cov == cur.cov {
                Cand {
                    t,
                    refs,
                    context: cur.context.clone(),
                    cov,
                    fit: cur.fit.clone(),
                }
            } else {
                let Some(cand) = fits.cand_with_cov(t, refs, cur.context.clone(), cov) else {
                    continue;
                };
                cand
            };
            let rank = Rank::new(in_context(&cand, base), lit);
            if rank.beats(score, best.as_ref().map(|b| b.rank)) {
                best = Some(Trimmed { rank, cand });
            }
        }
    }
    best
}
