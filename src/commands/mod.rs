//! One module per CLI verb; `main.rs` parses arguments and calls `run` here.

pub mod act;
pub mod check;
pub mod collect;
pub mod convert;
pub mod demo;
pub mod diff;
pub mod eval;
pub mod export;
pub mod fmt;
pub mod learn;
pub mod learn_rules;
pub mod plan;
pub mod render;
pub mod sample;
mod scene;
pub mod score;
pub mod test;
pub mod urdf_inertia;
