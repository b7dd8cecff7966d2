//! The greedy rule-set search (Pasula et al. 2007, Sec. 5.2): from the default rule,
//! apply the best of ExplainExamples, DropRules, DropLits, DropRefs, AddLits, AddRefs and
//! SplitOnLits while the score improves. A new rule replaces every rule that covers one
//! of its examples, so rules cover disjoint training examples.

use std::collections::HashSet;
use std::rc::Rc;

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use crate::logic::{ActionId, Lit};
use crate::rules::rule_set::RuleSet;
use crate::rules::score::Score;

use super::base::{Base, score_of};
use super::bits::Bits;
use super::explain::{Explanations, drop_ref, trim, unused_refs, without_refs};
use super::outcomes::Fits;
use super::params::{LearnParams, LearnReport, Operator};
use super::types::{Cand, FxMap, RuleKey};
use super::workspace::NO_ROW;

/// What the search found.
pub(crate) struct Search {
    /// The rules, with disjoint coverage, in canonical order.
    pub rules: Vec<Cand>,
    /// The operator and the score after every accepted step.
    pub trace: Vec<(Operator, f64)>,
}

/// The search on the workspace's active examples at its `alpha`, as a report on
/// `action`'s rule set.
pub(crate) fn learn(
    fits: &mut Fits<'_>,
    explained: &mut Explanations,
    action: ActionId,
    params: &LearnParams,
) -> LearnReport {
    let initial_score = score_of(&fits.ws, &[]);
    let found = run(fits, explained, params);
    let ws = &fits.ws;
    let mut rules = Vec::with_capacity(found.rules.len());
    let mut covered = Bits::zeros(ws.n());
    let mut ll = 0.0;
    let mut lits = 0;
    for c in &found.rules {
        covered.or_with(&c.cov);
        ll += c.fit.ll;
        lits += c.literal_count();
        rules.push(c.to_rule(action, ws.arity));
    }
    let (default, dll) = ws.default_fit(&covered);
    let score = Score::new(ll + dll, lits, ws.params.alpha);
    LearnReport {
        rule_set: RuleSet {
            action,
            rules,
            default,
            semantics: ws.params.semantics,
        },
        score,
        trace: found.trace,
        initial_score,
    }
}

/// The best edit of one step so far.
struct Best {
    score: f64,
    op: Operator,
    rules: Vec<Cand>,
}

/// One step of the search: the current rules and their score, priced through `base`,
/// and the best edit offered so far.
struct Step<'r> {
    rules: &'r [Cand],
    score: f64,
    base: Base,
    best: Option<Best>,
}

impl Step<'_> {
    /// Offers the edit that removes the rules `remove` and those `add` overlaps, and
    /// adds `add`: the best so far when it raises the score by more than the others.
    fn consider(&mut self, op: Operator, remove: &[usize], add: &[Cand]) {
        let added: Vec<&Cand> = add.iter().collect();
        let s = self.base.score_with(remove, &added);
        if s > self.score + 1e-9 && self.best.as_ref().is_none_or(|b| s > b.score + 1e-12) {
            let keep = self.base.kept(remove, add);
            let mut kept: Vec<Cand> = self
                .rules
                .iter()
                .zip(&keep)
                .filter(|(_, k)| **k)
                .map(|(r, _)| r.clone())
                .collect();
            kept.extend(add.iter().cloned());
            self.best = Some(Best {
                score: s,
                op,
                rules: kept,
            });
        }
    }
}

