//! Scene loading: a checked scenario's [`ScenarioBinding`] becomes one rapier world with the
//! scenario's objects, mechanisms and static relations ([`Scene`]); each named
//! configuration is set and settled once, and [`Scene::world`] hands a copy of it
//! ([`World`]) to the controller.

use std::path::Path;

use rapier3d::prelude::*;

use super::controller::ActionSettings;
use super::error::SimError;
use super::mechanism::{BlockRule, LockRule};
pub use super::urdf::JointKind;
use super::urdf::{self, JointBinding};
use super::world::{Physics, World};
use crate::check::{BoundConfig, ScenarioBinding, bind};
use crate::load::CheckedScenario;
use crate::syntax::ast::{JointBound, Scenario};
use crate::syntax::{Diagnostics, Problem};

/// Seconds a configuration settles before anything acts on it.
pub const SETTLE_SECONDS: f64 = 0.5;

/// Time step of every simulation, seconds.
pub const TIME_STEP: f64 = 1.0 / 60.0;

/// A scenario object bound to a body of the world.
#[derive(Clone, Debug)]
pub struct SimObject {
    pub name: String,
    pub ty: String,
    pub graspable: bool,
    pub closed: Option<JointBound>,
    pub open: Option<JointBound>,
    /// Binding friction: extra joint friction per newton of force across the joint axis.
    pub binding: Option<f64>,
    /// A free body (its model was declared `:free`).
    pub free: bool,
    pub(crate) body: RigidBodyHandle,
    /// Where the robot grasps it: the centre of the link's colliders, in the link frame.
    pub(crate) grasp_local: Vector,
    pub(crate) joint: Option<JointBinding>,
}

impl SimObject {
    pub fn has_joint(&self) -> bool {
        self.joint.is_some()
    }
}

/// A scenario object in the simulator: its index in [`Scene::objects`], which keeps the
/// scenario's object order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ObjectId(pub usize);

impl ObjectId {
    /// The object's position in [`Scene::objects`] (and in the scenario's `:objects`).
    pub fn index(self) -> usize {
        self.0
    }
}

impl std::ops::Index<ObjectId> for Vec<SimObject> {
    type Output = SimObject;
    fn index(&self, id: ObjectId) -> &SimObject {
        &self[id.0]
    }
}

/// One joint a configuration sets: (object, position set, position after settling).
pub type SettledJoint = (ObjectId, f64, f64);

/// A settled configuration: its physics and the lock joints active in it.
#[derive(Clone)]
pub(crate) struct Prepared {
    pub physics: Physics,
    pub locks: Vec<Option<ImpulseJointHandle>>,
    pub steps: u64,
}

/// A loaded scenario: bodies, bound objects, mechanisms and settled configurations.
pub struct Scene {
    pub name: String,
    pub objects: Vec<SimObject>,
    /// Names of the configurations, in scenario order.
    pub configs: Vec<String>,
    /// Defaults of the action controller, from the scenario's `:collect`.
    pub settings: ActionSettings,
    /// Experiences to collect by default.
    pub experiences: u64,
    /// Dataset seed by default.
    pub seed: u64,
    /// The probability that an experience continues from the previous one's end state.
    pub chain: f64,
    /// Static relations between objects, `(pred args...)` by object index: `partOf`
    /// derived from the URDF trees, then the scenario's `(:relations ...)`.
    pub relations: Vec<(String, Vec<ObjectId>)>,
    /// Per configuration: every joint it sets, as (object, position set, position after
    /// settling).
    pub settled: Vec<Vec<SettledJoint>>,
    pub(crate) locks: Vec<LockRule>,
    pub(crate) blocks: Vec<BlockRule>,
    pub(crate) params: IntegrationParameters,
    /// The ground plane's collider (not part of any object).
    pub(crate) ground: ColliderHandle,
    prepared: Vec<Prepared>,
}

