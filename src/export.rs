//! Export: a model as a PPDDL domain (`:probabilistic-effects`), and a planning task as
//! a PPDDL problem, for planners outside capel.
//!
//! Each NID rule becomes one action `ck-rN` whose parameters are the rule's variables
//! (action arguments, then deictic references). Its precondition is what capel's
//! grounding (`plan::Grounding`) requires of a rule instance: the action's objects are
//! graspable (`(graspable ?x)`, listed in the problem), the variables name distinct
//! objects (`(not (= ?x ?y))`, `:equality`), and the deictic restrictions and the
//! context hold. The domain's types become PDDL types (`:typing`): a positive type
//! literal on a variable is its parameter type; a variable with only negative type
//! literals gets one action per type it may have (`ck-rN-tJ`), so that `(not (handle
//! ?y))` keeps its meaning. Every effect is a top-level `(and (probabilistic ...))` over
//! the outcomes that change something, with decimal probabilities; the noise outcome is
//! folded into "no change", as is the rest of the probability mass. Rules that change
//! nothing (and the default rule) become no action, named in a comment.
//!
//! Two parts of capel's semantics are not expressed (PPDDL has them only through
//! quantified preconditions, which not every reader steps): a deictic reference must
//! pick out exactly one object, and an example covered by two rules of one action falls
//! to the default rule (no change). The exported domain lets a rule apply for every
//! binding that satisfies it; in states where capel's references are unique and at
//! most one rule of an action applies (the scenarios' task states and every state a
//! plan reaches in the tests), the two agree.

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

/// Writes formulas over one rule with its variables renamed (`map[i]` for variable
/// `i`, PPDDL text such as `?x` or `?q2`).
struct Writer<'a> {
    types: &'a [&'a str],
    typed: bool,
}

