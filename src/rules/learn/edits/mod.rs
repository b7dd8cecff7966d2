//! Pricing one-example edits of a fixed rule set without relearning: the engine behind
//! CAPEL's assignment step (paper Eq. 7), which asks what adding an experience to a
//! cluster, or removing it from its cluster, does to the cluster's score.
//!
//! An [`Indexed`] rule set knows which rule covers which member and by which of its
//! outcomes (a bit mask), so the log-likelihood after an edit is one mixture refit of
//! the rule it touches ([`fit_mixture`]) and one default-rule fit. Each price is the
//! exact change a full refit of the edited rule set gives (`tests/edit_prices_match_
//! refitting.rs` checks it against [`RuleSet::refit`] and [`RuleSet::score`]):
//!
//! - adding, when a rule covers e: refit that rule with e ([`Addition::Refit`]); or, when
//!   no outcome explains e, give the rule an outcome for e's change
//!   ([`Addition::NewOutcome`], which also explains the members it matches) and refit;
//! - adding, when no rule covers e: the default rule takes it ([`Addition::Default`]); or
//!   a new rule, the most specific one for e, with one outcome per distinct change of the
//!   members it takes; or an existing rule without the context literals e violates
//!   (both [`Addition::Coverage`], prepared once per coverage group by
//!   [`Indexed::coverage_edits`]);
//! - removing: refit the rule (or the default rule) that covered e without it.
//!
//! Edits that change coverage move the other members they reach: a member no rule
//! covered joins the edited rule, a member another rule covered becomes doubly covered
//! and falls to the default rule (unique coverage). Members with the same before-state,
//! arguments and objects (one coverage group, [`coverage_groups`]) are covered alike,
//! so coverage is computed once per group and edit. Costs are `-Δ log-likelihood + alpha ·
//! Δ literals`, literals as [`RuleSet::literal_count`] counts them (CAPEL's PEN).

use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex, PoisonError};

use crate::logic::{Example, Lit, ObjId, Semantics};
use crate::rules::fit::{MAX_OUTCOMES, Pattern, fit_mixture, mixture_log_likelihood};
use crate::rules::outcome::Outcome;
use crate::rules::rule::Rule;
use crate::rules::rule_set::{Coverage, DefaultRule, RuleSet};

use super::types::{FxMap, before_classes, distinct_examples, lifted_change};

mod bound;

pub use bound::Bound;

/// Experiences and their coverage groups ([`coverage_groups`]).
#[derive(Clone, Copy)]
pub struct Pool<'a> {
    /// The experiences.
    pub examples: &'a [Example],
    /// Their coverage groups ([`coverage_groups`]).
    pub groups: &'a [usize],
}

/// Group per example: examples with equal before-states, arguments and objects share a
/// group (numbered in order of first appearance), so every rule covers them alike.
pub fn coverage_groups(examples: &[Example]) -> Vec<usize> {
    before_classes(examples)
}

/// Row per example: equal examples (before-state, arguments and after-state alike) share
/// a row, numbered in order of first appearance. Every edit prices them alike at equal
/// weight, and every rule set explains them alike.
pub fn distinct_rows(examples: &[Example]) -> Vec<usize> {
    distinct_examples(examples)
}

/// How a member is covered by the rule set.
#[derive(Clone, Debug)]
enum Cover {
    /// The default rule: no rule covers it, or several do (`ambiguous`).
    Default { ambiguous: bool },
    /// Exactly one rule, under `sub`, explained by the outcomes in `mask`, with the
    /// outcomes in `applicable` its options.
    One {
        rule: usize,
        sub: Vec<ObjId>,
        mask: Key,
    },
}

/// An example's pattern under a rule: which outcomes explain it, which are options.
type Key = (u64, u64);

fn cover_of(rs: &RuleSet, ex: &Example, coverage: Coverage) -> Cover {
    match coverage {
        Coverage::Rule { index, sub } => Cover::One {
            rule: index,
            mask: (
                rs.rules[index].outcome_mask(ex, sub.objects(), rs.semantics),
                rs.rules[index].applicable_mask(&ex.before, sub.objects(), rs.semantics),
            ),
            sub: sub.0,
        },
        Coverage::Default { ambiguous } => Cover::Default { ambiguous },
    }
}

