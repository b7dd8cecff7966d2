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

/// `(scenario NAME :domain D (:models ...) (:objects ...) ...)`: see the module docs.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// The scenario's name.
    pub name: Ident,
    /// The domain whose types and predicates it uses.
    pub domain: Ident,
    /// The URDF robots placed in the world.
    pub models: Vec<ModelInstance>,
    /// The objects: which link and joint of which model each is.
    pub objects: Vec<ObjectDecl>,
    /// Declared static relations between objects, `(partOf o3 o2)`.
    pub relations: Vec<Relation>,
    /// Joints held fixed while a condition holds.
    pub locks: Vec<Lock>,
    /// Objects that block others while in a region.
    pub blocks: Vec<Block>,
    /// Named joint positions and poses to start from.
    pub configs: Vec<Config>,
    /// How experiences are collected; the simulator's defaults when absent.
    pub collect: Option<CollectPlan>,
    /// Planning tasks: a start configuration and a goal.
    pub tasks: Vec<Task>,
    /// What the furniture and its models must do (`capel test`).
    pub expectations: Vec<Expectation>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    /// Where the whole form was written.
    pub loc: Loc,
}

/// `(cabinet "urdf/cabinet_handle.urdf" :at (x y z) :yaw-deg 0.0)`: one URDF robot
/// placed in the world (metres, degrees about +Z).
#[derive(Clone, Debug, PartialEq)]
pub struct ModelInstance {
    /// The name objects refer to with `:model`.
    pub name: Ident,
    /// The URDF file, relative to the scenario file.
    pub urdf: Spanned<String>,
    /// Where the robot's root is placed, metres.
    pub at: Spanned<[Real; 3]>,
    /// The robot's rotation about +Z, degrees.
    pub yaw_deg: Spanned<Real>,
    /// A free body (the box) rather than an articulation rooted in the world.
    pub free: bool,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    /// Where the instance was written.
    pub loc: Loc,
}

/// A bound on a joint position: `:open-above 0.3` is `Above(0.3)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointBound {
    /// The joint position is above the value.
    Above(Real),
    /// The joint position is below the value.
    Below(Real),
}

impl JointBound {
    /// Whether joint position `q` satisfies the bound (strictly).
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
    /// The object's name, e.g. `o3`.
    pub name: Ident,
    /// The object's type, a domain type such as `handle`.
    pub ty: Ident,
    /// The model instance the object is part of.
    pub model: Ident,
    /// The URDF link that is the object.
    pub link: Ident,
    /// The joint whose position gives `jointOpen` / `jointClosed`.
    pub joint: Option<Ident>,
    /// When `jointClosed` holds (`:closed-below`, `:closed-above`).
    pub closed: Option<Spanned<JointBound>>,
    /// When `jointOpen` holds (`:open-above`, `:open-below`).
    pub open: Option<Spanned<JointBound>>,
    /// Whether the robot may grasp it during data collection and planning.
    pub graspable: bool,
    /// Binding friction (latches): resistance per newton of force across the joint axis.
    pub binding: Option<Spanned<Real>>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    /// Where the object was written.
    pub loc: Loc,
}

/// `(partOf o3 o2)` in `(:relations ...)`: a ground atom that holds in every state of the
/// scenario, beside those the simulator derives (`partOf` from the URDF tree).
#[derive(Clone, Debug, PartialEq)]
pub struct Relation {
    /// The ground atom.
    pub atom: Atom,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
}

/// `(lock o2 :while (jointClosed o3))`: the joint of `object` is held fixed while the
/// condition holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Lock {
    /// The object whose joint is held.
    pub object: Ident,
    /// While this ground formula holds, the joint is held.
    pub condition: Conjunction,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    /// Where the lock was written.
    pub loc: Loc,
}

/// `(block o4 :blocks o2 :region ((x0 y0 z0) (x1 y1 z1)))`: `blocker` is `blocking` and
/// `blocked` is `blocked` while the blocker's centre lies in the world-frame box `region`.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    /// The object whose position blocks.
    pub blocker: Ident,
    /// The object it blocks.
    pub blocked: Ident,
    /// The world-frame box, lower corner first, metres.
    pub region: Spanned<[[Real; 3]; 2]>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    /// Where the block was written.
    pub loc: Loc,
}

/// `(config locked-blocked :joints ((o2 0.0) (o3 0.0)) :poses ((o4 (0.45 0.0 0.15))))`.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    /// The name tasks and expectations start `:from`.
    pub name: Ident,
    /// Joint positions, by object.
    pub joints: Vec<JointSetting>,
    /// Positions of free objects.
    pub poses: Vec<PoseSetting>,
    /// `:unsettled`: the configuration is not expected to hold its joint values through
    /// settling (`capel test` then skips its settle check).
    pub unsettled: bool,
    /// `:settle-tolerance T`: how far (radians or metres) a joint may move while the
    /// configuration settles (default [`DEFAULT_SETTLE_TOLERANCE`]).
    pub settle_tolerance: Option<Spanned<Real>>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    /// Where the configuration was written.
    pub loc: Loc,
}

