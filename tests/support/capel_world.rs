//! Synthetic furniture worlds for CAPEL tests: mechanisms that respond to push
//! directions like the simulated ones, so the tests know the true actions.

#![allow(dead_code)]

use std::path::Path;

use capel::cluster::{self, Clustering, Input, Params, Strategy, V3, dot, normalise};
use capel::experience::{Experience, to_example};
use capel::logic::{Example, PredId, Symbols};
use capel::syntax::ast::Domain;
use capel::syntax::parse_domain;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub fn furniture() -> Domain {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/furniture/domain.capel");
    parse_domain(&std::fs::read_to_string(&path).unwrap(), "domain.capel").unwrap()
}

pub fn uniform(rng: &mut ChaCha8Rng) -> V3 {
    loop {
        let v: V3 = [
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        ];
        if dot(v, v) <= 1.0
            && let Some(n) = normalise(v)
        {
            return n;
        }
    }
}

/// A direction within `deg` degrees of `axis` (uniform over the cap).
pub fn near(rng: &mut ChaCha8Rng, axis: V3, deg: f64) -> V3 {
    loop {
        let v = uniform(rng);
        if dot(v, axis) >= deg.to_radians().cos() {
            return v;
        }
    }
}

pub fn angle_deg(a: V3, b: V3) -> f64 {
    dot(a, b).clamp(-1.0, 1.0).acos().to_degrees()
}

/// An experience of grasping `object` and pushing along `d`.
pub fn exp(object: &str, d: V3, before: &[&str], after: &[&str]) -> Experience {
    let atoms = |xs: &[&str]| xs.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    Experience {
        scenario: None,
        dataset_seed: None,
        index: None,
        action: None,
        object: object.to_string(),
        direction: d,
        executed_direction: None,
        before: atoms(before),
        after: atoms(after),
        joints_before: None,
        joints_after: None,
        termination: None,
        peak_force: None,
        extra: Default::default(),
    }
}

pub const LEFT: V3 = [0.0, 1.0, 0.0];
pub const RIGHT: V3 = [0.0, -1.0, 0.0];
pub const PULL: V3 = [1.0, 0.0, 0.0];

/// A box o4 blocks door o2 (a plane, grasped directly). Pushing the box within 35
/// degrees of +y or -y moves it out of the way (the same relational effect); pulling the
/// door within 35 degrees of +x opens it when it is not blocked. Half the box pushes and
/// door pulls are aimed near those directions, half are uniform on the sphere.
pub fn box_world(n: usize, seed: u64) -> Vec<Experience> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let cone = 35f64.to_radians().cos();
    (0..n)
        .map(|_| {
            let blocked = rng.random_bool(0.5);
            let mut before = vec!["(plane o2)", "(joint o2)", "(jointClosed o2)", "(box o4)"];
            if blocked {
                before.extend(["(blocked o2)", "(blocking o4)"]);
            }
            if rng.random_bool(0.5) {
                let d = match rng.random_range(0..3) {
                    0 => near(&mut rng, LEFT, 40.0),
                    1 => near(&mut rng, RIGHT, 40.0),
                    _ => uniform(&mut rng),
                };
                let moves = dot(d, LEFT) > cone || dot(d, RIGHT) > cone;
                let after: Vec<&str> = if blocked && moves {
                    before
                        .iter()
                        .copied()
                        .filter(|a| !a.starts_with("(block"))
                        .collect()
                } else {
                    before.clone()
                };
                exp("o4", d, &before, &after)
            } else {
                let d = if rng.random_bool(0.6) {
                    near(&mut rng, PULL, 40.0)
                } else {
                    uniform(&mut rng)
                };
                let after: Vec<&str> = if !blocked && dot(d, PULL) > cone {
                    vec!["(plane o2)", "(joint o2)", "(jointOpen o2)", "(box o4)"]
                } else {
                    before.clone()
                };
                exp("o2", d, &before, &after)
            }
        })
        .collect()
}

/// The axis of latch o4, 20 degrees from the door-pulling direction.
pub fn latch_axis() -> V3 {
    let a = 20f64.to_radians();
    [a.cos(), a.sin(), 0.0]
}

/// A door o2 locked by latch o4 and opened by knob o3. The latch opens only when pushed
/// within 8 degrees of its axis; the knob opens the unlocked door within 40 degrees of
/// +x. Most actions are aimed near +x, some uniformly.
pub fn latch_world(n: usize, seed: u64) -> Vec<Experience> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let axis = latch_axis();
    (0..n)
        .map(|_| {
            let locked = rng.random_bool(0.5);
            let latch = if locked {
                "(jointClosed o4)"
            } else {
                "(jointOpen o4)"
            };
            let base = [
                "(plane o2)",
                "(joint o2)",
                "(jointClosed o2)",
                "(knob o3)",
                "(latch1 o4)",
                "(joint o4)",
            ];
            let mut before: Vec<&str> = base.to_vec();
            before.push(latch);
            let d = if rng.random_bool(0.8) {
                near(&mut rng, PULL, 30.0)
            } else {
                uniform(&mut rng)
            };
            if rng.random_bool(0.5) {
                let after: Vec<&str> = if locked && dot(d, axis) > 8f64.to_radians().cos() {
                    base.iter().copied().chain(["(jointOpen o4)"]).collect()
                } else {
                    before.clone()
                };
                exp("o4", d, &before, &after)
            } else {
                let after: Vec<&str> = if !locked && dot(d, PULL) > 40f64.to_radians().cos() {
                    [
                        "(plane o2)",
                        "(joint o2)",
                        "(jointOpen o2)",
                        "(knob o3)",
                        "(latch1 o4)",
                        "(joint o4)",
                        "(jointOpen o4)",
                    ]
                    .to_vec()
                } else {
                    before.clone()
                };
                exp("o3", d, &before, &after)
            }
        })
        .collect()
}

/// Interned experiences, ready for clustering.
pub struct World {
    pub symbols: Symbols,
    pub examples: Vec<Example>,
    pub directions: Vec<V3>,
    pub types: Vec<PredId>,
    pub domain: Domain,
}

pub fn world(experiences: &[Experience]) -> World {
    let domain = furniture();
    let mut symbols = Symbols::from_domain(&domain).unwrap();
    let examples = experiences
        .iter()
        .map(|e| to_example(e, &mut symbols).unwrap())
        .collect();
    let types = domain
        .types
        .iter()
        .map(|t| symbols.predicate(&t.node).unwrap())
        .collect();
    World {
        symbols,
        examples,
        directions: experiences.iter().map(|e| e.direction).collect(),
        types,
        domain,
    }
}

impl World {
    pub fn run(&self, strategy: Strategy, params: &Params) -> Clustering {
        let input = self.input();
        cluster::run(&input, params, strategy)
    }

    pub fn input(&self) -> Input<'_> {
        let action = self.symbols.action("push").unwrap();
        Input::new(
            &self.examples,
            &self.directions,
            &self.symbols,
            action,
            &self.types,
        )
    }
}
