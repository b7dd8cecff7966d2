//! The formula writer: one rule's literals, distinctness, unique deictic references and
//! the exclusion of other rules, as PPDDL conditions over renamed variables.

use super::rule_view::RuleView;
use super::sexpr::{and, forall};
use super::typing::{concrete, product, type_choices};
use crate::syntax::ast::{Literal, Term};

/// Writes formulas over one rule with its variables renamed (`map[i]` for variable
/// `i`, PPDDL text such as `?x` or `?q2`).
pub(super) struct Writer<'a> {
    pub(super) types: &'a [&'a str],
    /// The domain has types: variables are declared with one (`?y - plane`).
    pub(super) typed: bool,
    /// Type literals are written as formulas, `(exists (?ty - handle) (= ?y ?ty))`, and
    /// every variable ranges over `object` (the one-action-per-learned-action form);
    /// otherwise a variable's type is its declared type and type literals are dropped.
    pub(super) tests: bool,
}

impl Writer<'_> {
    /// A type literal the form drops (its variable's declared type says it).
    pub(super) fn is_type(&self, l: &Literal) -> bool {
        self.typed && !self.tests && self.types.contains(&l.atom.predicate.node.as_str())
    }

    /// Whether variables get their types from the rules' type literals.
    fn typed_vars(&self) -> bool {
        self.typed && !self.tests
    }

    pub(super) fn lit(&self, l: &Literal, view: &RuleView<'_>, map: &[String]) -> String {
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

    pub(super) fn typed_var(&self, name: &str, ty: &Option<String>) -> String {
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
    pub(super) fn other_than(&self, new: &str, earlier: &[String]) -> Vec<String> {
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
    pub(super) fn one_of(&self, new: &str, earlier: &[String]) -> Vec<String> {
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
    pub(super) fn distinct(&self, vars: &[(String, Option<String>)], out: &mut Vec<String>) {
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
    pub(super) fn neg(&self, l: &Literal, view: &RuleView<'_>, map: &[String]) -> String {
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
    pub(super) fn unique(
        &self,
        view: &RuleView<'_>,
        map: &[String],
        prefix: &str,
        out: &mut Vec<String>,
    ) {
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
    pub(super) fn excludes(
        &self,
        other: &RuleView<'_>,
        args: &[(String, Option<String>)],
        shared: &[String],
        out: &mut Vec<String>,
    ) -> Option<()> {
        if self.arg_types_exclude(other, args) {
            return Some(());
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
            self.not_distinct(&all, bound, &mut alt);
            self.falsified(other, &map, shared.len(), deictic.is_empty(), &mut alt);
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

    /// Whether `other`'s type literals on the action arguments rule out their types
    /// `args` (or contradict each other): then it covers no such example.
    fn arg_types_exclude(&self, other: &RuleView<'_>, args: &[(String, Option<String>)]) -> bool {
        if !self.typed_vars() {
            return false;
        }
        args.iter()
            .enumerate()
            .take(other.arity)
            .any(
                |(i, (_, ty))| match type_choices(&other.vars[i], &other.pre, self.types) {
                    None => true, // contradictory: it never covers
                    Some(choices) => !choices.iter().any(|c| c.is_none() || c == ty),
                },
            )
    }

    /// The disjuncts that a variable of `all` from `bound` on names the object of an
    /// earlier one (of a type it may share), for [`Writer::excludes`].
    fn not_distinct(&self, all: &[(String, Option<String>)], bound: usize, alt: &mut Vec<String>) {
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
    }

    /// The disjuncts that a restriction or context literal of `other` is false, but for
    /// the restrictions of its first `shared` references, which hold already; for
    /// [`Writer::excludes`] (`unquantified`: `other` has no deictic variable of its
    /// own).
    fn falsified(
        &self,
        other: &RuleView<'_>,
        map: &[String],
        shared: usize,
        unquantified: bool,
        alt: &mut Vec<String>,
    ) {
        let known: usize = other.refs[..shared].iter().map(Vec::len).sum();
        for l in other.pre[known..].iter().filter(|l| !self.is_type(l)) {
            let neg = self.neg(l, other, map);
            let vars = self.vars_of(l, other, map);
            if let Some((last, rest)) = vars.split_last()
                && self.tests
                && unquantified
                && l.positive
                && !rest.is_empty()
            {
                // A disjunct of its own (plado makes it a clause): the distinctness of
                // its variables (the action's arguments and bound references, distinct
                // here) connects them, see [`Writer::other_than`].
                let mut both = vec![neg];
                both.extend(self.other_than(last, rest));
                alt.push(and(&both));
            } else {
                alt.push(neg);
            }
        }
    }
}
