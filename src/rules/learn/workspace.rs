//! The learner's evaluation engine for one action's weighted examples: binding tables
//! per list of deictic references, literal truth as bit sets over the examples, and
//! the examples' changes lifted onto each table. Scoring a candidate rule's coverage is
//! then mostly bit-set ANDs; outcome fits are cached a layer up ([`super::outcomes`]).

use std::cell::RefCell;
use std::rc::Rc;

use crate::logic::{ActionId, Example, Lit, ObjId, PredId, Symbols, resolve_reference};
use crate::rules::rule_set::DefaultRule;
use crate::rules::score::ScoreParams;

use super::bits::Bits;
use super::types::{FxMap, before_classes, lifted_change, positive, tuples};

/// The substitutions of one list of deictic references in every example, computed on
/// demand: a rule tried with one more reference only needs the examples it covers. The
/// examples of one before-state class bind alike, so a substitution is kept once per
/// class.
pub(crate) struct Table {
    /// The number of variables: the action's arguments and one per reference.
    pub nvars: usize,
    /// Each example's before-state class ([`Workspace::class_of`]).
    class: Rc<[u32]>,
    /// Per class, the objects the variables name (meaningful where valid).
    subs: Vec<ObjId>,
    /// Per class: [`UNBOUND`] not computed yet, [`INVALID`] or [`VALID`].
    bound: Vec<u8>,
    /// Examples where every reference picks out exactly one object (among `computed`).
    pub valid: Bits,
    computed: Bits,
    /// The table of all references but the last, and the last restriction.
    parent: Option<(usize, Vec<Lit>)>,
}

const UNBOUND: u8 = 0;
const INVALID: u8 = 1;
const VALID: u8 = 2;

impl Table {
    /// The objects the variables name in example `i` (meaningful where `valid`).
    #[inline]
    pub fn sub(&self, i: usize) -> &[ObjId] {
        let c = self.class[i] as usize;
        &self.subs[c * self.nvars..(c + 1) * self.nvars]
    }
}

/// Per example of one binding table, where a literal holds after the action as it says
/// (`ok`) and where its atom changed (`changed`), filled in for the examples asked
/// (`known`).
pub(crate) struct AfterBits {
    known: Bits,
    /// The literal holds after the action as it says.
    pub ok: Bits,
    /// The literal's atom changed.
    pub changed: Bits,
}

/// Lifted changes, numbered, and per table each example's number ([`UNKNOWN`] until
/// asked, [`UNLIFTABLE`] when its change touches an object the table does not bind).
#[derive(Default)]
struct Lifted {
    index: FxMap<Vec<Lit>, u32>,
    changes: Vec<Vec<Lit>>,
    per_table: Vec<Vec<u32>>,
}

const UNKNOWN: u32 = u32::MAX;
const UNLIFTABLE: u32 = u32::MAX - 1;

/// One action's examples with their weights, binding tables and literal bits.
pub(crate) struct Workspace<'a> {
    /// The examples.
    pub exs: Vec<&'a Example>,
    /// Their weights (0 for an example held out).
    pub w: Vec<f64>,
    /// The action's arity.
    pub arity: usize,
    /// The domain's predicates with their arities.
    pub preds: Vec<(PredId, usize)>,
    /// The score the search maximises.
    pub params: ScoreParams,
    /// The examples without a change.
    pub void: Bits,
    /// Each example's before-state class: examples with equal before-states, arguments
    /// and objects bind every reference alike and agree on every literal before the
    /// action, so tables and literal bits are computed once per class.
    class: Rc<[u32]>,
    /// The number of classes.
    classes: usize,
    /// The examples rules are learned from (all but a held-out fold); binding tables
    /// and literal bits span every example, coverages only these.
    active: Bits,
    tables: Vec<Table>,
    table_index: FxMap<Vec<Vec<Lit>>, usize>,
    lit_bits: FxMap<(usize, Lit), Rc<Bits>>,
    universes: FxMap<usize, Rc<Vec<Lit>>>,
    /// By table and literal (outcome induction asks through a shared borrow).
    after: RefCell<FxMap<(usize, Lit), AfterBits>>,
    /// What the search's `simplify` made of a context, by table, context, kept literal
    /// and coverage, for the active examples (cleared by [`Workspace::restart`]).
    pub simplified: FxMap<(usize, Vec<Lit>, Lit, Bits), Vec<Lit>>,
    lifted: RefCell<Lifted>,
    /// The row of each example the workspace was made from, in their order, or
    /// [`NO_ROW`] for one of weight 0 (which takes no part): the identity unless equal
    /// examples were merged ([`Workspace::of_action_merged`]). The search's order of
    /// ExplainExamples is a shuffle of the examples, read through this.
    pub rows: Vec<u32>,
}

