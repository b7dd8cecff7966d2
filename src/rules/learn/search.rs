//! The greedy rule-set search (Pasula et al. 2007, Sec. 5.2): from the default rule,
//! apply the best of ExplainExamples, DropRules, DropLits, DropRefs, AddLits, AddRefs and
//! SplitOnLits while the score improves. A new rule replaces every rule that covers one
//! of its examples, so rules cover disjoint training examples.

use std::collections::HashSet;
use std::rc::Rc;

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use crate::logic::Lit;
use crate::rules::DefaultRule;
use crate::rules::score::ScoreParams;

use super::Operator;
use super::bits::Bits;
use super::explain::{trim, unused_refs, without_refs};
use super::outcomes::Fit;
use super::workspace::Workspace;

/// A rule's deictic restrictions and context.
pub(crate) type RuleKey = (Vec<Vec<Lit>>, Vec<Lit>);

/// A candidate rule: references, context, what it covers and its fitted outcomes.
#[derive(Clone, Debug)]
pub(crate) struct Cand {
    pub t: usize,
    pub refs: Vec<Vec<Lit>>,
    pub context: Vec<Lit>,
    pub cov: Bits,
    pub fit: Rc<Fit>,
}

impl Cand {
    /// `None` when the rule covers nothing.
    pub fn build(ws: &mut Workspace<'_>, refs: Vec<Vec<Lit>>, context: Vec<Lit>) -> Option<Cand> {
        let t = ws.table_of(&refs);
        let cov = ws.coverage(t, &context);
        Cand::with_cov(ws, t, refs, context, cov)
    }

    pub(crate) fn with_cov(
        ws: &mut Workspace<'_>,
        t: usize,
        refs: Vec<Vec<Lit>>,
        context: Vec<Lit>,
        cov: Bits,
    ) -> Option<Cand> {
        if cov.is_empty() {
            return None;
        }
        let fit = ws.fit(t, &cov);
        Some(Cand {
            t,
            refs,
            context,
            cov,
            fit,
        })
    }

    /// Context, restriction and outcome literals: what the penalty charges.
    pub fn literal_count(&self) -> usize {
        self.context.len()
            + self.refs.iter().map(Vec::len).sum::<usize>()
            + self.fit.literal_count()
    }

    /// The candidate as a rule of `action`.
    pub fn to_rule(&self, action: crate::logic::ActionId, arity: usize) -> crate::rules::Rule {
        let mut rule =
            crate::rules::Rule::new(action, arity, self.refs.clone(), self.context.clone());
        rule.outcomes = self.fit.outcomes.clone();
        rule.noise = self.fit.noise;
        rule
    }

    fn nvars(&self, ws: &Workspace<'_>) -> usize {
        ws.arity + self.refs.len()
    }

    fn key(&self) -> RuleKey {
        (self.refs.clone(), self.context.clone())
    }
}

/// The score of a rule set given as candidates with disjoint coverage.
pub(crate) fn score_of(ws: &Workspace<'_>, rules: &[&Cand]) -> f64 {
    let mut covered = Bits::zeros(ws.n());
    let mut ll = 0.0;
    let mut lits = 0;
    for r in rules {
        covered.or_with(&r.cov);
        ll += r.fit.ll;
        lits += r.literal_count();
    }
    let (_, dll) = ws.default_fit(&covered);
    ll + dll - ws.params.alpha * lits as f64
}

const NO_RULE: u32 = u32::MAX;

/// The current rule set, summarised so that the score of an edit (remove some rules,
/// add some) costs the size of the added coverage instead of a pass over all examples.
pub(crate) struct Base {
    /// The rule covering each example, or [`NO_RULE`].
    owner: Vec<u32>,
    /// Each rule's coverage (a large added coverage meets the rules faster this way).
    covs: Vec<Bits>,
    rules: Vec<(f64, usize, f64, f64)>,
    sum_ll: f64,
    sum_lits: usize,
    sum_void: f64,
    sum_changed: f64,
    total_void: f64,
    total_changed: f64,
    params: ScoreParams,
}

impl Base {
    pub fn new(ws: &Workspace<'_>, rules: &[Cand]) -> Self {
        let mut owner = vec![NO_RULE; ws.n()];
        let mut summary = Vec::with_capacity(rules.len());
        let (mut sum_ll, mut sum_lits, mut sum_void, mut sum_changed) = (0.0, 0, 0.0, 0.0);
        for (j, r) in rules.iter().enumerate() {
            for i in r.cov.iter() {
                owner[i] = j as u32;
            }
            summary.push((r.fit.ll, r.literal_count(), r.fit.void, r.fit.changed));
            sum_ll += r.fit.ll;
            sum_lits += r.literal_count();
            sum_void += r.fit.void;
            sum_changed += r.fit.changed;
        }
        let (mut total_void, mut total_changed) = (0.0, 0.0);
        for i in 0..ws.n() {
            if ws.void.get(i) {
                total_void += ws.w[i];
            } else {
                total_changed += ws.w[i];
            }
        }
        Base {
            owner,
            covs: rules.iter().map(|r| r.cov.clone()).collect(),
            rules: summary,
            sum_ll,
            sum_lits,
            sum_void,
            sum_changed,
            total_void,
            total_changed,
            params: ws.params,
        }
    }

