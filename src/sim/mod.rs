//! The simulator: URDF furniture in rapier3d ([`Scene`], [`World`]), the mechanisms,
//! the force-controlled push/pull action ([`execute`]), the relational abstraction
//! ([`relational_state`]) and random data collection ([`collect`]).
//!
//! Build a scene once with [`Scene::new`] from a checked scenario, take a settled copy of a configuration with
//! [`Scene::world`], act with [`execute`], read the state with [`relational_state`].
//!
//! The modules form layers, bottom to top, each importing only those below it: `types`
//! (ids, time step, joint kinds, settings, the rapier sets), `error`, `urdf`, `mechanism`
//! (lock, block and binding-friction rules as plain data), `scene`, `world`,
//! `abstraction`, `step` (the mechanisms applied each step), `settle`, `controller`,
//! `collect`, `render`.

mod abstraction;
mod collect;
mod controller;
mod error;
mod mechanism;
mod render;
mod scene;
mod settle;
mod step;
mod types;
mod urdf;
mod world;

pub use crate::check::{PART_OF, SimPredicate};
pub use abstraction::{effect, holds, relational_state};
pub use collect::{Collection, collect, experience_rng, record, run_experience};
pub use controller::{Trace, execute, perturb};
pub use error::SimError;
pub use render::{Arrow, render};
pub use scene::{Scene, SimObject};
pub use settle::{Unsettled, check_settled, settle_diagnostics, settled_scene, unsettled_joints};
pub use types::{ActionSettings, JointKind, SETTLE_SECONDS, SceneObjectId, TIME_STEP};
pub use world::World;
