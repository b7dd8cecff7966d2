//! A scenario: the URDF models in the scene, which link/joint is which object, how joint
//! positions map to predicates, the mechanisms (locks, blocking), named configurations,
//! the data-collection plan and the planning tasks.
//!
//! ```text
//! (scenario box-handle :domain furniture
//!   (:models (cabinet "../../urdf/cabinet_handle.urdf" :at (0.0 0.0 0.0)))
//!   (:objects
//!     (o2 plane :model cabinet :link door :joint door_hinge :closed-below 0.05 :open-above 0.3)
//!     (o3 handle :model cabinet :link handle :joint handle_joint :graspable
//!         :closed-above -0.1 :open-below -0.4))
//!   (:locks (lock o2 :while (jointClosed o3)))
//!   (:configs (config locked :joints ((o2 0.0) (o3 0.0))))
//!   (:collect :experiences 500 :noise-deg 10.0 :seed 1)
//!   (:tasks (task open-door :from locked :goal (jointOpen o2) :max-actions 5)))
//! ```
//!
//! URDF paths are relative to the scenario file.

use super::comments::Comments;
use super::formula::{Atom, Conjunction, Ident};
use crate::syntax::real::Real;
use crate::syntax::span::{Loc, Spanned};

#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    pub name: Ident,
    pub domain: Ident,
    pub models: Vec<ModelInstance>,
    pub objects: Vec<ObjectDecl>,
    /// Declared static relations between objects, `(partOf o3 o2)`.
    pub relations: Vec<Relation>,
    pub locks: Vec<Lock>,
    pub blocks: Vec<Block>,
    pub configs: Vec<Config>,
    pub collect: Option<CollectPlan>,
    pub tasks: Vec<Task>,
    /// What the furniture and its models must do (`capel test`).
    pub expectations: Vec<Expectation>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    pub loc: Loc,
}

/// `(cabinet "urdf/cabinet_handle.urdf" :at (x y z) :yaw-deg 0.0)`: one URDF robot
/// placed in the world (metres, degrees about +Z).
#[derive(Clone, Debug, PartialEq)]
pub struct ModelInstance {
    pub name: Ident,
    pub urdf: Spanned<String>,
    pub at: Spanned<[Real; 3]>,
    pub yaw_deg: Spanned<Real>,
    /// A free body (the box) rather than an articulation rooted in the world.
    pub free: bool,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    pub loc: Loc,
}

/// A bound on a joint position: `:open-above 0.3` is `Above(0.3)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointBound {
    Above(Real),
    Below(Real),
}

impl JointBound {
    pub fn holds(self, q: f64) -> bool {
        match self {
            JointBound::Above(x) => q > x.get(),
            JointBound::Below(x) => q < x.get(),
        }
    }
}

/// `(o3 handle :model cabinet :link handle :joint handle_joint ...)`.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectDecl {
    pub name: Ident,
    /// The object's type, a domain type such as `handle`.
    pub ty: Ident,
    pub model: Ident,
    pub link: Ident,
    /// The joint whose position gives `jointOpen` / `jointClosed`.
    pub joint: Option<Ident>,
    pub closed: Option<Spanned<JointBound>>,
    pub open: Option<Spanned<JointBound>>,
    /// Whether the robot may grasp it during data collection and planning.
    pub graspable: bool,
    /// Binding friction (latches): resistance per newton of force across the joint axis.
    pub binding: Option<Spanned<Real>>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    pub loc: Loc,
}

/// `(partOf o3 o2)` in `(:relations ...)`: a ground atom that holds in every state of the
/// scenario, beside those the simulator derives (`partOf` from the URDF tree).
#[derive(Clone, Debug, PartialEq)]
pub struct Relation {
    pub atom: Atom,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
}

/// `(lock o2 :while (jointClosed o3))`: the joint of `object` is held fixed while the
/// condition holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Lock {
    pub object: Ident,
    pub condition: Conjunction,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    pub loc: Loc,
}

/// `(block o4 :blocks o2 :region ((x0 y0 z0) (x1 y1 z1)))`: `blocker` is `blocking` and
/// `blocked` is `blocked` while the blocker's centre lies in the world-frame box `region`.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    pub blocker: Ident,
    pub blocked: Ident,
    pub region: Spanned<[[Real; 3]; 2]>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    pub loc: Loc,
}

/// `(config locked-blocked :joints ((o2 0.0) (o3 0.0)) :poses ((o4 (0.45 0.0 0.15))))`.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    pub name: Ident,
    pub joints: Vec<JointSetting>,
    pub poses: Vec<PoseSetting>,
    /// `:unsettled`: the configuration is not expected to hold its joint values through
    /// settling (`capel test` then skips its settle check).
    pub unsettled: bool,
    /// `:settle-tolerance T`: how far (radians or metres) a joint may move while the
    /// configuration settles (default [`DEFAULT_SETTLE_TOLERANCE`]).
    pub settle_tolerance: Option<Spanned<Real>>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    pub loc: Loc,
}