    /// The score after removing the rules `remove` and every rule that overlaps an
    /// added one, then adding `add` (whose coverages must be disjoint).
    pub fn score_with(&self, remove: &[usize], add: &[&Cand]) -> f64 {
        let parts: Vec<(&Bits, &Fit, usize)> = add
            .iter()
            .map(|a| (&a.cov, &*a.fit, a.literal_count()))
            .collect();
        self.score_with_parts(remove, &parts)
    }

    /// [`Base::score_with`] for added rules given as (coverage, fit, literal count).
    pub fn score_with_parts(&self, remove: &[usize], add: &[(&Bits, &Fit, usize)]) -> f64 {
        let mut gone = Marks::new(self.rules.len());
        for &j in remove {
            gone.set(j);
        }
        let (mut ll, mut lits, mut void, mut changed) = (
            self.sum_ll,
            self.sum_lits as f64,
            self.sum_void,
            self.sum_changed,
        );
        for &(cov, fit, n) in add {
            let words = self.owner.len().div_ceil(64);
            if self.covs.len() * words < cov.count() {
                for (j, c) in self.covs.iter().enumerate() {
                    if !gone.get(j) && cov.intersects(c) {
                        gone.set(j);
                    }
                }
            } else {
                for i in cov.iter() {
                    let o = self.owner[i];
                    if o != NO_RULE {
                        gone.set(o as usize);
                    }
                }
            }
            ll += fit.ll;
            lits += n as f64;
            void += fit.void;
            changed += fit.changed;
        }
        for (j, r) in self.rules.iter().enumerate() {
            if gone.get(j) {
                ll -= r.0;
                lits -= r.1 as f64;
                void -= r.2;
                changed -= r.3;
            }
        }
        let dv = (self.total_void - void).max(0.0);
        let dc = (self.total_changed - changed).max(0.0);
        let (_, dll) = DefaultRule::fit_priced(dv, dc, &self.params);
        ll + dll - self.params.alpha * lits
    }

    /// Which rules `remove` plus the overlap with `add` takes away, as a keep mask.
    fn kept(&self, remove: &[usize], add: &[Cand]) -> Vec<bool> {
        let mut keep = vec![true; self.rules.len()];
        for &j in remove {
            keep[j] = false;
        }
        for a in add {
            for i in a.cov.iter() {
                let o = self.owner[i];
                if o != NO_RULE {
                    keep[o as usize] = false;
                }
            }
        }
        keep
    }
}

/// A set of rule numbers: a word for up to 128 rules (no allocation in the search's
/// innermost pricing), a vector beyond.
struct Marks {
    small: u128,
    big: Vec<bool>,
}

impl Marks {
    fn new(n: usize) -> Self {
        Marks {
            small: 0,
            big: if n > 128 { vec![false; n] } else { Vec::new() },
        }
    }

    fn set(&mut self, j: usize) {
        match self.big.get_mut(j) {
            Some(b) => *b = true,
            None => self.small |= 1 << j,
        }
    }

    fn get(&self, j: usize) -> bool {
        match self.big.get(j) {
            Some(&b) => b,
            None => self.small >> j & 1 == 1,
        }
    }
}

pub(crate) struct Search {
    pub rules: Vec<Cand>,
    pub trace: Vec<(Operator, f64)>,
}

struct Best {
    score: f64,
    op: Operator,
    rules: Vec<Cand>,
}

