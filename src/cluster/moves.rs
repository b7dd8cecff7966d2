//! The effect similarity of Eq. 7, from cheap incremental edits of the rule sets.
//!
//! `sim_effect(k, e) = -(ΔL_effect of adding e to cluster k + ΔL_effect of removing e from
//! its cluster l)`. Each ΔL is the best of a few edits of the fixed rule set, never a
//! relearning:
//!
//! - adding, when a rule covers e: refit that rule's outcome probabilities with e, or
//!   give it a new outcome for e's change (when no outcome explains e) and refit;
//! - adding, when no rule covers e: refit the default rule; or add a new rule, the most
//!   specific one for e, with one outcome per change it then covers (closed form); or drop
//!   the context literals of an existing rule that e violates, and refit it;
//! - removing: refit the rule (or the default rule) that covered e without it.
//!
//! Edits that change coverage (a new rule, dropped literals) move the other members they
//! reach: a member no rule covered joins the edited rule, a member another rule covered
//! becomes doubly covered and falls to the default rule (unique coverage). Members with
//! the same before-state and arguments are covered alike, so coverage is computed once
//! per such group and edit, and shared by every experience of the group.
//! EFF changes exactly (see [`super::effect`]).

use std::collections::{BTreeMap, HashMap};

use rayon::prelude::*;

use crate::logic::{Example, Lit, ObjId};
use crate::rules::learn::{LearnParams, explain_example, lifted_change};
use crate::rules::{
    DefaultRule, MAX_OUTCOMES, Pattern, Rule, RuleSet, fit_mixture, mixture_log_likelihood,
};

use super::effect::EffCounts;
use super::partition::Partition;
use super::{Input, Params};

/// How a member of a cluster is covered by the cluster's rule set.
#[derive(Clone, Debug)]
enum Cover {
    /// No rule: the default rule.
    None,
    /// Exactly one rule, under `sub`, explained by the outcomes in `mask`.
    One {
        rule: usize,
        sub: Vec<ObjId>,
        mask: u64,
    },
    /// Several rules: the default rule.
    Many,
}

/// A rule's covered weight by outcome pattern, and the changes no outcome explains.
#[derive(Clone, Debug, Default)]
struct RuleStats {
    patterns: BTreeMap<u64, f64>,
    /// Lifted changes of covered members no outcome explains (mask 0), with weights.
    unexplained: BTreeMap<Vec<Lit>, f64>,
    outcomes: usize,
    ll: f64,
}

/// The weighted log-likelihood of patterns after refitting (`k` outcomes + noise).
fn refit_ll(patterns: &BTreeMap<u64, f64>, k: usize, p_min: f64) -> f64 {
    let pats: Vec<Pattern> = patterns
        .iter()
        .filter(|(_, w)| **w > 1e-12)
        .map(|(&mask, &weight)| Pattern { mask, weight })
        .collect();
    if pats.is_empty() {
        return 0.0;
    }
    let (probs, noise) = fit_mixture(&pats, k, p_min);
    mixture_log_likelihood(&pats, &probs, noise, p_min)
}

fn default_ll(void: f64, changed: f64, p_min: f64) -> f64 {
    let (void, changed) = (void.max(0.0), changed.max(0.0));
    DefaultRule::fit(void, changed, p_min).log_likelihood(void, changed, p_min)
}

/// The weighted log-likelihood of a rule with one outcome per distinct change (the
/// maximum-likelihood fit when outcomes do not overlap); `None` keys only noise explains.
fn closed_form_ll(changes: &BTreeMap<Option<Vec<Lit>>, f64>, p_min: f64) -> f64 {
    let total: f64 = changes.values().filter(|w| **w > 0.0).sum();
    if total <= 0.0 {
        return 0.0;
    }
    changes
        .iter()
        .filter(|(_, w)| **w > 1e-12)
        .map(|(k, &w)| match k {
            Some(_) => w * (w / total).ln(),
            None => w * (w / total * p_min).ln(),
        })
        .sum()
}

