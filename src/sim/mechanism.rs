//! The mechanisms a scenario declares, as plain data and the decisions they make: locks
//! (a joint is held while a condition holds, e.g. a door while its handle is closed),
//! blocks (a blocker standing in a region) and binding friction (a latch jams while the
//! force across its axis is large). The caller evaluates the state and applies the holds
//! (`step`); blocking itself needs no code: the box's collider is in the door's way.

use nalgebra::Vector3;

use super::types::SceneObjectId;

/// `(lock o2 :while (jointClosed o3))`: object index and the condition as
/// (positive, predicate, object index) literals.
#[derive(Clone, Debug)]
pub(crate) struct LockRule {
    pub object: SceneObjectId,
    pub condition: Vec<(bool, String, SceneObjectId)>,
}

impl LockRule {
    /// Whether the lock's condition holds (the lock is engaged), given whether each unary
    /// atom `(pred o)` holds.
    pub fn holds(&self, atom: impl Fn(&str, SceneObjectId) -> bool) -> bool {
        self.condition
            .iter()
            .all(|(positive, pred, obj)| atom(pred, *obj) == *positive)
    }
}

/// `(block o4 :blocks o2 :region (min max))`, world-frame region.
#[derive(Clone, Debug)]
pub(crate) struct BlockRule {
    pub blocker: SceneObjectId,
    pub blocked: SceneObjectId,
    pub min: Vector3<f64>,
    pub max: Vector3<f64>,
}

impl BlockRule {
    /// Whether the blocker, its link origin at `blocker_at`, stands in the region.
    pub fn holds(&self, blocker_at: Vector3<f64>) -> bool {
        let c = blocker_at;
        (0..3).all(|k| c[k] >= self.min[k] && c[k] <= self.max[k])
    }
}

/// Binding friction as static friction: a latch pushed with `force` sticks while the
/// component along its world `axis` is below `base_friction + binding * |force across
/// the axis|`, and slides (against its base friction) otherwise.
pub(crate) fn jammed(
    force: Vector3<f64>,
    axis: Vector3<f64>,
    base_friction: f64,
    binding: f64,
) -> bool {
    let along = force.dot(&axis).abs();
    let across = (force - axis * force.dot(&axis)).norm();
    along < base_friction + binding * across
}