/// Runs the search: every operator on every step, the best edit taken, until none
/// improves the score or `params.max_steps` steps.
pub(crate) fn run(
    fits: &mut Fits<'_>,
    explained: &mut Explanations,
    params: &LearnParams,
) -> Search {
    // A shuffle of the examples, read as rows (equal examples merged share one).
    let mut order: Vec<usize> = (0..fits.ws.rows.len()).collect();
    order.shuffle(&mut ChaCha8Rng::seed_from_u64(params.seed));
    let order: Vec<usize> = order
        .into_iter()
        .map(|e| fits.ws.rows[e])
        .filter(|&r| r != NO_ROW)
        .map(|r| r as usize)
        .collect();
    let mut explaining = Explaining::new(order);
    let mut rules: Vec<Cand> = Vec::new();
    let mut score = score_of(&fits.ws, &[]);
    let mut trace = Vec::new();
    // What the operators on one rule offer depends on the rule alone (the examples and
    // alpha are fixed in a run); only the scores depend on the other rules.
    let mut offered: FxMap<(RuleKey, Bits), Rc<Offers>> = FxMap::default();
    for _ in 0..params.max_steps {
        let mut step = Step {
            rules: &rules,
            score,
            base: Base::new(&fits.ws, &rules),
            best: None,
        };
        explaining.start_step(fits, explained, &rules);
        let mut more = explain_examples(fits, explained, &mut step, &mut explaining, params);
        for (ri, rule) in rules.iter().enumerate() {
            let offers = offered
                .entry((rule.key(), rule.cov.clone()))
                .or_insert_with(|| Rc::new(rule_offers(fits, rule, params.max_refs)))
                .clone();
            for (op, add) in offers.iter() {
                step.consider(*op, &[ri], add);
            }
        }
        // Nothing improves: explain the examples the budget left out, round by round.
        while step.best.is_none() && more {
            more = explain_examples(fits, explained, &mut step, &mut explaining, params);
        }
        let Some(b) = step.best else { break };
        rules = b.rules;
        // Keep a canonical order so results do not depend on operator order.
        rules.sort_by_key(|c| c.key());
        score = b.score;
        trace.push((b.op, b.score));
    }
    Search { rules, trace }
}

/// ExplainExamples' place in the search: over the whole search, the examples in a
/// fixed shuffled `order` and, per lifted change, the position in it where the change
/// goes on; and what it has done in the current step.
struct Explaining {
    order: Vec<usize>,
    cursor: Vec<usize>,
    /// The examples the current rules cover.
    covered: Bits,
    /// Each distinct most specific rule is trimmed once per step (trimming depends on
    /// the current rules).
    seen: Vec<bool>,
    /// Most specific rules without their unused references, trimmed this step.
    tried: HashSet<RuleKey>,
}

impl Explaining {
    fn new(order: Vec<usize>) -> Self {
        Explaining {
            order,
            cursor: Vec::new(),
            covered: Bits::zeros(0),
            seen: Vec::new(),
            tried: HashSet::new(),
        }
    }

    /// Starts a step from the current `rules`.
    fn start_step(&mut self, fits: &Fits<'_>, explained: &Explanations, rules: &[Cand]) {
        let mut covered = Bits::zeros(fits.ws.n());
        for r in rules {
            covered.or_with(&r.cov);
        }
        self.covered = covered;
        self.seen = vec![false; explained.rule_count()];
        self.tried = HashSet::new();
    }
}

/// ExplainExamples, one round: for examples with an effect that only the default rule
/// predicts, for every lifted change, the next `explain_budget` most specific rules not
/// trimmed this step, in `order` from where the change's last round stopped. Whether
/// some change stopped at its budget.
fn explain_examples(
    fits: &mut Fits<'_>,
    explained: &mut Explanations,
    step: &mut Step<'_>,
    explaining: &mut Explaining,
    params: &LearnParams,
) -> bool {
    let Explaining {
        order,
        cursor,
        covered,
        seen,
        tried,
    } = explaining;
    let mut spent: Vec<usize> = vec![0; cursor.len()];
    let mut last: Vec<usize> = vec![0; cursor.len()];
    for lap in [true, false] {
        for (p, &i) in order.iter().enumerate() {
            let ws = &fits.ws;
            if covered.get(i) || ws.void.get(i) || ws.w[i] <= 0.0 {
                continue;
            }
            let id = explained.id(ws, i, params.max_refs);
            let change = id.change;
            if cursor.len() <= change {
                cursor.resize(change + 1, 0);
                spent.resize(change + 1, 0);
                last.resize(change + 1, 0);
            }
            if (p >= cursor[change]) != lap || spent[change] >= params.explain_budget {
                continue;
            }
            if seen.len() <= id.rule {
                seen.resize(id.rule + 1, false);
            }
            if std::mem::replace(&mut seen[id.rule], true) {
                continue;
            }
            spent[change] += 1;
            last[change] = p;
            explain_rule(fits, explained.rule(id.rule), step, tried, params);
        }
    }
    // A change cut short goes on after its last example next round (or step); one that
    // ran out of examples starts again from the beginning.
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
}

