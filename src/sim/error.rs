//! The errors of the simulator: loading URDF, binding scenario objects, running actions.

use std::path::PathBuf;

use miette::Diagnostic;
use thiserror::Error;

use crate::syntax::Diagnostics;

#[derive(Debug, Error, Diagnostic)]
pub enum SimError {
    /// The scenario does not bind to its URDF files: the problems `check` reports.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Binding(Diagnostics),

    #[error("link `{link}` of model `{model}` has no body (in `{}`)", path.display())]
    #[diagnostic(
        code(capel::sim::empty_link),
        help(
            "give the link a `<collision>` and an `<inertial>`: rapier drops empty links on fixed joints"
        )
    )]
    EmptyLink {
        model: String,
        link: String,
        path: PathBuf,
    },

    #[error("joint `{joint}` of model `{model}` does not move link `{link}`")]
    #[diagnostic(
        code(capel::sim::joint_link),
        help("an object's `:joint` must be the joint whose child is the object's `:link`")
    )]
    JointNotOnLink {
        model: String,
        joint: String,
        link: String,
    },

    #[error("`{name}` is not an object of scenario `{scenario}`")]
    #[diagnostic(code(capel::sim::unknown_object), help("objects: {known}"))]
    UnknownObject {
        name: String,
        scenario: String,
        known: String,
    },

    #[error("scenario `{scenario}` has no configuration `{name}`")]
    #[diagnostic(code(capel::sim::unknown_config), help("configurations: {known}"))]
    UnknownConfig {
        name: String,
        scenario: String,
        known: String,
    },

    #[error("object `{object}` has no joint to set or lock")]
    #[diagnostic(
        code(capel::sim::no_joint),
        help("give the object a `:joint` in `:objects`")
    )]
    NoJoint { object: String },

    #[error("object `{object}` is not a free body, so a configuration cannot place it")]
    #[diagnostic(
        code(capel::sim::not_free),
        help("mark its model `:free`, or set a joint position instead")
    )]
    NotFree { object: String },

    #[error("scenario `{scenario}` has no configurations to start from")]
    #[diagnostic(
        code(capel::sim::no_configs),
        help("add at least one `(config ...)` to `:configs`")
    )]
    NoConfigs { scenario: String },

    #[error("scenario `{scenario}` has no graspable object")]
    #[diagnostic(
        code(capel::sim::no_graspable),
        help("mark at least one object `:graspable`")
    )]
    NoGraspable { scenario: String },

    #[error("the direction must not be the zero vector")]
    #[diagnostic(
        code(capel::sim::zero_direction),
        help("give three numbers that are not all zero, e.g. `1 0 0`")
    )]
    ZeroDirection,

    #[error("cannot write `{}`", path.display())]
    #[diagnostic(code(capel::sim::io))]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },

    #[error("cannot draw `{}`: {message}", path.display())]
    #[diagnostic(code(capel::sim::render), help("use a `.png` or `.svg` output path"))]
    Render { path: PathBuf, message: String },

    #[error("cannot build the thread pool: {0}")]
    #[diagnostic(code(capel::sim::threads))]
    Threads(String),
}
