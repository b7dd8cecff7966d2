//! The command line as a user runs it: `capel test` reports, `capel demo`, and every
//! verb on bad arguments, closed pipes, modes and standard input; what `learn-rules`
//! reports.

#[path = "../support/mod.rs"]
mod support;

mod capel_test_reports;
mod cli_arguments;
mod demo_runs_the_main_job;
mod learn_rules_reports;
mod render_draws_learned_directions;
mod score_capel_models;