/// One cluster's rule set with its members' coverage, ready for incremental edits.
pub(super) struct View<'a> {
    rule_set: &'a RuleSet,
    /// Members and their weights in this cluster.
    members: Vec<usize>,
    weights: Vec<f64>,
    cover: Vec<Cover>,
    rules: Vec<RuleStats>,
    void: f64,
    changed: f64,
    eff: EffCounts,
    /// Member positions by group (same before-state and arguments).
    groups: BTreeMap<usize, Vec<usize>>,
    /// Position of each member experience in `members`.
    position: HashMap<usize, usize>,
}

impl<'a> View<'a> {
    pub(super) fn new(
        part: &'a Partition,
        c: usize,
        members: &[usize],
        input: &Input<'_>,
        p_min: f64,
    ) -> Self {
        let rule_set = &part.rule_sets[c];
        let mut v = View {
            rule_set,
            members: members.to_vec(),
            weights: members.iter().map(|&e| part.weight(input, c, e)).collect(),
            cover: Vec::with_capacity(members.len()),
            rules: rule_set
                .rules
                .iter()
                .map(|r| RuleStats {
                    outcomes: r.outcomes.len(),
                    ..RuleStats::default()
                })
                .collect(),
            void: 0.0,
            changed: 0.0,
            eff: EffCounts::default(),
            groups: BTreeMap::new(),
            position: HashMap::new(),
        };
        for (pos, &e) in members.iter().enumerate() {
            let ex = &input.examples[e];
            let w = v.weights[pos];
            let cover = cover_of(rule_set, ex);
            match &cover {
                Cover::One { rule, sub, mask } => {
                    let st = &mut v.rules[*rule];
                    *st.patterns.entry(*mask).or_insert(0.0) += w;
                    if *mask == 0
                        && let Some(ch) = lifted_change(ex, sub)
                    {
                        *st.unexplained.entry(ch).or_insert(0.0) += w;
                    }
                }
                _ if ex.is_void() => v.void += w,
                _ => v.changed += w,
            }
            v.cover.push(cover);
            if let Some(class) = &input.classes[e] {
                v.eff.add(class);
            }
            v.groups.entry(input.groups[e]).or_default().push(pos);
            v.position.insert(e, pos);
        }
        for st in &mut v.rules {
            st.ll = refit_ll(&st.patterns, st.outcomes, p_min);
        }
        v
    }
}

fn cover_of(rs: &RuleSet, ex: &Example) -> Cover {
    let mut found = Cover::None;
    for (i, r) in rs.rules.iter().enumerate() {
        if let Some(sub) = r.bind(ex) {
            if !matches!(found, Cover::None) {
                return Cover::Many;
            }
            let mask = r.outcome_mask(ex, sub.objects());
            found = Cover::One {
                rule: i,
                sub: sub.0,
                mask,
            };
        }
    }
    found
}

/// What an edit that changes coverage (a new or generalised rule) does to the other
/// members of a cluster, computed once per (group of e, cluster, edit).
#[derive(Clone, Debug, Default)]
struct Reach {
    /// Changes (lifted by the edited rule) and weights of members that join it.
    joined_changes: BTreeMap<Option<Vec<Lit>>, f64>,
    /// Patterns (under the edited rule's outcomes) of members that join it.
    joined_patterns: BTreeMap<u64, f64>,
    /// Weight moving out of the default rule (void, changed) and into it.
    default_out: (f64, f64),
    default_in: (f64, f64),
    /// Log-likelihood change of the rules that lose members (refit without them).
    displaced_ll: f64,
    /// The substitution under which the edited rule covers e.
    sub_e: Vec<ObjId>,
}

