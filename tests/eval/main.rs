//! The paper's evaluation: planning tests, calibration, replay and resumable sweeps.

#[path = "../support/mod.rs"]
mod support;

mod best_initialisation;
mod demo_rule_matches_the_simulator;
mod eval_calibration;
mod eval_replay;
mod eval_scores_hand_model;
mod eval_sweep_resumes_identically;
