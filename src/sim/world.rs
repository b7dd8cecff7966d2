//! Step one of the simulator: a scenario's URDF models become one rapier world and its
//! objects are bound to links and joints ([`Scene`]); each named configuration is set and
//! settled once, and [`Scene::world`] hands a copy of it ([`World`]) to the controller.
//!
//! This module is the one place where capel's nalgebra geometry meets rapier's glam types.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot, urdf_rs};

use super::controller::ActionSettings;
use super::error::SimError;
use super::mechanism::{self, BlockRule, LockRule};
use crate::syntax::ast::{JointBound, Scenario};

/// Seconds a configuration settles before anything acts on it.
pub const SETTLE_SECONDS: f64 = 0.5;

/// Mass of the robot's hand, kilograms, and its rotational inertia, kg m^2.
const HAND_MASS: Real = 0.05;
const HAND_INERTIA: Real = 1e-4;

/// Time step of every simulation, seconds.
pub const TIME_STEP: f64 = 1.0 / 60.0;

pub(crate) fn to_glam(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as Real, v.y as Real, v.z as Real)
}

pub(crate) fn from_glam(v: Vector) -> Vector3<f64> {
    Vector3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

pub(crate) fn rotation_from_glam(q: Rotation) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(Quaternion::new(
        f64::from(q.w),
        f64::from(q.x),
        f64::from(q.y),
        f64::from(q.z),
    ))
}

/// How a bound object's joint moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    Revolute,
    Prismatic,
    Fixed,
}

/// The joint that moves an object's link relative to its parent link.
#[derive(Clone, Debug)]
pub(crate) struct JointBinding {
    pub kind: JointKind,
    /// The body of the parent link (what a lock holds the object to).
    pub parent: RigidBodyHandle,
    /// Index of the joint coordinate in rapier's spatial layout (0 = LinX, 3 = AngX).
    pub coord: usize,
    /// The joint axis in the object's link frame.
    pub axis_local: Vector,
    /// Dry friction of the joint from the URDF `<dynamics friction=..>`.
    pub base_friction: f64,
    /// The joint's travel `[lower, upper]` from the URDF `<limit>` (none if unlimited).
    pub limits: Option<[f64; 2]>,
}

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

/// Everything rapier steps, cloneable so that one settled configuration can start many
/// experiences.
#[derive(Clone)]
pub(crate) struct Physics {
    pub bodies: RigidBodySet,
    pub colliders: ColliderSet,
    pub impulse_joints: ImpulseJointSet,
    pub multibody_joints: MultibodyJointSet,
    pub islands: IslandManager,
    pub broad_phase: BroadPhaseBvh,
    pub narrow_phase: NarrowPhase,
    pub ccd: CCDSolver,
    pub soft_bodies: SoftBodySet,
}

impl Physics {
    fn new() -> Self {
        Physics {
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::default(),
            narrow_phase: NarrowPhase::new(),
            ccd: CCDSolver::new(),
            soft_bodies: SoftBodySet::default(),
        }
    }
}

/// A settled configuration: its physics and the lock joints active in it.
#[derive(Clone)]
struct Prepared {
    physics: Physics,
    locks: Vec<Option<ImpulseJointHandle>>,
    steps: u64,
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
    pub relations: Vec<(String, Vec<usize>)>,
    /// Per configuration: every joint it sets, as (object, position set, position after
    /// settling).
    pub settled: Vec<Vec<(usize, f64, f64)>>,
    pub(crate) locks: Vec<LockRule>,
    pub(crate) blocks: Vec<BlockRule>,
    pub(crate) params: IntegrationParameters,
    /// The ground plane's collider (not part of any object).
    pub(crate) ground: ColliderHandle,
    prepared: Vec<Prepared>,
}

/// A running simulation of one scene, started from one configuration.
pub struct World<'s> {
    pub(crate) scene: &'s Scene,
    pub(crate) physics: Physics,
    pipeline: PhysicsPipeline,
    pub(crate) locks: Vec<Option<ImpulseJointHandle>>,
    /// The force the robot applies this step: object index and world-frame force.
    pub(crate) applied: Option<(usize, Vector3<f64>)>,
    /// Per object: the fixed joint that holds a jammed latch (binding friction).
    pub(crate) jams: Vec<Option<ImpulseJointHandle>>,
    /// The robot's hand while it grasps: object, hand body, grasp joint.
    hand: Option<(usize, RigidBodyHandle, ImpulseJointHandle)>,
    /// Physics steps taken since the scene was built (settling included).
    pub steps: u64,
}

