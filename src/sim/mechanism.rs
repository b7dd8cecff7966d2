//! The mechanisms a scenario declares, applied before every physics step: locks (a fixed
//! impulse joint holds a joint while its condition holds, e.g. a door while its handle is
//! closed) and binding friction (a latch's joint friction grows with the force pushing
//! across its axis). Blocking needs no code here: the box's collider is in the door's way.

use nalgebra::Vector3;
use rapier3d::prelude::*;

use super::abstraction;
use super::scene::ObjectId;
use super::world::World;

/// `(lock o2 :while (jointClosed o3))`: object index and the condition as
/// (positive, predicate, object index) literals.
#[derive(Clone, Debug)]
pub(crate) struct LockRule {
    pub object: ObjectId,
    pub condition: Vec<(bool, String, ObjectId)>,
}

impl LockRule {
    /// Whether the lock's condition holds (the lock is engaged) in `world`.
    pub fn holds(&self, world: &World<'_>) -> bool {
        self.condition
            .iter()
            .all(|(positive, pred, obj)| abstraction::holds(world, pred, *obj) == *positive)
    }
}

impl World<'_> {
    /// Whether a lock holds object `obj`'s joint in this state (its condition holds).
    pub fn locked(&self, obj: ObjectId) -> bool {
        self.scene
            .locks
            .iter()
            .any(|l| l.object == obj && l.holds(self))
    }
}

/// `(block o4 :blocks o2 :region (min max))`, world-frame region.
#[derive(Clone, Debug)]
pub(crate) struct BlockRule {
    pub blocker: ObjectId,
    pub blocked: ObjectId,
    pub min: Vector3<f64>,
    pub max: Vector3<f64>,
}

impl BlockRule {
    pub fn holds(&self, world: &World<'_>) -> bool {
        let c = world.object_position(self.blocker);
        (0..3).all(|k| c[k] >= self.min[k] && c[k] <= self.max[k])
    }
}

/// Engages or releases every lock and sets the binding friction of every latch.
pub(crate) fn update(world: &mut World<'_>) {
    update_locks(world);
    update_binding(world);
}

fn update_locks(world: &mut World<'_>) {
    let scene = world.scene;
    for (k, rule) in scene.locks.iter().enumerate() {
        let want = rule.holds(world);
        match (want, world.locks[k]) {
            (true, None) => {
                let o = &scene.objects[rule.object];
                let Some(j) = &o.joint else { continue };
                let p = &mut world.physics;
                let (Some(parent), Some(child)) = (p.bodies.get(j.parent), p.bodies.get(o.body))
                else {
                    continue;
                };
                // Hold the child where it is now, relative to its parent.
                let frame1 = parent.position().inverse() * *child.position();
                let joint = FixedJointBuilder::new()
                    .local_frame1(frame1)
                    .local_frame2(Pose::IDENTITY)
                    .contacts_enabled(false);
                world.locks[k] = Some(p.impulse_joints.insert(j.parent, o.body, joint, true));
            }
            (false, Some(handle)) => {
                world.physics.impulse_joints.remove(handle, true);
                world.locks[k] = None;
            }
            _ => {}
        }
    }
}

/// Binding friction as static friction: a latch pushed with force `F` sticks (a fixed
/// joint holds it to its parent) while the component along its axis is below
/// `base + binding * |F across the axis|`, and slides (against its base friction) otherwise.
fn update_binding(world: &mut World<'_>) {
    let scene = world.scene;
    for (id, o) in scene.objects_with_ids() {
        let i = id.index();
        let (Some(binding), Some(j)) = (o.binding, &o.joint) else {
            continue;
        };
        let jam = match (world.applied, world.joint_axis_world(id)) {
            (Some((obj, force)), Some(axis)) if obj == id => {
                let along = force.dot(&axis).abs();
                let across = (force - axis * force.dot(&axis)).norm();
                along < j.base_friction + binding * across
            }
            _ => false,
        };
        match (jam, world.jams[i]) {
            (true, None) => {
                let p = &mut world.physics;
                let (Some(parent), Some(child)) = (p.bodies.get(j.parent), p.bodies.get(o.body))
                else {
                    continue;
                };
                let frame1 = parent.position().inverse() * *child.position();
                let joint = FixedJointBuilder::new()
                    .local_frame1(frame1)
                    .local_frame2(Pose::IDENTITY)
                    .contacts_enabled(false);
                world.jams[i] = Some(p.impulse_joints.insert(j.parent, o.body, joint, true));
            }
            (false, Some(handle)) => {
                world.physics.impulse_joints.remove(handle, true);
                world.jams[i] = None;
            }
            _ => {}
        }
    }
}
