//! Semantic checks: what the grammar cannot see.
//!
//! Takes a parsed file and (for models and scenarios) its domain; hands back every
//! problem found at once: undeclared symbols, arities, unbound variables, probabilities,
//! contradictory outcomes, duplicate names, missing URDF files, links and joints. Its
//! loader (`loaded`) reads files from disk and finds the domain each names;
//! [`crate::load`] builds the typed loaders on it.

mod binding;
mod checker;
mod domain;
mod expect;
mod file;
mod loaded;
mod mechanics;
mod model;
mod paths;
mod scenario;
mod words;

pub use binding::{
    BoundBlock, BoundConfig, BoundLock, BoundObject, PART_OF, ScenarioBinding, SimPredicate,
    UrdfModel, bind,
};
pub use file::{check_bound, check_file};
pub(crate) use loaded::check_loaded_bound;
pub use loaded::{
    Loaded, check_loaded, domain_of, find_domain, find_only_domain, load_domain, parse_path,
    parse_text, parse_text_given, wrong_kind,
};
pub use mechanics::{MAX_FORCE_LIMIT, MAX_FORCE_RATE, MAX_MIN_SPEED, MAX_TIME_LIMIT};
pub use model::STRATEGIES;
pub use paths::check_paths;
