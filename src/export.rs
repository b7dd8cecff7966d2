//! Export: a model as a PPDDL domain (`:probabilistic-effects`), and a planning task as
//! a PPDDL problem, for planners outside capel.
//!
//! The domain states capel's grounding semantics (`plan::Grounding`, `rules::Coverage`):
//! a learned action applies to a graspable object (`(graspable ?x)`, listed in the
//! problem); a rule covers a state when its variables name distinct objects
//! (`:equality`), each deictic reference picks out exactly one object and the context
//! holds; when no rule or more than one covers, capel's default rule predicts no change.
//! Two forms ([`PpddlForm`]):
//!
//! - [`PpddlForm::Actions`]: one action `ck(?x)` per learned action, each rule a
//!   conditional effect `(forall (?y) (when C (probabilistic ...)))` whose condition `C`
//!   is that this rule and no other covers; type literals are `(exists (?ty - T) (= ?v
//!   ?ty))`.
//! - [`PpddlForm::Rules`]: one action `ck-rN` per rule (`ck-rN-tJ` per typing of its
//!   variables: a positive type literal is the parameter's type), `C` as the
//!   precondition.
//!
//! Every effect is a top-level `(and ...)` over the outcomes that change something, with
//! decimal probabilities; the noise outcome and the rest of the probability mass are
//! "no change". Rules and actions that change nothing are not written (a comment names
//! them). A model of change semantics (`:coverage changes`) has one branch per pattern of
//! options its context leaves open, with the options' probabilities renormalised there
//! ([`effect_branches`]): the distribution capel's scorer and planners use.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use crate::rules::var_name;
use crate::sim::{Scene, SimError, relational_state};
use crate::syntax::ast::{Conjunction, Domain, Literal, Model, OutcomeEffect, Term};

/// The predicate the export adds for the objects actions may be applied to.
pub const GRASPABLE: &str = "graspable";

/// A planning task to export with [`ppddl_problem`].
#[derive(Clone, Debug, Default)]
pub struct PpddlTask {
    pub name: String,
    /// Every object, in the scenario's order.
    pub objects: Vec<String>,
    /// The objects the learned actions apply to.
    pub graspable: Vec<String>,
    /// The initial state as text atoms, `(jointClosed o3)`, type atoms `(handle o3)`
    /// among them (they give the objects' PDDL types).
    pub atoms: Vec<String>,
    pub goal: Conjunction,
    /// The task's action limit (`:max-actions`), written as the horizon.
    pub max_actions: usize,
}

impl PpddlTask {
    /// Scenario task `name` of `scene`: its objects, the graspable ones and the settled
    /// state of configuration `config` (an index into the scene's configurations).
    pub fn of_scene(
        scene: &Scene,
        name: &str,
        config: usize,
        goal: Conjunction,
        max_actions: usize,
    ) -> Result<PpddlTask, SimError> {
        let world = scene.world(config)?;
        Ok(PpddlTask {
            name: name.to_string(),
            objects: scene.objects.iter().map(|o| o.name.clone()).collect(),
            graspable: scene
                .graspable()
                .into_iter()
                .map(|i| scene.objects[i].name.clone())
                .collect(),
            atoms: relational_state(&world),
            goal,
            max_actions,
        })
    }
}

fn term(t: &Term, names: &[(String, String)]) -> String {
    match t {
        Term::Var(v) => {
            let renamed = names
                .iter()
                .find(|(from, _)| from == &v.node)
                .map(|(_, to)| to.clone());
            format!("?{}", renamed.unwrap_or_else(|| v.node.clone()))
        }
        Term::Const(c) => c.node.clone(),
    }
}

fn literal(l: &Literal, names: &[(String, String)]) -> String {
    let mut s = format!("({}", l.atom.predicate.node);
    for t in &l.atom.args {
        s.push(' ');
        s.push_str(&term(t, names));
    }
    s.push(')');
    if l.positive { s } else { format!("(not {s})") }
}

fn and(parts: &[String]) -> String {
    if parts.is_empty() {
        "(and)".to_string()
    } else {
        format!("(and {})", parts.join(" "))
    }
}

/// `(forall (?a - T) (forall (?b - U) body))`: one variable per quantifier, which
/// every reader accepts (pddlgym's parser takes one).
fn forall(params: &[String], body: String) -> String {
    params
        .iter()
        .rev()
        .fold(body, |inner, p| format!("(forall ({p}) {inner})"))
}

