//! Outcome induction (Pasula et al. 2007, Sec. 5.1): one outcome per distinct observed
//! change, then greedy ADD (a new outcome joining two compatible ones) and REMOVE,
//! scored by the fitted log-likelihood minus `alpha` per outcome literal.

use std::collections::BTreeMap;

use crate::logic::{Example, Lit, ObjId, Semantics, outcome_explains};
use crate::rules::fit::{MAX_OUTCOMES, Pattern, fit_mixture_floor, mixture_log_likelihood};
use crate::rules::outcome::Outcome;
use crate::rules::score::ScoreParams;

use super::bits::Bits;
use super::workspace::{FxMap, Workspace};

/// Outcome search runs only while a rule has at most this many outcomes.
const MAX_SEARCH_OUTCOMES: usize = 12;
const EPS: f64 = 1e-9;

/// The outcomes of one candidate rule, fitted to the examples it covers.
#[derive(Clone, Debug)]
pub(crate) struct Fit {
    pub outcomes: Vec<Outcome>,
    pub noise: f64,
    /// The weighted log-likelihood of the covered examples.
    pub ll: f64,
    /// Weight of the covered examples without, and with, a change.
    pub void: f64,
    pub changed: f64,
    /// The penalties `alpha` for which outcome induction returns this same fit.
    pub alpha_range: (f64, f64),
}

impl Fit {
    /// Literals in the outcomes (charged by the rule-set score).
    pub fn literal_count(&self) -> usize {
        self.outcomes.iter().map(|o| o.changes.len()).sum()
    }
}

/// A covered example: its weight and the group (distinct lifted change) it belongs to.
struct Row<'e> {
    ex: &'e Example,
    sub: &'e [ObjId],
    weight: f64,
    group: Option<usize>,
    /// Whether the change is liftable: a change touching an object the rule does not
    /// bind is explained by no outcome, only by noise.
    liftable: bool,
}

/// Outcome probabilities and the noise probability.
type Mixture = (Vec<f64>, f64);

/// Fitted mixtures by their patterns (mask, weight bits): the fit is a function of the
/// patterns alone, and outcome induction meets the same patterns again and again (a
/// REMOVE or ADD that changes no example's mask, a coverage with the same groups).
#[derive(Default)]
pub(crate) struct MixtureMemo {
    fits: FxMap<Vec<(u64, u64, u64)>, Mixture>,
}

impl MixtureMemo {
    /// [`fit_mixture_floor`] of `pats` with `k` outcomes, remembered. Outcomes in no
    /// pattern get probability 0 whatever `k` is, so the key leaves `k` out.
    fn fit(&mut self, pats: &[Pattern], k: usize, params: &ScoreParams) -> (Vec<f64>, f64) {
        let key: Vec<(u64, u64, u64)> = pats
            .iter()
            .map(|p| (p.mask, p.applicable, p.weight.to_bits()))
            .collect();
        let (probs, noise) = self.fits.entry(key).or_insert_with(|| {
            let width = pats
                .iter()
                .map(|p| 64 - p.mask.leading_zeros() as usize)
                .max()
                .unwrap_or(0);
            fit_mixture_floor(pats, width, params.p_min, params.noise_floor)
        });
        let mut out = probs.clone();
        out.resize(k, 0.0);
        (out, *noise)
    }
}

/// The change of `ex` in terms of `sub`'s variables, sorted; `None` when it touches an
/// object `sub` does not bind (then only noise explains it).
pub fn lifted_change(ex: &Example, sub: &[ObjId]) -> Option<Vec<Lit>> {
    let mut out = Vec::with_capacity(ex.added.len() + ex.removed.len());
    for &a in &ex.added {
        out.push(Lit::lift(a, true, sub)?);
    }
    for &a in &ex.removed {
        out.push(Lit::lift(a, false, sub)?);
    }
    out.sort_unstable();
    Some(out)
}

pub(crate) fn induce(ws: &Workspace<'_>, t: usize, cov: &Bits, memo: &mut MixtureMemo) -> Fit {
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
    induce_with(&rows, &ws.params, memo, Some((ws, t, &examples, &set)))
}

