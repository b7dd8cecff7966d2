//! PRADA's sampling weights, kept up to date along a sampled sequence.
//!
//! An action's weight ([`Belief::applies`]) is a function of its instances'
//! probabilities ([`Belief::instance_probability`]), and an instance's is a product over
//! literal lists: its context, and one exclusivity test per other candidate of each
//! deictic reference. Across the ground actions of a learned model those lists repeat:
//! the learned kitchen model's 16,762 exclusivity tests are 61 distinct lists. So the
//! weights are compiled once per decision into distinct lists, the instances that use
//! them and the actions those belong to. After a step only the lists that read an atom
//! whose marginal changed are evaluated again, then the instances that use a list whose
//! value changed, then the actions of the instances whose probability changed. Each
//! value is computed by the same arithmetic in the same order as [`Belief::applies`]
//! does afresh, so the weights are bit-identical to it.

use crate::fx::FxMap;

use super::belief::{Belief, applies_given};
use super::ground::{GLit, Grounding};

/// The allowed ground actions' instances over their distinct literal lists.
pub(super) struct Compiled {
    /// The distinct literal lists: contexts and exclusivity tests.
    lists: Vec<Vec<GLit>>,
    /// For every atom, the lists that read it.
    readers: Vec<Vec<usize>>,
    /// For every list, the instances (numbered flat) that use it.
    users: Vec<Vec<usize>>,
    /// For every instance, its action.
    action: Vec<usize>,
    /// For every instance, its context's list.
    pre: Vec<usize>,
    /// Instance `i`'s exclusivity tests are `tests[test_start[i]..test_start[i + 1]]`.
    test_start: Vec<usize>,
    tests: Vec<usize>,
    /// Action `a`'s instances are numbered `offsets[a]..offsets[a + 1]`.
    offsets: Vec<usize>,
}

impl Compiled {
    /// Compiles the instances of the `allowed` actions of `g`, over `atoms` atoms.
    pub(super) fn new(g: &Grounding, atoms: usize, allowed: &[bool]) -> Self {
        let mut c = Compiled {
            lists: Vec::new(),
            readers: vec![Vec::new(); atoms],
            users: Vec::new(),
            action: Vec::new(),
            pre: Vec::new(),
            test_start: vec![0],
            tests: Vec::new(),
            offsets: Vec::with_capacity(g.actions.len() + 1),
        };
        let mut ids: FxMap<&[GLit], usize> = FxMap::default();
        for (a, ground) in g.actions.iter().enumerate() {
            c.offsets.push(c.action.len());
            if !allowed[a] {
                continue;
            }
            for inst in &ground.instances {
                let i = c.action.len();
                c.action.push(a);
                let pre = c.list(&mut ids, &inst.pre, i);
                c.pre.push(pre);
                for test in &inst.exclusive {
                    let l = c.list(&mut ids, test, i);
                    c.tests.push(l);
                }
                c.test_start.push(c.tests.len());
            }
        }
        c.offsets.push(c.action.len());
        c
    }

    /// The id of `lits` (added when new), with instance `i` among its users.
    fn list<'g>(
        &mut self,
        ids: &mut FxMap<&'g [GLit], usize>,
        lits: &'g [GLit],
        i: usize,
    ) -> usize {
        let id = *ids.entry(lits).or_insert_with(|| {
            let id = self.lists.len();
            self.lists.push(lits.to_vec());
            self.users.push(Vec::new());
            for &(atom, _) in lits {
                if let Some(list) = self.readers.get_mut(atom)
                    && list.last() != Some(&id)
                {
                    list.push(id);
                }
            }
            id
        });
        if self.users[id].last() != Some(&i) {
            self.users[id].push(i);
        }
        id
    }

    /// How many instances there are.
    fn instances(&self) -> usize {
        self.action.len()
    }

    /// Instance `i`'s probability from its lists' values: as
    /// [`Belief::instance_probability`] computes it.
    fn instance(&self, lists: &[f64], i: usize) -> f64 {
        let mut q = lists[self.pre[i]];
        for &t in &self.tests[self.test_start[i]..self.test_start[i + 1]] {
            if q == 0.0 {
                break;
            }
            q *= 1.0 - lists[t];
        }
        q
    }
}

/// One belief as the sampler weighs it: every list's probability ([`Belief::all`]),
/// every instance's, and every action's weight (0 for an action not allowed).
#[derive(Clone)]
pub(super) struct Weighed {
    /// False when it holds the weights alone ([`Weighed::weights_only`]).
    whole: bool,
    lists: Vec<f64>,
    instances: Vec<f64>,
    /// The actions' weights, by ground action.
    pub(super) weights: Vec<f64>,
}

/// What a step made stale, with buffers for the reweighing.
pub(super) struct Stale {
    lists: Vec<bool>,
    instances: Vec<bool>,
    actions: Vec<bool>,
    stale_lists: Vec<usize>,
    stale_instances: Vec<usize>,
    others: Vec<f64>,
}

impl Stale {
    pub(super) fn new(c: &Compiled) -> Self {
        Stale {
            lists: vec![false; c.lists.len()],
            instances: vec![false; c.instances()],
            actions: vec![false; c.offsets.len() - 1],
            stale_lists: Vec::new(),
            stale_instances: Vec::new(),
            others: Vec::new(),
        }
    }
}

impl Weighed {
    /// Weighs every allowed action of `g` in `b`.
    pub(super) fn new(g: &Grounding, c: &Compiled, b: &Belief) -> Self {
        let lists: Vec<f64> = c.lists.iter().map(|l| b.all(l)).collect();
        let instances: Vec<f64> = (0..c.instances()).map(|i| c.instance(&lists, i)).collect();
        let mut w = Weighed {
            whole: true,
            lists,
            instances,
            weights: vec![0.0; g.actions.len()],
        };
        let mut others = Vec::new();
        for a in 0..g.actions.len() {
            w.weigh_action(g, c, a, &mut others);
        }
        w
    }