/// A probability as a plain decimal with a point (`0.8`, `1.0`, `0.0005`): the number
/// syntax every PPDDL reader accepts (no exponent).
pub fn decimal(p: f64) -> String {
    let p = if p.is_finite() {
        p.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = format!("{p}");
    if s.contains('.') { s } else { format!("{s}.0") }
}

/// A name PPDDL accepts: letters, digits, `-` and `_`, starting with a letter.
fn ppddl_name(s: &str) -> String {
    let mut out: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect();
    if !out.starts_with(|c: char| c.is_ascii_alphabetic()) {
        out.insert(0, 'm');
    }
    out
}

/// The type choices of one variable: `[Some(t)]` for a positive type literal, the
/// types a negative literal leaves, `[None]` (any object) without type literals;
/// `None` when the literals contradict each other.
fn type_choices(var: &str, lits: &[&Literal], types: &[&str]) -> Option<Vec<Option<String>>> {
    let on_var = |l: &&&Literal| {
        types.contains(&l.atom.predicate.node.as_str())
            && matches!(l.atom.args.as_slice(), [Term::Var(v)] if v.node == var)
    };
    let pos: BTreeSet<&str> = lits
        .iter()
        .filter(on_var)
        .filter(|l| l.positive)
        .map(|l| l.atom.predicate.node.as_str())
        .collect();
    let neg: BTreeSet<&str> = lits
        .iter()
        .filter(on_var)
        .filter(|l| !l.positive)
        .map(|l| l.atom.predicate.node.as_str())
        .collect();
    match pos.len() {
        0 if neg.is_empty() => Some(vec![None]),
        0 => {
            let left: Vec<Option<String>> = types
                .iter()
                .filter(|t| !neg.contains(*t))
                .map(|t| Some((*t).to_string()))
                .collect();
            (!left.is_empty()).then_some(left)
        }
        1 => {
            let t = pos.iter().next().copied().unwrap_or_default();
            (!neg.contains(t)).then(|| vec![Some(t.to_string())])
        }
        _ => None,
    }
}

/// The choices with "any object" spelled out as every type: the export types every
/// variable (pddlgym evaluates quantified preconditions only over flat types).
fn concrete(choices: Vec<Option<String>>, types: &[&str]) -> Vec<Option<String>> {
    if choices.iter().any(Option::is_none) {
        types.iter().map(|t| Some((*t).to_string())).collect()
    } else {
        choices
    }
}

/// Every combination of one choice per variable.
fn product(choices: &[Vec<Option<String>>]) -> Vec<Vec<Option<String>>> {
    let mut out: Vec<Vec<Option<String>>> = vec![Vec::new()];
    for c in choices {
        let mut next = Vec::new();
        for prefix in &out {
            for t in c {
                let mut v = prefix.clone();
                v.push(t.clone());
                next.push(v);
            }
        }
        out = next;
    }
    out
}

/// The outcomes that change something, as `(probability, PPDDL conjunction)`; the
/// probabilities sum to at most 1 (an excess of the printed rounding is taken from the
/// largest).
fn effects(
    r: &crate::syntax::ast::RuleDecl,
    names: &[(String, String)],
    types: &[&str],
) -> Vec<(f64, String)> {
    let mut out: Vec<(f64, String)> = Vec::new();
    for o in &r.outcomes {
        let p = o.probability.node.get();
        if let OutcomeEffect::Changes(c) = &o.effect
            && p > 0.0
        {
            let lits: Vec<String> = c
                .literals
                .iter()
                .filter(|l| !types.contains(&l.atom.predicate.node.as_str()))
                .map(|l| literal(l, names))
                .collect();
            if !lits.is_empty() {
                out.push((p, and(&lits)));
            }
        }
    }
    let sum: f64 = out.iter().map(|(p, _)| p).sum();
    if sum > 1.0
        && let Some(max) = out.iter_mut().max_by(|a, b| a.0.total_cmp(&b.0))
    {
        max.0 -= sum - 1.0;
    }
    out
}

/// One branch of a rule's effect: the condition on which outcomes are options (empty
/// under Pasula semantics, where every outcome always is) and the outcomes that change
/// something, with their probabilities there.
type Branch = (Vec<String>, Vec<(f64, String)>);

/// Under change semantics at most this many outcomes of one rule may be undecided by
/// its context (each doubles the branches).
const MAX_UNDECIDED: usize = 10;

/// The branches of rule `r`'s effect (see [`Branch`]). Under change semantics an
/// outcome is an option where all its literals are false: where the rule's context
/// decides that, nothing is written; for the `u` outcomes it leaves open there is one
/// branch per subset of them, with the options' probabilities renormalised as capel's
/// learner, scorer and planner do. `None` when `u` exceeds [`MAX_UNDECIDED`].
fn effect_branches(
    r: &crate::syntax::ast::RuleDecl,
    view: &RuleView<'_>,
    map: &[String],
    names: &[(String, String)],
    w: &Writer<'_>,
    sem: crate::logic::Semantics,
) -> Option<Vec<Branch>> {
    if sem == crate::logic::Semantics::Pasula {
        let effects = effects(r, names, w.types);
        return Some(if effects.is_empty() {
            Vec::new()
        } else {
            vec![(Vec::new(), effects)]
        });
    }
    let same = |a: &Literal, b: &Literal| a.positive == b.positive && a.atom == b.atom;
    let mut noise = 0.0;
    // Outcomes that are always options, and the undecided ones with the literals the
    // context leaves open.
    let mut always: Vec<&crate::syntax::ast::OutcomeDecl> = Vec::new();
    let mut undecided: Vec<(&crate::syntax::ast::OutcomeDecl, Vec<&Literal>)> = Vec::new();
    for o in &r.outcomes {
        let p = o.probability.node.get();
        let OutcomeEffect::Changes(c) = &o.effect else {
            noise += p;
            continue;
        };
        if p <= 0.0
            || c.literals
                .iter()
                .any(|l| view.pre.iter().any(|q| same(q, l)))
        {
            continue; // never an option: the context says a literal already holds
        }
        let open: Vec<&Literal> = c
            .literals
            .iter()
            .filter(|l| {
                let flipped = Literal {
                    positive: !l.positive,
                    atom: l.atom.clone(),
                };
                !view.pre.iter().any(|q| same(q, &flipped))
            })
            .collect();
        if open.is_empty() {
            always.push(o);
        } else {
            undecided.push((o, open));
        }
    }
    if undecided.len() > MAX_UNDECIDED {
        return None;
    }
    let mut out = Vec::new();
    for subset in 0u32..1 << undecided.len() {
        let mut conds = Vec::new();
        let mut options: Vec<&crate::syntax::ast::OutcomeDecl> = always.clone();
        for (i, (o, open)) in undecided.iter().enumerate() {
            if subset >> i & 1 == 1 {
                options.push(o);
                conds.extend(open.iter().map(|l| w.neg(l, view, map)));
            } else {
                let held: Vec<String> = open.iter().map(|l| w.lit(l, view, map)).collect();
                conds.push(match held.as_slice() {
                    [one] => one.clone(),
                    _ => format!("(or {})", held.join(" ")),
                });
            }
        }
        let mass = noise
            + options
                .iter()
                .map(|o| o.probability.node.get())
                .sum::<f64>();
        if mass <= 0.0 {
            continue;
        }
        let mut sub = r.clone();
        sub.outcomes = options
            .iter()
            .map(|o| {
                let mut o = (*o).clone();
                o.probability.node = crate::syntax::Real(o.probability.node.get() / mass);
                o
            })
            .collect();
        let effects = effects(&sub, names, w.types);
        if !effects.is_empty() {
            out.push((conds, effects));
        }
    }
    Some(out)
}

/// A rule's literals and variables as the export needs them.
struct RuleView<'a> {
    /// capel variable names in binding order.
    vars: Vec<String>,
    arity: usize,
    /// Deictic restrictions, by reference.
    refs: Vec<Vec<&'a Literal>>,
    /// Restrictions and context.
    pre: Vec<&'a Literal>,
}

