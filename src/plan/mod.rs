//! Planning with learned rules: ground a model over a scenario's objects ([`Grounding`]),
//! propagate beliefs through the ground rules ([`Belief`]), plan with PRADA ([`plan`]),
//! over every ground action or over those that can matter to the goal ([`relevant`]),
//! or with a depth-bounded expectimax over the relevant ones ([`bounded`]); [`expectimax`]
//! is an exact planner over true states for small problems, used to test PRADA.

mod belief;
mod exact;
mod ground;
mod prada;
mod relevance;
mod task;
mod value;
mod weigh;

/// For the planner's unit tests: a shipped model fixture planned over a shipped scene.
#[cfg(test)]
#[allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]
fn fixture_planner(
    fixture: &str,
    scenario: &str,
) -> (Planner, crate::sim::Scene, crate::syntax::ast::Scenario) {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let (model, domain) = crate::load::load_model(&root.join(fixture), None).unwrap();
    let path = root.join(format!("domains/furniture/{scenario}.scenario"));
    let (scenario, _, _) = crate::load::load_scenario(&path, None).unwrap();
    let scene = crate::sim::Scene::load(&scenario, &path).unwrap();
    let planner = crate::execute::planner_for(&model, &domain, &scene).unwrap();
    (planner, scene, scenario)
}

pub use belief::Belief;
pub use exact::{Goal, expectimax, first_action_value, successors};
pub use ground::{GLit, GroundAction, Grounding, Instance};
pub use prada::{PlannerKind, PradaParams, plan};
pub use relevance::{Budget, bounded, relevant};
pub use task::task_of;
pub use value::{Plan, Step, evaluate, goal_probability};

use crate::logic::{GroundAtom, ObjId, State, Symbols, parse_ground_atom};
use crate::rules::RuleSet;
use crate::syntax::ast::{Conjunction, Domain, Model, Term};
use crate::syntax::{Diagnostics, Problem as Diag, Span};

/// A model ready to plan with over a set of objects.
#[derive(Clone, Debug)]
pub struct Planner {
    /// The domain's and the scenario's symbols.
    pub symbols: Symbols,
    /// The model's rule sets, one per learned action.
    pub rule_sets: Vec<RuleSet>,
    /// The learned actions' names (`c1`..), by rule-set index.
    pub names: Vec<String>,
    /// The scenario's objects, which deictic references range over.
    pub objects: Vec<ObjId>,
    /// The objects actions apply to.
    pub graspable: Vec<ObjId>,
    /// The ground actions over those objects.
    pub grounding: Grounding,
}

fn diag(code: &'static str, message: String, help: &str) -> Diagnostics {
    Diag::error(code, message, Span::default())
        .help(help)
        .into()
}

impl Planner {
    /// Grounds `model` (checked against `domain`) over `objects`; actions apply to the
    /// `graspable` ones.
    pub fn new(
        model: &Model,
        domain: &Domain,
        objects: &[&str],
        graspable: &[&str],
    ) -> Result<Self, Diagnostics> {
        let mut symbols = Symbols::from_domain(domain).map_err(|e| {
            diag(
                "capel::plan::domain",
                e.to_string(),
                "check the domain with `capel check`",
            )
        })?;
        let mut ids = Vec::new();
        for o in objects {
            ids.push(
                symbols
                    .intern_object(o)
                    .map_err(|e| diag("capel::plan::object", e.to_string(), "use fewer objects"))?,
            );
        }
        let grasp: Vec<ObjId> = graspable.iter().filter_map(|o| symbols.object(o)).collect();
        let mut rule_sets = Vec::new();
        let mut names = Vec::new();
        for a in &model.actions {
            let mut rs = RuleSet::from_ast(a, &mut symbols).map_err(|e| {
                diag(
                    "capel::plan::model",
                    format!("action `{}`: {e}", a.name.node),
                    "check the model with `capel check`",
                )
            })?;
            rs.semantics = model.header.semantics();
            rule_sets.push(rs);
            names.push(a.name.node.clone());
        }
        let grounding = Grounding::new(&rule_sets, &grasp, &ids);
        Ok(Planner {
            symbols,
            rule_sets,
            names,
            objects: ids,
            graspable: grasp,
            grounding,
        })
    }

    /// A state from ground atoms as text, `(jointClosed o3)`.
    pub fn state(&mut self, atoms: &[String]) -> Result<State, Diagnostics> {
        let mut out = Vec::with_capacity(atoms.len());
        for a in atoms {
            out.push(parse_ground_atom(a, &mut self.symbols).map_err(|e| {
                diag(
                    "capel::plan::state",
                    format!("atom `{a}`: {e}"),
                    "atoms name declared predicates and scenario objects",
                )
            })?);
        }
        Ok(State::new(out))
    }

    /// A ground goal from a conjunction over the scenario's objects.
    pub fn goal(&mut self, goal: &Conjunction) -> Result<(Vec<GLit>, Goal), Diagnostics> {
        let mut lits = Vec::new();
        let mut exact = Vec::new();
        for l in &goal.literals {
            let pred = self
                .symbols
                .predicate(&l.atom.predicate.node)
                .ok_or_else(|| {
                    diag(
                        "capel::plan::goal",
                        format!("predicate `{}` is not declared", l.atom.predicate.node),
                        "use a predicate of the domain",
                    )
                })?;
            let mut args = Vec::new();
            for t in &l.atom.args {
                match t {
                    Term::Const(c) => args.push(self.symbols.object(&c.node).ok_or_else(|| {
                        diag(
                            "capel::plan::goal",
                            format!("object `{}` is not in the scenario", c.node),
                            "name an object of the scenario",
                        )
                    })?),
                    Term::Var(v) => {
                        return Err(diag(
                            "capel::plan::goal",
                            format!("a goal cannot use variable `?{}`", v.node),
                            "name objects, e.g. `o2`",
                        ));
                    }
                }
            }
            let atom = GroundAtom::new(pred, &args);
            lits.push((self.grounding.atom_index(atom), l.positive));
            exact.push((atom, l.positive));
        }
        Ok((lits, exact))
    }

    /// The belief that is certain of `state`.
    pub fn belief(&self, state: &State) -> Belief {
        Belief(
            self.grounding
                .atoms
                .iter()
                .map(|&a| f64::from(u8::from(state.holds(a))))
                .collect(),
        )
    }

    /// `c3(o3)`.
    pub fn describe(&self, ground_action: usize) -> String {
        let a = &self.grounding.actions[ground_action];
        format!(
            "{}({})",
            self.names[a.action],
            self.symbols.object_name(a.object)
        )
    }

    /// Whether every goal literal holds or some rule instance that can ever apply makes
    /// it so. An instance can never apply when it needs a static atom (one no outcome
    /// changes, such as an object's type) to differ from `state`.
    pub fn goal_reachable(&self, goal: &[GLit], state: &State) -> bool {
        let mut changeable = vec![false; self.grounding.atoms.len()];
        for (atom, _) in self.grounding.outcome_literals() {
            changeable[atom] = true;
        }
        let holds = |(atom, positive): GLit| state.holds(self.grounding.atoms[atom]) == positive;
        let feasible = |i: &Instance| i.pre.iter().all(|&l| changeable[l.0] || holds(l));
        goal.iter().all(|&lit| {
            holds(lit)
                || self.grounding.actions.iter().any(|a| {
                    a.instances.iter().any(|i| {
                        feasible(i)
                            && i.outcomes
                                .iter()
                                .any(|(p, ch)| *p > 0.0 && ch.contains(&lit))
                    })
                })
        })
    }
}
