//! URDF binding in the world: a [`ScenarioBinding`]'s models inserted into rapier (multibody
//! joints for articulations, impulse joints for free bodies), their `<dynamics>` applied,
//! and each scenario object tied to its body and joint.
//!
//! The binding resolved every name already (`check`); what can still fail here is rapier's
//! side of a model: a link it built no body for.

use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot, urdf_rs};

use super::error::SimError;
use super::types::{JointKind, Physics};
use crate::check::{ScenarioBinding, UrdfModel};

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

/// The bodies of one inserted model, by URDF link index (`None`: rapier squeezed an empty
/// link away).
pub(crate) struct InsertedModel {
    pub bodies: Vec<Option<RigidBodyHandle>>,
}

/// Inserts every model of `binding` into `physics`, in scenario order.
pub(crate) fn insert_models(
    binding: &ScenarioBinding,
    physics: &mut Physics,
) -> Vec<InsertedModel> {
    binding
        .models
        .iter()
        .map(|m| insert_model(m, physics))
        .collect()
}

fn insert_model(m: &UrdfModel, physics: &mut Physics) -> InsertedModel {
    let shift = Pose::from_parts(
        Vector::new(m.at.x as Real, m.at.y as Real, m.at.z as Real),
        Rotation::from_rotation_z(m.yaw_deg.to_radians() as Real),
    );
    let options = UrdfLoaderOptions {
        make_roots_fixed: !m.free,
        shift,
        collider_blueprint: ColliderBuilder::default().density(0.0).friction(0.5),
        ..UrdfLoaderOptions::default()
    };
    let mesh_dir = m.path.parent().unwrap_or(std::path::Path::new("."));
    let urdf = UrdfRobot::from_robot(&m.robot, options, mesh_dir);
    let link_indices: Vec<usize> = urdf.links.iter().map(|l| l.urdf_link_index).collect();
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
    let mut bodies = vec![None; m.robot.links.len()];
    for (i, h) in link_indices.into_iter().zip(handles.iter()) {
        if let Some(slot) = bodies.get_mut(i) {
            *slot = Some(h.body);
        }
    }
    let inserted = InsertedModel { bodies };
    apply_joint_dynamics(m, &inserted, physics);
    inserted
}

impl InsertedModel {
    /// The body of the URDF link called `name`.
    fn body_of(&self, m: &UrdfModel, name: &str) -> Option<RigidBodyHandle> {
        let i = m.robot.links.iter().position(|l| l.name == name)?;
        self.bodies.get(i).copied().flatten()
    }
}

/// The body of object `object` and its joint binding.
pub(crate) fn bind_object(
    binding: &ScenarioBinding,
    inserted: &[InsertedModel],
    object: usize,
    physics: &Physics,
) -> Result<(RigidBodyHandle, Option<JointBinding>), SimError> {
    let b = &binding.objects[object];
    let model = &binding.models[b.model];
    let link = binding.link(object);
    let empty = |link: &str| SimError::EmptyLink {
        model: model.name.clone(),
        link: link.to_string(),
        path: model.path.clone(),
    };
    let body = inserted[b.model].bodies[b.link].ok_or_else(|| empty(&link.name))?;
    let Some(joint) = binding.joint(object) else {
        return Ok((body, None));
    };
    let parent = inserted[b.model]
        .body_of(model, &joint.parent.link)
        .ok_or_else(|| empty(&joint.parent.link))?;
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
        .ok_or_else(|| SimError::JointNotOnLink {
            model: model.name.clone(),
            joint: joint.name.clone(),
            link: link.name.clone(),
        })?;
    Ok((
        body,
        Some(JointBinding {
            kind,
            parent,
            coord,
            axis_local: frame2.rotation * Vector::X,
            base_friction: joint.dynamics.as_ref().map_or(0.0, |d| d.friction),
            limits: binding.joint_limits(object),
        }),
    ))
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
fn apply_joint_dynamics(model: &UrdfModel, inserted: &InsertedModel, physics: &mut Physics) {
    for joint in &model.robot.joints {
        let (Some(dynamics), Some(body)) =
            (&joint.dynamics, inserted.body_of(model, &joint.child.link))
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

/// The centre of the bounding box of a body's colliders, in the body frame.
pub(crate) fn grasp_point(physics: &Physics, body: RigidBodyHandle) -> Vector {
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
