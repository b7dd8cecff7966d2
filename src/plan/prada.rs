//! PRADA (Lang & Toussaint 2010): sample action sequences, each step's action drawn in
//! proportion to the probability that its rules apply in the propagated belief, and keep
//! the sequence of highest discounted expected reward; A-PRADA then drops the actions
//! that do not add to it.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::fx::FxMap;

use super::belief::Belief;
use super::ground::{GLit, Grounding};
use super::relevance::{Budget, bounded, relevant};
use super::value::{Plan, Step, evaluate, goal_probability};
use super::weigh::{Compiled, Stale, Weighed};

/// How a decision is searched for (`--planner`).
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum PlannerKind {
    /// PRADA over every ground action.
    #[default]
    Prada,
    /// PRADA over the ground actions that can matter to the goal
    /// ([`super::relevance::relevant`]), then over all of them if those reach nothing.
    Relevant,
    /// Depth-bounded expectimax over the relevant ground actions in the known state
    /// ([`super::relevance::bounded`]); PRADA over the relevant actions when the state
    /// is not known or the search exceeds its budget, then over all actions.
    Expectimax,
}

impl PlannerKind {
    /// Every planner, in the order `--planner` lists them.
    pub const ALL: [PlannerKind; 3] = [
        PlannerKind::Prada,
        PlannerKind::Relevant,
        PlannerKind::Expectimax,
    ];

    /// The name `--planner` takes.
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Prada => "prada",
            PlannerKind::Relevant => "relevant",
            PlannerKind::Expectimax => "expectimax",
        }
    }

    /// The planner `--planner NAME` names.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// PRADA's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PradaParams {
    /// The reward's discount per step.
    pub discount: f64,
    /// How many steps a sampled sequence has.
    pub horizon: usize,
    /// How many sequences are sampled.
    pub samples: usize,
    /// The sampler's seed.
    pub seed: u64,
    /// A-PRADA: shorten the best sequence by dropping actions that do not add value.
    pub shorten: bool,
    /// How the decision is searched for.
    pub planner: PlannerKind,
}

impl Default for PradaParams {
    fn default() -> Self {
        PradaParams {
            discount: 0.95,
            horizon: 5,
            samples: 500,
            seed: 0,
            shorten: false,
            planner: PlannerKind::default(),
        }
    }
}

/// Plans from `start` towards `goal` with `params.planner`. Deterministic for a seed.
pub fn plan(g: &Grounding, start: &Belief, goal: &[GLit], params: &PradaParams) -> Plan {
    let empty = Plan {
        steps: Vec::new(),
        value: 0.0,
    };
    if g.actions.is_empty() || params.horizon == 0 {
        return empty;
    }
    // Only what can matter from `start` (bit-identical probabilities, fewer instances).
    let live = g.live(&start.0);
    let g = &live;
    let all: Vec<usize> = (0..g.actions.len()).collect();
    let relevant_actions = || -> Vec<usize> {
        let mask = relevant(g, start, goal);
        all.iter().copied().filter(|&a| mask[a]).collect()
    };
    let over = |actions: &[usize]| -> Plan {
        if actions.is_empty() {
            return empty.clone();
        }
        sample(g, start, goal, params, actions)
    };
    let or_all = |p: Plan| -> Plan { if p.steps.is_empty() { over(&all) } else { p } };
    match params.planner {
        PlannerKind::Prada => over(&all),
        PlannerKind::Relevant => or_all(over(&relevant_actions())),
        PlannerKind::Expectimax => {
            let actions = relevant_actions();
            let exact = bounded(
                g,
                start,
                goal,
                &actions,
                params.horizon,
                params.discount,
                Budget::default(),
            );
            match exact {
                Some(p) if !p.steps.is_empty() => p,
                Some(_) => or_all(empty.clone()),
                None => or_all(over(&actions)),
            }
        }
    }
}

/// PRADA's sampling over the ground actions `actions` (ascending indices of `g`).
fn sample(
    g: &Grounding,
    start: &Belief,
    goal: &[GLit],
    params: &PradaParams,
    actions: &[usize],
) -> Plan {
    sample_keeping(g, start, goal, params, actions, KEPT_VALUES)
}