impl<'a> RuleView<'a> {
    fn new(r: &'a crate::syntax::ast::RuleDecl) -> Self {
        let vars: Vec<String> = r.bound_variables().iter().map(|v| v.to_string()).collect();
        let refs: Vec<Vec<&Literal>> = r
            .deictic
            .iter()
            .map(|d| d.restriction.literals.iter().collect())
            .collect();
        let mut pre: Vec<&Literal> = refs.iter().flatten().copied().collect();
        pre.extend(r.context.literals.iter());
        RuleView {
            vars,
            arity: r.action.args.len(),
            refs,
            pre,
        }
    }
}

/// Literal `l` of `view` as a key over variable numbers (`map[i]` for the rule's
/// variable `i`); `None` when a variable has no number.
fn lit_key(l: &Literal, view: &RuleView<'_>, map: &[Option<usize>]) -> Option<(bool, String)> {
    let mut key = l.atom.predicate.node.clone();
    for t in &l.atom.args {
        match t {
            Term::Var(v) => {
                let i = view.vars.iter().position(|x| *x == v.node)?;
                key.push_str(&format!(" #{}", map.get(i).copied().flatten()?));
            }
            Term::Const(c) => {
                key.push(' ');
                key.push_str(&c.node);
            }
        }
    }
    Some((l.positive, key))
}

/// How many of `b`'s first deictic references equal `a`'s (the same restriction over
/// the action's arguments and the earlier equal references): where `a`'s references
/// pick out one object each, those of `b` pick out the same objects.
fn shared_refs(a: &RuleView<'_>, b: &RuleView<'_>) -> usize {
    if a.arity != b.arity {
        return 0;
    }
    let ident: Vec<Option<usize>> = (0..a.vars.len()).map(Some).collect();
    let keys = |lits: &[&Literal], view: &RuleView<'_>, map: &[Option<usize>]| {
        let mut k: Vec<Option<(bool, String)>> =
            lits.iter().map(|l| lit_key(l, view, map)).collect();
        k.sort();
        k
    };
    let mut map: Vec<Option<usize>> = vec![None; b.vars.len()];
    for (i, m) in map.iter_mut().enumerate().take(b.arity) {
        *m = Some(i);
    }
    let mut shared = 0;
    for j in 0..a.refs.len().min(b.refs.len()) {
        map[b.arity + j] = Some(a.arity + j);
        let kb = keys(&b.refs[j], b, &map);
        if kb.iter().any(Option::is_none) || kb != keys(&a.refs[j], a, &ident) {
            break;
        }
        shared += 1;
    }
    shared
}

/// Whether rule `b` of an action covers no state that rule `a` covers, by the rules'
/// text: `b`'s first deictic references equal `a`'s (the same restriction over the
/// same earlier variables, so they pick out the same objects or none), and a literal of
/// `b` over the action's arguments and those references contradicts one of `a`'s (its
/// negation, or another type: the types are flat). Then the exclusion of `b` need not
/// be written in `a`'s condition.
fn disjoint(a: &RuleView<'_>, b: &RuleView<'_>, types: &[&str]) -> bool {
    if a.arity != b.arity {
        return false;
    }
    let ident: Vec<Option<usize>> = (0..a.vars.len()).map(Some).collect();
    let shared = shared_refs(a, b);
    let map: Vec<Option<usize>> = (0..b.vars.len())
        .map(|i| (i < b.arity + shared).then_some(i))
        .collect();
    let own: Vec<(bool, String)> = a.pre.iter().filter_map(|l| lit_key(l, a, &ident)).collect();
    let type_of = |(pos, key): &(bool, String)| -> Option<(String, String)> {
        let (pred, arg) = key.split_once(' ')?;
        (*pos && types.contains(&pred) && !arg.contains(' '))
            .then(|| (pred.to_string(), arg.to_string()))
    };
    b.pre.iter().filter_map(|l| lit_key(l, b, &map)).any(|k| {
        let negated = (!k.0, k.1.clone());
        own.contains(&negated)
            || type_of(&k).is_some_and(|(t, v)| {
                own.iter()
                    .filter_map(type_of)
                    .any(|(t2, v2)| v2 == v && t2 != t)
            })
    })
}

