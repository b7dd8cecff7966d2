//! Semantic checks: what the grammar cannot see.
//!
//! Takes a parsed file and (for models and scenarios) its domain; hands back every
//! problem found at once: undeclared symbols, arities, unbound variables, probabilities,
//! contradictory outcomes, duplicate names, missing URDF files, links and joints.

mod binding;
mod domain;
mod expect;
mod mechanics;
mod model;
mod paths;
mod scenario;

use std::collections::HashMap;
use std::path::Path;

pub use binding::{
    BoundBlock, BoundConfig, BoundLock, BoundObject, PART_OF, ScenarioBinding, SimPredicate,
    UrdfModel, bind,
};
pub use mechanics::{MAX_FORCE_LIMIT, MAX_FORCE_RATE, MAX_MIN_SPEED, MAX_TIME_LIMIT};
pub use model::STRATEGIES;
pub use paths::check_paths;

use crate::syntax::ast::{Conjunction, Domain, File, Ident, Literal, Term};
use crate::syntax::{Diagnostics, Problem, Source};

/// Checks one parsed file. `domain` is the domain a model or scenario names (`None` when
/// it was not found: that is reported by the loader). `path` is the file's path on disk,
/// used to find the URDF files a scenario names.
pub fn check_file(file: &File, domain: Option<&Domain>, path: &Path, src: &Source) -> Diagnostics {
    check_bound(file, domain, path, src).0
}

/// [`check_file`], also handing back a scenario's binding to its URDF files when every
/// name in it resolved (its checks may still have found other problems).
pub fn check_bound(
    file: &File,
    domain: Option<&Domain>,
    path: &Path,
    src: &Source,
) -> (Diagnostics, Option<ScenarioBinding>) {
    let mut c = Checker {
        src: src.clone(),
        problems: Vec::new(),
        libprada: false,
        binding: None,
    };
    match file {
        File::Domain(d) => c.domain(d),
        File::Model(m) => {
            if let Some(d) = domain {
                c.model(m, d);
            }
        }
        File::Scenario(s) => {
            if let Some(d) = domain {
                c.scenario(s, d, path);
            }
        }
    }
    (Diagnostics::new(c.problems), c.binding)
}

struct Checker {
    src: Source,
    problems: Vec<Problem>,
    /// Checking a model read from libPRADA (`:strategy libprada`).
    libprada: bool,
    /// A scenario's binding to its URDF files, when every name resolved.
    binding: Option<ScenarioBinding>,
}

impl Checker {
    fn report(&mut self, p: Problem) {
        self.problems.push(p.in_source(&self.src));
    }

    /// Reports every name that appears twice; `what` is "object", "task", ...
    fn unique<'a>(&mut self, what: &str, names: impl Iterator<Item = &'a Ident>) {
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
    fn literal_symbol(&mut self, l: &Literal, d: &Domain) -> bool {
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
    fn ground_formula(&mut self, c: &Conjunction, d: &Domain, objects: &[&str], what: &str) {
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

    fn unknown_object(&mut self, o: &Ident, objects: &[&str]) {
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

pub(crate) fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

pub(crate) fn list(names: &[&str]) -> String {
    if names.is_empty() {
        return "none".to_string();
    }
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

pub(crate) use crate::syntax::closest;