/// [`Workspace::rows`] of an example that takes no part.
pub(crate) const NO_ROW: u32 = u32::MAX;

impl<'a> Workspace<'a> {
    /// The workspace of `action`'s examples among `examples` (those of its arity), with
    /// their `weights` (missing ones 1, negative ones 0).
    pub fn of_action(
        examples: &[&'a Example],
        weights: &[f64],
        action: ActionId,
        symbols: &Symbols,
        params: ScoreParams,
    ) -> Self {
        let mut exs = Vec::new();
        let mut w = Vec::new();
        let arity = symbols.action_arity(action);
        for (i, ex) in examples.iter().enumerate() {
            if ex.action == action && ex.args.len() == arity {
                exs.push(*ex);
                w.push(weights.get(i).copied().unwrap_or(1.0).max(0.0));
            }
        }
        let preds: Vec<_> = symbols.predicates().collect();
        Workspace::new(exs, w, arity, preds, params)
    }

    /// [`Workspace::of_action`] with equal examples (before-state, arguments and
    /// after-state alike) as one row of their summed weight, in the order of their first
    /// appearance. The likelihood, the coverages and the default rule are sums over the
    /// examples, so rows give the same score up to the rounding of those sums, for a
    /// fraction of the work: a cluster of a thousand experiences has a few hundred
    /// distinct ones. [`Workspace::rows`] keeps each example's row, so the search visits
    /// rows in the order it would visit the examples. `ids`, when given, number the
    /// examples so that equal ones, and only they, share a number (as
    /// [`super::edits::distinct_rows`] does); else they are numbered here. Not for
    /// cross-validation, whose folds split rows.
    pub fn of_action_merged(
        examples: &[&'a Example],
        ids: Option<&[usize]>,
        weights: &[f64],
        action: ActionId,
        symbols: &Symbols,
        params: ScoreParams,
    ) -> Self {
        let arity = symbols.action_arity(action);
        let mut exs: Vec<&'a Example> = Vec::new();
        let mut w: Vec<f64> = Vec::new();
        let mut rows = Vec::new();
        let found;
        let ids = match ids {
            Some(ids) => ids,
            None => {
                found = super::types::distinct_examples(examples.iter().copied());
                &found
            }
        };
        let mut by_id: FxMap<usize, u32> = FxMap::default();
        for (i, ex) in examples.iter().enumerate() {
            if ex.action != action || ex.args.len() != arity {
                continue;
            }
            let weight = weights.get(i).copied().unwrap_or(1.0).max(0.0);
            let fresh = || {
                exs.push(*ex);
                w.push(0.0);
                (exs.len() - 1) as u32
            };
            let row = *by_id.entry(ids[i]).or_insert_with(fresh);
            w[row as usize] += weight;
            rows.push(if weight > 0.0 { row } else { NO_ROW });
        }
        let preds: Vec<_> = symbols.predicates().collect();
        let mut ws = Workspace::new(exs, w, arity, preds, params);
        ws.rows = rows;
        ws
    }

    /// The workspace of `exs` with weights `w`, all active.
    pub fn new(
        exs: Vec<&'a Example>,
        w: Vec<f64>,
        arity: usize,
        preds: Vec<(PredId, usize)>,
        params: ScoreParams,
    ) -> Self {
        let n = exs.len();
        let mut void = Bits::zeros(n);
        for (i, ex) in exs.iter().enumerate() {
            if ex.is_void() {
                void.set(i);
            }
        }
        let active = positive(&w);
        let class: Rc<[u32]> = before_classes(exs.iter().copied())
            .into_iter()
            .map(|c| c as u32)
            .collect();
        let classes = class.iter().max().map_or(0, |&c| c as usize + 1);
        Workspace {
            active,
            class,
            classes,
            exs,
            w,
            arity,
            preds,
            params,
            void,
            tables: Vec::new(),
            table_index: FxMap::default(),
            lit_bits: FxMap::default(),
            universes: FxMap::default(),
            after: RefCell::new(FxMap::default()),
            simplified: FxMap::default(),
            lifted: RefCell::new(Lifted::default()),
            rows: (0..n as u32).collect(),
        }
    }

    /// The number of examples.
    pub fn n(&self) -> usize {
        self.exs.len()
    }

    /// Example `i`'s before-state class (see [`Workspace::class`]'s field docs): examples
    /// of one class agree on everything before the action under every table.
    pub fn class_of(&self, i: usize) -> u32 {
        self.class[i]
    }

    /// Learn from the examples in `active` with weights `w` and penalty `alpha` next.
    /// Binding tables and literal bits are kept; so are the outcome fits cached on top
    /// ([`super::outcomes::Fits`]), which is right when every example either keeps its
    /// weight or is inactive in every run that may read them (a coverage then always
    /// means the same weighted rows), as in cross-validation, where a held-out example
    /// has weight 0 only while inactive.
    pub fn restart(&mut self, active: Bits, w: Vec<f64>, alpha: f64) {
        self.simplified.clear();
        self.active = active;
        self.w = w;
        self.params.alpha = alpha;
    }

    /// The examples where table `t` binds every reference, among the active ones.
    pub fn valid_active(&self, t: usize) -> Bits {
        let mut b = self.tables[t].valid.clone();
        b.and_with(&self.active);
        b
    }

    /// The examples, active or not, that a rule with references `t` and this context
    /// covers.
    pub fn coverage_all(&mut self, t: usize, context: &[Lit]) -> Bits {
        self.ensure_all(t);
        let mut cov = self.tables[t].valid.clone();
        for &l in context {
            let b = self.lit_bits(t, l);
            cov.and_with(&b);
        }
        cov
    }

    /// Binding table `t`.
    pub fn table(&self, t: usize) -> &Table {
        &self.tables[t]
    }

    /// The binding table of `refs` (nothing computed yet beyond the action arguments;
    /// see [`Workspace::ensure`]).
    pub fn table_of(&mut self, refs: &[Vec<Lit>]) -> usize {
        if let Some(&t) = self.table_index.get(refs) {
            return t;
        }
        let n = self.n();
        let classes = self.classes;
        let table = match refs.split_last() {
            None => {
                let mut valid = Bits::zeros(n);
                let mut subs = vec![ObjId(0); classes * self.arity];
                let mut bound = vec![UNBOUND; classes];
                for (i, ex) in self.exs.iter().enumerate() {
                    let c = self.class[i] as usize;
                    if bound[c] == UNBOUND {
                        bound[c] = INVALID;
                        if ex.args.len() == self.arity {
                            bound[c] = VALID;
                            subs[c * self.arity..(c + 1) * self.arity].copy_from_slice(&ex.args);
                        }
                    }
                    if bound[c] == VALID {
                        valid.set(i);
                    }
                }
                Table {
                    nvars: self.arity,
                    class: self.class.clone(),
                    subs,
                    bound,
                    valid,
                    computed: Bits::ones(n),
                    parent: None,
                }
            }
            Some((last, prefix)) => {
                let p = self.table_of(prefix);
                let nvars = self.tables[p].nvars + 1;
                Table {
                    nvars,
                    class: self.class.clone(),
                    subs: vec![ObjId(0); classes * nvars],
                    bound: vec![UNBOUND; classes],
                    valid: Bits::zeros(n),
                    computed: Bits::zeros(n),
                    parent: Some((p, last.clone())),
                }
            }
        };
        let t = self.tables.len();
        self.tables.push(table);
        self.table_index.insert(refs.to_vec(), t);
        t
    }

    /// Computes table `t` on the examples in `mask` (and its ancestors with it).
    pub fn ensure(&mut self, t: usize, mask: &Bits) {
        let mut todo = mask.clone();
        todo.and_not_with(&self.tables[t].computed);
        if todo.is_empty() {
            return;
        }
        let Some((p, last)) = self.tables[t].parent.clone() else {
            return;
        };
        self.ensure(p, &todo);
        // INVARIANT: a parent table is created before its children, so `p < t`.
        let (left, right) = self.tables.split_at_mut(t);
        let (parent, child) = (&left[p], &mut right[0]);
        let nvars = child.nvars;
        let mut sub = Vec::with_capacity(nvars);
        for i in todo.iter() {
            child.computed.set(i);
            let c = self.class[i] as usize;
            if child.bound[c] == UNBOUND {
                child.bound[c] = INVALID;
                if parent.valid.get(i) {
                    sub.clear();
                    sub.extend_from_slice(parent.sub(i));
                    if let Some(o) = resolve_reference(&last, self.exs[i], &mut sub) {
                        sub.push(o);
                        child.subs[c * nvars..(c + 1) * nvars].copy_from_slice(&sub);
                        child.bound[c] = VALID;
                    }
                }
            }
            if child.bound[c] == VALID {
                child.valid.set(i);
            }
        }
    }

    /// Computes table `t` on every example.
    pub fn ensure_all(&mut self, t: usize) {
        if self.tables[t].computed.count() < self.n() {
            self.ensure(t, &Bits::ones(self.n()));
        }
    }

    /// The examples (valid in table `t`) where `lit` holds in the before-state.
    pub fn lit_bits(&mut self, t: usize, lit: Lit) -> Rc<Bits> {
        if let Some(b) = self.lit_bits.get(&(t, lit)) {
            return b.clone();
        }
        self.ensure_all(t);
        let bits = if !lit.positive() {
            let mut b = self.tables[t].valid.clone();
            b.and_not_with(&self.lit_bits(t, lit.atom()));
            b
        } else {
            let table = &self.tables[t];
            self.per_class(&table.valid, |i| {
                lit.holds(&self.exs[i].before, table.sub(i))
            })
        };
        let rc = Rc::new(bits);
        self.lit_bits.insert((t, lit), rc.clone());
        rc
    }

    /// The active examples a rule with references `t` and this context covers. A table
    /// not yet computed everywhere is computed only where the context's literals over
    /// the variables of its longest computed ancestor hold (the bindings of an ancestor
    /// are a prefix of the table's), and its other literals are tested directly.
    pub fn coverage(&mut self, t: usize, context: &[Lit]) -> Bits {
        let n = self.n();
        if self.tables[t].computed.count() == n {
            let mut cov = self.coverage_all(t, context);
            cov.and_with(&self.active);
            return cov;
        }
        let mut anc = t;
        while let Some((p, _)) = &self.tables[anc].parent {
            anc = *p;
            if self.tables[anc].computed.count() == n {
                break;
            }
        }
        let bound = self.tables[anc].nvars;
        let mut mask = self.tables[anc].valid.clone();
        mask.and_with(&self.active);
        let mut rest = Vec::new();
        for &l in context {
            if l.max_var().is_none_or(|v| (v as usize) < bound) {
                let b = self.lit_bits(anc, l);
                mask.and_with(&b);
            } else {
                rest.push(l);
            }
        }
        self.ensure(t, &mask);
        let table = &self.tables[t];
        mask.and_with(&table.valid);
        self.per_class(&mask, |i| {
            rest.iter()
                .all(|l| l.holds(&self.exs[i].before, table.sub(i)))
        })
    }

    /// The examples of `among` for which `holds` (a test of the before-state under a
    /// table's bindings, alike for one class) is true, asked once per class.
    fn per_class(&self, among: &Bits, holds: impl Fn(usize) -> bool) -> Bits {
        let mut out = Bits::zeros(self.n());
        // Per class: unknown, false, true.
        let mut known = vec![0u8; self.classes];
        for i in among.iter() {
            let k = &mut known[self.class[i] as usize];
            if *k == 0 {
                *k = 1 + u8::from(holds(i));
            }
            if *k == 2 {
                out.set(i);
            }
        }
        out
    }

    /// The default rule fitted to the examples outside `covered`, and its log-likelihood.
    pub fn default_fit(&self, covered: &Bits) -> (DefaultRule, f64) {
        let (mut void, mut changed) = (0.0, 0.0);
        let mut rest = Bits::ones(self.n());
        rest.and_not_with(covered);
        for i in rest.iter() {
            if self.void.get(i) {
                void += self.w[i];
            } else {
                changed += self.w[i];
            }
        }
        DefaultRule::fit_priced(void, changed, &self.params)
    }

    /// Calls `f` with the [`AfterBits`] of each of `lits` under table `t`, in order,
    /// filled in for `examples` (which the table binds).
    pub fn after_bits<R>(
        &self,
        t: usize,
        lits: &[Lit],
        examples: &Bits,
        f: impl FnOnce(&[&AfterBits]) -> R,
    ) -> R {
        let mut after = self.after.borrow_mut();
        let n = self.n();
        let table = &self.tables[t];
        for &lit in lits {
            let bits = after.entry((t, lit)).or_insert_with(|| AfterBits {
                known: Bits::zeros(n),
                ok: Bits::zeros(n),
                changed: Bits::zeros(n),
            });
            if examples.is_subset(&bits.known) {
                continue;
            }
            let mut todo = examples.clone();
            todo.and_not_with(&bits.known);
            for i in todo.iter() {
                bits.known.set(i);
                if let Some(atom) = lit.ground(table.sub(i)) {
                    let ex = self.exs[i];
                    let holds = ex.after.holds(atom);
                    if holds == lit.positive() {
                        bits.ok.set(i);
                    }
                    if holds != ex.before.holds(atom) {
                        bits.changed.set(i);
                    }
                }
            }
        }
        let filled: Vec<&AfterBits> = lits.iter().filter_map(|&l| after.get(&(t, l))).collect();
        f(&filled)
    }

    /// The number of each of `examples`' changes lifted onto table `t`'s variables
    /// ([`lifted_change`]), `None` where it does not lift.
    pub fn lifted_ids(&self, t: usize, examples: &[usize]) -> Vec<Option<u32>> {
        let mut lifted = self.lifted.borrow_mut();
        let Lifted {
            index,
            changes,
            per_table,
        } = &mut *lifted;
        if per_table.len() <= t {
            per_table.resize_with(t + 1, Vec::new);
        }
        let ids = &mut per_table[t];
        if ids.is_empty() {
            *ids = vec![UNKNOWN; self.n()];
        }
        let table = &self.tables[t];
        examples
            .iter()
            .map(|&i| {
                if ids[i] == UNKNOWN {
                    ids[i] = match lifted_change(self.exs[i], table.sub(i)) {
                        None => UNLIFTABLE,
                        Some(c) => {
                            let next = changes.len() as u32;
                            let id = *index.entry(c.clone()).or_insert(next);
                            if id == next {
                                changes.push(c);
                            }
                            id
                        }
                    };
                }
                (ids[i] != UNLIFTABLE).then_some(ids[i])
            })
            .collect()
    }

    /// The literals of lifted change number `id`.
    pub fn lifted_literals(&self, id: u32) -> Vec<Lit> {
        self.lifted.borrow().changes[id as usize].clone()
    }

    /// Every positive atom over `nvars` distinct variables, in a fixed order.
    pub fn universe(&mut self, nvars: usize) -> Rc<Vec<Lit>> {
        if let Some(u) = self.universes.get(&nvars) {
            return u.clone();
        }
        let mut out = Vec::new();
        for &(p, arity) in &self.preds {
            for tuple in tuples(nvars, arity) {
                out.push(Lit::vars(p, &tuple));
            }
        }
        out.sort_unstable();
        let rc = Rc::new(out);
        self.universes.insert(nvars, rc.clone());
        rc
    }
}