/// Offers most specific rule `key` trimmed, and (with `params.retrim_unused_refs`)
/// trimmed again without the references its trimmed form leaves unused.
fn explain_rule(
    fits: &mut Fits<'_>,
    key: &RuleKey,
    step: &mut Step<'_>,
    tried: &mut HashSet<RuleKey>,
    params: &LearnParams,
) {
    let RuleKey { refs, context } = key.clone();
    let Some(c) = trim(fits, refs, context, &step.base) else {
        return;
    };
    let arity = fits.ws.arity;
    let unused = if params.retrim_unused_refs {
        unused_refs(&c, arity)
    } else {
        Vec::new()
    };
    let full_cov = (!unused.is_empty()).then(|| c.cov.clone());
    step.consider(Operator::ExplainExamples, &[], std::slice::from_ref(&c));
    // Without the unused references: a competitor only when it covers other examples
    // (a reference that names an object wherever the rule applies costs nothing but a
    // literal, and AddLits may still need its variable).
    if let Some(full_cov) = full_cov
        && let Some(smaller) = without_refs(arity, &key.refs, &key.context, &unused)
        && tried.insert(smaller.clone())
        && let Some(c) = trim(fits, smaller.refs, smaller.context, &step.base)
        && c.cov != full_cov
    {
        step.consider(Operator::ExplainExamples, &[], std::slice::from_ref(&c));
    }
}

/// What the operators on one rule offer, in the order they offer it: each edit
/// removes the rule and adds the candidates.
type Offers = Vec<(Operator, Vec<Cand>)>;

/// DropRules, DropLits, DropRefs, AddLits, SplitOnLits and AddRefs on `rule`.
fn rule_offers(fits: &mut Fits<'_>, rule: &Cand, max_refs: usize) -> Offers {
    let mut out = vec![(Operator::DropRules, Vec::new())];
    drop_lits(fits, &mut out, rule);
    drop_refs(fits, &mut out, rule);
    add_lits_and_split_on_lits(fits, &mut out, rule);
    add_refs(fits, &mut out, rule, max_refs);
    out
}

/// DropLits: the rule without one context literal, then without one restriction
/// literal (a reference keeps at least one).
fn drop_lits(fits: &mut Fits<'_>, out: &mut Offers, rule: &Cand) {
    for j in 0..rule.context.len() {
        let mut ctx = rule.context.clone();
        ctx.remove(j);
        if let Some(c) = fits.cand(rule.refs.clone(), ctx) {
            out.push((Operator::DropLits, vec![c]));
        }
    }
    for r in 0..rule.refs.len() {
        for j in 0..rule.refs[r].len() {
            if rule.refs[r].len() == 1 {
                continue;
            }
            let mut refs = rule.refs.clone();
            refs[r].remove(j);
            if let Some(c) = fits.cand(refs, rule.context.clone()) {
                out.push((Operator::DropLits, vec![c]));
            }
        }
    }
}

/// DropRefs: the rule without one reference and the literals that mention it.
fn drop_refs(fits: &mut Fits<'_>, out: &mut Offers, rule: &Cand) {
    for r in 0..rule.refs.len() {
        if let Some(key) = drop_ref(fits.ws.arity, &rule.refs, &rule.context, r)
            && let Some(c) = fits.cand(key.refs, key.context)
        {
            out.push((Operator::DropRefs, vec![c]));
        }
    }
}