impl View<'_> {
    /// The coverage change of `candidate` (replacing rule `replaces`, or added), for
    /// an experience whose group is represented by `rep`.
    fn reach(
        &self,
        candidate: &Rule,
        replaces: Option<usize>,
        rep: &Example,
        input: &Input<'_>,
        p_min: f64,
    ) -> Option<Reach> {
        let sub_e = candidate.bind(rep)?;
        let mut r = Reach {
            sub_e: sub_e.0,
            ..Reach::default()
        };
        let mut losing: BTreeMap<usize, BTreeMap<u64, f64>> = BTreeMap::new();
        for positions in self.groups.values() {
            let first = &input.examples[self.members[positions[0]]];
            let Some(sub) = candidate.bind(first) else {
                continue;
            };
            for &pos in positions {
                let ex = &input.examples[self.members[pos]];
                let w = self.weights[pos];
                match &self.cover[pos] {
                    Cover::None => {
                        if ex.is_void() {
                            r.default_out.0 += w;
                        } else {
                            r.default_out.1 += w;
                        }
                        *r.joined_changes
                            .entry(lifted_change(ex, sub.objects()))
                            .or_insert(0.0) += w;
                        let mask = candidate.outcome_mask(ex, sub.objects());
                        *r.joined_patterns.entry(mask).or_insert(0.0) += w;
                    }
                    Cover::One { rule, mask, .. } if Some(*rule) != replaces => {
                        if ex.is_void() {
                            r.default_in.0 += w;
                        } else {
                            r.default_in.1 += w;
                        }
                        *losing.entry(*rule).or_default().entry(*mask).or_insert(0.0) += w;
                    }
                    _ => {}
                }
            }
        }
        for (rule, lost) in losing {
            let st = &self.rules[rule];
            let mut pats = st.patterns.clone();
            for (m, w) in lost {
                *pats.entry(m).or_insert(0.0) -= w;
            }
            r.displaced_ll += refit_ll(&pats, st.outcomes, p_min) - st.ll;
        }
        Some(r)
    }

    /// ΔL_effect of removing member `e` (by refitting what covered it).
    pub(super) fn remove_cost(&self, e: usize, input: &Input<'_>, params: &Params) -> f64 {
        let Some(&pos) = self.position.get(&e) else {
            return 0.0;
        };
        let w = self.weights[pos];
        let ex = &input.examples[e];
        let p_min = params.learn.p_min;
        let dll = match &self.cover[pos] {
            Cover::One { rule, mask, .. } => {
                let st = &self.rules[*rule];
                let mut pats = st.patterns.clone();
                *pats.entry(*mask).or_insert(0.0) -= w;
                refit_ll(&pats, st.outcomes, p_min) - st.ll
            }
            _ => {
                let (v, c) = if ex.is_void() {
                    (self.void - w, self.changed)
                } else {
                    (self.void, self.changed - w)
                };
                default_ll(v, c, p_min) - default_ll(self.void, self.changed, p_min)
            }
        };
        let deff = self
            .eff
            .value_without(input.classes[e].as_ref(), params.eff)
            - self.eff.value(params.eff);
        -dll + params.beta * deff
    }

    /// ΔL_effect of adding experience `e` (not a member) with weight `w`: the best edit.
    fn add_cost(
        &self,
        e: usize,
        w: f64,
        cache: &EditCache,
        k: usize,
        input: &Input<'_>,
        params: &Params,
    ) -> f64 {
        let ex = &input.examples[e];
        let p_min = params.learn.p_min;
        let alpha = params.learn.alpha;
        let deff = params.beta
            * (self.eff.value_with(input.classes[e].as_ref(), params.eff)
                - self.eff.value(params.eff));
        let mut best = f64::INFINITY;
        match cover_of(self.rule_set, ex) {
            Cover::One { rule, sub, mask } => {
                let st = &self.rules[rule];
                // Refit the covering rule with e.
                let mut pats = st.patterns.clone();
                *pats.entry(mask).or_insert(0.0) += w;
                best = best.min(-(refit_ll(&pats, st.outcomes, p_min) - st.ll));
                // A new outcome for e's change, taking the members it also explains.
                if mask == 0
                    && st.outcomes < MAX_OUTCOMES
                    && let Some(ch) = lifted_change(ex, &sub)
                {
                    let bit = 1u64 << st.outcomes;
                    let mut pats = st.patterns.clone();
                    let same = st.unexplained.get(&ch).copied().unwrap_or(0.0);
                    *pats.entry(0).or_insert(0.0) -= same;
                    *pats.entry(bit).or_insert(0.0) += same + w;
                    best = best.min(-(refit_ll(&pats, st.outcomes + 1, p_min) - st.ll));
                }
            }
            cover => {
                // The default rule takes e.
                let (v, c) = if ex.is_void() {
                    (self.void + w, self.changed)
                } else {
                    (self.void, self.changed + w)
                };
                let d0 = default_ll(self.void, self.changed, p_min);
                best = best.min(-(default_ll(v, c, p_min) - d0));
                if matches!(cover, Cover::None) {
                    let edits = cache.edits(input.groups[e], k);
                    for edit in edits {
                        let reach = &edit.reach;
                        let v = self.void - reach.default_out.0 + reach.default_in.0;
                        let c = self.changed - reach.default_out.1 + reach.default_in.1;
                        let dd = default_ll(v, c, p_min) - d0;
                        let (rule_ll, lits) = match &edit.kind {
                            EditKind::NewRule { rule } => {
                                let mut changes = reach.joined_changes.clone();
                                *changes
                                    .entry(lifted_change(ex, &reach.sub_e))
                                    .or_insert(0.0) += w;
                                (closed_form_ll(&changes, p_min), rule.literal_count() as f64)
                            }
                            EditKind::DropLiterals {
                                rule,
                                replaces,
                                dropped,
                            } => {
                                let st = &self.rules[*replaces];
                                let mut pats = st.patterns.clone();
                                for (m, x) in &reach.joined_patterns {
                                    *pats.entry(*m).or_insert(0.0) += x;
                                }
                                *pats
                                    .entry(rule.outcome_mask(ex, &reach.sub_e))
                                    .or_insert(0.0) += w;
                                (
                                    refit_ll(&pats, st.outcomes, p_min) - st.ll,
                                    -(*dropped as f64),
                                )
                            }
                        };
                        let cost = -(rule_ll + dd + reach.displaced_ll) + alpha * lits;
                        best = best.min(cost);
                    }
                }
            }
        }
        best + deff
    }
}