    fn weigh_action(&mut self, g: &Grounding, c: &Compiled, a: usize, others: &mut Vec<f64>) {
        let (from, to) = (c.offsets[a], c.offsets[a + 1]);
        if from < to {
            self.weights[a] = applies_given(&g.actions[a], &self.instances[from..to], others);
        }
    }

    /// Whether it holds the lists' and instances' probabilities, not only the weights.
    pub(super) fn is_whole(&self) -> bool {
        self.whole
    }

    /// How many probabilities of lists and instances it holds.
    pub(super) fn values(&self) -> usize {
        self.lists.len() + self.instances.len()
    }

    /// The weights alone.
    pub(super) fn weights_only(&self) -> Weighed {
        Weighed {
            whole: false,
            lists: Vec::new(),
            instances: Vec::new(),
            weights: self.weights.clone(),
        }
    }

    /// Becomes a copy of `other` (no allocation), which [`Weighed::is_whole`].
    pub(super) fn copy_from(&mut self, other: &Weighed) {
        self.lists.copy_from_slice(&other.lists);
        self.instances.copy_from_slice(&other.instances);
        self.weights.copy_from_slice(&other.weights);
    }

    /// From `before`'s weights to `after`'s: the lists that read an atom whose marginal
    /// changed, then the instances that use a list whose value changed, then the actions
    /// of the instances whose probability changed.
    pub(super) fn reweigh(
        &mut self,
        g: &Grounding,
        c: &Compiled,
        before: &Belief,
        after: &Belief,
        stale: &mut Stale,
    ) {
        for (atom, (x, y)) in before.0.iter().zip(&after.0).enumerate() {
            if x.to_bits() == y.to_bits() {
                continue;
            }
            for &l in &c.readers[atom] {
                if !std::mem::replace(&mut stale.lists[l], true) {
                    stale.stale_lists.push(l);
                }
            }
        }
        // A value whose bits did not change leaves what uses it as it was.
        for &l in &stale.stale_lists {
            stale.lists[l] = false;
            let value = after.all(&c.lists[l]);
            if value.to_bits() == self.lists[l].to_bits() {
                continue;
            }
            self.lists[l] = value;
            for &i in &c.users[l] {
                if !std::mem::replace(&mut stale.instances[i], true) {
                    stale.stale_instances.push(i);
                }
            }
        }
        stale.stale_lists.clear();
        for &i in &stale.stale_instances {
            stale.instances[i] = false;
            let q = c.instance(&self.lists, i);
            if q.to_bits() != self.instances[i].to_bits() {
                self.instances[i] = q;
                stale.actions[c.action[i]] = true;
            }
        }
        stale.stale_instances.clear();
        for a in 0..stale.actions.len() {
            if std::mem::take(&mut stale.actions[a]) {
                self.weigh_action(g, c, a, &mut stale.others);
            }
        }
    }
}

#[cfg(test)]
#[allow(
    clippy::unwrap_used,
    clippy::panic,
    reason = "test code: a failure should stop the run"
)]
mod tests {
    use rand::{Rng, SeedableRng};

    use super::*;

    /// Along random sequences from every configuration of a scene, with every action
    /// allowed and with a random half of them, the weights kept by [`Weighed::reweigh`]
    /// must be the bits [`Belief::applies`] gives afresh (0 for an action not allowed),
    /// on the full grounding and on the live one PRADA samples over.
    #[test]
    fn reweighing_gives_the_bits_of_weighing_afresh() {
        let mut shared_lists = 0;
        for (fixture, scenario) in [
            ("benches/fixtures/latches-learned-k9.rules", "latches"),
            ("benches/fixtures/kitchen-learned-k12.rules", "kitchen"),
            ("tests/fixtures/rules/kitchen-hand.rules", "kitchen"),
        ] {
            let (mut planner, scene, _) = crate::plan::fixture_planner(fixture, scenario);
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
            for config in 0..scene.configs.len() {
                let world = scene.world(config).unwrap();
                let state = planner
                    .state(&crate::sim::relational_state(&world))
                    .unwrap();
                let start = planner.belief(&state);
                let live = planner.grounding.live(&start.0);
                for g in [&planner.grounding, &live] {
                    let n = g.actions.len();
                    for half in [false, true] {
                        let allowed: Vec<bool> =
                            (0..n).map(|_| !half || rng.random_bool(0.5)).collect();
                        let c = Compiled::new(g, start.0.len(), &allowed);
                        let tests: usize = g
                            .actions
                            .iter()
                            .flat_map(|a| &a.instances)
                            .map(|i| i.exclusive.len() + 1)
                            .sum();
                        shared_lists += usize::from(c.lists.len() < tests);
                        let mut w = Weighed::new(g, &c, &start);
                        let mut stale = Stale::new(&c);
                        let mut b = start.clone();
                        for _ in 0..6 {
                            for (a, action) in g.actions.iter().enumerate() {
                                let fresh = if allowed[a] { b.applies(action) } else { 0.0 };
                                assert_eq!(w.weights[a].to_bits(), fresh.to_bits(), "{fixture}");
                            }
                            let next = b.step(&g.actions[rng.random_range(0..n)]);
                            w.reweigh(g, &c, &b, &next, &mut stale);
                            b = next;
                        }
                    }
                }
            }
        }
        // The lists are shared across instances: the compiled form is not a copy.
        assert!(shared_lists > 0);
    }
}
