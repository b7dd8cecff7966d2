//! Plans and what they are worth: a sequence's steps and its discounted expected
//! reward under the propagated belief, which every planner ranks its candidates by.

use super::belief::Belief;
use super::ground::{GLit, Grounding};

/// One planned step: the ground action, the probability that one of its rules applies,
/// and the probability of the goal after it.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// The ground action's index in [`Grounding::actions`].
    pub action: usize,
    /// The probability that one of the action's rules applies before it.
    pub applies: f64,
    /// The goal's probability after the step.
    pub goal: f64,
}

/// A planned sequence and its discounted expected reward.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The best sequence up to its last step that raises the goal's probability.
    pub steps: Vec<Step>,
    /// `sum_t discount^(t-1) P_t(goal)` over the horizon, `P_t` persisting after the last step.
    pub value: f64,
}

/// `P(goal)` under the belief: the product of the goal literals' marginals.
pub fn goal_probability(b: &Belief, goal: &[GLit]) -> f64 {
    b.all(goal)
}

/// The value of a fixed sequence over `horizon` steps, the goal's probability after the
/// sequence taken to persist for the steps that remain, and its steps.
pub fn evaluate(
    g: &Grounding,
    start: &Belief,
    goal: &[GLit],
    seq: &[usize],
    discount: f64,
    horizon: usize,
) -> Plan {
    let mut b = start.clone();
    let mut value = 0.0;
    let mut weight = 1.0;
    let mut steps = Vec::with_capacity(seq.len());
    let mut pg = goal_probability(start, goal);
    for &a in seq {
        let applies = b.applies(&g.actions[a]);
        b = b.step(&g.actions[a]);
        pg = goal_probability(&b, goal);
        value += weight * pg;
        weight *= discount;
        steps.push(Step {
            action: a,
            applies,
            goal: pg,
        });
    }
    for _ in seq.len()..horizon {
        value += weight * pg;
        weight *= discount;
    }
    Plan { steps, value }
}