/// `(partOf a b)` for every object `a` whose link hangs, in its model's URDF tree, below
/// the link of object `b` with no other object's link between them.
fn part_of(
    scenario: &Scenario,
    models: &BTreeMap<String, LoadedModel>,
) -> Vec<(String, Vec<usize>)> {
    let mut out = Vec::new();
    for (a, o) in scenario.objects.iter().enumerate() {
        let Some(model) = models.get(&o.model.node) else {
            continue;
        };
        let owner = |link: &str| {
            scenario
                .objects
                .iter()
                .position(|p| p.model.node == o.model.node && p.link.node == link)
                .filter(|&b| b != a)
        };
        let mut link = o.link.node.as_str();
        // A URDF tree has fewer joints than links; the bound guards a malformed cycle.
        for _ in 0..=model.robot.joints.len() {
            let Some(j) = model.robot.joints.iter().find(|j| j.child.link == link) else {
                break;
            };
            link = j.parent.link.as_str();
            if let Some(b) = owner(link) {
                out.push(("partOf".to_string(), vec![a, b]));
                break;
            }
        }
    }
    out
}

struct LoadedModel {
    path: PathBuf,
    robot: urdf_rs::Robot,
    /// URDF link name -> body.
    links: BTreeMap<String, RigidBodyHandle>,
    free: bool,
}

