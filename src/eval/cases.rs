//! The test cases of a scenario: the one-action changes the centroid and distribution
//! tests try to cause, and the task sequences of the planning test.

use crate::sim::{Scene, SimError, SimPredicate};
use crate::syntax::ast::{Conjunction, Scenario, Term};

/// One state change to cause with a single action.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Case {
    /// The scenario configuration the case starts from (an index into its `:configs`).
    pub config: usize,
    /// The atom that changes, as text (`"(jointOpen o2)"`).
    pub atom: String,
    /// Whether it becomes true (or false).
    pub becomes: bool,
}

/// One case of the centroid test and whether some centroid caused it (paper Fig. 4).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct CaseResult {
    /// `CONFIG: +(atom)` for an atom that becomes true, `CONFIG: -(atom)` for one that
    /// becomes false (`locked-blocked: -(blocked o2)`).
    pub case: String,
    /// Whether some centroid, executed, caused the change.
    pub success: bool,
}

/// The cases of the scenario, by configuration (see the module documentation).
pub fn cases(scene: &Scene) -> Result<Vec<Case>, SimError> {
    let mut out = Vec::new();
    for config in 0..scene.configs.len() {
        let world = scene.world(config)?;
        for (i, o) in scene.objects_with_ids() {
            let blocked = SimPredicate::Blocked.holds(&world, i);
            let case = |pred: SimPredicate, becomes: bool| Case {
                config,
                atom: format!("({} {})", pred.name(), o.name),
                becomes,
            };
            if o.has_joint() && !blocked {
                if SimPredicate::JointClosed.holds(&world, i) && !world.locked(i) {
                    out.push(case(SimPredicate::JointOpen, true));
                } else if SimPredicate::JointOpen.holds(&world, i) {
                    out.push(case(SimPredicate::JointClosed, true));
                }
            }
            if blocked {
                out.push(case(SimPredicate::Blocked, false));
            }
        }
    }
    Ok(out)
}

/// A case as [`CaseResult::case`] names it.
pub fn case_name(scene: &Scene, case: &Case) -> String {
    let config = scene.configs.get(case.config).map_or("?", String::as_str);
    let sign = if case.becomes { '+' } else { '-' };
    format!("{config}: {sign}{}", case.atom)
}

/// The joint a goal opens (`Some(("jointOpen", "o2"))`-style) or closes.
fn goal_joint(goal: &Conjunction, pred: SimPredicate) -> Option<String> {
    goal.literals.iter().find_map(|l| {
        (l.positive && l.atom.predicate.node == pred.name())
            .then(|| match l.atom.args.first() {
                Some(Term::Const(o)) => Some(o.node.clone()),
                _ => None,
            })
            .flatten()
    })
}

/// The planning test's task sequences, as indices into `scenario.tasks`.
pub fn task_sequences(scenario: &Scenario) -> Vec<Vec<usize>> {
    let mut used = vec![false; scenario.tasks.len()];
    let mut out = Vec::new();
    for (i, t) in scenario.tasks.iter().enumerate() {
        if used[i] {
            continue;
        }
        used[i] = true;
        let mut seq = vec![i];
        if let Some(o) = goal_joint(&t.goal, SimPredicate::JointOpen) {
            let partner = scenario.tasks.iter().enumerate().find(|(j, u)| {
                !used[*j]
                    && goal_joint(&u.goal, SimPredicate::JointClosed).as_deref() == Some(o.as_str())
            });
            if let Some((j, _)) = partner {
                used[j] = true;
                seq.push(j);
            }
        }
        out.push(seq);
    }
    out
}