/// A coverage edit's rule: the rule it replaces (none for a new one), its references
/// and its context.
type EditedRule = (Option<usize>, Vec<Vec<Lit>>, Vec<Lit>);

/// Values remembered by key, shared by the threads that price (each value is a
/// function of its key alone).
#[derive(Debug)]
struct Memo<K, V>(Mutex<FxMap<K, V>>);

impl<K, V> Default for Memo<K, V> {
    fn default() -> Self {
        Memo(Mutex::new(FxMap::default()))
    }
}

impl<K: std::hash::Hash + Eq, V: Clone> Memo<K, V> {
    /// The value of `key`, computed by `compute` the first time (outside the lock: two
    /// threads may both compute it, to the same value).
    fn get_or(&self, key: K, compute: impl FnOnce() -> V) -> V {
        if let Some(v) = self.lock().get(&key) {
            return v.clone();
        }
        let v = compute();
        self.lock().insert(key, v.clone());
        v
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, FxMap<K, V>> {
        self.0.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// A rule set's coverage of each coverage group ([`coverage_groups`]) asked so far:
/// every member of a group is covered alike. Shared by the threads that ask.
#[derive(Debug, Default)]
pub struct GroupCoverages(Memo<usize, Coverage>);

impl GroupCoverages {
    /// [`RuleSet::coverage`] of experience `e` of `pool` by `rs` (the same `rs` at
    /// every call).
    pub fn coverage(&self, rs: &RuleSet, e: usize, pool: Pool<'_>) -> Coverage {
        self.0
            .get_or(pool.groups[e], || rs.coverage(&pool.examples[e]))
    }

    /// How `rs` covers experience `e` of `pool`, and which outcomes explain it.
    fn cover(&self, rs: &RuleSet, e: usize, pool: Pool<'_>) -> Cover {
        cover_of(rs, &pool.examples[e], self.coverage(rs, e, pool))
    }
}

/// Members of one coverage group and lifted change, covered by one rule.
#[derive(Clone, Debug)]
struct Entry {
    /// A member of the entry (they share before-state, arguments and change).
    rep: usize,
    sub: Vec<ObjId>,
    mask: Key,
    weight: f64,
}

/// A rule's covered weight by outcome pattern, and its members by group and change.
#[derive(Clone, Debug, Default)]
struct RuleStats {
    patterns: BTreeMap<Key, f64>,
    entries: BTreeMap<(usize, Option<Vec<Lit>>), Entry>,
    outcomes: usize,
    ll: f64,
}

/// The weighted log-likelihood of patterns after refitting (`k` outcomes + noise).
fn refit_ll(patterns: &BTreeMap<Key, f64>, k: usize, p_min: f64) -> f64 {
    let pats: Vec<Pattern> = patterns
        .iter()
        .filter(|(_, w)| **w > 1e-12)
        .map(|(&(mask, applicable), &weight)| Pattern {
            mask,
            applicable,
            weight,
        })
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

/// Which of `outcomes` explain `ex` under `sub`, and which are options.
fn mask_over(outcomes: &[Vec<Lit>], ex: &Example, sub: &[ObjId], sem: Semantics) -> Key {
    let bits = |f: &dyn Fn(&[Lit]) -> bool| {
        outcomes
            .iter()
            .take(MAX_OUTCOMES)
            .enumerate()
            .filter(|(_, o)| f(o))
            .fold(0, |m, (j, _)| m | 1 << j)
    };
    let applicable = match sem {
        Semantics::Pasula => !0,
        Semantics::Changes => bits(&|o| sem.applicable(o, &ex.before, sub)),
    };
    (bits(&|o| sem.explains(o, ex, sub)), applicable)
}

/// `key` with outcome `bit` added: explaining where `explains`, an option where
/// `option` (every outcome is one under Pasula semantics).
fn with_outcome(key: Key, bit: u64, explains: bool, option: bool) -> Key {
    (
        key.0 | if explains { bit } else { 0 },
        key.1 | if option { bit } else { 0 },
    )
}

/// A rule set indexed by its members' coverage, ready for pricing edits.
pub struct Indexed<'a> {
    rule_set: &'a RuleSet,
    p_min: f64,
    members: Vec<usize>,
    weights: Vec<f64>,
    cover: Vec<Cover>,
    rules: Vec<RuleStats>,
    void: f64,
    changed: f64,
    /// Member positions by coverage group.
    groups: BTreeMap<usize, Vec<usize>>,
    /// Position of each member experience in `members`.
    position: HashMap<usize, usize>,
    /// The ends of the chords that bound the additions' costs ([`bound`]).
    chords: bound::Chords,
    /// The rule set's coverage by coverage group.
    coverages: GroupCoverages,
    /// What each coverage edit's rule does to the members, by the rule it replaces and
    /// its references and context.
    reaches: Memo<EditedRule, Arc<MembersReach>>,
}

/// An edit that changes coverage, prepared for one coverage group of uncovered
/// experiences ([`Indexed::coverage_edits`]).
#[derive(Clone, Debug)]
pub struct CoverageEdit {
    /// What the edit does to the rule set.
    pub kind: CoverageKind,
    reach: Reach,
}

/// The rule-set change of a [`CoverageEdit`].
#[derive(Clone, Debug)]
pub enum CoverageKind {
    /// A new rule; its outcomes are one per distinct change of the members it takes.
    NewRule {
        /// The new rule.
        rule: Rule,
    },
    /// Rule `replaces` becomes `rule`, which lacks `dropped` of its context literals.
    DropLiterals {
        /// The rule without the literals.
        rule: Rule,
        /// The rule it replaces.
        replaces: usize,
        /// How many context literals it lacks.
        dropped: usize,
    },
}

/// What a coverage edit does to the other members, and how its rule binds the added
/// experience's group.
#[derive(Clone, Debug)]
struct Reach {
    /// What the edit does to the members, shared by every group whose edit's rule is
    /// the same ([`Indexed::reach`]).
    members: Arc<MembersReach>,
    /// The substitution under which the edited rule covers the group.
    sub: Vec<ObjId>,
}

/// What a coverage edit's rule does to a cluster's members.
#[derive(Debug, Default)]
struct MembersReach {
    /// Members that join the edited rule (no rule covered them), by group and change,
    /// with their masks: over `outcomes` for a new rule, over the rule's own outcomes
    /// when literals are dropped.
    joined: Vec<Entry>,
    /// A new rule's outcomes: the distinct changes of the joined members, sorted.
    outcomes: Vec<Vec<Lit>>,
    /// Weight moving out of the default rule (void, changed) and into it.
    default_out: (f64, f64),
    default_in: (f64, f64),
    /// Log-likelihood change of the rules that lose members (refit without them).
    displaced_ll: f64,
}

/// One way to add an experience, with its cost.
#[derive(Clone, Debug)]
pub enum Addition<'e> {
    /// The covering rule refitted with it.
    Refit {
        /// The covering rule's number.
        rule: usize,
    },
    /// The covering rule gets an outcome for the experience's change.
    NewOutcome {
        /// The covering rule's number.
        rule: usize,
        /// The new outcome's change.
        change: Vec<Lit>,
    },
    /// The default rule takes it.
    Default,
    /// A coverage edit.
    Coverage(&'e CoverageEdit),
}

/// An addition and its cost (`-Δ log-likelihood + alpha · Δ literals`).
#[derive(Clone, Debug)]
pub struct Priced<'e> {
    /// The addition.
    pub addition: Addition<'e>,
    /// Its cost.
    pub cost: f64,
}

impl<'a> Indexed<'a> {
    /// Indexes `rule_set` on `members` of `pool` with their `weights`; the prices are
    /// relative to the rule set refitted on them.
    pub fn new(
        rule_set: &'a RuleSet,
        pool: Pool<'_>,
        members: &[usize],
        weights: Vec<f64>,
        p_min: f64,
    ) -> Self {
        let mut v = Indexed {
            rule_set,
            p_min,
            members: members.to_vec(),
            weights,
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
            groups: BTreeMap::new(),
            position: HashMap::new(),
            chords: bound::Chords::default(),
            coverages: GroupCoverages::default(),
            reaches: Memo::default(),
        };
        for (pos, &e) in members.iter().enumerate() {
            let ex = &pool.examples[e];
            let w = v.weights[pos];
            let cover = v.coverages.cover(rule_set, e, pool);
            match &cover {
                Cover::One { rule, sub, mask } => {
                    let st = &mut v.rules[*rule];
                    *st.patterns.entry(*mask).or_insert(0.0) += w;
                    let key = (pool.groups[e], lifted_change(ex, sub));
                    st.entries
                        .entry(key)
                        .or_insert_with(|| Entry {
                            rep: e,
                            sub: sub.clone(),
                            mask: *mask,
                            weight: 0.0,
                        })
                        .weight += w;
                }
                Cover::Default { .. } if ex.is_void() => v.void += w,
                Cover::Default { .. } => v.changed += w,
            }
            v.cover.push(cover);
            v.groups.entry(pool.groups[e]).or_default().push(pos);
            v.position.insert(e, pos);
        }
        for st in &mut v.rules {
            st.ll = refit_ll(&st.patterns, st.outcomes, p_min);
        }
        v
    }

    /// The rule set the index is of.
    pub fn rule_set(&self) -> &RuleSet {
        self.rule_set
    }

    /// Δ log-likelihood of removing member `e` (refitting what covered it); `None`
    /// when `e` is not a member.
    pub fn removal(&self, e: usize, pool: Pool<'_>) -> Option<f64> {
        let &pos = self.position.get(&e)?;
        let w = self.weights[pos];
        Some(match &self.cover[pos] {
            Cover::One { rule, mask, .. } => {
                let st = &self.rules[*rule];
                let mut pats = st.patterns.clone();
                *pats.entry(*mask).or_insert(0.0) -= w;
                refit_ll(&pats, st.outcomes, self.p_min) - st.ll
            }
            Cover::Default { .. } => {
                let (v, c) = if pool.examples[e].is_void() {
                    (self.void - w, self.changed)
                } else {
                    (self.void, self.changed - w)
                };
                default_ll(v, c, self.p_min) - default_ll(self.void, self.changed, self.p_min)
            }
        })
    }

    /// The coverage edits for the coverage group of `rep`, when no rule covers it
    /// (uniquely or not, the edits are empty otherwise): the most specific rule
    /// `explained` for it, and every rule without the context literals `rep` violates.
    pub fn coverage_edits(
        &self,
        rep: usize,
        explained: Option<&Rule>,
        pool: Pool<'_>,
    ) -> Vec<CoverageEdit> {
        let ex = &pool.examples[rep];
        let mut out = Vec::new();
        if !matches!(
            self.rule_set.coverage(ex),
            Coverage::Default { ambiguous: false }
        ) {
            return out;
        }
        if let Some(rule) = explained
            && let Some(reach) = self.reach(rule, None, ex, pool)
        {
            out.push(CoverageEdit {
                kind: CoverageKind::NewRule { rule: rule.clone() },
                reach,
            });
        }
        for (i, r) in self.rule_set.rules.iter().enumerate() {
            let mut sub = Vec::new();
            if !crate::logic::bind(&r.deictic, ex, &mut sub) {
                continue;
            }
            let kept: Vec<Lit> = r
                .context
                .iter()
                .copied()
                .filter(|l| l.holds(&ex.before, &sub))
                .collect();
            let dropped = r.context.len() - kept.len();
            if dropped == 0 {
                continue;
            }
            let mut general = Rule::new(r.action, r.arity, r.deictic.clone(), kept);
            general.outcomes = r.outcomes.clone();
            general.noise = r.noise;
            if let Some(reach) = self.reach(&general, Some(i), ex, pool) {
                out.push(CoverageEdit {
                    kind: CoverageKind::DropLiterals {
                        rule: general,
                        replaces: i,
                        dropped,
                    },
                    reach,
                });
            }
        }
        out
    }

    /// The coverage change of `candidate` (replacing rule `replaces`, or added), for
    /// the coverage group of `rep`.
    fn reach(
        &self,
        candidate: &Rule,
        replaces: Option<usize>,
        rep: &Example,
        pool: Pool<'_>,
    ) -> Option<Reach> {
        let sub_e = candidate.bind(rep)?;
        // What the edit does to the members depends on the candidate alone: groups
        // whose edits coincide (the same literals dropped, say) share it.
        let key = (
            replaces,
            candidate.deictic.clone(),
            candidate.context.clone(),
        );
        let members = self.reaches.get_or(key, || {
            Arc::new(self.members_reach(candidate, replaces, pool))
        });
        Some(Reach {
            members,
            sub: sub_e.0,
        })
    }

    /// [`Indexed::reach`] without the edited rule's substitution in the group.
    fn members_reach(
        &self,
        candidate: &Rule,
        replaces: Option<usize>,
        pool: Pool<'_>,
    ) -> MembersReach {
        let mut r = MembersReach::default();
        let mut joined: BTreeMap<(usize, Option<Vec<Lit>>), Entry> = BTreeMap::new();
        let mut losing: BTreeMap<usize, BTreeMap<Key, f64>> = BTreeMap::new();
        for (&group, positions) in &self.groups {
            let first = &pool.examples[self.members[positions[0]]];
            let Some(sub) = candidate.bind(first) else {
                continue;
            };
            for &pos in positions {
                let e = self.members[pos];
                let ex = &pool.examples[e];
                let w = self.weights[pos];
                let (into, gone) = if ex.is_void() {
                    (&mut r.default_in.0, &mut r.default_out.0)
                } else {
                    (&mut r.default_in.1, &mut r.default_out.1)
                };
                match &self.cover[pos] {
                    Cover::Default { ambiguous: false } => {
                        *gone += w;
                        let key = (group, lifted_change(ex, sub.objects()));
                        joined
                            .entry(key)
                            .or_insert_with(|| Entry {
                                rep: e,
                                sub: sub.0.clone(),
                                mask: (0, 0),
                                weight: 0.0,
                            })
                            .weight += w;
                    }
                    Cover::One { rule, mask, .. } if Some(*rule) != replaces => {
                        *into += w;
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
            r.displaced_ll += refit_ll(&pats, st.outcomes, self.p_min) - st.ll;
        }
        if replaces.is_none() {
            let mut outs: Vec<Vec<Lit>> = joined.keys().filter_map(|k| k.1.clone()).collect();
            outs.sort_unstable();
            outs.dedup();
            r.outcomes = outs;
        }
        r.joined = joined
            .into_values()
            .map(|mut entry| {
                let ex = &pool.examples[entry.rep];
                entry.mask = if replaces.is_none() {
                    mask_over(&r.outcomes, ex, &entry.sub, self.rule_set.semantics)
                } else {
                    rule_key(candidate, ex, &entry.sub, self.rule_set.semantics)
                };
                entry
            })
            .collect();
        r
    }

    /// Every way to add experience `e` (not a member) with weight `w`, priced; the
    /// coverage edits are those of `e`'s coverage group.
    pub fn additions<'e>(
        &self,
        e: usize,
        w: f64,
        edits: &'e [CoverageEdit],
        pool: Pool<'_>,
        alpha: f64,
    ) -> Vec<Priced<'e>> {
        self.priced(
            self.coverages.cover(self.rule_set, e, pool),
            e,
            w,
            edits,
            pool,
            alpha,
        )
    }

    /// [`Indexed::additions`] of `e`, whose coverage is `cover`.
    fn priced<'e>(
        &self,
        cover: Cover,
        e: usize,
        w: f64,
        edits: &'e [CoverageEdit],
        pool: Pool<'_>,
        alpha: f64,
    ) -> Vec<Priced<'e>> {
        let ex = &pool.examples[e];
        let mut out = Vec::new();
        match cover {
            Cover::One { rule, sub, mask } => {
                out.push(Priced {
                    addition: Addition::Refit { rule },
                    cost: self.refit_cost(rule, mask, w),
                });
                if let Some(change) = self.new_outcome_change(rule, mask, &sub, ex) {
                    let base = self.new_outcome_base(rule, &change, pool);
                    out.push(Priced {
                        cost: self.new_outcome_cost(rule, &base, mask, w),
                        addition: Addition::NewOutcome { rule, change },
                    });
                }
            }
            Cover::Default { ambiguous } => {
                out.push(Priced {
                    addition: Addition::Default,
                    cost: self.default_cost(ex, w),
                });
                if ambiguous {
                    return out;
                }
                for edit in edits {
                    out.push(Priced {
                        addition: Addition::Coverage(edit),
                        cost: self.coverage_cost(edit, ex, w, pool, alpha),
                    });
                }
            }
        }
        out
    }

    /// The cost of refitting `rule` with one more example of pattern `mask`, weight `w`.
    fn refit_cost(&self, rule: usize, mask: Key, w: f64) -> f64 {
        let st = &self.rules[rule];
        let mut pats = st.patterns.clone();
        *pats.entry(mask).or_insert(0.0) += w;
        -(refit_ll(&pats, st.outcomes, self.p_min) - st.ll)
    }

    /// `ex`'s change, when no outcome of `rule` (under `sub`, `mask` its pattern)
    /// explains it and the rule has room for one more: the outcome
    /// [`Addition::NewOutcome`] gives the rule.
    fn new_outcome_change(
        &self,
        rule: usize,
        mask: Key,
        sub: &[ObjId],
        ex: &Example,
    ) -> Option<Vec<Lit>> {
        if mask.0 != 0 || self.rules[rule].outcomes >= MAX_OUTCOMES {
            return None;
        }
        lifted_change(ex, sub)
    }

    /// The patterns of `rule`'s members with an outcome for `change` (what
    /// [`Indexed::new_outcome_cost`] adds an example to).
    fn new_outcome_base(&self, rule: usize, change: &[Lit], pool: Pool<'_>) -> BTreeMap<Key, f64> {
        let st = &self.rules[rule];
        let sem = self.rule_set.semantics;
        let bit = 1u64 << st.outcomes;
        let mut pats: BTreeMap<Key, f64> = BTreeMap::new();
        for entry in st.entries.values() {
            let other = &pool.examples[entry.rep];
            let m = with_outcome(
                entry.mask,
                bit,
                sem.explains(change, other, &entry.sub),
                sem.applicable(change, &other.before, &entry.sub),
            );
            *pats.entry(m).or_insert(0.0) += entry.weight;
        }
        pats
    }

    /// The cost of giving `rule` an outcome for the change of an example of pattern
    /// `mask` and weight `w`, `base` the members' patterns with that outcome
    /// ([`Indexed::new_outcome_base`]).
    fn new_outcome_cost(&self, rule: usize, base: &BTreeMap<Key, f64>, mask: Key, w: f64) -> f64 {
        let st = &self.rules[rule];
        let bit = 1u64 << st.outcomes;
        let mut pats = base.clone();
        *pats
            .entry(with_outcome(mask, bit, true, true))
            .or_insert(0.0) += w;
        -(refit_ll(&pats, st.outcomes + 1, self.p_min) - st.ll)
    }

    /// The cost of the default rule taking `ex` with weight `w`.
    fn default_cost(&self, ex: &Example, w: f64) -> f64 {
        let (v, c) = if ex.is_void() {
            (self.void + w, self.changed)
        } else {
            (self.void, self.changed + w)
        };
        let d0 = default_ll(self.void, self.changed, self.p_min);
        -(default_ll(v, c, self.p_min) - d0)
    }

    /// The cost of coverage edit `edit` taking `ex` with weight `w`.
    fn coverage_cost(
        &self,
        edit: &CoverageEdit,
        ex: &Example,
        w: f64,
        pool: Pool<'_>,
        alpha: f64,
    ) -> f64 {
        let p_min = self.p_min;
        let d0 = default_ll(self.void, self.changed, p_min);
        let reach = &edit.reach;
        let v = self.void - reach.members.default_out.0 + reach.members.default_in.0;
        let c = self.changed - reach.members.default_out.1 + reach.members.default_in.1;
        let dd = default_ll(v, c, p_min) - d0;
        let (rule_ll, lits) = match &edit.kind {
            CoverageKind::NewRule { rule } => (
                self.new_rule_ll(reach, ex, w, pool),
                rule.literal_count() as f64,
            ),
            CoverageKind::DropLiterals {
                rule,
                replaces,
                dropped,
            } => {
                let st = &self.rules[*replaces];
                let mut pats = st.patterns.clone();
                for entry in &reach.members.joined {
                    *pats.entry(entry.mask).or_insert(0.0) += entry.weight;
                }
                *pats
                    .entry(rule_key(rule, ex, &reach.sub, self.rule_set.semantics))
                    .or_insert(0.0) += w;
                (
                    refit_ll(&pats, st.outcomes, p_min) - st.ll,
                    -(*dropped as f64),
                )
            }
        };
        -(rule_ll + dd + reach.members.displaced_ll) + alpha * lits
    }

    /// The log-likelihood of a new rule on the members it takes and `ex` (weight `w`),
    /// with one outcome per distinct change (`ex`'s last when it is new), refitted.
    fn new_rule_ll(&self, reach: &Reach, ex: &Example, w: f64, pool: Pool<'_>) -> f64 {
        let outcomes = new_rule_outcomes(reach, ex);
        let extra = outcomes.len() > reach.members.outcomes.len()
            && reach.members.outcomes.len() < MAX_OUTCOMES;
        let bit = 1u64 << reach.members.outcomes.len().min(MAX_OUTCOMES - 1);
        let sem = self.rule_set.semantics;
        let mut pats: BTreeMap<Key, f64> = BTreeMap::new();
        for entry in &reach.members.joined {
            let mut m = entry.mask;
            if extra {
                let (new, other) = (
                    &outcomes[reach.members.outcomes.len()],
                    &pool.examples[entry.rep],
                );
                m = with_outcome(
                    m,
                    bit,
                    sem.explains(new, other, &entry.sub),
                    sem.applicable(new, &other.before, &entry.sub),
                );
            }
            *pats.entry(m).or_insert(0.0) += entry.weight;
        }
        *pats
            .entry(mask_over(&outcomes, ex, &reach.sub, sem))
            .or_insert(0.0) += w;
        refit_ll(&pats, outcomes.len(), self.p_min)
    }

    /// The rule set after `addition` of experience `e`, its probabilities not refitted
    /// (what the price assumes; [`RuleSet::refit`] on the members and `e` then gives
    /// the priced log-likelihood).
    pub fn apply(&self, addition: &Addition<'_>, e: usize, pool: Pool<'_>) -> RuleSet {
        let mut rs = self.rule_set.clone();
        match addition {
            Addition::Refit { .. } | Addition::Default => {}
            Addition::NewOutcome { rule, change } => {
                rs.rules[*rule]
                    .outcomes
                    .push(Outcome::new(change.clone(), 0.0));
            }
            Addition::Coverage(edit) => match &edit.kind {
                CoverageKind::NewRule { rule } => {
                    let mut rule = rule.clone();
                    rule.outcomes = new_rule_outcomes(&edit.reach, &pool.examples[e])
                        .into_iter()
                        .take(MAX_OUTCOMES)
                        .map(|c| Outcome::new(c, 0.0))
                        .collect();
                    rs.rules.push(rule);
                }
                CoverageKind::DropLiterals { rule, replaces, .. } => {
                    rs.rules[*replaces] = rule.clone();
                }
            },
        }
        rs
    }
}

/// `rule`'s pattern for `ex` under `sub`.
fn rule_key(rule: &Rule, ex: &Example, sub: &[ObjId], sem: Semantics) -> Key {
    (
        rule.outcome_mask(ex, sub, sem),
        rule.applicable_mask(&ex.before, sub, sem),
    )
}

/// A new rule's outcomes: the joined members' distinct changes, then `ex`'s when new.
fn new_rule_outcomes(reach: &Reach, ex: &Example) -> Vec<Vec<Lit>> {
    let mut outs = reach.members.outcomes.clone();
    if let Some(c) = lifted_change(ex, &reach.sub)
        && reach.members.outcomes.binary_search(&c).is_err()
    {
        outs.push(c);
    }
    outs
}
