//! The world: a running simulation of one scene from one configuration ([`World`]): the
//! robot's hand and force, rapier's step, holding a joint fixed, and reading and setting
//! joint positions. `step` runs the mechanisms around [`World::physics_step`].
//!
//! This module is the one place where capel's nalgebra geometry meets rapier's glam types.

use std::collections::BTreeMap;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

use super::error::SimError;
use super::scene::{Prepared, Scene, SimObject};
use super::types::{JointKind, Physics, SceneObjectId};

/// Mass of the robot's hand, kilograms, and its rotational inertia, kg m^2.
const HAND_MASS: Real = 0.05;
const HAND_INERTIA: Real = 1e-4;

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

/// A running simulation of one scene, started from one configuration.
pub struct World<'s> {
    pub(crate) scene: &'s Scene,
    pub(crate) physics: Physics,
    pipeline: PhysicsPipeline,
    pub(crate) locks: Vec<Option<ImpulseJointHandle>>,
    /// The force the robot applies this step: object index and world-frame force.
    pub(crate) applied: Option<(SceneObjectId, Vector3<f64>)>,
    /// Per object: the fixed joint that holds a jammed latch (binding friction).
    pub(crate) jams: Vec<Option<ImpulseJointHandle>>,
    /// The robot's hand while it grasps: object, hand body, grasp joint.
    hand: Option<(SceneObjectId, RigidBodyHandle, ImpulseJointHandle)>,
    /// Physics steps taken since the scene was built (settling included).
    pub steps: u64,
}

impl<'s> World<'s> {
    /// A fresh copy of a settled configuration.
    pub(crate) fn start(scene: &'s Scene, p: &Prepared) -> World<'s> {
        World {
            scene,
            physics: p.physics.clone(),
            pipeline: PhysicsPipeline::new(),
            locks: p.locks.clone(),
            applied: None,
            jams: vec![None; scene.objects.len()],
            hand: None,
            steps: p.steps,
        }
    }
}

impl Scene {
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
        Ok(World::start(self, p))
    }
}

/// Holds object `o`'s joint where it is now, relative to its parent link (a fixed impulse
/// joint kept in `slot`), while `want`; releases it when not. What a lock and a jammed
/// latch both do.
pub(super) fn hold(
    physics: &mut Physics,
    slot: &mut Option<ImpulseJointHandle>,
    want: bool,
    o: &SimObject,
) {
    match (want, *slot) {
        (true, None) => {
            let Some(j) = &o.joint else { return };
            let p = physics;
            let (Some(parent), Some(child)) = (p.bodies.get(j.parent), p.bodies.get(o.body)) else {
                return;
            };
            let frame1 = parent.position().inverse() * *child.position();
            let joint = FixedJointBuilder::new()
                .local_frame1(frame1)
                .local_frame2(Pose::IDENTITY)
                .contacts_enabled(false);
            *slot = Some(p.impulse_joints.insert(j.parent, o.body, joint, true));
        }
        (false, Some(handle)) => {
            physics.impulse_joints.remove(handle, true);
            *slot = None;
        }
        _ => {}
    }
}

impl World<'_> {
    /// One physics step without the mechanisms: the robot's force, then rapier.
    pub(super) fn physics_step(&mut self) {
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
    pub fn applied_force(&mut self, obj: SceneObjectId, force: Vector3<f64>) {
        self.applied = Some((obj, force));
    }

    /// The scene this world simulates.
    pub fn scene(&self) -> &Scene {
        self.scene
    }

    fn grasp_point_glam(&self, obj: SceneObjectId) -> Vector {
        let o = &self.scene.objects[obj];
        self.physics.bodies[o.body]
            .position()
            .transform_point(o.grasp_local)
    }

    /// Where the robot grasps object `obj`, world frame.
    pub fn grasp_point(&self, obj: SceneObjectId) -> Vector3<f64> {
        from_glam(self.grasp_point_glam(obj))
    }

    /// The rotation of object `obj`'s frame (its link) in the world.
    pub fn object_rotation(&self, obj: SceneObjectId) -> UnitQuaternion<f64> {
        rotation_from_glam(
            self.physics.bodies[self.scene.objects[obj].body]
                .position()
                .rotation,
        )
    }

    /// The world position of object `obj`'s link origin.
    pub fn object_position(&self, obj: SceneObjectId) -> Vector3<f64> {
        from_glam(
            self.physics.bodies[self.scene.objects[obj].body]
                .position()
                .translation,
        )
    }

    /// The joint's world axis of object `obj`, if it has a moving joint.
    pub(crate) fn joint_axis_world(&self, obj: SceneObjectId) -> Option<Vector3<f64>> {
        let o = &self.scene.objects[obj];
        let j = o.joint.as_ref()?;
        Some(from_glam(
            self.physics.bodies[o.body].position().rotation * j.axis_local,
        ))
    }

    /// The position of object `obj`'s joint (radians or metres), if it has a joint.
    pub fn joint_position(&self, obj: SceneObjectId) -> Option<f64> {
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
    pub fn joint_limits(&self, obj: SceneObjectId) -> Option<[f64; 2]> {
        self.scene.objects[obj]
            .joint
            .as_ref()
            .and_then(|j| j.limits)
    }

    /// Joint positions of every object that has a moving joint, by object name.
    pub fn joint_positions(&self) -> BTreeMap<String, f64> {
        self.scene
            .objects_with_ids()
            .filter(|(_, o)| o.joint.as_ref().is_some_and(|j| j.kind != JointKind::Fixed))
            .filter_map(|(i, o)| Some((o.name.clone(), self.joint_position(i)?)))
            .collect()
    }

    /// Moves object `obj`'s joint to `q` (kinematically, at rest), for setting up a
    /// configuration.
    pub fn set_joint_position(&mut self, obj: SceneObjectId, q: f64) -> Result<(), SimError> {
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
    pub fn set_position(&mut self, obj: SceneObjectId, at: Vector3<f64>) -> Result<(), SimError> {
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
    pub fn colliders(
        &self,
    ) -> Vec<(
        Option<SceneObjectId>,
        Pose,
        &dyn rapier3d::parry::shape::Shape,
    )> {
        let mut out = Vec::new();
        for (h, co) in self.physics.colliders.iter() {
            if h == self.scene.ground {
                continue;
            }
            let owner = co
                .parent()
                .and_then(|b| self.scene.objects.iter().position(|o| o.body == b))
                .map(SceneObjectId);
            out.push((owner, *co.position(), co.shape()));
        }
        out
    }
}