impl Scene {
    /// Builds the world of `scenario`, whose URDF paths are relative to `scenario_path`'s
    /// directory, and settles every configuration.
    pub fn load(scenario: &Scenario, scenario_path: &Path) -> Result<Scene, SimError> {
        let base = scenario_path.parent().unwrap_or_else(|| Path::new("."));
        let mut physics = Physics::new();
        let ground_body = physics
            .bodies
            .insert(RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, -0.05)));
        let ground = physics.colliders.insert_with_parent(
            ColliderBuilder::cuboid(5.0, 5.0, 0.05).friction(0.5),
            ground_body,
            &mut physics.bodies,
        );

        let mut models: BTreeMap<String, LoadedModel> = BTreeMap::new();
        for m in &scenario.models {
            let path = normalize(&base.join(&m.urdf.node));
            let at = m.at.node;
            let shift = Pose::from_parts(
                Vector::new(
                    at[0].get() as Real,
                    at[1].get() as Real,
                    at[2].get() as Real,
                ),
                Rotation::from_rotation_z(m.yaw_deg.get().to_radians() as Real),
            );
            let options = UrdfLoaderOptions {
                make_roots_fixed: !m.free,
                shift,
                collider_blueprint: ColliderBuilder::default().density(0.0).friction(0.5),
                ..UrdfLoaderOptions::default()
            };
            let (urdf, robot) =
                UrdfRobot::from_file(&path, options, None).map_err(|e| SimError::Urdf {
                    path: path.clone(),
                    source: e.into(),
                })?;
            let link_names: Vec<String> = urdf
                .links
                .iter()
                .map(|l| robot.links[l.urdf_link_index].name.clone())
                .collect();
            let handles = if m.free {
                urdf.insert_using_impulse_joints(
                    &mut physics.bodies,
                    &mut physics.colliders,
                    &mut physics.impulse_joints,
                )
                .links
            } else {
                urdf.insert_using_multibody_joints(
                    &mut physics.bodies,
                    &mut physics.colliders,
                    &mut physics.multibody_joints,
                    UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
                )
                .links
            };
            let links = link_names
                .into_iter()
                .zip(handles.iter().map(|h| h.body))
                .collect();
            let loaded = LoadedModel {
                path,
                robot,
                links,
                free: m.free,
            };
            apply_joint_dynamics(&loaded, &mut physics);
            models.insert(m.name.node.clone(), loaded);
        }

        let mut objects = Vec::new();
        for o in &scenario.objects {
            let model = models
                .get(&o.model.node)
                .ok_or_else(|| SimError::UnknownModel {
                    object: o.name.node.clone(),
                    model: o.model.node.clone(),
                })?;
            let body = *model
                .links
                .get(&o.link.node)
                .ok_or_else(|| SimError::UnknownLink {
                    model: o.model.node.clone(),
                    link: o.link.node.clone(),
                    path: model.path.clone(),
                    known: model
                        .links
                        .keys()
                        .map(|k| format!("`{k}`"))
                        .collect::<Vec<_>>()
                        .join(", "),
                })?;
            let joint = match &o.joint {
                None => None,
                Some(j) => Some(bind_joint(
                    model,
                    &o.model.node,
                    &j.node,
                    &o.link.node,
                    body,
                    &physics,
                )?),
            };
            objects.push(SimObject {
                name: o.name.node.clone(),
                ty: o.ty.node.clone(),
                graspable: o.graspable,
                closed: o.closed.as_ref().map(|b| b.node),
                open: o.open.as_ref().map(|b| b.node),
                binding: o.binding.as_ref().map(|b| b.get()),
                free: model.free,
                body,
                grasp_local: grasp_point(&physics, body),
                joint,
            });
        }

        let index = |name: &str| -> Result<usize, SimError> {
            objects
                .iter()
                .position(|o| o.name == name)
                .ok_or_else(|| SimError::UnknownObject {
                    name: name.to_string(),
                    scenario: scenario.name.node.clone(),
                    known: objects
                        .iter()
                        .map(|o| format!("`{}`", o.name))
                        .collect::<Vec<_>>()
                        .join(", "),
                })
        };
        let mut relations = part_of(scenario, &models);
        for r in &scenario.relations {
            let args = r
                .atom
                .args
                .iter()
                .map(|t| index(&t.ident().node))
                .collect::<Result<Vec<_>, _>>()?;
            let rel = (r.atom.predicate.node.clone(), args);
            if !relations.contains(&rel) {
                relations.push(rel);
            }
        }
        let mut locks = Vec::new();
        for l in &scenario.locks {
            let object = index(&l.object.node)?;
            if objects[object].joint.is_none() {
                return Err(SimError::NoJoint {
                    object: l.object.node.clone(),
                });
            }
            let mut condition = Vec::new();
            for lit in &l.condition.literals {
                let arg = lit
                    .atom
                    .args
                    .first()
                    .map(|t| t.ident().node.clone())
                    .unwrap_or_default();
                condition.push((lit.positive, lit.atom.predicate.node.clone(), index(&arg)?));
            }
            locks.push(LockRule { object, condition });
        }
        let mut blocks = Vec::new();
        for b in &scenario.blocks {
            let r = b.region.node;
            let v = |p: [crate::syntax::Real; 3]| Vector3::new(p[0].get(), p[1].get(), p[2].get());
            blocks.push(BlockRule {
                blocker: index(&b.blocker.node)?,
                blocked: index(&b.blocked.node)?,
                min: v(r[0]).inf(&v(r[1])),
                max: v(r[0]).sup(&v(r[1])),
            });
        }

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
            configs: scenario
                .configs
                .iter()
                .map(|c| c.name.node.clone())
                .collect(),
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
        let mut prepared = Vec::new();
        let mut settled = Vec::new();
        for c in &scenario.configs {
            let mut world = scene.world_from(&template);
            let mut set = Vec::new();
            for j in &c.joints {
                let i = scene.object_index(&j.object.node)?;
                world.set_joint_position(i, j.position.get())?;
                set.push((i, j.position.get()));
            }
            for p in &c.poses {
                let i = scene.object_index(&p.object.node)?;
                let at = p.at.node;
                world.set_position(i, Vector3::new(at[0].get(), at[1].get(), at[2].get()))?;
            }
            world.settle(SETTLE_SECONDS);
            settled.push(
                set.into_iter()
                    .map(|(i, q)| (i, q, world.joint_position(i).unwrap_or(f64::NAN)))
                    .collect(),
            );
            prepared.push(Prepared {
                physics: world.physics,
                locks: world.locks,
                steps: world.steps,
            });
        }
        scene.prepared = prepared;
        scene.settled = settled;
        Ok(scene)
    }

    fn world_from(&self, p: &Prepared) -> World<'_> {
        World {
            scene: self,
            physics: p.physics.clone(),
            pipeline: PhysicsPipeline::new(),
            locks: p.locks.clone(),
            applied: None,
            jams: vec![None; self.objects.len()],
            hand: None,
            steps: p.steps,
        }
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

    /// The index of the object called `name`.
    pub fn object_index(&self, name: &str) -> Result<usize, SimError> {
        self.objects
            .iter()
            .position(|o| o.name == name)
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

    /// Indices of the objects the robot may grasp.
    pub fn graspable(&self) -> Vec<usize> {
        (0..self.objects.len())
            .filter(|&i| self.objects[i].graspable)
            .collect()
    }
}

/// `a/b/../c` -> `a/c`, without touching the file system (the scenario's directory need
/// not exist for its URDF files to be found).
fn normalize(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::ParentDir if out.file_name().is_some() => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    out
}