/// AddLits and SplitOnLits over the atoms the rule does not mention yet, atom by atom
/// (the two share the coverages of an atom's two signs).
fn add_lits_and_split_on_lits(fits: &mut Fits<'_>, out: &mut Offers, rule: &Cand) {
    let universe = fits.ws.universe(rule.nvars(fits.ws.arity));
    for &atom in universe.iter() {
        let used = rule
            .context
            .iter()
            .chain(rule.refs.iter().flatten())
            .any(|l| l.atom() == atom);
        if used {
            continue;
        }
        let pos_bits = fits.ws.lit_bits(rule.t, atom);
        let mut pos_cov = rule.cov.clone();
        pos_cov.and_with(&pos_bits);
        let mut neg_cov = rule.cov.clone();
        neg_cov.and_not_with(&pos_bits);
        if pos_cov.is_empty() || neg_cov.is_empty() {
            let lit = if neg_cov.is_empty() {
                atom
            } else {
                atom.negated()
            };
            add_lit_keeping_coverage(fits, out, rule, lit);
            continue;
        }
        let with = |lit: Lit| {
            let mut c = rule.context.clone();
            c.push(lit);
            c.sort_unstable();
            c
        };
        let pos = fits.cand_with_cov(rule.t, rule.refs.clone(), with(atom), pos_cov);
        let neg = fits.cand_with_cov(rule.t, rule.refs.clone(), with(atom.negated()), neg_cov);
        if let (Some(p), Some(n)) = (pos, neg) {
            out.push((Operator::AddLits, vec![p.clone()]));
            out.push((Operator::AddLits, vec![n.clone()]));
            out.push((Operator::SplitOnLits, vec![p, n]));
        }
    }
}

/// AddLits where `lit` holds wherever the rule applies: worth adding only when it
/// makes other literals redundant (e.g. `(knob ?x)` for `(not (plane ?x)) (not (handle
/// ?x))`).
fn add_lit_keeping_coverage(fits: &mut Fits<'_>, out: &mut Offers, rule: &Cand, lit: Lit) {
    let mut ctx = rule.context.clone();
    ctx.push(lit);
    ctx.sort_unstable();
    let ctx = simplify(fits, rule.t, ctx, &rule.cov, lit);
    if ctx.len() < rule.context.len()
        && let Some(c) = fits.cand_with_cov(rule.t, rule.refs.clone(), ctx, rule.cov.clone())
    {
        out.push((Operator::AddLits, vec![c]));
    }
}

/// AddRefs: the rule with a new variable restricted by one positive literal.
fn add_refs(fits: &mut Fits<'_>, out: &mut Offers, rule: &Cand, max_refs: usize) {
    if rule.refs.len() >= max_refs {
        return;
    }
    let nvars = rule.nvars(fits.ws.arity);
    let new_var = nvars as u8;
    let universe = fits.ws.universe(nvars + 1);
    for &atom in universe.iter() {
        if !atom.mentions_var(new_var) {
            continue;
        }
        let mut refs = rule.refs.clone();
        refs.push(vec![atom]);
        let t = fits.ws.table_of(&refs);
        fits.ws.ensure(t, &rule.cov);
        let mut cov = rule.cov.clone();
        cov.and_with(&fits.ws.table(t).valid);
        if let Some(c) = fits.cand_with_cov(t, refs, rule.context.clone(), cov) {
            out.push((Operator::AddRefs, vec![c]));
        }
    }
}

/// Drops context literals (other than `keep`) whose removal leaves the coverage `cov`
/// unchanged, negative literals first, until none is redundant.
fn simplify(fits: &mut Fits<'_>, t: usize, ctx: Vec<Lit>, cov: &Bits, keep: Lit) -> Vec<Lit> {
    let key = (t, ctx, keep, cov.clone());
    if let Some(known) = fits.ws.simplified.get(&key) {
        return known.clone();
    }
    let simple = simplify_uncached(fits, t, key.1.clone(), cov, keep);
    fits.ws.simplified.insert(key, simple.clone());
    simple
}

/// [`simplify`], computed.
fn simplify_uncached(
    fits: &mut Fits<'_>,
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
            if fits.ws.coverage(t, &rest) == *cov {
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
