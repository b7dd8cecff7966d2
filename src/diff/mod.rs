//! Semantic diff of two models: which learned actions, rules and outcomes differ.
//!
//! Learned actions are matched across the files by centroid (optimal assignment on the
//! angle between directions; actions without a direction by name), then rules by their
//! action, deictic references and context (variables renamed in binding order, literals
//! as sets), then outcomes by the changes they make. Probabilities that moved by more
//! than the tolerance are changes.

mod assignment;
mod files;
mod models;

pub use assignment::assign;
pub use files::{diff_paths, read_model};
pub use models::{Change, Entry, ModelDiff, Tolerance, diff_models};
