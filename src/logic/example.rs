//! A relational example `(s, a, s')`: interned before/after states, the grounded action,
//! the objects in scope, and the state change, computed once.

use super::atom::GroundAtom;
use super::state::State;
use super::symbols::{ActionId, ObjId};

/// One experience in integers: an action applied to its arguments, the state
/// before and after, and what changed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Example {
    /// The action symbol.
    pub action: ActionId,
    /// The action's arguments, e.g. the grasped object.
    pub args: Vec<ObjId>,
    /// The state the action was applied in.
    pub before: State,
    /// The state it led to.
    pub after: State,
    /// The objects deictic references range over: every object the states or the action
    /// mention, sorted.
    pub objects: Vec<ObjId>,
    /// Atoms that became true.
    pub added: Vec<GroundAtom>,
    /// Atoms that became false.
    pub removed: Vec<GroundAtom>,
}

impl Example {
    /// The example of `action(args)` from `before` to `after`; the changes and the objects
    /// are computed.
    pub fn new(action: ActionId, args: Vec<ObjId>, before: State, after: State) -> Self {
        let added = after.minus(&before);
        let removed = before.minus(&after);
        let mut objects = before.objects();
        objects.extend(after.objects());
        objects.extend(args.iter().copied());
        objects.sort_unstable();
        objects.dedup();
        Example {
            action,
            args,
            before,
            after,
            objects,
            added,
            removed,
        }
    }

    /// No atom changed (a void effect).
    pub fn is_void(&self) -> bool {
        self.added.is_empty() && self.removed.is_empty()
    }
}