/// Outcome induction over covered examples `(example, substitution, weight)`.
pub(crate) fn induce_rows(
    covered: &[(&Example, &[ObjId], f64)],
    params: &ScoreParams,
    memo: &mut MixtureMemo,
) -> Fit {
    induce_with(covered, params, memo, None)
}

/// Which rows an outcome explains: from the workspace's per-literal bits when the rows
/// are examples of one of its tables, else by [`outcome_explains`] per row.
enum Explainer<'w, 'e> {
    Rows,
    Table(TableRows<'w, 'e>),
}

/// Rows that are the examples `examples` (the set `set`, ascending) of the workspace's
/// table `t`, with the examples of each group and the rows whose change fell to the
/// 64-outcome cap.
struct TableRows<'w, 'e> {
    ws: &'w Workspace<'e>,
    t: usize,
    examples: &'w [usize],
    set: &'w Bits,
    by_group: Vec<Bits>,
    capped: Vec<u32>,
}

/// [`induce_rows`]; with `source`, the rows are the examples `source.2` (the set
/// `source.3`) of the workspace's table `source.1`.
fn induce_with(
    covered: &[(&Example, &[ObjId], f64)],
    params: &ScoreParams,
    memo: &mut MixtureMemo,
    source: Option<(&Workspace<'_>, usize, &[usize], &Bits)>,
) -> Fit {
    // Distinct lifted changes with their weights summed in row order, then the
    // heaviest first (ties by literal order), at most 64.
    let mut distinct: Vec<(Vec<Lit>, f64)> = Vec::new();
    let mut change_of: Vec<Option<usize>> = Vec::with_capacity(covered.len());
    match source {
        Some((ws, t, examples, _)) => {
            let mut local: FxMap<u32, usize> = FxMap::default();
            for (id, &(_, _, w)) in ws.lifted_ids(t, examples).into_iter().zip(covered) {
                change_of.push(id.map(|id| {
                    let c = *local.entry(id).or_insert_with(|| {
                        distinct.push((ws.lifted_literals(id), 0.0));
                        distinct.len() - 1
                    });
                    distinct[c].1 += w;
                    c
                }));
            }
        }
        None => {
            let lifted: Vec<Option<Vec<Lit>>> = covered
                .iter()
                .map(|&(ex, sub, _)| lifted_change(ex, sub))
                .collect();
            let mut index: BTreeMap<&[Lit], usize> = BTreeMap::new();
            for (l, &(_, _, w)) in lifted.iter().zip(covered) {
                change_of.push(l.as_deref().map(|l| {
                    let c = *index.entry(l).or_insert_with(|| {
                        distinct.push((l.to_vec(), 0.0));
                        distinct.len() - 1
                    });
                    distinct[c].1 += w;
                    c
                }));
            }
        }
    }
    let mut heaviest: Vec<usize> = (0..distinct.len()).collect();
    heaviest.sort_by(|&a, &b| {
        distinct[b]
            .1
            .total_cmp(&distinct[a].1)
            .then_with(|| distinct[a].0.cmp(&distinct[b].0))
    });
    heaviest.truncate(MAX_OUTCOMES);
    let mut group_of: Vec<Option<usize>> = vec![None; distinct.len()];
    for (j, &c) in heaviest.iter().enumerate() {
        group_of[c] = Some(j);
    }
    let mut outcomes: Vec<Vec<Lit>> = heaviest.iter().map(|&c| distinct[c].0.clone()).collect();
    let rows: Vec<Row<'_>> = covered
        .iter()
        .zip(&change_of)
        .map(|(&(ex, sub, weight), c)| Row {
            ex,
            sub,
            weight,
            group: c.and_then(|c| group_of[c]),
            liftable: c.is_some(),
        })
        .collect();

    if params.semantics == Semantics::Changes {
        return induce_changes(&rows, outcomes, params, memo);
    }
    let groups = outcomes.clone();
    let explainer = match source {
        Some((ws, t, examples, set)) => {
            let mut by_group = vec![Bits::zeros(ws.n()); groups.len()];
            let mut capped = Vec::new();
            for (k, (r, &i)) in rows.iter().zip(examples).enumerate() {
                match r.group {
                    Some(g) => by_group[g].set(i),
                    None if r.liftable => capped.push(k as u32),
                    None => {}
                }
            }
            Explainer::Table(TableRows {
                ws,
                t,
                examples,
                set,
                by_group,
                capped,
            })
        }
        None => Explainer::Rows,
    };
    // Which rows each union tried by ADD explains: a function of the union alone.
    let mut unions: BTreeMap<Vec<Lit>, Column> = BTreeMap::new();
    // A row's own change explains it; another outcome can only where it contains the
    // row's change (or the change fell to the 64-outcome cap), which `column` tests.
    let mut masks: Vec<u64> = rows.iter().map(|r| r.group.map_or(0, |g| 1 << g)).collect();
    let capped = rows.iter().any(|r| r.group.is_none() && r.liftable);
    for j in 0..outcomes.len() {
        let contains_another = (0..groups.len()).any(|g| g != j && part_of(&groups[g], &groups[j]));
        if !capped && !contains_another {
            continue;
        }
        for k in column(&rows, &groups, &groups[j], &explainer) {
            masks[k as usize] |= 1 << j;
        }
    }
    let mut active: u64 = if outcomes.len() >= 64 {
        !0
    } else {
        (1u64 << outcomes.len()) - 1
    };
    let alpha = params.alpha;
    let mut sums = Sums::new(&rows, &masks);
    let (mut probs, mut noise, mut ll, mut lits) = evaluate_patterns(
        sums.at(&rows, &masks, active),
        active,
        &outcomes,
        params,
        memo,
    );
    // The alphas for which every decision below comes out the same, so that the fit
    // can be reused for them (cross-validation tries several alphas on one coverage).
    let mut range = (f64::NEG_INFINITY, f64::INFINITY);

    if outcomes.len() <= MAX_SEARCH_OUTCOMES && outcomes.len() >= 2 {
        loop {
            let score = ll - alpha * lits;
            // Every trial's (log-likelihood, outcome literals), and the best.
            let mut trials: Vec<(f64, f64)> = Vec::new();
            let mut best: Option<(f64, usize, Move)> = None;
            let act: Vec<usize> = (0..outcomes.len())
                .filter(|&j| active >> j & 1 == 1)
                .collect();
            for &j in &act {
                let trial = active & !(1 << j);
                let (_, _, tl, tk) = evaluate_patterns(
                    sums.at(&rows, &masks, trial),
                    trial,
                    &outcomes,
                    params,
                    memo,
                );
                let s = tl - alpha * tk;
                if s > score + EPS && best.as_ref().is_none_or(|b| s > b.0) {
                    best = Some((s, trials.len(), Move::Remove(j)));
                }
                trials.push((tl, tk));
            }
            if outcomes.len() < MAX_SEARCH_OUTCOMES {
                for (ai, &a) in act.iter().enumerate() {
                    for &b in &act[ai + 1..] {
                        if !Outcome::compatible(&outcomes[a], &outcomes[b]) {
                            continue;
                        }
                        let mut union: Vec<Lit> =
                            outcomes[a].iter().chain(&outcomes[b]).copied().collect();
                        union.sort_unstable();
                        union.dedup();
                        if outcomes.contains(&union) {
                            continue;
                        }
                        let j = outcomes.len();
                        let col = unions
                            .entry(union.clone())
                            .or_insert_with(|| column(&rows, &groups, &union, &explainer));
                        let pats = sums.with_column(&rows, &masks, &union, col, j, active | 1 << j);
                        outcomes.push(union);
                        let (_, _, tl, tk) =
                            evaluate_patterns(pats, active | 1 << j, &outcomes, params, memo);
                        let s = tl - alpha * tk;
                        let union = outcomes.pop().unwrap_or_default();
                        if s > score + EPS && best.as_ref().is_none_or(|b| s > b.0) {
                            best = Some((s, trials.len(), Move::Add(union, col.clone())));
                        }
                        trials.push((tl, tk));
                    }
                }
            }
            narrow(
                &mut range,
                alpha,
                (ll, lits),
                &trials,
                best.as_ref().map(|b| b.1),
            );
            match best {
                None => break,
                Some((_, _, Move::Remove(j))) => active &= !(1 << j),
                Some((_, _, Move::Add(union, col))) => {
                    let j = outcomes.len();
                    outcomes.push(union);
                    for k in col {
                        masks[k as usize] |= 1 << j;
                    }
                    active |= 1 << j;
                    sums.reclass(&rows, &masks);
                }
            }
            (probs, noise, ll, lits) = evaluate_patterns(
                sums.at(&rows, &masks, active),
                active,
                &outcomes,
                params,
                memo,
            );
        }
    }

    let patterns = sums.at(&rows, &masks, active);
    let ll = mixture_log_likelihood(&patterns, &probs, noise, params.p_min);
    fit_of(&rows, outcomes, active, (probs, noise, ll), range)
}

/// The fit of the `active` outcomes with their probabilities, noise and log-likelihood
/// (outcomes of probability 0 left out, sorted), over `rows`.
fn fit_of(
    rows: &[Row<'_>],
    outcomes: Vec<Vec<Lit>>,
    active: u64,
    (probs, noise, ll): (Vec<f64>, f64, f64),
    alpha_range: (f64, f64),
) -> Fit {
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
    outcomes: Vec<Vec<Lit>>,
    params: &ScoreParams,
    memo: &mut MixtureMemo,
) -> Fit {
    let sem = params.semantics;
    // Rows summed by (explaining outcome, options), in row order.
    let mut classes: Vec<Pattern> = Vec::new();
    for r in rows {
        let mask = r.group.map_or(0, |g| 1u64 << g);
        let applicable = outcomes
            .iter()
            .enumerate()
            .filter(|(_, o)| sem.applicable(o, &r.ex.before, r.sub))
            .fold(0u64, |m, (j, _)| m | 1 << j);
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
    let mut active: u64 = if outcomes.len() >= 64 {
        !0
    } else {
        (1u64 << outcomes.len()) - 1
    };
    let alpha = params.alpha;
    let (mut probs, mut noise, mut ll, mut lits) =
        evaluate_patterns(under(active), active, &outcomes, params, memo);
    let mut range = (f64::NEG_INFINITY, f64::INFINITY);
    if outcomes.len() <= MAX_SEARCH_OUTCOMES && outcomes.len() >= 2 {
        loop {
            let score = ll - alpha * lits;
            let mut trials: Vec<(f64, f64)> = Vec::new();
            let mut best: Option<(f64, usize, usize)> = None;
            for j in (0..outcomes.len()).filter(|&j| active >> j & 1 == 1) {
                let trial = active & !(1 << j);
                let (_, _, tl, tk) =
                    evaluate_patterns(under(trial), trial, &outcomes, params, memo);
                let s = tl - alpha * tk;
                if s > score + EPS && best.is_none_or(|b| s > b.0) {
                    best = Some((s, trials.len(), j));
                }
                trials.push((tl, tk));
            }
            narrow(&mut range, alpha, (ll, lits), &trials, best.map(|b| b.1));
            let Some((_, _, j)) = best else { break };
            active &= !(1 << j);
            (probs, noise, ll, lits) =
                evaluate_patterns(under(active), active, &outcomes, params, memo);
        }
    }
    fit_of(rows, outcomes, active, (probs, noise, ll), range)
}

/// Narrows `range` to the alphas under which one step of the outcome search decides as
/// it did at `alpha`: the chosen trial (index `chosen`) beats every other trial and the
/// current outcomes by the search's margin, or, with none chosen, no trial beats the
/// current outcomes. Each condition is linear in alpha. A tie at `alpha` itself leaves
/// only `alpha`.
fn narrow(
    range: &mut (f64, f64),
    alpha: f64,
    current: (f64, f64),
    trials: &[(f64, f64)],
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
        Some((c, (lc, kc))) => {
            need(lc - current.0 - EPS - MARGIN, kc - current.1);
            for (i, &(li, ki)) in trials.iter().enumerate() {
                if i != c {
                    need(lc - li - MARGIN, kc - ki);
                }
            }
        }
        None => {
            for &(li, ki) in trials {
                need(current.0 - li + EPS - MARGIN, current.1 - ki);
            }
        }
    }
    if !(range.0 <= alpha && alpha <= range.1) {
        *range = (alpha, alpha);
    }
}

enum Move {
    Remove(usize),
    Add(Vec<Lit>, Column),
}

/// Whether every literal of change `g` is one of outcome `o` (both sorted).
fn part_of(g: &[Lit], o: &[Lit]) -> bool {
    g.iter().all(|l| o.binary_search(l).is_ok())
}

/// The rows an outcome explains, by index, ascending.
type Column = Vec<u32>;

/// Which rows outcome `o` explains (`groups`: the distinct lifted changes, which rows'
/// `group` numbers). Only rows whose own change is part of `o` can be explained by it,
/// which the group test decides without touching the states.
fn column(
    rows: &[Row<'_>],
    groups: &[Vec<Lit>],
    o: &[Lit],
    explainer: &Explainer<'_, '_>,
) -> Column {
    match explainer {
        Explainer::Rows => {
            let candidate: Vec<bool> = groups.iter().map(|g| part_of(g, o)).collect();
            let mut out = Vec::new();
            for (k, r) in rows.iter().enumerate() {
                let explained = match r.group {
                    Some(g) if groups[g].as_slice() == o => true,
                    Some(g) => candidate[g] && outcome_explains(o, r.ex, r.sub),
                    None => r.liftable && outcome_explains(o, r.ex, r.sub),
                };
                if explained {
                    out.push(k as u32);
                }
            }
            out
        }
        Explainer::Table(source) => {
            let TableRows {
                ws,
                t,
                examples,
                set,
                by_group,
                capped,
            } = source;
            // [`outcome_explains`] literal by literal, as bit sets over the examples: a
            // row whose own change `g` is part of `o` is explained when every literal
            // of `o` holds afterwards as it says and none outside `g` changed (its own
            // literals are its changes, one each).
            let mut out = Bits::zeros(ws.n());
            let mut scratch = Bits::zeros(ws.n());
            ws.after_bits(*t, o, set, |after| {
                let mut ok = (*set).clone();
                for bits in after {
                    ok.and_with(&bits.ok);
                }
                for (g, members) in groups.iter().zip(by_group) {
                    if g.as_slice() == o {
                        out.or_with(members);
                    } else if part_of(g, o) {
                        scratch.assign_and(&ok, members);
                        for (l, bits) in o.iter().zip(after) {
                            if g.binary_search(l).is_err() {
                                scratch.and_not_with(&bits.changed);
                            }
                        }
                        out.or_with(&scratch);
                    }
                }
            });
            // Changes dropped by the 64-outcome cap.
            for &k in capped {
                let r = &rows[k as usize];
                if outcome_explains(o, r.ex, r.sub) {
                    out.set(examples[k as usize]);
                }
            }
            out.ranks_in(set)
        }
    }
}

/// The rows' weights summed by mask (in row order), ordered by mask. Few distinct
/// masks: a linear scan beats a map.
fn patterns(rows: &[Row<'_>], masks: &[u64], active: u64) -> Vec<Pattern> {
    sum_by_mask(rows.iter().zip(masks).map(|(r, &m)| (m, r.weight)), active)
}

/// `(mask, weight)` pairs summed, in their order, by mask under `active`; ordered by
/// mask.
fn sum_by_mask(items: impl Iterator<Item = (u64, f64)>, active: u64) -> Vec<Pattern> {
    let mut agg: Vec<Pattern> = Vec::new();
    for (m, w) in items {
        let mask = m & active;
        match agg.iter_mut().find(|p| p.mask == mask) {
            Some(p) => p.weight += w,
            None => agg.push(Pattern {
                mask,
                applicable: !0,
                weight: 0.0 + w,
            }),
        }
    }
    agg.sort_unstable_by_key(|p| p.mask);
    agg
}

/// The patterns of one induction's rows. With positive integer weights whose total is
/// exact in a double, so that every sum is exact in any order, the rows are summed once
/// per distinct mask (`classes`, and per ADD union tried while the masks stay, by moving
/// the weight of the rows its column explains) and every pattern is summed from those
/// sums; otherwise row by row, in row order, as [`patterns`] does.
struct Sums {
    classes: Option<Vec<Pattern>>,
    /// By union: the classes of the masks with the union's column added.
    with: BTreeMap<Vec<Lit>, Vec<Pattern>>,
}

impl Sums {
    fn new(rows: &[Row<'_>], masks: &[u64]) -> Self {
        const EXACT: f64 = (1u64 << f64::MANTISSA_DIGITS) as f64;
        let integral = rows
            .iter()
            .all(|r| r.weight > 0.0 && r.weight.fract() == 0.0)
            && rows.iter().map(|r| r.weight).sum::<f64>() < EXACT;
        Sums {
            classes: integral.then(|| patterns(rows, masks, !0)),
            with: BTreeMap::new(),
        }
    }

    /// After the masks changed: the classes again, and no union's.
    fn reclass(&mut self, rows: &[Row<'_>], masks: &[u64]) {
        if let Some(classes) = &mut self.classes {
            *classes = patterns(rows, masks, !0);
        }
        self.with.clear();
    }

    /// The patterns of `masks` under `active`.
    fn at(&self, rows: &[Row<'_>], masks: &[u64], active: u64) -> Vec<Pattern> {
        match &self.classes {
            Some(classes) => regroup(classes, active),
            None => patterns(rows, masks, active),
        }
    }

    /// The patterns under `active` of `masks` with outcome `j` (`union`, explaining the
    /// rows `col`) added.
    fn with_column(
        &mut self,
        rows: &[Row<'_>],
        masks: &[u64],
        union: &[Lit],
        col: &[u32],
        j: usize,
        active: u64,
    ) -> Vec<Pattern> {
        let Some(classes) = &self.classes else {
            let mut trial = masks.to_vec();
            for &k in col {
                trial[k as usize] |= 1 << j;
            }
            return patterns(rows, &trial, active);
        };
        let with = self.with.entry(union.to_vec()).or_insert_with(|| {
            // Outcome `j` is new, so the explained rows of each class form a class of
            // their own, with bit `j` set.
            let moved = sum_by_mask(
                col.iter()
                    .map(|&k| (masks[k as usize], rows[k as usize].weight)),
                !0,
            );
            let mut out: Vec<Pattern> = classes
                .iter()
                .filter_map(|c| {
                    let gone = moved
                        .binary_search_by_key(&c.mask, |m| m.mask)
                        .map_or(0.0, |m| moved[m].weight);
                    (c.weight > gone).then_some(Pattern {
                        mask: c.mask,
                        applicable: !0,
                        weight: c.weight - gone,
                    })
                })
                .collect();
            out.extend(moved.iter().map(|m| Pattern {
                mask: m.mask | 1 << j,
                applicable: !0,
                weight: m.weight,
            }));
            out.sort_unstable_by_key(|p| p.mask);
            out
        });
        regroup(with, active)
    }
}

/// Classes summed by their masks under `active`, ordered by mask.
fn regroup(classes: &[Pattern], active: u64) -> Vec<Pattern> {
    sum_by_mask(classes.iter().map(|c| (c.mask, c.weight)), active)
}

/// The fitted probabilities and noise of the active outcomes on patterns `pats`, their
/// log-likelihood and their number of literals.
fn evaluate_patterns(
    pats: Vec<Pattern>,
    active: u64,
    outcomes: &[Vec<Lit>],
    params: &ScoreParams,
    memo: &mut MixtureMemo,
) -> (Vec<f64>, f64, f64, f64) {
    let (probs, noise) = memo.fit(&pats, outcomes.len(), params);
    let ll = mixture_log_likelihood(&pats, &probs, noise, params.p_min);
    let lits: usize = outcomes
        .iter()
        .enumerate()
        .filter(|&(j, _)| active >> j & 1 == 1)
        .map(|(_, o)| o.len())
        .sum();
    (probs, noise, ll, lits as f64)
}
