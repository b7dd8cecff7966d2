//! The checker's state: the problems found so far, and the checks every file kind shares
//! (duplicate names, a literal's predicate and arity, ground formulas, objects). Each
//! file kind's checks are `impl Checker` blocks in their own files.

use std::collections::HashMap;

use super::binding::ScenarioBinding;
use super::words::{list, plural};
use crate::syntax::ast::{Conjunction, Domain, Ident, Literal, Term};
use crate::syntax::{Problem, Source, closest};

/// Collects the problems of one file, each placed in its source.
pub(super) struct Checker {
    pub(super) src: Source,
    pub(super) problems: Vec<Problem>,
    /// Checking a model read from libPRADA (`:strategy libprada`).
    pub(super) libprada: bool,
    /// A scenario's binding to its URDF files, when every name resolved.
    pub(super) binding: Option<ScenarioBinding>,
}

impl Checker {
    pub(super) fn report(&mut self, p: Problem) {
        self.problems.push(p.in_source(&self.src));
    }

    /// Reports every name that appears twice; `what` is "object", "task", ...
    pub(super) fn unique<'a>(&mut self, what: &str, names: impl Iterator<Item = &'a Ident>) {
        let mut seen: HashMap<&str, &Ident> = HashMap::new();
        for n in names {
            if n.node.is_empty() {
                continue;
            }
            if let Some(first) = seen.get(n.node.as_str()) {
                let first_span = first.span;
                self.report(
                    Problem::error(
                        "capel::check::duplicate",
                        format!("{what} `{}` is defined twice", n.node),
                        n.span,
                    )
                    .label("defined again here")
                    .help(format!(
                        "rename one of the two {what}s; the first is at byte {}",
                        first_span.start
                    )),
                );
            } else {
                seen.insert(&n.node, n);
            }
        }
    }

    /// A literal's predicate is declared and takes as many arguments as it is given.
    pub(super) fn literal_symbol(&mut self, l: &Literal, d: &Domain) -> bool {
        let name = &l.atom.predicate;
        match d.arity_of(&name.node) {
            None => {
                let mut known: Vec<&str> = d.types.iter().map(|t| t.node.as_str()).collect();
                known.extend(d.predicates.iter().map(|p| p.name.node.as_str()));
                let help = match closest(&name.node, &known) {
                    Some(s) => format!(
                        "did you mean `{s}`? Otherwise declare it in `(:predicates ...)` of domain `{}`",
                        d.name.node
                    ),
                    None => format!(
                        "declare it in `(:predicates ...)` of domain `{}`",
                        d.name.node
                    ),
                };
                self.report(
                    Problem::error(
                        "capel::check::undeclared",
                        format!("predicate `{}` is not declared", name.node),
                        name.span,
                    )
                    .label("not in the domain")
                    .help(help)
                    .replace_with(closest(&name.node, &known)),
                );
                false
            }
            Some(arity) if arity != l.atom.args.len() => {
                self.report(
                    Problem::error(
                        "capel::check::arity",
                        format!(
                            "`{}` takes {arity} argument{}, but is given {}",
                            name.node,
                            plural(arity),
                            l.atom.args.len()
                        ),
                        l.span(),
                    )
                    .label(format!(
                        "{} argument{}",
                        l.atom.args.len(),
                        plural(l.atom.args.len())
                    ))
                    .help(format!(
                        "give `{}` exactly {arity} argument{}",
                        name.node,
                        plural(arity)
                    )),
                );
                false
            }
            Some(_) => true,
        }
    }

    /// Checks a ground formula (scenario conditions and goals): declared symbols, no
    /// variables, constants that are objects of the scenario.
    pub(super) fn ground_formula(
        &mut self,
        c: &Conjunction,
        d: &Domain,
        objects: &[&str],
        what: &str,
    ) {
        for l in &c.literals {
            self.literal_symbol(l, d);
            for t in &l.atom.args {
                match t {
                    Term::Var(v) => self.report(
                        Problem::error(
                            "capel::check::variable",
                            format!("a {what} cannot use variable `?{}`", v.node),
                            v.span,
                        )
                        .label("a variable")
                        .help("name an object of the scenario, e.g. `o2`"),
                    ),
                    Term::Const(o) if !objects.contains(&o.node.as_str()) => {
                        self.unknown_object(o, objects)
                    }
                    Term::Const(_) => {}
                }
            }
        }
    }

    /// Reports an object the scenario does not declare, with the nearest one.
    pub(super) fn unknown_object(&mut self, o: &Ident, objects: &[&str]) {
        let help = match closest(&o.node, objects) {
            Some(s) => format!(
                "did you mean `{s}`? The scenario's objects are {}",
                list(objects)
            ),
            None => format!("the scenario's objects are {}", list(objects)),
        };
        self.report(
            Problem::error(
                "capel::check::unknown-object",
                format!("object `{}` is not in the scenario", o.node),
                o.span,
            )
            .label("unknown object")
            .help(help)
            .replace_with(closest(&o.node, objects)),
        );
    }
}