impl Scene {
    /// Builds the world of a checked scenario and settles every configuration.
    pub fn new(checked: &CheckedScenario) -> Result<Scene, SimError> {
        Scene::build(&checked.scenario, &checked.binding)
    }

    /// Binds `scenario` (whose URDF paths are relative to `scenario_path`'s directory) to
    /// its URDF files, then builds it as [`Scene::new`] does. Prefer [`Scene::new`] with a
    /// scenario from [`crate::load::checked_scenario`], which reads the URDF files once.
    pub fn load(scenario: &Scenario, scenario_path: &Path) -> Result<Scene, SimError> {
        let binding = bind(scenario, scenario_path)
            .map_err(|problems| SimError::Binding(Diagnostics::new(problems)))?;
        Scene::build(scenario, &binding)
    }

    /// Builds the world of `scenario` from its binding and settles every configuration.
    pub fn build(scenario: &Scenario, binding: &ScenarioBinding) -> Result<Scene, SimError> {
        if binding.objects.len() != scenario.objects.len() {
            return Err(SimError::Binding(Diagnostics::from(
                Problem::error(
                    "capel::internal",
                    "the binding is not of this scenario",
                    scenario.name.span,
                )
                .help(
                    "bind the scenario with `check::bind` or load it with `load::checked_scenario`",
                ),
            )));
        }
        let mut physics = Physics::new();
        let ground_body = physics
            .bodies
            .insert(RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, -0.05)));
        let ground = physics.colliders.insert_with_parent(
            ColliderBuilder::cuboid(5.0, 5.0, 0.05).friction(0.5),
            ground_body,
            &mut physics.bodies,
        );
        let inserted = urdf::insert_models(binding, &mut physics);

        let mut objects = Vec::new();
        for (i, o) in scenario.objects.iter().enumerate() {
            let (body, joint): (RigidBodyHandle, Option<JointBinding>) =
                urdf::bind_object(binding, &inserted, i, &physics)?;
            objects.push(SimObject {
                name: o.name.node.clone(),
                ty: o.ty.node.clone(),
                graspable: o.graspable,
                closed: o.closed.as_ref().map(|b| b.node),
                open: o.open.as_ref().map(|b| b.node),
                binding: o.binding.as_ref().map(|b| b.get()),
                free: binding.model_of(i).free,
                body,
                grasp_local: urdf::grasp_point(&physics, body),
                joint,
            });
        }

        let ids = |args: &[usize]| args.iter().copied().map(ObjectId).collect::<Vec<_>>();
        let mut relations: Vec<(String, Vec<ObjectId>)> = binding
            .part_of()
            .into_iter()
            .map(|(p, args)| (p, ids(&args)))
            .collect();
        for (p, args) in &binding.relations {
            let rel = (p.clone(), ids(args));
            if !relations.contains(&rel) {
                relations.push(rel);
            }
        }
        let locks = binding
            .locks
            .iter()
            .map(|l| LockRule {
                object: ObjectId(l.object),
                condition: l
                    .condition
                    .iter()
                    .map(|(positive, pred, o)| (*positive, pred.clone(), ObjectId(*o)))
                    .collect(),
            })
            .collect();
        let blocks = binding
            .blocks
            .iter()
            .map(|b| BlockRule {
                blocker: ObjectId(b.blocker),
                blocked: ObjectId(b.blocked),
                min: b.min,
                max: b.max,
            })
            .collect();

        let settings = ActionSettings::from_plan(scenario.collect.as_ref());
        let experiences = scenario
            .collect
            .as_ref()
            .and_then(|c| c.experiences.as_ref())
            .map_or(500, |n| n.node);
        let seed = scenario
            .collect
            .as_ref()
            .and_then(|c| c.seed.as_ref())
            .map_or(1, |n| n.node);
        let chain = scenario
            .collect
            .as_ref()
            .and_then(|c| c.chain.as_ref())
            .map_or(0.0, |p| p.get());
        let params = IntegrationParameters {
            dt: TIME_STEP as Real,
            ..IntegrationParameters::default()
        };
        let mut scene = Scene {
            name: scenario.name.node.clone(),
            objects,
            configs: binding.configs.iter().map(|c| c.name.clone()).collect(),
            settings,
            experiences,
            seed,
            chain,
            relations,
            settled: Vec::new(),
            locks,
            blocks,
            params,
            ground,
            prepared: Vec::new(),
        };

        let template = Prepared {
            physics,
            locks: vec![None; scene.locks.len()],
            steps: 0,
        };
        for c in &binding.configs {
            let (prepared, settled) = scene.settle_config(&template, c)?;
            scene.prepared.push(prepared);
            scene.settled.push(settled);
        }
        Ok(scene)
    }

    /// Sets configuration `c` on a copy of `template` and settles it: the settled physics
    /// and, per joint it sets, (object, position set, position after settling).
    fn settle_config(
        &self,
        template: &Prepared,
        c: &BoundConfig,
    ) -> Result<(Prepared, Vec<SettledJoint>), SimError> {
        let mut world = self.world_from(template);
        let mut set = Vec::new();
        for &(i, q) in &c.joints {
            world.set_joint_position(ObjectId(i), q)?;
            set.push((ObjectId(i), q));
        }
        for &(i, at) in &c.poses {
            world.set_position(ObjectId(i), at)?;
        }
        world.settle(SETTLE_SECONDS);
        let settled = set
            .into_iter()
            .map(|(i, q)| (i, q, world.joint_position(i).unwrap_or(f64::NAN)))
            .collect();
        let prepared = Prepared {
            physics: world.physics,
            locks: world.locks,
            steps: world.steps,
        };
        Ok((prepared, settled))
    }

    fn world_from(&self, p: &Prepared) -> World<'_> {
        World::start(self, p)
    }

    /// A fresh copy of configuration `config` (an index into [`Scene::configs`]), settled.
    pub fn world(&self, config: usize) -> Result<World<'_>, SimError> {
        let p = self
            .prepared
            .get(config)
            .ok_or_else(|| SimError::UnknownConfig {
                name: config.to_string(),
                scenario: self.name.clone(),
                known: self.configs.join(", "),
            })?;
        Ok(self.world_from(p))
    }

    /// The index of the configuration called `name`.
    pub fn config_index(&self, name: &str) -> Result<usize, SimError> {
        self.configs
            .iter()
            .position(|c| c == name)
            .ok_or_else(|| SimError::UnknownConfig {
                name: name.to_string(),
                scenario: self.name.clone(),
                known: self.configs.join(", "),
            })
    }

    /// The object called `name`.
    pub fn object_index(&self, name: &str) -> Result<ObjectId, SimError> {
        self.objects
            .iter()
            .position(|o| o.name == name)
            .map(ObjectId)
            .ok_or_else(|| SimError::UnknownObject {
                name: name.to_string(),
                scenario: self.name.clone(),
                known: self
                    .objects
                    .iter()
                    .map(|o| format!("`{}`", o.name))
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// Every object, in scenario order.
    pub fn object_ids(&self) -> impl Iterator<Item = ObjectId> + use<> {
        (0..self.objects.len()).map(ObjectId)
    }

    /// Every object with its id, in scenario order.
    pub fn objects_with_ids(&self) -> impl Iterator<Item = (ObjectId, &SimObject)> {
        self.objects
            .iter()
            .enumerate()
            .map(|(i, o)| (ObjectId(i), o))
    }

    /// The object with id `id`, if the scene has it.
    pub fn object(&self, id: ObjectId) -> Option<&SimObject> {
        self.objects.get(id.0)
    }

    /// The objects the robot may grasp.
    pub fn graspable(&self) -> Vec<ObjectId> {
        self.object_ids()
            .filter(|&i| self.objects[i].graspable)
            .collect()
    }
}