/// Writes formulas over one rule with its variables renamed (`map[i]` for variable
/// `i`, PPDDL text such as `?x` or `?q2`).
struct Writer<'a> {
    types: &'a [&'a str],
    /// The domain has types: variables are declared with one (`?y - plane`).
    typed: bool,
    /// Type literals are written as formulas, `(exists (?ty - handle) (= ?y ?ty))`, and
    /// every variable ranges over `object` (the one-action-per-learned-action form);
    /// otherwise a variable's type is its declared type and type literals are dropped.
    tests: bool,
}

impl Writer<'_> {
    /// A type literal the form drops (its variable's declared type says it).
    fn is_type(&self, l: &Literal) -> bool {
        self.typed && !self.tests && self.types.contains(&l.atom.predicate.node.as_str())
    }

    /// Whether variables get their types from the rules' type literals.
    fn typed_vars(&self) -> bool {
        self.typed && !self.tests
    }

    fn lit(&self, l: &Literal, view: &RuleView<'_>, map: &[String]) -> String {
        let args: Vec<String> = l
            .atom
            .args
            .iter()
            .map(|t| match t {
                Term::Var(v) => match view.vars.iter().position(|x| *x == v.node) {
                    Some(i) => map[i].clone(),
                    None => format!("?{}", v.node),
                },
                Term::Const(c) => c.node.clone(),
            })
            .collect();
        let pred = l.atom.predicate.node.as_str();
        let s = match args.as_slice() {
            [a] if self.typed && self.tests && self.types.contains(&pred) => {
                format!("(exists (?ty - {pred}) (= {a} ?ty))")
            }
            _ if args.is_empty() => format!("({pred})"),
            _ => format!("({pred} {})", args.join(" ")),
        };
        if l.positive { s } else { format!("(not {s})") }
    }

    fn typed_var(&self, name: &str, ty: &Option<String>) -> String {
        if self.typed {
            format!("{name} - {}", ty.as_deref().unwrap_or("object"))
        } else {
            name.to_string()
        }
    }

    /// That `new` names an object other than every one of `earlier`. In the
    /// one-action-per-learned-action form one formula, `(exists (?dN - object) (and (= ?dN
    /// new) (not (= ?dN e1)) ...))`, which means `(not (= new e1)) ...` and mentions all
    /// of them; otherwise those literals. plado 0.1.6 needs the one formula: its datalog
    /// planner (`datalog/evaluator/planner.py`) joins a clause's positive atoms by
    /// connected components of shared variables (equalities are filters, not atoms) and
    /// drops a negated atom whose variables lie in two components, so `(forall (?u) (or
    /// (= ?u ?x) (= ?u ?y) (not R)))` next to unary literals of `?x` and `?y` would be
    /// read as true. The formula becomes a derived atom over `new` and `earlier` and
    /// connects them. (The per-rule form keeps the literals: unified-planning's Fast
    /// Downward writer turns the formula over typed parameters into a `true` it cannot
    /// write.)
    fn other_than(&self, new: &str, earlier: &[String]) -> Vec<String> {
        if !self.tests {
            return earlier
                .iter()
                .map(|e| format!("(not (= {new} {e}))"))
                .collect();
        }
        let d = format!("?d{}", new.trim_start_matches('?'));
        let mut body = vec![format!("(= {d} {new})")];
        body.extend(earlier.iter().map(|e| format!("(not (= {d} {e}))")));
        vec![format!(
            "(exists ({}) {})",
            self.typed_var(&d, &None),
            and(&body)
        )]
    }

    /// The negation of [`Writer::other_than`] as disjuncts: `new` names one of
    /// `earlier`'s objects, `(forall (?dN - object) (or (not (= ?dN new)) (= ?dN e1)
    /// ...))` (pddlgym has no negated `exists`; plado reads it as the negated derived
    /// atom), or `(= new e1) ...`.
    fn one_of(&self, new: &str, earlier: &[String]) -> Vec<String> {
        if !self.tests {
            return earlier.iter().map(|e| format!("(= {new} {e})")).collect();
        }
        let d = format!("?d{}", new.trim_start_matches('?'));
        let mut alt = vec![format!("(not (= {d} {new}))")];
        alt.extend(earlier.iter().map(|e| format!("(= {d} {e})")));
        vec![format!(
            "(forall ({}) (or {}))",
            self.typed_var(&d, &None),
            alt.join(" ")
        )]
    }

    /// The PPDDL variables of `l` (renamed by `map`), each once.
    fn vars_of(&self, l: &Literal, view: &RuleView<'_>, map: &[String]) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for t in &l.atom.args {
            if let Term::Var(v) = t {
                let name = match view.vars.iter().position(|x| *x == v.node) {
                    Some(i) => map[i].clone(),
                    None => format!("?{}", v.node),
                };
                if !out.contains(&name) {
                    out.push(name);
                }
            }
        }
        out
    }

    /// `(not (= a b))` for every pair of `vars` whose types may coincide.
    fn distinct(&self, vars: &[(String, Option<String>)], out: &mut Vec<String>) {
        for i in 0..vars.len() {
            for j in i + 1..vars.len() {
                let (ti, tj) = (&vars[i].1, &vars[j].1);
                if ti.is_some() && tj.is_some() && ti != tj {
                    continue; // different types: distinct already
                }
                out.push(format!("(not (= {} {}))", vars[i].0, vars[j].0));
            }
        }
    }

    /// The literal `l` negated.
    fn neg(&self, l: &Literal, view: &RuleView<'_>, map: &[String]) -> String {
        let flipped = Literal {
            positive: !l.positive,
            atom: l.atom.clone(),
        };
        self.lit(&flipped, view, map)
    }

    /// For reference `j` of `view`, one `(forall (?u - T) (or ...))` per type `T` the
    /// restriction allows: every object of type `T` other than the ones bound so far and
    /// the reference's own falsifies the restriction. With `negate`, instead the
    /// `(exists ...)` that some other object satisfies it (one per type).
    fn unique_ref(
        &self,
        view: &RuleView<'_>,
        j: usize,
        map: &[String],
        u: &str,
        negate: bool,
        out: &mut Vec<String>,
    ) {
        let v = view.arity + j;
        let r = &view.refs[j];
        let mut inner = map.to_vec();
        inner[v] = u.to_string();
        let choices = if self.typed_vars() {
            type_choices(&view.vars[v], r, self.types).map(|c| concrete(c, self.types))
        } else {
            Some(vec![None])
        };
        let Some(choices) = choices else { return };
        let lits: Vec<&&Literal> = r.iter().filter(|l| !self.is_type(l)).collect();
        for ty in choices {
            let var = self.typed_var(u, &ty);
            if negate {
                let mut body = self.other_than(u, &map[..=v]);
                body.extend(lits.iter().map(|l| self.lit(l, view, &inner)));
                out.push(format!("(exists ({var}) {})", and(&body)));
            } else {
                let mut alt = self.one_of(u, &map[..=v]);
                alt.extend(lits.iter().map(|l| self.neg(l, view, &inner)));
                out.push(format!("(forall ({var}) (or {}))", alt.join(" ")));
            }
        }
    }

    /// The deictic references of `view` pick out exactly one object each (`prefix`
    /// names the quantified variables).
    fn unique(&self, view: &RuleView<'_>, map: &[String], prefix: &str, out: &mut Vec<String>) {
        for j in 0..view.refs.len() {
            self.unique_ref(view, j, map, &format!("?{prefix}{}", j + 1), false, out);
        }
    }

    /// Rule `other` of the same action covers no example with action arguments `args`
    /// (typed): for every typing of its deictic variables, every binding falsifies one
    /// of its restrictions or context literals, or leaves a reference ambiguous. `None`
    /// when it covers every state. `shared` names the objects of `other`'s first
    /// references when they are known to be bound (they equal references of the rule
    /// whose condition this is, see [`shared_refs`]): those are not quantified, their
    /// uniqueness and distinctness hold already.
    fn excludes(
        &self,
        other: &RuleView<'_>,
        args: &[(String, Option<String>)],
        shared: &[String],
        out: &mut Vec<String>,
    ) -> Option<()> {
        // Its type literals on the action arguments.
        for (i, (_, ty)) in args.iter().enumerate().take(other.arity) {
            if !self.typed_vars() {
                break;
            }
            let Some(choices) = type_choices(&other.vars[i], &other.pre, self.types) else {
                return Some(()); // contradictory: it never covers
            };
            if !choices.iter().any(|c| c.is_none() || c == ty) {
                return Some(());
            }
        }
        let bound = args.len() + shared.len();
        let mut map: Vec<String> = args.iter().map(|(n, _)| n.clone()).collect();
        map.extend(shared.iter().cloned());
        let deictic: Vec<String> = (shared.len()..other.refs.len())
            .map(|j| format!("?q{}", j + 1))
            .collect();
        map.extend(deictic.iter().cloned());
        let choices: Option<Vec<Vec<Option<String>>>> = if self.typed_vars() {
            (other.arity + shared.len()..other.vars.len())
                .map(|v| {
                    type_choices(&other.vars[v], &other.pre, self.types)
                        .map(|c| concrete(c, self.types))
                })
                .collect()
        } else {
            Some(vec![vec![None]; deictic.len()])
        };
        let Some(choices) = choices else {
            return Some(());
        };
        for variant in product(&choices) {
            let mut alt = Vec::new();
            let all: Vec<(String, Option<String>)> = args
                .iter()
                .cloned()
                .chain(shared.iter().map(|n| (n.clone(), None)))
                .chain(deictic.iter().cloned().zip(variant.iter().cloned()))
                .collect();
            let names: Vec<String> = all.iter().map(|(n, _)| n.clone()).collect();
            for k in bound..all.len() {
                if self.tests {
                    alt.extend(self.one_of(&names[k], &names[..k]));
                    continue;
                }
                for i in 0..k {
                    let (ti, tk) = (&all[i].1, &all[k].1);
                    if ti.is_none() || tk.is_none() || ti == tk {
                        alt.push(format!("(= {} {})", all[i].0, all[k].0));
                    }
                }
            }
            // The shared references' restrictions hold already.
            let known: usize = other.refs[..shared.len()].iter().map(Vec::len).sum();
            for l in other.pre[known..].iter().filter(|l| !self.is_type(l)) {
                let neg = self.neg(l, other, &map);
                let vars = self.vars_of(l, other, &map);
                if let Some((last, rest)) = vars.split_last()
                    && self.tests
                    && deictic.is_empty()
                    && l.positive
                    && !rest.is_empty()
                {
                    // A disjunct of its own (plado makes it a clause): the
                    // distinctness of its variables (the action's arguments and
                    // bound references, distinct here) connects them, see
                    // [`Writer::other_than`].
                    let mut both = vec![neg];
                    both.extend(self.other_than(last, rest));
                    alt.push(and(&both));
                } else {
                    alt.push(neg);
                }
            }
            for j in shared.len()..other.refs.len() {
                self.unique_ref(other, j, &map, &format!("?qu{}", j + 1), true, &mut alt);
            }
            if alt.is_empty() {
                return None;
            }
            if deictic.is_empty() {
                out.push(format!("(or {})", alt.join(" ")));
            } else {
                let params: Vec<String> = deictic
                    .iter()
                    .zip(&variant)
                    .map(|(q, t)| self.typed_var(q, t))
                    .collect();
                out.push(forall(&params, format!("(or {})", alt.join(" "))));
            }
        }
        Some(())
    }
}

