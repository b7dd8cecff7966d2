//! Outcome induction (Pasula et al. 2007, Sec. 5.1): one outcome per distinct observed
//! change, then greedy ADD (a new outcome joining two compatible ones) and REMOVE,
//! scored by the fitted log-likelihood minus `alpha` per outcome literal. [`Fits`]
//! keeps the workspace's fits by binding table and coverage for the steps above.

mod patterns;
mod rows;

use std::collections::BTreeMap;
use std::rc::Rc;

use crate::logic::{Example, Lit, ObjId, Semantics};
use crate::rules::fit::{MAX_OUTCOMES, Pattern, mixture_log_likelihood};
use crate::rules::outcome::Outcome;
use crate::rules::score::ScoreParams;

use super::bits::Bits;
use super::types::{Cand, Fit, FxMap, lifted_change};
use super::workspace::Workspace;
use patterns::{Evaluated, MixtureMemo, Sums, evaluate_patterns};
use rows::{Column, Explainer, Row, TableSource, column, part_of};

/// Outcome search runs only while a rule has at most this many outcomes.
const MAX_SEARCH_OUTCOMES: usize = 12;
const EPS: f64 = 1e-9;

/// The workspace with the outcomes induced for every binding table and coverage asked,
/// each reused for every alpha in its [`Fit::alpha_range`] (a coverage's examples and
/// weights are the same in every fold).
pub(crate) struct Fits<'a> {
    /// The workspace the fits are of.
    pub ws: Workspace<'a>,
    /// Fits by table and coverage.
    by_table: Vec<FxMap<Bits, Vec<Rc<Fit>>>>,
    memo: MixtureMemo,
}

impl<'a> Fits<'a> {
    /// No fits yet over `ws`.
    pub fn new(ws: Workspace<'a>) -> Self {
        Fits {
            ws,
            by_table: Vec::new(),
            memo: MixtureMemo::default(),
        }
    }

    /// The outcomes induced for (and fitted to) the examples in `cov` under table `t`.
    pub fn fit(&mut self, t: usize, cov: &Bits) -> Rc<Fit> {
        let alpha = self.ws.params.alpha;
        if self.by_table.len() <= t {
            self.by_table.resize_with(t + 1, FxMap::default);
        }
        if let Some(fs) = self.by_table[t].get(cov)
            && let Some(f) = fs
                .iter()
                .find(|f| f.alpha_range.0 <= alpha && alpha <= f.alpha_range.1)
        {
            return f.clone();
        }
        self.ws.ensure(t, cov);
        let fit = Rc::new(induce(&self.ws, t, cov, &mut self.memo));
        self.by_table[t]
            .entry(cov.clone())
            .or_default()
            .push(fit.clone());
        fit
    }

    /// The candidate with references `refs` and this context, `None` when it covers
    /// nothing.
    pub fn cand(&mut self, refs: Vec<Vec<Lit>>, context: Vec<Lit>) -> Option<Cand> {
        let t = self.ws.table_of(&refs);
        let cov = self.ws.coverage(t, &context);
        self.cand_with_cov(t, refs, context, cov)
    }

    /// The candidate with references `refs` (table `t`), this context and its coverage
    /// `cov`, `None` when that is empty.
    pub fn cand_with_cov(
        &mut self,
        t: usize,
        refs: Vec<Vec<Lit>>,
        context: Vec<Lit>,
        cov: Bits,
    ) -> Option<Cand> {
        if cov.is_empty() {
            return None;
        }
        let fit = self.fit(t, &cov);
        Some(Cand {
            t,
            refs,
            context,
            cov,
            fit,
        })
    }
}

/// Outcome induction over the examples in `cov` of table `t`.
fn induce(ws: &Workspace<'_>, t: usize, cov: &Bits, memo: &mut MixtureMemo) -> Fit {
    let table = ws.table(t);
    let mut rows = Vec::new();
    let mut examples = Vec::new();
    let mut set = Bits::zeros(ws.n());
    for i in cov.iter() {
        if ws.w[i] <= 0.0 {
            continue;
        }
        rows.push((ws.exs[i], table.sub(i), ws.w[i]));
        examples.push(i);
        set.set(i);
    }
    let source = TableSource {
        ws,
        t,
        examples: &examples,
        set: &set,
    };
    induce_with(&rows, &ws.params, memo, Some(source))
}

/// Outcome induction over covered examples `(example, substitution, weight)`.
pub(crate) fn induce_rows(covered: &[(&Example, &[ObjId], f64)], params: &ScoreParams) -> Fit {
    induce_with(covered, params, &mut MixtureMemo::default(), None)
}

