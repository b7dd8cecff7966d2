//! The file formats: parsing, diagnostics, the canonical printer, round trips and the model diff.

#[path = "../support/mod.rs"]
mod support;

mod diagnostics;
mod experience_files_are_validated;
mod fuzz;
mod golden_formats;
mod learned_rules_round_trip;
mod model_diff;
mod roundtrip_props;
