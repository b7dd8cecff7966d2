//! The abstraction: continuous state -> the relational state of the paper's Table I
//! (object types, `joint`, `jointOpen`/`jointClosed` from the scenario's thresholds,
//! `blocked`/`blocking` from where the blocker stands), plus the scene's static relations
//! (`partOf` from the URDF trees and the scenario's `(:relations ...)`).

use super::mechanism::{BlockRule, LockRule};
use super::types::SceneObjectId;
use super::world::World;
use crate::check::SimPredicate;

impl SimPredicate {
    /// Whether `(self o)` holds for object `obj`.
    pub fn holds(self, world: &World<'_>, obj: SceneObjectId) -> bool {
        let scene = world.scene;
        let Some(o) = scene.object(obj) else {
            return false;
        };
        match self {
            SimPredicate::Joint => o.has_joint(),
            SimPredicate::JointOpen => o
                .open
                .zip(world.joint_position(obj))
                .is_some_and(|(b, q)| b.holds(q)),
            SimPredicate::JointClosed => o
                .closed
                .zip(world.joint_position(obj))
                .is_some_and(|(b, q)| b.holds(q)),
            SimPredicate::Blocked => scene
                .blocks
                .iter()
                .any(|b| b.blocked == obj && blocks(world, b)),
            SimPredicate::Blocking => scene
                .blocks
                .iter()
                .any(|b| b.blocker == obj && blocks(world, b)),
        }
    }
}

/// Whether block `rule`'s blocker stands in its region in `world`.
fn blocks(world: &World<'_>, rule: &BlockRule) -> bool {
    rule.holds(world.object_position(rule.blocker))
}

/// Whether lock `rule`'s condition holds (the lock is engaged) in `world`.
pub(super) fn lock_engaged(world: &World<'_>, rule: &LockRule) -> bool {
    rule.holds(|pred, obj| holds(world, pred, obj))
}

impl World<'_> {
    /// Whether a lock holds object `obj`'s joint in this state (its condition holds).
    pub fn locked(&self, obj: SceneObjectId) -> bool {
        self.scene
            .locks
            .iter()
            .any(|l| l.object == obj && lock_engaged(self, l))
    }
}

/// Whether the unary atom `(pred o)` holds for object `obj`: a simulator predicate, or
/// else the object's type.
pub fn holds(world: &World<'_>, pred: &str, obj: SceneObjectId) -> bool {
    match SimPredicate::from_name(pred) {
        Some(p) => p.holds(world, obj),
        None => world.scene.object(obj).is_some_and(|o| o.ty == pred),
    }
}

/// The true ground atoms of the current state, as text (`"(jointClosed o3)"`), sorted.
pub fn relational_state(world: &World<'_>) -> Vec<String> {
    let scene = world.scene;
    let mut atoms = Vec::new();
    for (i, o) in scene.objects_with_ids() {
        atoms.push(format!("({} {})", o.ty, o.name));
        for pred in SimPredicate::ALL {
            if pred.holds(world, i) {
                atoms.push(format!("({} {})", pred.name(), o.name));
            }
        }
    }
    for (pred, args) in &scene.relations {
        let names: Vec<&str> = args
            .iter()
            .map(|&i| scene.objects[i].name.as_str())
            .collect();
        atoms.push(format!("({pred} {})", names.join(" ")));
    }
    atoms.sort();
    atoms
}

/// The atoms that changed: `(added, removed)`.
pub fn effect(before: &[String], after: &[String]) -> (Vec<String>, Vec<String>) {
    let added = after
        .iter()
        .filter(|a| !before.contains(a))
        .cloned()
        .collect();
    let removed = before
        .iter()
        .filter(|a| !after.contains(a))
        .cloned()
        .collect();
    (added, removed)
}