pub(crate) fn run(ws: &mut Workspace<'_>, params: &super::LearnParams) -> Search {
    let (seed, max_refs, max_steps) = (params.seed, params.max_refs, params.max_steps);
    let mut order: Vec<usize> = (0..ws.n()).collect();
    order.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));

    let mut rules: Vec<Cand> = Vec::new();
    let mut score = score_of(ws, &[]);
    // Per lifted change, the position in `order` where ExplainExamples goes on.
    let mut cursor: Vec<usize> = Vec::new();
    let mut trace = Vec::new();
    for _ in 0..max_steps {
        let mut best: Option<Best> = None;
        let base = Base::new(ws, &rules);
        let consider = |_: &Workspace<'_>,
                        op: Operator,
                        remove: &[usize],
                        add: Vec<Cand>,
                        best: &mut Option<Best>| {
            let added: Vec<&Cand> = add.iter().collect();
            let s = base.score_with(remove, &added);
            if s > score + 1e-9 && best.as_ref().is_none_or(|b| s > b.score + 1e-12) {
                let keep = base.kept(remove, &add);
                let mut kept: Vec<Cand> = rules
                    .iter()
                    .zip(&keep)
                    .filter(|(_, k)| **k)
                    .map(|(r, _)| r.clone())
                    .collect();
                kept.extend(add);
                *best = Some(Best {
                    score: s,
                    op,
                    rules: kept,
                });
            }
        };

        // ExplainExamples: examples with an effect that only the default rule predicts.
        let mut covered = Bits::zeros(ws.n());
        for r in &rules {
            covered.or_with(&r.cov);
        }
        // Each distinct most specific rule is trimmed once per step (trimming depends
        // on the current rules).
        let mut seen = vec![false; ws.explain_rules.len()];
        // Most specific rules without their unused references, trimmed this step.
        let mut tried: HashSet<RuleKey> = HashSet::new();
        // One round: for every lifted change, the next `explain_budget` most specific
        // rules not trimmed this step, in `order` from where the change's last round
        // stopped. Whether some change stopped at its budget.
        let mut explain_round =
            |ws: &mut Workspace<'_>, best: &mut Option<Best>, cursor: &mut Vec<usize>| -> bool {
                let mut spent: Vec<usize> = vec![0; cursor.len()];
                let mut last: Vec<usize> = vec![0; cursor.len()];
                for lap in [true, false] {
                    for (p, &i) in order.iter().enumerate() {
                        if covered.get(i) || ws.void.get(i) || ws.w[i] <= 0.0 {
                            continue;
                        }
                        let (id, change) = ws.explain_id(i, max_refs);
                        if cursor.len() <= change {
                            cursor.resize(change + 1, 0);
                            spent.resize(change + 1, 0);
                            last.resize(change + 1, 0);
                        }
                        if (p >= cursor[change]) != lap || spent[change] >= params.explain_budget {
                            continue;
                        }
                        if seen.len() <= id {
                            seen.resize(id + 1, false);
                        }
                        if std::mem::replace(&mut seen[id], true) {
                            continue;
                        }
                        spent[change] += 1;
                        last[change] = p;
                        let (refs, context) = ws.explain_rules[id].clone();
                        let Some(c) = trim(ws, refs, context, &base) else {
                            continue;
                        };
                        let unused = if params.retrim_unused_refs {
                            unused_refs(&c, ws.arity)
                        } else {
                            Vec::new()
                        };
                        let full_cov = (!unused.is_empty()).then(|| c.cov.clone());
                        consider(ws, Operator::ExplainExamples, &[], vec![c], best);
                        // Without the unused references: a competitor only when it covers
                        // other examples (a reference that names an object wherever the rule
                        // applies costs nothing but a literal, and AddLits may still need
                        // its variable).
                        let (refs, context) = &ws.explain_rules[id];
                        if let Some(full_cov) = full_cov
                            && let Some((refs, context)) =
                                without_refs(ws.arity, refs, context, &unused)
                            && tried.insert((refs.clone(), context.clone()))
                            && let Some(c) = trim(ws, refs, context, &base)
                            && c.cov != full_cov
                        {
                            consider(ws, Operator::ExplainExamples, &[], vec![c], best);
                        }
                    }
                }
                // A change cut short goes on after its last example next round (or step);
                // one that ran out of examples starts again from the beginning.
                let mut cut = false;
                for (c, cur) in cursor.iter_mut().enumerate() {
                    if spent[c] >= params.explain_budget {
                        *cur = last[c] + 1;
                        cut = true;
                    } else {
                        *cur = 0;
                    }
                }
                cut
            };
        let mut more = explain_round(ws, &mut best, &mut cursor);

        for (ri, rule) in rules.clone().into_iter().enumerate() {
            consider(ws, Operator::DropRules, &[ri], vec![], &mut best);

            // DropLits: context literals, then restriction literals.
            for j in 0..rule.context.len() {
                let mut ctx = rule.context.clone();
                ctx.remove(j);
                if let Some(c) = Cand::build(ws, rule.refs.clone(), ctx) {
                    consider(ws, Operator::DropLits, &[ri], vec![c], &mut best);
                }
            }
            for r in 0..rule.refs.len() {
                for j in 0..rule.refs[r].len() {
                    if rule.refs[r].len() == 1 {
                        continue;
                    }
                    let mut refs = rule.refs.clone();
                    refs[r].remove(j);
                    if let Some(c) = Cand::build(ws, refs, rule.context.clone()) {
                        consider(ws, Operator::DropLits, &[ri], vec![c], &mut best);
                    }
                }
            }

            // DropRefs.
            for r in 0..rule.refs.len() {
                if let Some((refs, ctx)) = drop_ref(ws.arity, &rule.refs, &rule.context, r)
                    && let Some(c) = Cand::build(ws, refs, ctx)
                {
                    consider(ws, Operator::DropRefs, &[ri], vec![c], &mut best);
                }
            }

            // AddLits and SplitOnLits over atoms the rule does not mention yet.
            let nvars = rule.nvars(ws);
            let universe = ws.universe(nvars);
            for &atom in universe.iter() {
                let used = rule
                    .context
                    .iter()
                    .chain(rule.refs.iter().flatten())
                    .any(|l| l.atom() == atom);
                if used {
                    continue;
                }
                let pos_bits = ws.lit_bits(rule.t, atom);
                let mut pos_cov = rule.cov.clone();
                pos_cov.and_with(&pos_bits);
                let mut neg_cov = rule.cov.clone();
                neg_cov.and_not_with(&pos_bits);
                if pos_cov.is_empty() || neg_cov.is_empty() {
                    // One sign keeps the coverage: worth adding only when it makes
                    // other literals redundant (e.g. `(knob ?x)` for
                    // `(not (plane ?x)) (not (handle ?x))`).
                    let lit = if neg_cov.is_empty() {
                        atom
                    } else {
                        atom.negated()
                    };
                    let mut ctx = rule.context.clone();
                    ctx.push(lit);
                    ctx.sort_unstable();
                    let ctx = simplify(ws, rule.t, ctx, &rule.cov, lit);
                    if ctx.len() < rule.context.len()
                        && let Some(c) =
                            Cand::with_cov(ws, rule.t, rule.refs.clone(), ctx, rule.cov.clone())
                    {
                        consider(ws, Operator::AddLits, &[ri], vec![c], &mut best);
                    }
                    continue;
                }
                let with = |lit: Lit| {
                    let mut c = rule.context.clone();
                    c.push(lit);
                    c.sort_unstable();
                    c
                };
                let pos = Cand::with_cov(ws, rule.t, rule.refs.clone(), with(atom), pos_cov);
                let neg =
                    Cand::with_cov(ws, rule.t, rule.refs.clone(), with(atom.negated()), neg_cov);
                if let (Some(p), Some(n)) = (pos, neg) {
                    consider(ws, Operator::AddLits, &[ri], vec![p.clone()], &mut best);
                    consider(ws, Operator::AddLits, &[ri], vec![n.clone()], &mut best);
                    consider(ws, Operator::SplitOnLits, &[ri], vec![p, n], &mut best);
                }
            }

            // AddRefs: a new variable restricted by one positive literal.
            if rule.refs.len() < max_refs {
                let new_var = nvars as u8;
                let universe = ws.universe(nvars + 1);
                for &atom in universe.iter() {
                    if !atom.mentions_var(new_var) {
                        continue;
                    }
                    let mut refs = rule.refs.clone();
                    refs.push(vec![atom]);
                    let t = ws.table_of(&refs);
                    ws.ensure(t, &rule.cov);
                    let mut cov = rule.cov.clone();
                    cov.and_with(&ws.table(t).valid);
                    if let Some(c) = Cand::with_cov(ws, t, refs, rule.context.clone(), cov) {
                        consider(ws, Operator::AddRefs, &[ri], vec![c], &mut best);
                    }
                }
            }
        }

        // Nothing improves: explain the examples the budget left out, round by round.
        while best.is_none() && more {
            more = explain_round(ws, &mut best, &mut cursor);
        }

        match best {
            Some(b) => {
                rules = b.rules;
                // Keep a canonical order so results do not depend on operator order.
                rules.sort_by_key(|c| c.key());
                score = b.score;
                trace.push((b.op, b.score));
            }
            None => break,
        }
    }
    Search { rules, trace }
}

/// Drops context literals (other than `keep`) whose removal leaves the coverage `cov`
/// unchanged, negative literals first, until none is redundant.
fn simplify(
    ws: &mut Workspace<'_>,
    t: usize,
    mut ctx: Vec<Lit>,
    cov: &Bits,
    keep: Lit,
) -> Vec<Lit> {
    loop {
        let mut order: Vec<usize> = (0..ctx.len()).filter(|&j| ctx[j] != keep).collect();
        order.sort_by_key(|&j| (ctx[j].positive(), ctx[j]));
        let mut dropped = false;
        for j in order {
            let mut rest = ctx.clone();
            rest.remove(j);
            if ws.coverage(t, &rest) == *cov {
                ctx = rest;
                dropped = true;
                break;
            }
        }
        if !dropped {
            return ctx;
        }
    }
}

/// The references and context without reference `r`: literals that mention its
/// variable go, later variables shift down. `None` when a later restriction empties.
pub(crate) fn drop_ref(
    arity: usize,
    refs: &[Vec<Lit>],
    context: &[Lit],
    r: usize,
) -> Option<(Vec<Vec<Lit>>, Vec<Lit>)> {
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
    Some((new_refs, keep(context)))
}