/// A joint position for one object, `(o3 -0.5)`.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSetting {
    pub object: Ident,
    pub position: Spanned<Real>,
    pub loc: Loc,
}

/// A world position for a free object, `(o4 (0.45 0.0 0.15))`.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseSetting {
    pub object: Ident,
    pub at: Spanned<[Real; 3]>,
    pub loc: Loc,
}

/// `(:collect :experiences 500 :noise-deg 10.0 :force-limit 40.0 ...)`; unset fields
/// take the simulator's defaults (`sim::ActionSettings::from_plan`).
#[derive(Clone, Debug, PartialEq)]
pub struct CollectPlan {
    pub experiences: Option<Spanned<u64>>,
    pub seed: Option<Spanned<u64>>,
    /// Standard deviation of the direction noise, degrees.
    pub noise_deg: Option<Spanned<Real>>,
    /// Newtons.
    pub force_limit: Option<Spanned<Real>>,
    /// Force ramp, newtons per second.
    pub force_rate: Option<Spanned<Real>>,
    /// Seconds.
    pub time_limit: Option<Spanned<Real>>,
    /// The speed that counts as moving, metres per second.
    pub min_speed: Option<Spanned<Real>>,
    /// The probability that an experience starts from the state the previous one left
    /// rather than from a random configuration (default 0).
    pub chain: Option<Spanned<Real>>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    pub loc: Loc,
}

/// `(task open-door :from locked :goal (and (jointOpen o2)) :max-actions 5)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    pub name: Ident,
    pub from: Ident,
    pub goal: Conjunction,
    pub max_actions: Spanned<u64>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    pub loc: Loc,
}

/// How far a joint may move while its configuration settles, by default.
pub const DEFAULT_SETTLE_TOLERANCE: f64 = 0.01;

/// `(effect NAME ...)`, `(never NAME ...)`, `(plan NAME ...)` or `(snapshot NAME ...)` in
/// `(:expect ...)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Expectation {
    pub name: Ident,
    pub body: Expect,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    pub loc: Loc,
}

/// What an expectation states.
#[derive(Clone, Debug, PartialEq)]
pub enum Expect {
    /// `(effect NAME :from CONFIG :object O :direction (x y z) :effect F :trials N
    /// :at-least R [:seed S])`: pushing O along the direction (in O's frame, with the
    /// scenario's noise) from CONFIG causes F in at least a fraction R of N trials. F
    /// holds when every literal of F changed that way; `(and)` means nothing changed.
    Effect {
        from: Ident,
        object: Ident,
        direction: Spanned<[Real; 3]>,
        effect: Conjunction,
        trials: Spanned<u64>,
        at_least: Spanned<Real>,
        seed: Option<Spanned<u64>>,
    },
    /// `(never NAME :from CONFIG :object O :effect F :directions M [:seed S])`: none of M
    /// directions uniform on the sphere causes F.
    Never {
        from: Ident,
        object: Ident,
        effect: Conjunction,
        directions: Spanned<u64>,
        seed: Option<Spanned<u64>>,
    },
    /// `(plan NAME :task T :model "FILE" :trials N :at-least R [:seed S])`: PRADA with the
    /// model reaches the task's goal in the simulator in at least a fraction R of N
    /// seeded executions.
    Plan {
        task: Ident,
        model: Spanned<String>,
        trials: Spanned<u64>,
        at_least: Spanned<Real>,
        seed: Option<Spanned<u64>>,
    },
    /// `(snapshot NAME :model "FILE" :strategy S :k K :seed S [:experiences N]
    /// [:tolerance T] [:angle-tolerance D])`: the model learned from the scenario's
    /// `:collect` plan equals the committed FILE under `capel diff`.
    Snapshot {
        model: Spanned<String>,
        strategy: Ident,
        k: Spanned<u64>,
        seed: Spanned<u64>,
        experiences: Option<Spanned<u64>>,
        tolerance: Option<Spanned<Real>>,
        angle_tolerance: Option<Spanned<Real>>,
    },
}

impl Expect {
    /// The keyword that introduces it.
    pub fn kind(&self) -> &'static str {
        match self {
            Expect::Effect { .. } => "effect",
            Expect::Never { .. } => "never",
            Expect::Plan { .. } => "plan",
            Expect::Snapshot { .. } => "snapshot",
        }
    }
}

impl Scenario {
    pub fn object(&self, name: &str) -> Option<&ObjectDecl> {
        self.objects.iter().find(|o| o.name.node == name)
    }

    pub fn config(&self, name: &str) -> Option<&Config> {
        self.configs.iter().find(|c| c.name.node == name)
    }

    pub fn task(&self, name: &str) -> Option<&Task> {
        self.tasks.iter().find(|t| t.name.node == name)
    }
}