#[derive(Clone, Debug)]
enum EditKind {
    NewRule {
        rule: Rule,
    },
    DropLiterals {
        rule: Rule,
        replaces: usize,
        dropped: usize,
    },
}

#[derive(Clone, Debug)]
struct Edit {
    kind: EditKind,
    reach: Reach,
}

/// Coverage-changing edits per (group of the added experience, cluster).
pub(super) struct EditCache {
    edits: HashMap<(usize, usize), Vec<Edit>>,
}

impl EditCache {
    fn edits(&self, group: usize, k: usize) -> &[Edit] {
        self.edits
            .get(&(group, k))
            .map(Vec::as_slice)
            .unwrap_or(&[])
    }

    /// Builds the edits for every group that occurs and every cluster.
    pub(super) fn build(views: &[View<'_>], input: &Input<'_>, learn: &LearnParams) -> Self {
        let mut reps: BTreeMap<usize, usize> = BTreeMap::new();
        for (e, &g) in input.groups.iter().enumerate() {
            reps.entry(g).or_insert(e);
        }
        let p_min = learn.p_min;
        let jobs: Vec<(usize, usize, usize)> = reps
            .iter()
            .flat_map(|(&g, &e)| (0..views.len()).map(move |k| (g, e, k)))
            .collect();
        let explained: HashMap<usize, Rule> = reps
            .par_iter()
            .map(|(&g, &e)| (g, explain_example(&input.examples[e], input.symbols, learn)))
            .collect::<Vec<_>>()
            .into_iter()
            .collect();
        let built: Vec<((usize, usize), Vec<Edit>)> = jobs
            .par_iter()
            .map(|&(g, e, k)| {
                let view = &views[k];
                let rep = &input.examples[e];
                let mut out = Vec::new();
                if !matches!(cover_of(view.rule_set, rep), Cover::None) {
                    return ((g, k), out);
                }
                if let Some(rule) = explained.get(&g)
                    && let Some(reach) = view.reach(rule, None, rep, input, p_min)
                {
                    out.push(Edit {
                        kind: EditKind::NewRule { rule: rule.clone() },
                        reach,
                    });
                }
                for (i, r) in view.rule_set.rules.iter().enumerate() {
                    let mut sub = Vec::new();
                    if !crate::logic::bind(&r.deictic, rep, &mut sub) {
                        continue;
                    }
                    let kept: Vec<Lit> = r
                        .context
                        .iter()
                        .copied()
                        .filter(|l| l.holds(&rep.before, &sub))
                        .collect();
                    let dropped = r.context.len() - kept.len();
                    if dropped == 0 {
                        continue;
                    }
                    let mut g2 = Rule::new(r.action, r.arity, r.deictic.clone(), kept);
                    g2.outcomes = r.outcomes.clone();
                    g2.noise = r.noise;
                    if let Some(reach) = view.reach(&g2, Some(i), rep, input, p_min) {
                        out.push(Edit {
                            kind: EditKind::DropLiterals {
                                rule: g2,
                                replaces: i,
                                dropped,
                            },
                            reach,
                        });
                    }
                }
                ((g, k), out)
            })
            .collect();
        EditCache {
            edits: built.into_iter().collect(),
        }
    }
}

/// A proposed move: experience, target cluster, similarity gain over staying.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Move {
    pub e: usize,
    pub to: usize,
    pub gain: f64,
}