/// Kept beliefs keep their lists' and instances' probabilities while at most this many
/// such values are kept in all (64 MiB); beyond, only their weights, and a sample that
/// goes on from one weighs it afresh (the same bits, more work). The learned kitchen
/// model keeps at most about 1.7 million (573 beliefs of 2,976 values).
const KEPT_VALUES: usize = 8 << 20;

/// [`sample`], keeping at most `budget` probabilities of lists and instances.
fn sample_keeping(
    g: &Grounding,
    start: &Belief,
    goal: &[GLit],
    params: &PradaParams,
    actions: &[usize],
    budget: usize,
) -> Plan {
    let n = g.actions.len();
    let mut best = Plan {
        steps: Vec::new(),
        value: 0.0,
    };
    let mut allowed = vec![false; n];
    actions.iter().for_each(|&a| allowed[a] = true);
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    // The first step's weights are the same for every sample; after a step only what
    // reads an atom whose marginal changed is weighed again (`weigh`), and the belief and
    // weights after a short prefix (shared by many samples) are kept.
    let compiled = Compiled::new(g, start.0.len(), &allowed);
    let mut nodes = vec![(start.clone(), Weighed::new(g, &compiled, start))];
    let mut memo: FxMap<Vec<usize>, usize> = FxMap::default();
    let mut cur = nodes[0].1.clone();
    let mut kept_values = 0;
    let mut stale = Stale::new(&compiled);
    for _ in 0..params.samples.max(1) {
        let mut b = start.clone();
        // The weights of `b`: a kept node's, or `cur`'s when `None`.
        let mut at = Some(0);
        let mut value = 0.0;
        let mut weight = 1.0;
        let mut steps: Vec<Step> = Vec::with_capacity(params.horizon);
        let mut prefix: Vec<usize> = Vec::with_capacity(params.horizon);
        for t in 0..params.horizon {
            let weights = match at {
                Some(k) => &nodes[k].1.weights,
                None => &cur.weights,
            };
            let a = draw(weights, actions, &mut rng);
            let applies = weights[a];
            prefix.push(a);
            let last = t + 1 == params.horizon;
            let kept = prefix.len() <= MEMO_DEPTH && !last;
            let next = match kept.then(|| memo.get(&prefix).copied()).flatten() {
                Some(k) => {
                    at = Some(k);
                    nodes[k].0.clone()
                }
                None => {
                    let next = b.step(&g.actions[a]);
                    if !last {
                        if let Some(k) = at.take() {
                            let (belief, weighed) = &nodes[k];
                            match weighed.is_whole() {
                                true => cur.copy_from(weighed),
                                false => cur = Weighed::new(g, &compiled, belief),
                            }
                        }
                        cur.reweigh(g, &compiled, &b, &next, &mut stale);
                        if kept {
                            memo.insert(prefix.clone(), nodes.len());
                            let whole = kept_values + cur.values() <= budget;
                            kept_values += if whole { cur.values() } else { 0 };
                            let node = if whole {
                                cur.clone()
                            } else {
                                cur.weights_only()
                            };
                            nodes.push((next.clone(), node));
                        }
                    }
                    next
                }
            };
            let pg = goal_probability(&next, goal);
            value += weight * pg;
            weight *= params.discount;
            steps.push(Step {
                action: a,
                applies,
                goal: pg,
            });
            b = next;
        }
        if value > best.value + 1e-12 {
            best = Plan { steps, value };
        }
    }
    // Report the sequence up to the last step that raises P(goal); the value still counts
    // the whole horizon (the goal's probability persisting after it).
    let mut last_gain = None;
    let mut prev = goal_probability(start, goal);
    for (i, s) in best.steps.iter().enumerate() {
        if s.goal > prev + 1e-12 {
            last_gain = Some(i);
        }
        prev = prev.max(s.goal);
    }
    best.steps.truncate(last_gain.map_or(0, |i| i + 1));
    if !best.steps.is_empty() {
        let seq: Vec<usize> = best.steps.iter().map(|s| s.action).collect();
        best = evaluate(g, start, goal, &seq, params.discount, params.horizon);
    }
    if params.shorten {
        best = shorten(g, start, goal, best, params.discount, params.horizon);
    }
    best
}