/// How stiffly the friction motor holds a joint still below its force limit
/// (N s/m or N m s/rad).
const FRICTION_GAIN: Real = 1.0e6;

/// The joint axis rapier drives for a one-dof joint with coordinate index `coord`.
fn joint_axis(coord: usize) -> JointAxis {
    if coord == 3 {
        JointAxis::AngX
    } else {
        JointAxis::LinX
    }
}

/// Sets the dry friction of the one-dof joint that moves `body`: a velocity motor with
/// target zero whose force is capped at `friction` (N or N m), i.e. Coulomb friction.
///
/// A motor rather than the multibody's own `frictions`, which rapier 0.36 does not apply.
fn set_joint_friction(physics: &mut Physics, body: RigidBodyHandle, friction: f64) {
    let Some(id) = physics.multibody_joints.rigid_body_link(body).copied() else {
        return;
    };
    let Some(mb) = physics.multibody_joints.get_multibody_mut(id.multibody) else {
        return;
    };
    let Some(link) = mb.link_mut(id.id) else {
        return;
    };
    if link.joint.ndofs() != 1 {
        return;
    }
    let locked = link.joint.data.locked_axes.bits();
    let coord = if locked & (1 << 3) == 0 { 3 } else { 0 };
    let axis = joint_axis(coord);
    link.joint
        .data
        .set_motor_model(axis, MotorModel::ForceBased)
        .set_motor_velocity(axis, 0.0, FRICTION_GAIN)
        .set_motor_max_force(axis, friction.max(0.0) as Real);
}

/// Copies the URDF `<dynamics damping friction>` of every moving joint onto the multibody.
fn apply_joint_dynamics(model: &LoadedModel, physics: &mut Physics) {
    for joint in &model.robot.joints {
        let (Some(dynamics), Some(&body)) = (&joint.dynamics, model.links.get(&joint.child.link))
        else {
            continue;
        };
        let Some(id) = physics.multibody_joints.rigid_body_link(body).copied() else {
            continue;
        };
        let Some(mb) = physics.multibody_joints.get_multibody_mut(id.multibody) else {
            continue;
        };
        let Some(link) = mb.link(id.id) else { continue };
        if link.joint().ndofs() != 1 {
            continue;
        }
        let dof = link.assembly_id();
        mb.damping_mut()[dof] = dynamics.damping as Real;
        set_joint_friction(physics, body, dynamics.friction);
    }
}

fn bind_joint(
    model: &LoadedModel,
    model_name: &str,
    joint_name: &str,
    link_name: &str,
    body: RigidBodyHandle,
    physics: &Physics,
) -> Result<JointBinding, SimError> {
    let joint = model
        .robot
        .joints
        .iter()
        .find(|j| j.name == joint_name)
        .ok_or_else(|| SimError::UnknownJoint {
            model: model_name.to_string(),
            joint: joint_name.to_string(),
            path: model.path.clone(),
            known: model
                .robot
                .joints
                .iter()
                .map(|j| format!("`{}`", j.name))
                .collect::<Vec<_>>()
                .join(", "),
        })?;
    let not_on_link = || SimError::JointNotOnLink {
        model: model_name.to_string(),
        joint: joint_name.to_string(),
        link: link_name.to_string(),
    };
    if joint.child.link != link_name {
        return Err(not_on_link());
    }
    let parent = *model
        .links
        .get(&joint.parent.link)
        .ok_or_else(not_on_link)?;
    let (kind, coord) = match joint.joint_type {
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => (JointKind::Revolute, 3),
        urdf_rs::JointType::Prismatic => (JointKind::Prismatic, 0),
        _ => (JointKind::Fixed, 0),
    };
    let frame2 = physics
        .multibody_joints
        .rigid_body_link(body)
        .and_then(|id| {
            physics
                .multibody_joints
                .get_multibody(id.multibody)
                .and_then(|mb| mb.link(id.id))
        })
        .map(|link| link.joint().data.local_frame2)
        .ok_or_else(not_on_link)?;
    Ok(JointBinding {
        kind,
        parent,
        coord,
        axis_local: frame2.rotation * Vector::X,
        base_friction: joint.dynamics.as_ref().map_or(0.0, |d| d.friction),
        limits: match kind {
            JointKind::Revolute if joint.joint_type == urdf_rs::JointType::Revolute => {
                Some([joint.limit.lower, joint.limit.upper])
            }
            JointKind::Prismatic => Some([joint.limit.lower, joint.limit.upper]),
            _ => None,
        },
    })
}

