//! The simulator's bottom layer: the plain types every other step names (object ids, the
//! time step, joint kinds, the controller's settings, the rapier sets). Imports nothing
//! of `sim`.

use rapier3d::prelude::*;

use crate::syntax::ast::CollectPlan;

/// Seconds a configuration settles before anything acts on it.
pub const SETTLE_SECONDS: f64 = 0.5;

/// Time step of every simulation, seconds.
pub const TIME_STEP: f64 = 1.0 / 60.0;

/// A scenario object in the simulator (the relational layer's is `logic::ObjId`): its index in [`Scene::objects`], which keeps the
/// scenario's object order.
///
/// [`Scene::objects`]: crate::sim::Scene::objects
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct SceneObjectId(pub usize);

impl SceneObjectId {
    /// The object's position in [`Scene::objects`] (and in the scenario's `:objects`).
    ///
    /// [`Scene::objects`]: crate::sim::Scene::objects
    pub fn index(self) -> usize {
        self.0
    }
}

/// How a bound object's joint moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// A hinge (URDF `revolute` or `continuous`); positions in radians.
    Revolute,
    /// A slide (URDF `prismatic`); positions in metres.
    Prismatic,
    /// Any other URDF joint: it does not move.
    Fixed,
}

/// The controller's parameters. The first five come from the scenario's `:collect`.
#[derive(Clone, Debug, PartialEq)]
pub struct ActionSettings {
    /// Standard deviation of the direction noise, degrees.
    pub noise_deg: f64,
    /// Newtons.
    pub force_limit: f64,
    /// Newtons per second.
    pub force_rate: f64,
    /// Seconds.
    pub time_limit: f64,
    /// Metres per second at the grasp point that count as moving.
    pub min_speed: f64,
    /// Once moving, the force is regulated toward this speed, metres per second.
    pub cruise_speed: f64,
    /// Once moving, the action ends after the grasp point travelled this far, metres.
    pub travel: f64,
    /// Once moving, the action ends when the part stayed below `min_speed` this long.
    pub stall_time: f64,
    /// How strongly the force follows the motion once moving: 0 keeps the commanded
    /// direction, 1 pushes exactly along the motion.
    pub compliance: f64,
    /// Seconds of release (no force) before the outcome is read.
    pub release: f64,
}

impl Default for ActionSettings {
    fn default() -> Self {
        ActionSettings {
            noise_deg: 10.0,
            force_limit: 40.0,
            force_rate: 50.0,
            time_limit: 5.0,
            min_speed: 0.01,
            cruise_speed: 0.2,
            travel: 0.3,
            stall_time: 0.15,
            compliance: 0.5,
            release: 0.3,
        }
    }
}

impl ActionSettings {
    /// The defaults, overridden by whatever `plan` sets.
    pub fn from_plan(plan: Option<&CollectPlan>) -> Self {
        let mut s = ActionSettings::default();
        if let Some(p) = plan {
            let get = |x: &Option<crate::syntax::Spanned<crate::syntax::Real>>, d: f64| {
                x.as_ref().map_or(d, |v| v.get())
            };
            s.noise_deg = get(&p.noise_deg, s.noise_deg);
            s.force_limit = get(&p.force_limit, s.force_limit);
            s.force_rate = get(&p.force_rate, s.force_rate);
            s.time_limit = get(&p.time_limit, s.time_limit);
            s.min_speed = get(&p.min_speed, s.min_speed);
        }
        s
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
    pub(crate) fn new() -> Self {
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