/// A distinct lifted change of the covered examples and its summed weight.
struct Change {
    lits: Vec<Lit>,
    weight: f64,
}

/// [`induce_rows`]; with `source`, the rows are the examples of a workspace table.
fn induce_with(
    covered: &[(&Example, &[ObjId], f64)],
    params: &ScoreParams,
    memo: &mut MixtureMemo,
    source: Option<TableSource<'_, '_>>,
) -> Fit {
    let (distinct, change_of) = match source {
        Some(source) => changes_in_table(covered, source),
        None => changes_in_rows(covered),
    };
    let (rows, outcomes) = group_rows(covered, &distinct, &change_of);
    if params.semantics == Semantics::Changes {
        let classes = source.map(|s| s.examples.iter().map(|&i| s.ws.class_of(i)).collect());
        return induce_changes(&rows, classes, outcomes, params, memo);
    }
    let explainer = Explainer::new(source, &rows, outcomes.len());
    let masks = initial_masks(&rows, &outcomes, &explainer);
    let search = OutcomeSearch {
        sums: Sums::new(&rows, &masks),
        active: all_of(outcomes.len()),
        groups: outcomes.clone(),
        outcomes,
        rows,
        explainer,
        masks,
        unions: BTreeMap::new(),
    };
    search.run(params, memo)
}

/// The distinct lifted changes of the covered examples of a table, with their weights
/// summed in row order, and each row's change.
fn changes_in_table(
    covered: &[(&Example, &[ObjId], f64)],
    source: TableSource<'_, '_>,
) -> (Vec<Change>, Vec<Option<usize>>) {
    let TableSource {
        ws, t, examples, ..
    } = source;
    let mut distinct: Vec<Change> = Vec::new();
    let mut change_of: Vec<Option<usize>> = Vec::with_capacity(covered.len());
    let mut local: FxMap<u32, usize> = FxMap::default();
    for (id, &(_, _, w)) in ws.lifted_ids(t, examples).into_iter().zip(covered) {
        change_of.push(id.map(|id| {
            let c = *local.entry(id).or_insert_with(|| {
                distinct.push(Change {
                    lits: ws.lifted_literals(id),
                    weight: 0.0,
                });
                distinct.len() - 1
            });
            distinct[c].weight += w;
            c
        }));
    }
    (distinct, change_of)
}

/// [`changes_in_table`] for rows given directly.
fn changes_in_rows(covered: &[(&Example, &[ObjId], f64)]) -> (Vec<Change>, Vec<Option<usize>>) {
    let mut distinct: Vec<Change> = Vec::new();
    let mut change_of: Vec<Option<usize>> = Vec::with_capacity(covered.len());
    let lifted: Vec<Option<Vec<Lit>>> = covered
        .iter()
        .map(|&(ex, sub, _)| lifted_change(ex, sub))
        .collect();
    let mut index: BTreeMap<&[Lit], usize> = BTreeMap::new();
    for (l, &(_, _, w)) in lifted.iter().zip(covered) {
        change_of.push(l.as_deref().map(|l| {
            let c = *index.entry(l).or_insert_with(|| {
                distinct.push(Change {
                    lits: l.to_vec(),
                    weight: 0.0,
                });
                distinct.len() - 1
            });
            distinct[c].weight += w;
            c
        }));
    }
    (distinct, change_of)
}

/// The rows, grouped by the heaviest distinct changes first (ties by literal order, at
/// most 64), and those changes: the first outcomes.
fn group_rows<'e>(
    covered: &[(&'e Example, &'e [ObjId], f64)],
    distinct: &[Change],
    change_of: &[Option<usize>],
) -> (Vec<Row<'e>>, Vec<Vec<Lit>>) {
    let mut heaviest: Vec<usize> = (0..distinct.len()).collect();
    heaviest.sort_by(|&a, &b| {
        distinct[b]
            .weight
            .total_cmp(&distinct[a].weight)
            .then_with(|| distinct[a].lits.cmp(&distinct[b].lits))
    });
    heaviest.truncate(MAX_OUTCOMES);
    let mut group_of: Vec<Option<usize>> = vec![None; distinct.len()];
    for (j, &c) in heaviest.iter().enumerate() {
        group_of[c] = Some(j);
    }
    let outcomes: Vec<Vec<Lit>> = heaviest.iter().map(|&c| distinct[c].lits.clone()).collect();
    let rows: Vec<Row<'e>> = covered
        .iter()
        .zip(change_of)
        .map(|(&(ex, sub, weight), c)| Row {
            ex,
            sub,
            weight,
            group: c.and_then(|c| group_of[c]),
            liftable: c.is_some(),
        })
        .collect();
    (rows, outcomes)
}