/// The centre of the bounding box of a body's colliders, in the body frame.
fn grasp_point(physics: &Physics, body: RigidBodyHandle) -> Vector {
    let mut aabb: Option<rapier3d::parry::bounding_volume::Aabb> = None;
    for &c in physics.bodies[body].colliders() {
        let co = &physics.colliders[c];
        let pose = co.position_wrt_parent().copied().unwrap_or(Pose::IDENTITY);
        let b = co.shape().compute_aabb(&pose);
        aabb = Some(match aabb {
            None => b,
            Some(a) => a.merged(&b),
        });
    }
    aabb.map_or(Vector::ZERO, |a| a.center())
}

impl World<'_> {
    /// One physics step: mechanisms first (locks, binding friction), then the robot's
    /// force, then rapier.
    pub fn step(&mut self) {
        mechanism::update(self);
        self.update_hand();
        if let (Some((_, force)), Some((_, hand, _))) = (self.applied, self.hand)
            && let Some(rb) = self.physics.bodies.get_mut(hand)
        {
            rb.reset_forces(false);
            rb.add_force(to_glam(&force), true);
        }
        let p = &mut self.physics;
        self.pipeline.step(
            Vector::new(0.0, 0.0, -9.81),
            &self.scene.params,
            &mut p.islands,
            &mut p.broad_phase,
            &mut p.narrow_phase,
            &mut p.bodies,
            &mut p.colliders,
            &mut p.impulse_joints,
            &mut p.multibody_joints,
            &mut p.soft_bodies,
            &mut p.ccd,
            &(),
            &(),
        );
        if let Some((_, hand, _)) = self.hand
            && let Some(rb) = self.physics.bodies.get_mut(hand)
        {
            rb.reset_forces(false);
        }
        self.steps += 1;
    }

    /// The robot's hand: a small body without gravity, held to the grasp point by a ball
    /// joint, to which the force is applied. It exists while a force is applied.
    ///
    /// A force is applied to the hand rather than to the link itself because rapier 0.36
    /// mis-applies torques (off-centre forces) on multibody links; a joint constraint
    /// reaches the link correctly.
    fn update_hand(&mut self) {
        let want = self.applied.map(|(obj, _)| obj);
        if let Some((obj, hand, _)) = self.hand {
            if want == Some(obj) {
                return;
            }
            let p = &mut self.physics;
            p.bodies.remove(
                hand,
                &mut p.islands,
                &mut p.colliders,
                &mut p.impulse_joints,
                &mut p.multibody_joints,
                &mut p.soft_bodies,
                true,
            );
            self.hand = None;
        }
        let Some(obj) = want else { return };
        let o = &self.scene.objects[obj];
        let at = self.grasp_point_glam(obj);
        let p = &mut self.physics;
        let hand = p.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(at)
                .gravity_scale(0.0)
                .additional_mass_properties(MassProperties::new(
                    Vector::ZERO,
                    HAND_MASS,
                    Vector::splat(HAND_INERTIA),
                )),
        );
        let grip = SphericalJointBuilder::new()
            .local_anchor1(o.grasp_local)
            .local_anchor2(Vector::ZERO);
        let joint = p.impulse_joints.insert(o.body, hand, grip, true);
        self.hand = Some((obj, hand, joint));
    }

    /// Sets the force the robot applies to object `obj`'s grasp point from the next step
    /// on (world frame, newtons).
    pub fn applied_force(&mut self, obj: usize, force: Vector3<f64>) {
        self.applied = Some((obj, force));
    }

    /// Steps without any applied force for `seconds`.
    pub fn settle(&mut self, seconds: f64) {
        self.applied = None;
        let n = (seconds / TIME_STEP).round() as usize;
        for _ in 0..n {
            self.step();
        }
    }

    pub fn scene(&self) -> &Scene {
        self.scene
    }

    fn grasp_point_glam(&self, obj: usize) -> Vector {
        let o = &self.scene.objects[obj];
        self.physics.bodies[o.body]
            .position()
            .transform_point(o.grasp_local)
    }

    /// Where the robot grasps object `obj`, world frame.
    pub fn grasp_point(&self, obj: usize) -> Vector3<f64> {
        from_glam(self.grasp_point_glam(obj))
    }

    /// The rotation of object `obj`'s frame (its link) in the world.
    pub fn object_rotation(&self, obj: usize) -> UnitQuaternion<f64> {
        rotation_from_glam(
            self.physics.bodies[self.scene.objects[obj].body]
                .position()
                .rotation,
        )
    }

    /// The world position of object `obj`'s link origin.
    pub fn object_position(&self, obj: usize) -> Vector3<f64> {
        from_glam(
            self.physics.bodies[self.scene.objects[obj].body]
                .position()
                .translation,
        )
    }

    /// The joint's world axis of object `obj`, if it has a moving joint.
    pub(crate) fn joint_axis_world(&self, obj: usize) -> Option<Vector3<f64>> {
        let o = &self.scene.objects[obj];
        let j = o.joint.as_ref()?;
        Some(from_glam(
            self.physics.bodies[o.body].position().rotation * j.axis_local,
        ))
    }

    /// The position of object `obj`'s joint (radians or metres), if it has a joint.
    pub fn joint_position(&self, obj: usize) -> Option<f64> {
        let o = &self.scene.objects[obj];
        let j = o.joint.as_ref()?;
        if j.kind == JointKind::Fixed {
            return Some(0.0);
        }
        let id = self.physics.multibody_joints.rigid_body_link(o.body)?;
        let mb = self.physics.multibody_joints.get_multibody(id.multibody)?;
        Some(f64::from(mb.link(id.id)?.joint().coords()[j.coord]))
    }

    /// The travel `[lower, upper]` of object `obj`'s joint, if it is limited.
    pub fn joint_limits(&self, obj: usize) -> Option<[f64; 2]> {
        self.scene.objects[obj]
            .joint
            .as_ref()
            .and_then(|j| j.limits)
    }

    /// Joint positions of every object that has a moving joint, by object name.
    pub fn joint_positions(&self) -> BTreeMap<String, f64> {
        (0..self.scene.objects.len())
            .filter(|&i| {
                self.scene.objects[i]
                    .joint
                    .as_ref()
                    .is_some_and(|j| j.kind != JointKind::Fixed)
            })
            .filter_map(|i| Some((self.scene.objects[i].name.clone(), self.joint_position(i)?)))
            .collect()
    }

    /// Moves object `obj`'s joint to `q` (kinematically, at rest), for setting up a
    /// configuration.
    pub fn set_joint_position(&mut self, obj: usize, q: f64) -> Result<(), SimError> {
        let o = &self.scene.objects[obj];
        let no_joint = || SimError::NoJoint {
            object: o.name.clone(),
        };
        let j = o
            .joint
            .as_ref()
            .filter(|j| j.kind != JointKind::Fixed)
            .ok_or_else(no_joint)?;
        let p = &mut self.physics;
        let id = *p
            .multibody_joints
            .rigid_body_link(o.body)
            .ok_or_else(no_joint)?;
        let mb = p
            .multibody_joints
            .get_multibody_mut(id.multibody)
            .ok_or_else(no_joint)?;
        let link = mb.link(id.id).ok_or_else(no_joint)?;
        let current = link.joint().coords()[j.coord];
        let dof = link.assembly_id();
        let mut disp = vec![0.0; mb.ndofs()];
        disp[dof] = q as Real - current;
        mb.apply_displacements(&disp);
        mb.generalized_velocity_mut().fill(0.0);
        mb.forward_kinematics(&p.bodies, true);
        mb.update_rigid_bodies(&mut p.bodies, true);
        Ok(())
    }

    /// Places free object `obj` at world position `at`, at rest.
    pub fn set_position(&mut self, obj: usize, at: Vector3<f64>) -> Result<(), SimError> {
        let o = &self.scene.objects[obj];
        if !o.free {
            return Err(SimError::NotFree {
                object: o.name.clone(),
            });
        }
        if let Some(rb) = self.physics.bodies.get_mut(o.body) {
            rb.set_translation(to_glam(&at), true);
            rb.set_linvel(Vector::ZERO, true);
            rb.set_angvel(Vector::ZERO, true);
        }
        Ok(())
    }

    /// Every collider of the scene with its world pose and the object it belongs to
    /// (`None` for the ground and for links that are no object), for drawing.
    pub fn colliders(&self) -> Vec<(Option<usize>, Pose, &dyn rapier3d::parry::shape::Shape)> {
        let mut out = Vec::new();
        for (h, co) in self.physics.colliders.iter() {
            if h == self.scene.ground {
                continue;
            }
            let owner = co
                .parent()
                .and_then(|b| self.scene.objects.iter().position(|o| o.body == b));
            out.push((owner, *co.position(), co.shape()));
        }
        out
    }
}