impl Writer<'_> {
    fn is_type(&self, l: &Literal) -> bool {
        self.typed && self.types.contains(&l.atom.predicate.node.as_str())
    }

    fn lit(&self, l: &Literal, view: &RuleView<'_>, map: &[String]) -> String {
        let mut s = format!("({}", l.atom.predicate.node);
        for t in &l.atom.args {
            s.push(' ');
            match t {
                Term::Var(v) => match view.vars.iter().position(|x| *x == v.node) {
                    Some(i) => s.push_str(&map[i]),
                    None => s.push_str(&format!("?{}", v.node)),
                },
                Term::Const(c) => s.push_str(&c.node),
            }
        }
        s.push(')');
        if l.positive { s } else { format!("(not {s})") }
    }

    fn typed_var(&self, name: &str, ty: &Option<String>) -> String {
        if self.typed {
            format!("{name} - {}", ty.as_deref().unwrap_or("object"))
        } else {
            name.to_string()
        }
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
        let choices = if self.typed {
            type_choices(&view.vars[v], r, self.types).map(|c| concrete(c, self.types))
        } else {
            Some(vec![None])
        };
        let Some(choices) = choices else { return };
        let lits: Vec<&&Literal> = r.iter().filter(|l| !self.is_type(l)).collect();
        for ty in choices {
            let var = self.typed_var(u, &ty);
            if negate {
                let mut body: Vec<String> = (0..=v)
                    .map(|b| format!("(not (= {u} {}))", map[b]))
                    .collect();
                body.extend(lits.iter().map(|l| self.lit(l, view, &inner)));
                out.push(format!("(exists ({var}) {})", and(&body)));
            } else {
                let mut alt: Vec<String> = (0..=v).map(|b| format!("(= {u} {})", map[b])).collect();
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
    /// when it covers every state.
    fn excludes(
        &self,
        other: &RuleView<'_>,
        args: &[(String, Option<String>)],
        out: &mut Vec<String>,
    ) -> Option<()> {
        // Its type literals on the action arguments.
        for (i, (_, ty)) in args.iter().enumerate().take(other.arity) {
            if !self.typed {
                break;
            }
            let Some(choices) = type_choices(&other.vars[i], &other.pre, self.types) else {
                return Some(()); // contradictory: it never covers
            };
            if !choices.iter().any(|c| c.is_none() || c == ty) {
                return Some(());
            }
        }
        let mut map: Vec<String> = args.iter().map(|(n, _)| n.clone()).collect();
        let deictic: Vec<String> = (0..other.refs.len())
            .map(|j| format!("?q{}", j + 1))
            .collect();
        map.extend(deictic.iter().cloned());
        let choices: Option<Vec<Vec<Option<String>>>> = if self.typed {
            (other.arity..other.vars.len())
                .map(|v| {
                    type_choices(&other.vars[v], &other.pre, self.types)
                        .map(|c| concrete(c, self.types))
                })
                .collect()
        } else {
            Some(vec![vec![None]; other.refs.len()])
        };
        let Some(choices) = choices else {
            return Some(());
        };
        for variant in product(&choices) {
            let mut alt = Vec::new();
            let all: Vec<(String, Option<String>)> = args
                .iter()
                .cloned()
                .chain(deictic.iter().cloned().zip(variant.iter().cloned()))
                .collect();
            for i in 0..all.len() {
                for k in (i + 1).max(args.len())..all.len() {
                    let (ti, tk) = (&all[i].1, &all[k].1);
                    if ti.is_none() || tk.is_none() || ti == tk {
                        alt.push(format!("(= {} {})", all[i].0, all[k].0));
                    }
                }
            }
            alt.extend(
                other
                    .pre
                    .iter()
                    .filter(|l| !self.is_type(l))
                    .map(|l| self.neg(l, other, &map)),
            );
            for j in 0..other.refs.len() {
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
                out.push(format!(
                    "(forall ({}) (or {}))",
                    params.join(" "),
                    alt.join(" ")
                ));
            }
        }
        Some(())
    }
}

/// The PPDDL domain of `model` over `domain`'s types and predicates.
pub fn ppddl_domain(model: &Model, domain: &Domain) -> String {
    let model = &crate::syntax::canonical_model(model);
    let types: Vec<&str> = domain.types.iter().map(|t| t.node.as_str()).collect();
    let typed = !types.is_empty();
    let w = Writer {
        types: &types,
        typed,
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "; capel model `{}` (domain `{}`) as a PPDDL domain: one action per NID rule.",
        model.name.node, domain.name.node
    );
    for line in [
        "; Preconditions are what capel's grounding requires of a rule instance: the action's",
        "; objects are graspable, all variables name distinct objects, each deictic reference",
        "; picks out exactly one object (no other satisfies its restriction), the context",
        "; holds, and no other rule of the action covers the state (capel's default rule, no",
        "; change, takes states two rules cover). Noise outcomes and the rest of each rule's",
        "; probability are no change.",
    ] {
        let _ = writeln!(s, "{line}");
    }
    let _ = writeln!(s, "(define (domain {})", ppddl_domain_name(model, domain));
    let _ = writeln!(
        s,
        "  (:requirements :strips{} :equality :negative-preconditions :disjunctive-preconditions :quantified-preconditions :probabilistic-effects :rewards)",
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
    for a in &model.actions {
        let views: Vec<RuleView<'_>> = a.rules.iter().map(RuleView::new).collect();
        for (ri, r) in a.rules.iter().enumerate() {
            let view = &views[ri];
            let rule_name = format!("{}-r{}", ppddl_name(&a.name.node), ri + 1);
            let map: Vec<String> = (0..view.vars.len())
                .map(|i| format!("?{}", var_name(i)))
                .collect();
            let names: Vec<(String, String)> = view
                .vars
                .iter()
                .cloned()
                .zip(map.iter().map(|m| m[1..].to_string()))
                .collect();
            let effects = effects(r, &names, &types);
            if effects.is_empty() {
                let _ = writeln!(s, "  ; {rule_name}: predicts no change, not exported");
                continue;
            }
            let choices: Option<Vec<Vec<Option<String>>>> = if typed {
                (0..view.vars.len())
                    .map(|v| {
                        type_choices(&view.vars[v], &view.pre, &types).map(|c| concrete(c, &types))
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
            let effect = format!(
                "(and (probabilistic {}))",
                effects
                    .iter()
                    .map(|(p, e)| format!("{} {e}", decimal(*p)))
                    .collect::<Vec<_>>()
                    .join(" ")
            );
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
                    if oi != ri && w.excludes(other, args, &mut conds).is_none() {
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
                let _ = writeln!(s, "  (:action {name}");
                let _ = writeln!(s, "    :parameters ({})", params.join(" "));
                let _ = writeln!(s, "    :precondition {}", and(&conds));
                let _ = writeln!(s, "    :effect {effect})");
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
    s.push_str(")\n");
    s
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