/// Which of the first outcomes (the `groups`) explains each row: a row's own change
/// explains it; another outcome can only where it contains the row's change (or the
/// change fell to the 64-outcome cap), which [`column`] tests.
fn initial_masks(rows: &[Row<'_>], groups: &[Vec<Lit>], explainer: &Explainer<'_, '_>) -> Vec<u64> {
    let mut masks: Vec<u64> = rows.iter().map(|r| r.group.map_or(0, |g| 1 << g)).collect();
    let capped = rows.iter().any(|r| r.group.is_none() && r.liftable);
    for j in 0..groups.len() {
        let contains_another = (0..groups.len()).any(|g| g != j && part_of(&groups[g], &groups[j]));
        if !capped && !contains_another {
            continue;
        }
        for k in column(rows, groups, &groups[j], explainer) {
            masks[k as usize] |= 1 << j;
        }
    }
    masks
}

/// The bits of the first `n` outcomes.
fn all_of(n: usize) -> u64 {
    if n >= 64 { !0 } else { (1u64 << n) - 1 }
}

/// A trial of the outcome search: its log-likelihood and outcome literals.
#[derive(Clone, Copy)]
struct Trial {
    ll: f64,
    lits: f64,
}

/// A step of the outcome search.
enum Move {
    Remove(usize),
    Add(Vec<Lit>, Column),
}

/// The best trial of one search step.
struct Chosen {
    score: f64,
    /// Its number among the step's trials.
    index: usize,
    step: Move,
}

/// The trials of one step of the outcome search, and the best that beats the current
/// score by more than the margin.
struct Trials {
    current: f64,
    list: Vec<Trial>,
    best: Option<Chosen>,
}

impl Trials {
    fn new(current: f64) -> Self {
        Trials {
            current,
            list: Vec::new(),
            best: None,
        }
    }

    /// Records the trial `e` of `step` at `alpha`.
    fn offer(&mut self, e: &Evaluated, alpha: f64, step: impl FnOnce() -> Move) {
        let s = e.ll - alpha * e.lits;
        if s > self.current + EPS && self.best.as_ref().is_none_or(|b| s > b.score) {
            self.best = Some(Chosen {
                score: s,
                index: self.list.len(),
                step: step(),
            });
        }
        self.list.push(Trial {
            ll: e.ll,
            lits: e.lits,
        });
    }

    /// Narrows `range` to the alphas that decide this step as at `alpha` from `current`.
    fn narrow(&self, range: &mut (f64, f64), alpha: f64, current: &Evaluated) {
        let current = Trial {
            ll: current.ll,
            lits: current.lits,
        };
        narrow(
            range,
            alpha,
            current,
            &self.list,
            self.best.as_ref().map(|b| b.index),
        );
    }
}

/// ADD and REMOVE over one rule's rows under Pasula semantics: the outcomes so far
/// (the groups first, then the unions added), which rows each explains (`masks`) and
/// which are in (`active`).
struct OutcomeSearch<'w, 'e> {
    rows: Vec<Row<'e>>,
    /// The distinct lifted changes, which rows' `group` numbers.
    groups: Vec<Vec<Lit>>,
    explainer: Explainer<'w, 'e>,
    masks: Vec<u64>,
    outcomes: Vec<Vec<Lit>>,
    active: u64,
    sums: Sums,
    /// Which rows each union tried by ADD explains: a function of the union alone.
    unions: BTreeMap<Vec<Lit>, Column>,
}

impl OutcomeSearch<'_, '_> {
    /// The active outcomes' fit under `active`.
    fn evaluate(&self, active: u64, params: &ScoreParams, memo: &mut MixtureMemo) -> Evaluated {
        let pats = self.sums.at(&self.rows, &self.masks, active);
        evaluate_patterns(pats, active, &self.outcomes, params, memo)
    }

    /// Greedy steps while one raises the score by more than the margin, then the fit.
    fn run(mut self, params: &ScoreParams, memo: &mut MixtureMemo) -> Fit {
        let alpha = params.alpha;
        let mut cur = self.evaluate(self.active, params, memo);
        // The alphas for which every decision below comes out the same, so that the fit
        // can be reused for them (cross-validation tries several alphas on one coverage).
        let mut range = (f64::NEG_INFINITY, f64::INFINITY);
        if self.outcomes.len() <= MAX_SEARCH_OUTCOMES && self.outcomes.len() >= 2 {
            loop {
                let mut trials = Trials::new(cur.ll - alpha * cur.lits);
                let act: Vec<usize> = (0..self.outcomes.len())
                    .filter(|&j| self.active >> j & 1 == 1)
                    .collect();
                self.try_removes(&act, &mut trials, params, memo);
                if self.outcomes.len() < MAX_SEARCH_OUTCOMES {
                    self.try_adds(&act, &mut trials, params, memo);
                }
                trials.narrow(&mut range, alpha, &cur);
                let Some(best) = trials.best else { break };
                self.apply(best.step);
                cur = self.evaluate(self.active, params, memo);
            }
        }
        let patterns = self.sums.at(&self.rows, &self.masks, self.active);
        let ll = mixture_log_likelihood(&patterns, &cur.probs, cur.noise, params.p_min);
        fit_of(
            &self.rows,
            self.outcomes,
            self.active,
            Evaluated { ll, ..cur },
            range,
        )
    }

    /// REMOVE: each active outcome left out.
    fn try_removes(
        &self,
        act: &[usize],
        trials: &mut Trials,
        params: &ScoreParams,
        memo: &mut MixtureMemo,
    ) {
        for &j in act {
            let trial = self.active & !(1 << j);
            let e = self.evaluate(trial, params, memo);
            trials.offer(&e, params.alpha, || Move::Remove(j));
        }
    }

    /// ADD: the union of two compatible active outcomes that is not one yet, as a new
    /// outcome.
    fn try_adds(
        &mut self,
        act: &[usize],
        trials: &mut Trials,
        params: &ScoreParams,
        memo: &mut MixtureMemo,
    ) {
        for (ai, &a) in act.iter().enumerate() {
            for &b in &act[ai + 1..] {
                if !Outcome::compatible(&self.outcomes[a], &self.outcomes[b]) {
                    continue;
                }
                let mut union: Vec<Lit> = self.outcomes[a]
                    .iter()
                    .chain(&self.outcomes[b])
                    .copied()
                    .collect();
                union.sort_unstable();
                union.dedup();
                if self.outcomes.contains(&union) {
                    continue;
                }
                let j = self.outcomes.len();
                let col = self
                    .unions
                    .entry(union.clone())
                    .or_insert_with(|| column(&self.rows, &self.groups, &union, &self.explainer));
                let with = self.active | 1 << j;
                let pats = self
                    .sums
                    .with_column(&self.rows, &self.masks, &union, col, j, with);
                self.outcomes.push(union);
                let e = evaluate_patterns(pats, with, &self.outcomes, params, memo);
                let union = self.outcomes.pop().unwrap_or_default();
                trials.offer(&e, params.alpha, || Move::Add(union, col.clone()));
            }
        }
    }

    /// Takes `step`.
    fn apply(&mut self, step: Move) {
        match step {
            Move::Remove(j) => self.active &= !(1 << j),
            Move::Add(union, col) => {
                let j = self.outcomes.len();
                self.outcomes.push(union);
                for k in col {
                    self.masks[k as usize] |= 1 << j;
                }
                self.active |= 1 << j;
                self.sums.reclass(&self.rows, &self.masks);
            }
        }
    }
}

/// The fit of the `active` outcomes with their probabilities, noise and log-likelihood
/// (outcomes of probability 0 left out, sorted), over `rows`.
fn fit_of(
    rows: &[Row<'_>],
    outcomes: Vec<Vec<Lit>>,
    active: u64,
    fitted: Evaluated,
    alpha_range: (f64, f64),
) -> Fit {
    let Evaluated {
        probs, noise, ll, ..
    } = fitted;
    let mut out: Vec<Outcome> = outcomes
        .into_iter()
        .enumerate()
        .filter(|&(j, _)| active >> j & 1 == 1 && probs[j] > 0.0)
        .map(|(j, c)| Outcome {
            changes: c,
            probability: probs[j],
        })
        .collect();
    out.sort_by(|a, b| a.changes.cmp(&b.changes));
    let (mut void, mut changed) = (0.0, 0.0);
    for r in rows {
        if r.ex.is_void() {
            void += r.weight;
        } else {
            changed += r.weight;
        }
    }
    Fit {
        outcomes: out,
        noise,
        ll,
        void,
        changed,
        alpha_range,
    }
}

/// Outcome induction under change semantics: an outcome explains exactly the rows
/// whose lifted change it is, so the candidates are the distinct changes (`outcomes`,
/// the rows' groups) and a union of two explains nothing; ADD never helps and only
/// REMOVE runs, greedily, while it raises the score by more than the margin. A row's
/// outcome options are the changes whose literals are all false in its before-state.
fn induce_changes(
    rows: &[Row<'_>],
    before_classes: Option<Vec<u32>>,
    outcomes: Vec<Vec<Lit>>,
    params: &ScoreParams,
    memo: &mut MixtureMemo,
) -> Fit {
    let sem = params.semantics;
    let options = |r: &Row<'_>| {
        outcomes
            .iter()
            .enumerate()
            .filter(|(_, o)| sem.applicable(o, &r.ex.before, r.sub))
            .fold(0u64, |m, (j, _)| m | 1 << j)
    };
    // A row's options depend on its before-state and substitution alone: once per
    // before-state class of the workspace's examples.
    let mut by_class: FxMap<u32, u64> = FxMap::default();
    // Rows summed by (explaining outcome, options), in row order.
    let mut classes: Vec<Pattern> = Vec::new();
    for (k, r) in rows.iter().enumerate() {
        let mask = r.group.map_or(0, |g| 1u64 << g);
        let applicable = match &before_classes {
            Some(c) => *by_class.entry(c[k]).or_insert_with(|| options(r)),
            None => options(r),
        };
        Pattern::accumulate(&mut classes, mask, applicable, r.weight);
    }
    let under = |active: u64| {
        let mut agg: Vec<Pattern> = Vec::new();
        for c in &classes {
            Pattern::accumulate(&mut agg, c.mask & active, c.applicable & active, c.weight);
        }
        agg.sort_unstable_by_key(|p| (p.mask, p.applicable));
        agg
    };
    let mut active = all_of(outcomes.len());
    let alpha = params.alpha;
    let mut cur = evaluate_patterns(under(active), active, &outcomes, params, memo);
    let mut range = (f64::NEG_INFINITY, f64::INFINITY);
    if outcomes.len() <= MAX_SEARCH_OUTCOMES && outcomes.len() >= 2 {
        loop {
            let mut trials = Trials::new(cur.ll - alpha * cur.lits);
            for j in (0..outcomes.len()).filter(|&j| active >> j & 1 == 1) {
                let trial = active & !(1 << j);
                let e = evaluate_patterns(under(trial), trial, &outcomes, params, memo);
                trials.offer(&e, alpha, || Move::Remove(j));
            }
            trials.narrow(&mut range, alpha, &cur);
            let Some(Chosen {
                step: Move::Remove(j),
                ..
            }) = trials.best
            else {
                break;
            };
            active &= !(1 << j);
            cur = evaluate_patterns(under(active), active, &outcomes, params, memo);
        }
    }
    fit_of(rows, outcomes, active, cur, range)
}

/// Narrows `range` to the alphas under which one step of the outcome search decides as
/// it did at `alpha`: the chosen trial (index `chosen`) beats every other trial and the
/// current outcomes by the search's margin, or, with none chosen, no trial beats the
/// current outcomes. Each condition is linear in alpha. A tie at `alpha` itself leaves
/// only `alpha`.
fn narrow(
    range: &mut (f64, f64),
    alpha: f64,
    current: Trial,
    trials: &[Trial],
    chosen: Option<usize>,
) {
    const MARGIN: f64 = 1e-12;
    // Requires `d - a k > 0`.
    let mut need = |d: f64, k: f64| {
        if k > 0.0 {
            range.1 = range.1.min(d / k);
        } else if k < 0.0 {
            range.0 = range.0.max(d / k);
        } else if d <= 0.0 {
            *range = (alpha, alpha);
        }
    };
    match chosen.and_then(|c| trials.get(c).map(|t| (c, *t))) {
        Some((c, chosen)) => {
            need(
                chosen.ll - current.ll - EPS - MARGIN,
                chosen.lits - current.lits,
            );
            for (i, other) in trials.iter().enumerate() {
                if i != c {
                    need(chosen.ll - other.ll - MARGIN, chosen.lits - other.lits);
                }
            }
        }
        None => {
            for other in trials {
                need(
                    current.ll - other.ll + EPS - MARGIN,
                    current.lits - other.lits,
                );
            }
        }
    }
    if !(range.0 <= alpha && alpha <= range.1) {
        *range = (alpha, alpha);
    }
}