/// The assignment step: every experience goes to the cluster of highest similarity
/// (`with_action`: sim_action + sim_effect; otherwise sim_effect alone) when that beats
/// staying by more than the threshold. Models are fixed while the moves are chosen.
/// Returns the moves, largest gain first (ties by experience).
pub(super) fn assignment_step(
    part: &Partition,
    input: &Input<'_>,
    params: &Params,
    with_action: bool,
) -> Vec<Move> {
    let members = part.members();
    let views: Vec<View<'_>> = (0..part.k())
        .map(|c| View::new(part, c, &members[c], input, params.learn.p_min))
        .collect();
    let cache = EditCache::build(&views, input, &params.learn);
    (0..input.examples.len())
        .into_par_iter()
        .map(|e| {
            let l = part.assign[e];
            let remove = views[l].remove_cost(e, input, params);
            let sim_a = |c: usize| {
                if with_action {
                    super::sim_action(part.centroids[c], input.directions[e])
                } else {
                    0.0
                }
            };
            let stay = sim_a(l);
            let mut best = (l, stay);
            for (k, view) in views.iter().enumerate() {
                if k == l {
                    continue;
                }
                let w = part.weight(input, k, e);
                let add = view.add_cost(e, w, &cache, k, input, params);
                let sim = sim_a(k) - (add + remove);
                if sim > best.1 {
                    best = (k, sim);
                }
            }
            (best.0 != l && best.1 - stay > params.threshold).then_some(Move {
                e,
                to: best.0,
                gain: best.1 - stay,
            })
        })
        .collect::<Vec<Option<Move>>>()
        .into_iter()
        .flatten()
        .collect::<Vec<Move>>()
        .tap_sort()
}

trait TapSort {
    fn tap_sort(self) -> Self;
}

impl TapSort for Vec<Move> {
    fn tap_sort(mut self) -> Self {
        self.sort_by(|a, b| b.gain.total_cmp(&a.gain).then(a.e.cmp(&b.e)));
        self
    }
}
