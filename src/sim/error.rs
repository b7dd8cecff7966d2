//! The errors of the simulator: loading URDF, binding scenario objects, running actions.

use std::path::PathBuf;

use miette::Diagnostic;
use thiserror::Error;

use crate::syntax::Diagnostics;

/// What can go wrong building a scene, running an action or writing its output.
#[derive(Debug, Error, Diagnostic)]
pub enum SimError {
    /// The scenario does not bind to its URDF files: the problems `check` reports.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Binding(Diagnostics),

    /// rapier built no body for a link an object names.
    #[error("link `{link}` of model `{model}` has no body (in `{}`)", path.display())]
    #[diagnostic(
        code(capel::sim::empty_link),
        help(
            "give the link a `<collision>` and an `<inertial>`: rapier drops empty links on fixed joints"
        )
    )]
    EmptyLink {
        /// The model's name in the scenario.
        model: String,
        /// The URDF link.
        link: String,
        /// The model's URDF file.
        path: PathBuf,
    },

    /// An object's joint is not the one that moves its link.
    #[error("joint `{joint}` of model `{model}` does not move link `{link}`")]
    #[diagnostic(
        code(capel::sim::joint_link),
        help("an object's `:joint` must be the joint whose child is the object's `:link`")
    )]
    JointNotOnLink {
        /// The model's name in the scenario.
        model: String,
        /// The URDF joint.
        joint: String,
        /// The object's URDF link.
        link: String,
    },

    /// An object name the scenario does not declare.
    #[error("`{name}` is not an object of scenario `{scenario}`")]
    #[diagnostic(code(capel::sim::unknown_object), help("objects: {known}"))]
    UnknownObject {
        /// The name asked for.
        name: String,
        /// The scenario's name.
        scenario: String,
        /// The scenario's objects, for the help.
        known: String,
    },

    /// A configuration name (or index) the scenario does not have.
    #[error("scenario `{scenario}` has no configuration `{name}`")]
    #[diagnostic(code(capel::sim::unknown_config), help("configurations: {known}"))]
    UnknownConfig {
        /// The name (or index) asked for.
        name: String,
        /// The scenario's name.
        scenario: String,
        /// The scenario's configurations, for the help.
        known: String,
    },

    /// A joint position set (or a lock declared) on an object without a joint.
    #[error("object `{object}` has no joint to set or lock")]
    #[diagnostic(
        code(capel::sim::no_joint),
        help("give the object a `:joint` in `:objects`")
    )]
    NoJoint {
        /// The object's name.
        object: String,
    },

    /// A configuration places an object that is not a free body.
    #[error("object `{object}` is not a free body, so a configuration cannot place it")]
    #[diagnostic(
        code(capel::sim::not_free),
        help("mark its model `:free`, or set a joint position instead")
    )]
    NotFree {
        /// The object's name.
        object: String,
    },

    /// Collection needs a configuration to start from.
    #[error("scenario `{scenario}` has no configurations to start from")]
    #[diagnostic(
        code(capel::sim::no_configs),
        help("add at least one `(config ...)` to `:configs`")
    )]
    NoConfigs {
        /// The scenario's name.
        scenario: String,
    },

    /// Collection needs an object to grasp.
    #[error("scenario `{scenario}` has no graspable object")]
    #[diagnostic(
        code(capel::sim::no_graspable),
        help("mark at least one object `:graspable`")
    )]
    NoGraspable {
        /// The scenario's name.
        scenario: String,
    },

    /// An action's direction is zero (or not finite).
    #[error("the direction must not be the zero vector")]
    #[diagnostic(
        code(capel::sim::zero_direction),
        help("give three numbers that are not all zero, e.g. `1 0 0`")
    )]
    ZeroDirection,

    /// Writing an output file failed.
    #[error("cannot write `{}`", path.display())]
    #[diagnostic(code(capel::sim::io))]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },

    /// Drawing a picture failed.
    #[error("cannot draw `{}`: {message}", path.display())]
    #[diagnostic(code(capel::sim::draw), help("use a `.png` or `.svg` output path"))]
    Render {
        /// The picture's file.
        path: PathBuf,
        /// What plotters reported.
        message: String,
    },

    /// rayon could not build its pool; the message it gave.
    #[error("cannot build the thread pool: {0}")]
    #[diagnostic(code(capel::sim::threads))]
    Threads(String),
}
