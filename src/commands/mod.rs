//! One module per CLI verb; `main.rs` parses arguments and calls `run` here.

pub mod check;
pub mod diff;
pub mod fmt;
pub mod learn_rules;
pub mod sample;