/// How [`ppddl_domain`] writes a model's rules.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PpddlForm {
    /// One action per learned action `ck(?x)`; each rule is a conditional effect whose
    /// condition is that the rule, and no other rule of the action, covers the state
    /// (its deictic variables bound by a `forall` effect: at most one binding satisfies
    /// it). Readers need `:conditional-effects` (plado, Fast Downward after
    /// determinisation); the size grows with the rules, quadratically at most.
    #[default]
    Actions,
    /// One action per rule and typing of its variables, capel's semantics as quantified
    /// preconditions; for readers without conditional effects (pddlgym). The number of
    /// actions grows with the product of the variables' type choices.
    Rules,
}

/// The PPDDL domain of `model` over `domain`'s types and predicates, in `form`.
pub fn ppddl_domain(model: &Model, domain: &Domain, form: PpddlForm) -> String {
    let model = &crate::syntax::canonical_model(model);
    let types: Vec<&str> = domain.types.iter().map(|t| t.node.as_str()).collect();
    let typed = !types.is_empty();
    let w = Writer {
        types: &types,
        typed,
        tests: form == PpddlForm::Actions,
    };
    let mut s = String::new();
    let (what, lines, conditional): (&str, &[&str], &str) = match form {
        PpddlForm::Rules => (
            "one action per NID rule",
            &[
                "; Preconditions are what capel's grounding requires of a rule instance: the action's",
                "; objects are graspable, all variables name distinct objects, each deictic reference",
                "; picks out exactly one object (no other satisfies its restriction), the context",
                "; holds, and no other rule of the action covers the state (capel's default rule, no",
                "; change, takes states two rules cover). Noise outcomes and the rest of each rule's",
                "; probability are no change.",
            ],
            "",
        ),
        PpddlForm::Actions => (
            "one action per learned action",
            &[
                "; The precondition is that the action's objects are graspable. Each rule is one",
                "; conditional effect, its deictic variables bound by `forall`: it applies when its",
                "; variables name distinct objects, each deictic reference picks out exactly one",
                "; object (no other satisfies its restriction), the context holds, and no other rule",
                "; of the action covers the state. When no rule applies (capel's default rule, also",
                "; for states two rules cover) nothing changes. Type literals are written as",
                "; `(exists (?ty - T) (= ?v ?ty))`. Noise outcomes and the rest of each rule's",
                "; probability are no change.",
            ],
            " :conditional-effects",
        ),
    };
    let _ = writeln!(
        s,
        "; capel model `{}` (domain `{}`) as a PPDDL domain: {what}.",
        model.name.node, domain.name.node
    );
    for line in lines {
        let _ = writeln!(s, "{line}");
    }
    let _ = writeln!(s, "(define (domain {})", ppddl_domain_name(model, domain));
    let _ = writeln!(
        s,
        "  (:requirements :strips{} :equality :negative-preconditions :disjunctive-preconditions :quantified-preconditions{conditional} :probabilistic-effects :rewards)",
        if typed { " :typing" } else { "" }
    );
    if typed {
        // Flat types (every parameter and quantified variable has a domain type);
        // `object`, the predicates' argument type, is listed for readers that want every
        // type declared.
        let _ = writeln!(s, "  (:types {} object)", types.join(" "));
    }
    let mut preds: Vec<String> = vec![format!("({GRASPABLE} {})", w.typed_var("?o", &None))];
    for p in &domain.predicates {
        let params: Vec<String> = (0..p.arity())
            .map(|i| w.typed_var(&format!("?a{i}"), &None))
            .collect();
        preds.push(
            format!("({} {})", p.name.node, params.join(" "))
                .trim_end()
                .replace(" )", ")"),
        );
    }
    let _ = writeln!(s, "  (:predicates {})", preds.join(" "));
    match form {
        PpddlForm::Rules => rule_actions(model, &w, &mut s),
        PpddlForm::Actions => learned_actions(model, &w, &mut s),
    }
    s.push_str(")\n");
    s
}