/// A joint position for one object, `(o3 -0.5)`.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSetting {
    /// The object whose joint is set.
    pub object: Ident,
    /// The joint position, radians or metres.
    pub position: Spanned<Real>,
    /// Where the setting was written.
    pub loc: Loc,
}

/// A world position for a free object, `(o4 (0.45 0.0 0.15))`.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseSetting {
    /// The free object placed.
    pub object: Ident,
    /// Its position in the world, metres.
    pub at: Spanned<[Real; 3]>,
    /// Where the setting was written.
    pub loc: Loc,
}

/// `(:collect :experiences 500 :noise-deg 10.0 :force-limit 40.0 ...)`; unset fields
/// take the simulator's defaults (`sim::ActionSettings::from_plan`).
#[derive(Clone, Debug, PartialEq)]
pub struct CollectPlan {
    /// How many experiences to collect.
    pub experiences: Option<Spanned<u64>>,
    /// The collection's random seed.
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
    /// Where the plan was written.
    pub loc: Loc,
}

/// `(task open-door :from locked :goal (and (jointOpen o2)) :max-actions 5)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    /// The task's name.
    pub name: Ident,
    /// The configuration it starts from.
    pub from: Ident,
    /// The ground goal formula.
    pub goal: Conjunction,
    /// The most actions a plan may take.
    pub max_actions: Spanned<u64>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    /// Where the task was written.
    pub loc: Loc,
}

/// How far a joint may move while its configuration settles, by default.
pub const DEFAULT_SETTLE_TOLERANCE: f64 = 0.01;

/// `(effect NAME ...)`, `(never NAME ...)`, `(plan NAME ...)` or `(snapshot NAME ...)` in
/// `(:expect ...)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Expectation {
    /// The expectation's name, reported by `capel test`.
    pub name: Ident,
    /// What it states.
    pub body: Expect,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    /// Where the expectation was written.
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
        /// The configuration each trial starts from.
        from: Ident,
        /// The object pushed.
        object: Ident,
        /// The push direction, in the object's frame.
        direction: Spanned<[Real; 3]>,
        /// The change expected.
        effect: Conjunction,
        /// How many trials (default 10).
        trials: Spanned<u64>,
        /// The share of trials that must show the effect (default 1).
        at_least: Spanned<Real>,
        /// The trials' seed; the `:collect` seed when absent.
        seed: Option<Spanned<u64>>,
    },
    /// `(never NAME :from CONFIG :object O :effect F :directions M [:seed S])`: none of M
    /// directions uniform on the sphere causes F.
    Never {
        /// The configuration each trial starts from.
        from: Ident,
        /// The object pushed.
        object: Ident,
        /// The change that must not happen.
        effect: Conjunction,
        /// How many directions are drawn (default 10).
        directions: Spanned<u64>,
        /// The draws' seed; the `:collect` seed when absent.
        seed: Option<Spanned<u64>>,
    },
    /// `(plan NAME :task T :model "FILE" :trials N :at-least R [:seed S])`: PRADA with the
    /// model reaches the task's goal in the simulator in at least a fraction R of N
    /// seeded executions.
    Plan {
        /// The task planned for.
        task: Ident,
        /// The model file planned with, relative to the scenario.
        model: Spanned<String>,
        /// How many executions (default 10).
        trials: Spanned<u64>,
        /// The share that must reach the goal (default 1).
        at_least: Spanned<Real>,
        /// The executions' seed; the `:collect` seed when absent.
        seed: Option<Spanned<u64>>,
    },
    /// `(snapshot NAME :model "FILE" :strategy S :k K :seed S [:experiences N]
    /// [:tolerance T] [:angle-tolerance D])`: the model learned from the scenario's
    /// `:collect` plan equals the committed FILE under `capel diff`.
    Snapshot {
        /// The committed model file, relative to the scenario.
        model: Spanned<String>,
        /// The clustering strategy learned with.
        strategy: Ident,
        /// The number of learned actions.
        k: Spanned<u64>,
        /// The learner's seed.
        seed: Spanned<u64>,
        /// How many experiences to learn from; the `:collect` count when absent.
        experiences: Option<Spanned<u64>>,
        /// How far probabilities may differ (`capel diff`'s default when absent).
        tolerance: Option<Spanned<Real>>,
        /// How far directions may differ, degrees (`capel diff`'s default when absent).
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
    /// The object called `name`.
    pub fn object(&self, name: &str) -> Option<&ObjectDecl> {
        self.objects.iter().find(|o| o.name.node == name)
    }

    /// The configuration called `name`.
    pub fn config(&self, name: &str) -> Option<&Config> {
        self.configs.iter().find(|c| c.name.node == name)
    }

    /// The task called `name`.
    pub fn task(&self, name: &str) -> Option<&Task> {
        self.tasks.iter().find(|t| t.name.node == name)
    }
}
