//! The command line as a user runs it: `capel test` reports and `capel demo`.

#[path = "../support/mod.rs"]
mod support;

mod capel_test_reports;
mod demo_runs_the_main_job;