/// The variables of `view` as PPDDL variables (`?x`, `?y`, ...) and the renaming from
/// the rule's names.
fn rule_names(view: &RuleView<'_>) -> (Vec<String>, Vec<(String, String)>) {
    let map: Vec<String> = (0..view.vars.len())
        .map(|i| format!("?{}", var_name(i)))
        .collect();
    let names: Vec<(String, String)> = view
        .vars
        .iter()
        .cloned()
        .zip(map.iter().map(|m| m[1..].to_string()))
        .collect();
    (map, names)
}

/// `(probabilistic P1 E1 ...)` of a rule's outcomes that change something.
fn probabilistic(effects: &[(f64, String)]) -> String {
    format!(
        "(probabilistic {})",
        effects
            .iter()
            .map(|(p, e)| format!("{} {e}", decimal(*p)))
            .collect::<Vec<_>>()
            .join(" ")
    )
}

/// [`PpddlForm::Actions`]: one action per learned action, its rules as conditional
/// effects.
fn learned_actions(model: &Model, w: &Writer<'_>, s: &mut String) {
    let sem = model.header.semantics();
    for a in &model.actions {
        let name = ppddl_name(&a.name.node);
        let views: Vec<RuleView<'_>> = a.rules.iter().map(RuleView::new).collect();
        let Some(arity) = views.first().map(|v| v.arity) else {
            let _ = writeln!(
                s,
                "  ; {name}: no rule (only the default rule), not exported"
            );
            continue;
        };
        let args: Vec<(String, Option<String>)> = (0..arity)
            .map(|i| (format!("?{}", var_name(i)), None))
            .collect();
        let mut branches: Vec<String> = Vec::new();
        for (ri, r) in a.rules.iter().enumerate() {
            let view = &views[ri];
            let (map, names) = rule_names(view);
            let Some(effects) = effect_branches(r, view, &map, &names, w, sem) else {
                let _ = writeln!(
                    s,
                    "  ; {name} rule {}: more than {MAX_UNDECIDED} outcomes its context leaves open, not exported",
                    ri + 1
                );
                continue;
            };
            if effects.is_empty() {
                let _ = writeln!(
                    s,
                    "  ; {name} rule {}: predicts no change, no effect",
                    ri + 1
                );
                continue;
            }
            // Deictic variables name objects other than the ones bound before them (the
            // action's arguments are distinct in the precondition).
            let mut conds: Vec<String> = Vec::new();
            for j in arity..map.len() {
                conds.extend(w.other_than(&map[j], &map[..j]));
            }
            conds.extend(view.pre.iter().map(|l| w.lit(l, view, &map)));
            w.unique(view, &map, "u", &mut conds);
            let mut possible = true;
            for (oi, other) in views.iter().enumerate() {
                let shared = &map[arity..arity + shared_refs(view, other)];
                if oi != ri
                    && !disjoint(view, other, w.types)
                    && w.excludes(other, &args, shared, &mut conds).is_none()
                {
                    possible = false;
                }
            }
            if !possible {
                let _ = writeln!(
                    s,
                    "  ; {name} rule {}: another rule covers every state it does, no effect",
                    ri + 1
                );
                continue;
            }
            for (options, effects) in &effects {
                let when: Vec<String> = conds.iter().chain(options).cloned().collect();
                let body = format!("(when {} {})", and(&when), probabilistic(effects));
                if view.vars.len() > arity {
                    let params: Vec<String> =
                        map[arity..].iter().map(|m| w.typed_var(m, &None)).collect();
                    branches.push(forall(&params, body));
                } else {
                    branches.push(body);
                }
            }
        }
        if branches.is_empty() {
            let _ = writeln!(s, "  ; {name}: no rule changes anything, not exported");
            continue;
        }
        let mut pre: Vec<String> = args
            .iter()
            .map(|(n, _)| format!("({GRASPABLE} {n})"))
            .collect();
        w.distinct(&args, &mut pre);
        let params: Vec<String> = args.iter().map(|(n, t)| w.typed_var(n, t)).collect();
        let _ = writeln!(s, "  (:action {name}");
        let _ = writeln!(s, "    :parameters ({})", params.join(" "));
        let _ = writeln!(s, "    :precondition {}", and(&pre));
        let _ = writeln!(s, "    :effect (and");
        for b in &branches {
            let _ = writeln!(s, "      {b}");
        }
        let _ = writeln!(s, "    ))");
    }
}

