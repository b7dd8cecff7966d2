//! The furniture scenes of `domains/furniture/*.scenario`, loaded as a user would, and
//! small helpers to run one action.

#![allow(
    dead_code,
    clippy::panic,
    clippy::unwrap_used,
    reason = "test helpers fail loudly"
)]

use std::path::PathBuf;

use capel::sim::{Scene, Trace, execute};
use capel::syntax::ast::Scenario;
use rand::SeedableRng;

pub fn scenario_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("domains/furniture")
        .join(format!("{name}.scenario"))
}

pub fn scenario(name: &str) -> Scenario {
    match capel::load::load_scenario(&scenario_path(name), None) {
        Ok((s, _, _)) => s,
        Err(e) => panic!("{name}: {:?}", miette::Report::new(e)),
    }
}

pub fn scene(name: &str) -> Scene {
    match Scene::load(&scenario(name), &scenario_path(name)) {
        Ok(s) => s,
        Err(e) => panic!("{name} scene: {:?}", miette::Report::new(e)),
    }
}

pub fn box_handle() -> Scene {
    scene("box-handle")
}

pub fn latches() -> Scene {
    scene("latches")
}

pub fn kitchen() -> Scene {
    scene("kitchen")
}

/// Experiences collected in a shipped scene, interned against its domain, with what
/// CAPEL learns from them.
pub struct Collected {
    pub domain: capel::syntax::ast::Domain,
    /// The records as collected, in order.
    pub experiences: Vec<capel::experience::Experience>,
    pub symbols: capel::logic::Symbols,
    pub examples: Vec<capel::logic::Example>,
    pub directions: Vec<[f64; 3]>,
    pub types: Vec<capel::logic::PredId>,
    pub action: capel::logic::ActionId,
}

/// `n` experiences of scene `name` collected with `seed`, as a user's `capel collect`.
pub fn collected(name: &str, n: u64, seed: u64) -> Collected {
    let (scenario, domain, _) = capel::load::load_scenario(&scenario_path(name), None).unwrap();
    let scene = Scene::load(&scenario, &scenario_path(name)).unwrap();
    let data = capel::sim::collect(&scene, n, seed).unwrap().experiences;
    let mut symbols = capel::logic::Symbols::from_domain(&domain).unwrap();
    let examples = data
        .iter()
        .map(|e| capel::experience::to_example(e, &mut symbols).unwrap())
        .collect();
    let types = domain
        .types
        .iter()
        .map(|t| symbols.predicate(&t.node).unwrap())
        .collect();
    let action = symbols.action("push").unwrap();
    Collected {
        domain,
        directions: data.iter().map(|e| e.direction).collect(),
        experiences: data,
        symbols,
        examples,
        types,
        action,
    }
}

impl Collected {
    /// CAPEL's input over these experiences.
    pub fn input(&self) -> capel::cluster::Input<'_> {
        capel::cluster::Input::new(
            &self.examples,
            &self.directions,
            &self.symbols,
            self.action,
            &self.types,
        )
    }
}

/// Runs one action without direction noise from configuration `config`.
pub fn act(scene: &Scene, config: &str, object: &str, dir: [f64; 3]) -> Trace {
    let mut settings = scene.settings.clone();
    settings.noise_deg = 0.0;
    let c = scene.config_index(config).unwrap();
    let o = scene.object_index(object).unwrap();
    let mut world = scene.world(c).unwrap();
    let mut rng = rand_chacha::ChaCha12Rng::seed_from_u64(7);
    execute(
        &mut world,
        o,
        nalgebra::Vector3::new(dir[0], dir[1], dir[2]),
        &settings,
        &mut rng,
    )
    .unwrap()
}

pub fn has(atoms: &[String], atom: &str) -> bool {
    atoms.iter().any(|a| a == atom)
}

/// The hand-written box-handle model (directions picked by hand and checked in the
/// simulator) with its domain, and the box-handle scenario and scene it plans in.
pub struct HandModel {
    pub model: capel::syntax::ast::Model,
    pub domain: capel::syntax::ast::Domain,
    pub scenario: Scenario,
    pub scene: Scene,
}

pub fn box_handle_hand_model() -> HandModel {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/rules/box-handle-hand.rules");
    let (model, domain) = match capel::load::load_model(&path, None) {
        Ok(md) => md,
        Err(e) => panic!("hand model: {:?}", miette::Report::new(e)),
    };
    HandModel {
        model,
        domain,
        scenario: scenario("box-handle"),
        scene: box_handle(),
    }
}
