//! The simulator: URDF furniture in rapier3d ([`Scene`], [`World`]), the mechanisms,
//! the force-controlled push/pull action ([`execute`]), the relational abstraction
//! ([`relational_state`]) and random data collection ([`collect`]).
//!
//! Build a scene once with [`Scene::new`] from a checked scenario, take a settled copy of a configuration with
//! [`Scene::world`], act with [`execute`], read the state with [`relational_state`].

mod abstraction;
mod collect;
mod controller;
mod error;
mod mechanism;
mod render;
mod scene;
mod settle;
mod urdf;
mod world;

pub use crate::check::{PART_OF, SimPredicate};
pub use abstraction::{effect, holds, relational_state};
pub use collect::{Collection, collect, experience_rng, record, run_experience};
pub use controller::{ActionSettings, Trace, execute, perturb};
pub use error::SimError;
pub use render::{Arrow, render};
pub use scene::{JointKind, ObjectId, SETTLE_SECONDS, Scene, SimObject, TIME_STEP};
pub use settle::{Unsettled, check_settled, settle_diagnostics, settled_scene, unsettled_joints};
pub use world::World;