/// [`PpddlForm::Rules`]: one action per rule and typing of its variables.
fn rule_actions(model: &Model, w: &Writer<'_>, s: &mut String) {
    let types = w.types;
    let typed = w.typed;
    let sem = model.header.semantics();
    for a in &model.actions {
        let views: Vec<RuleView<'_>> = a.rules.iter().map(RuleView::new).collect();
        for (ri, r) in a.rules.iter().enumerate() {
            let view = &views[ri];
            let rule_name = format!("{}-r{}", ppddl_name(&a.name.node), ri + 1);
            let (map, names) = rule_names(view);
            let Some(branches) = effect_branches(r, view, &map, &names, w, sem) else {
                let _ = writeln!(
                    s,
                    "  ; {rule_name}: more than {MAX_UNDECIDED} outcomes its context leaves open, not exported"
                );
                continue;
            };
            if branches.is_empty() {
                let _ = writeln!(s, "  ; {rule_name}: predicts no change, not exported");
                continue;
            }
            let choices: Option<Vec<Vec<Option<String>>>> = if typed {
                (0..view.vars.len())
                    .map(|v| {
                        type_choices(&view.vars[v], &view.pre, types).map(|c| concrete(c, types))
                    })
                    .collect()
            } else {
                Some(vec![vec![None]; view.vars.len()])
            };
            let Some(choices) = choices else {
                let _ = writeln!(
                    s,
                    "  ; {rule_name}: its type literals contradict each other, not exported"
                );
                continue;
            };
            let variants = product(&choices);
            let mut written = 0;
            for variant in &variants {
                let typed_vars: Vec<(String, Option<String>)> =
                    map.iter().cloned().zip(variant.iter().cloned()).collect();
                let mut conds: Vec<String> = (0..view.arity)
                    .map(|i| format!("({GRASPABLE} {})", map[i]))
                    .collect();
                w.distinct(&typed_vars, &mut conds);
                conds.extend(
                    view.pre
                        .iter()
                        .filter(|l| !w.is_type(l))
                        .map(|l| w.lit(l, view, &map)),
                );
                w.unique(view, &map, "u", &mut conds);
                let args = &typed_vars[..view.arity];
                let mut possible = true;
                for (oi, other) in views.iter().enumerate() {
                    if oi != ri && w.excludes(other, args, &[], &mut conds).is_none() {
                        possible = false;
                    }
                }
                if !possible {
                    continue; // another rule always covers these states too
                }
                written += 1;
                let name = if variants.len() == 1 {
                    rule_name.clone()
                } else {
                    format!("{rule_name}-t{written}")
                };
                let params: Vec<String> =
                    typed_vars.iter().map(|(n, t)| w.typed_var(n, t)).collect();
                // Change semantics: one action per pattern of options the context leaves
                // open, its condition in the precondition.
                for (bi, (options, effects)) in branches.iter().enumerate() {
                    let name = if branches.len() == 1 {
                        name.clone()
                    } else {
                        format!("{name}-o{}", bi + 1)
                    };
                    let pre: Vec<String> = conds.iter().chain(options).cloned().collect();
                    let _ = writeln!(s, "  (:action {name}");
                    let _ = writeln!(s, "    :parameters ({})", params.join(" "));
                    let _ = writeln!(s, "    :precondition {}", and(&pre));
                    let _ = writeln!(s, "    :effect (and {}))", probabilistic(effects));
                }
            }
            if written == 0 {
                let _ = writeln!(
                    s,
                    "  ; {rule_name}: another rule of `{}` covers every state it does, not exported",
                    a.name.node
                );
            }
        }
    }
}

