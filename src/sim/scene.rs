//! Scene assembly: a checked scenario's [`ScenarioBinding`] becomes one rapier world with
//! the scenario's objects, mechanisms and static relations ([`Scene`]), not yet settled.
//! `settle` sets and settles each configuration once (`Scene::new`), and `world` hands a
//! copy of one to the controller (`Scene::world`).

use rapier3d::prelude::*;

use super::error::SimError;
use super::mechanism::{BlockRule, LockRule};
use super::types::{ActionSettings, Physics, SceneObjectId, TIME_STEP};
use super::urdf::{self, JointBinding};
use crate::check::ScenarioBinding;
use crate::syntax::ast::{JointBound, Scenario};
use crate::syntax::{Diagnostics, Problem};

/// A scenario object bound to a body of the world.
#[derive(Clone, Debug)]
pub struct SimObject {
    /// The object's name in the scenario (`o2`).
    pub name: String,
    /// The object's type (`door`).
    pub ty: String,
    /// Whether the robot may grasp it.
    pub graspable: bool,
    /// The joint positions where `jointClosed` holds.
    pub closed: Option<JointBound>,
    /// The joint positions where `jointOpen` holds.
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
    /// Whether the object has a joint (`(joint o)` holds).
    pub fn has_joint(&self) -> bool {
        self.joint.is_some()
    }
}

impl std::ops::Index<SceneObjectId> for Vec<SimObject> {
    type Output = SimObject;
    fn index(&self, id: SceneObjectId) -> &SimObject {
        &self[id.0]
    }
}

/// One joint a configuration sets: (object, position set, position after settling).
pub type SettledJoint = (SceneObjectId, f64, f64);

/// A settled configuration: its physics and the lock joints active in it.
#[derive(Clone)]
pub(crate) struct Prepared {
    pub physics: Physics,
    pub locks: Vec<Option<ImpulseJointHandle>>,
    pub steps: u64,
}

/// A loaded scenario: bodies, bound objects, mechanisms and settled configurations.
pub struct Scene {
    /// The scenario's name.
    pub name: String,
    /// The scenario's objects, in scenario order (indexed by [`SceneObjectId`]).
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
    pub relations: Vec<(String, Vec<SceneObjectId>)>,
    /// Per configuration: every joint it sets, as (object, position set, position after
    /// settling).
    pub settled: Vec<Vec<SettledJoint>>,
    pub(crate) locks: Vec<LockRule>,
    pub(crate) blocks: Vec<BlockRule>,
    pub(crate) params: IntegrationParameters,
    /// The ground plane's collider (not part of any object).
    pub(crate) ground: ColliderHandle,
    /// Per configuration: its settled physics (filled by `settle`).
    pub(super) prepared: Vec<Prepared>,
}

impl Scene {
    /// The scene of `scenario` from its binding, with no configuration settled yet, and
    /// the physics every configuration starts from.
    pub(super) fn assemble(
        scenario: &Scenario,
        binding: &ScenarioBinding,
    ) -> Result<(Scene, Prepared), SimError> {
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
        let (physics, ground, objects) = insert_objects(scenario, binding)?;
        let collect = scenario.collect.as_ref();
        let params = IntegrationParameters {
            dt: TIME_STEP as Real,
            ..IntegrationParameters::default()
        };
        let scene = Scene {
            name: scenario.name.node.clone(),
            objects,
            configs: binding.configs.iter().map(|c| c.name.clone()).collect(),
            settings: ActionSettings::from_plan(collect),
            experiences: collect
                .and_then(|c| c.experiences.as_ref())
                .map_or(500, |n| n.node),
            seed: collect.and_then(|c| c.seed.as_ref()).map_or(1, |n| n.node),
            chain: collect
                .and_then(|c| c.chain.as_ref())
                .map_or(0.0, |p| p.get()),
            relations: relations(binding),
            settled: Vec::new(),
            locks: lock_rules(binding),
            blocks: block_rules(binding),
            params,
            ground,
            prepared: Vec::new(),
        };
        let template = Prepared {
            physics,
            locks: vec![None; scene.locks.len()],
            steps: 0,
        };
        Ok((scene, template))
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
    pub fn object_index(&self, name: &str) -> Result<SceneObjectId, SimError> {
        self.objects
            .iter()
            .position(|o| o.name == name)
            .map(SceneObjectId)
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
    pub fn object_ids(&self) -> impl Iterator<Item = SceneObjectId> + use<> {
        (0..self.objects.len()).map(SceneObjectId)
    }

    /// Every object with its id, in scenario order.
    pub fn objects_with_ids(&self) -> impl Iterator<Item = (SceneObjectId, &SimObject)> {
        self.objects
            .iter()
            .enumerate()
            .map(|(i, o)| (SceneObjectId(i), o))
    }

    /// The object with id `id`, if the scene has it.
    pub fn object(&self, id: SceneObjectId) -> Option<&SimObject> {
        self.objects.get(id.0)
    }

    /// The objects the robot may grasp.
    pub fn graspable(&self) -> Vec<SceneObjectId> {
        self.object_ids()
            .filter(|&i| self.objects[i].graspable)
            .collect()
    }
}

/// The ground and every model of `binding` in a new physics, and the scenario's objects
/// bound to their bodies.
fn insert_objects(
    scenario: &Scenario,
    binding: &ScenarioBinding,
) -> Result<(Physics, ColliderHandle, Vec<SimObject>), SimError> {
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
    Ok((physics, ground, objects))
}

/// `partOf` from the URDF trees, then the scenario's `(:relations ...)` not already among
/// them.
fn relations(binding: &ScenarioBinding) -> Vec<(String, Vec<SceneObjectId>)> {
    let ids = |args: &[usize]| args.iter().copied().map(SceneObjectId).collect::<Vec<_>>();
    let mut relations: Vec<(String, Vec<SceneObjectId>)> = binding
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
    relations
}

fn lock_rules(binding: &ScenarioBinding) -> Vec<LockRule> {
    binding
        .locks
        .iter()
        .map(|l| LockRule {
            object: SceneObjectId(l.object),
            condition: l
                .condition
                .iter()
                .map(|(positive, pred, o)| (*positive, pred.clone(), SceneObjectId(*o)))
                .collect(),
        })
        .collect()
}

fn block_rules(binding: &ScenarioBinding) -> Vec<BlockRule> {
    binding
        .blocks
        .iter()
        .map(|b| BlockRule {
            blocker: SceneObjectId(b.blocker),
            blocked: SceneObjectId(b.blocked),
            min: b.min,
            max: b.max,
        })
        .collect()
}
