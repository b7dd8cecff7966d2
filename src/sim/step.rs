//! One simulation step: the mechanisms first (each lock engaged or released by the
//! relational state, each latch jammed or freed by the force on it), then the robot's
//! force and rapier ([`World::physics_step`]). Hands [`World::step`] to the controller.

use super::abstraction::lock_engaged;
use super::mechanism::jammed;
use super::types::TIME_STEP;
use super::world::{World, hold};

impl World<'_> {
    /// One physics step: mechanisms first (locks, binding friction), then the robot's
    /// force, then rapier.
    pub fn step(&mut self) {
        self.update_locks();
        self.update_binding();
        self.physics_step();
    }

    /// Steps without any applied force for `seconds`.
    pub fn settle(&mut self, seconds: f64) {
        self.applied = None;
        let n = (seconds / TIME_STEP).round() as usize;
        for _ in 0..n {
            self.step();
        }
    }

    /// Engages every lock whose condition holds and releases every other.
    fn update_locks(&mut self) {
        let scene = self.scene;
        for (k, rule) in scene.locks.iter().enumerate() {
            let want = lock_engaged(self, rule);
            hold(
                &mut self.physics,
                &mut self.locks[k],
                want,
                &scene.objects[rule.object],
            );
        }
    }

    /// Jams every latch with binding friction whose applied force binds it (a fixed joint
    /// holds it to its parent) and frees every other.
    fn update_binding(&mut self) {
        let scene = self.scene;
        for (id, o) in scene.objects_with_ids() {
            let (Some(binding), Some(j)) = (o.binding, &o.joint) else {
                continue;
            };
            let jam = match (self.applied, self.joint_axis_world(id)) {
                (Some((obj, force)), Some(axis)) if obj == id => {
                    jammed(force, axis, j.base_friction, binding)
                }
                _ => false,
            };
            hold(&mut self.physics, &mut self.jams[id.index()], jam, o);
        }
    }
}