/// `(pred a b)` as its predicate and arguments.
fn split_atom(a: &str) -> Option<(&str, Vec<&str>)> {
    let inner = a.trim().strip_prefix('(')?.strip_suffix(')')?;
    let mut parts = inner.split_whitespace();
    let pred = parts.next()?;
    Some((pred, parts.collect()))
}

/// The PPDDL problem of `task` for the domain `ppddl_domain` writes for `domain`:
/// typed objects, the graspable ones and the non-type atoms as the initial state, the
/// goal with a reward of 1 for reaching it, and the task's action limit as a horizon
/// comment (PPDDL has no horizon).
pub fn ppddl_problem(task: &PpddlTask, domain: &Domain, domain_name: &str) -> String {
    let types: Vec<&str> = domain.types.iter().map(|t| t.node.as_str()).collect();
    let typed = !types.is_empty();
    let mut obj_type: Vec<(String, String)> = Vec::new();
    let mut init: Vec<String> = task
        .graspable
        .iter()
        .map(|o| format!("({GRASPABLE} {o})"))
        .collect();
    for a in &task.atoms {
        match split_atom(a) {
            Some((p, args)) if typed && types.contains(&p) && args.len() == 1 => {
                obj_type.push((args[0].to_string(), p.to_string()));
            }
            _ => init.push(a.clone()),
        }
    }
    let objects: Vec<String> = task
        .objects
        .iter()
        .map(|o| {
            if !typed {
                return o.clone();
            }
            let t = obj_type
                .iter()
                .find(|(n, _)| n == o)
                .map_or("object", |(_, t)| t.as_str());
            format!("{o} - {t}")
        })
        .collect();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "; horizon: at most {} actions (the task's :max-actions)",
        task.max_actions
    );
    let _ = writeln!(s, "(define (problem {})", ppddl_name(&task.name));
    let _ = writeln!(s, "  (:domain {})", ppddl_name(domain_name));
    let _ = writeln!(s, "  (:objects {})", objects.join(" "));
    let _ = writeln!(s, "  (:init {})", init.join(" "));
    let goal: Vec<String> = task.goal.literals.iter().map(|l| literal(l, &[])).collect();
    let _ = writeln!(s, "  (:goal {})", and(&goal));
    let _ = writeln!(s, "  (:goal-reward 1)");
    let _ = writeln!(s, "  (:metric maximize (reward)))");
    s
}

/// The name `ppddl_domain` gives the domain of `model`.
pub fn ppddl_domain_name(model: &Model, domain: &Domain) -> String {
    ppddl_name(&format!("{}-{}", domain.name.node, model.name.node))
}
