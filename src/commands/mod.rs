//! One module per CLI verb; `main.rs` parses arguments and calls `run` here.

pub mod check;
pub mod fmt;