/// Prefixes of at most this many actions keep their belief and weights.
const MEMO_DEPTH: usize = 2;

/// A-PRADA: repeatedly drop the action whose removal lowers the value least, while the
/// value does not fall.
fn shorten(
    g: &Grounding,
    start: &Belief,
    goal: &[GLit],
    mut best: Plan,
    discount: f64,
    horizon: usize,
) -> Plan {
    loop {
        let seq: Vec<usize> = best.steps.iter().map(|s| s.action).collect();
        let mut improved = None;
        for i in 0..seq.len() {
            let mut shorter = seq.clone();
            shorter.remove(i);
            let p = evaluate(g, start, goal, &shorter, discount, horizon);
            if p.value >= best.value - 1e-12
                && improved.as_ref().is_none_or(|q: &Plan| p.value > q.value)
            {
                improved = Some(p);
            }
        }
        match improved {
            Some(p) if !p.steps.is_empty() => best = p,
            _ => return best,
        }
    }
}

/// An index drawn in proportion to `weights`; uniform over `actions` (where every other
/// weight is 0) when all are zero.
fn draw(weights: &[f64], actions: &[usize], rng: &mut ChaCha8Rng) -> usize {
    let total: f64 = weights.iter().sum();
    if total <= 0.0 {
        if actions.len() == weights.len() {
            return rng.random_range(0..weights.len());
        }
        return actions[rng.random_range(0..actions.len())];
    }
    let mut x = rng.random::<f64>() * total;
    for (i, &w) in weights.iter().enumerate() {
        if x < w {
            return i;
        }
        x -= w;
    }
    weights.iter().rposition(|&w| w > 0.0).unwrap_or(0)
}

#[cfg(test)]
#[allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]
mod tests {
    use super::*;

    /// The kept beliefs' budget changes the work, never the plan: with no budget (every
    /// sample that goes on from a kept belief weighs it afresh) PRADA returns the plan
    /// of the default budget, bit for bit, from every task of two scenes.
    #[test]
    fn the_kept_beliefs_budget_leaves_plans_alone() {
        let mut plans = 0;
        for (fixture, scenario) in [
            ("benches/fixtures/latches-learned-k9.rules", "latches"),
            ("tests/fixtures/rules/kitchen-hand.rules", "kitchen"),
        ] {
            let (mut planner, scene, scenario) = crate::plan::fixture_planner(fixture, scenario);
            for task in &scenario.tasks {
                let world = scene
                    .world(scene.config_index(&task.from.node).unwrap())
                    .unwrap();
                let state = planner
                    .state(&crate::sim::relational_state(&world))
                    .unwrap();
                let start = planner.belief(&state);
                let (goal, _) = planner.goal(&task.goal).unwrap();
                let live = planner.grounding.live(&start.0);
                let all: Vec<usize> = (0..live.actions.len()).collect();
                let params = PradaParams {
                    samples: 200,
                    seed: 3,
                    ..PradaParams::default()
                };
                let whole = sample_keeping(&live, &start, &goal, &params, &all, KEPT_VALUES);
                let none = sample_keeping(&live, &start, &goal, &params, &all, 0);
                assert_eq!(whole.steps.len(), none.steps.len());
                for (x, y) in whole.steps.iter().zip(&none.steps) {
                    assert_eq!(x.action, y.action);
                    assert_eq!(x.applies.to_bits(), y.applies.to_bits());
                    assert_eq!(x.goal.to_bits(), y.goal.to_bits());
                }
                assert_eq!(whole.value.to_bits(), none.value.to_bits());
                plans += usize::from(!whole.steps.is_empty());
            }
        }
        // Some of the compared plans do something.
        assert!(plans > 0);
    }
}
