//! Helpers shared by the test crates: learner fixtures and ground truth (`learner`),
//! the shipped furniture scenes (`sim`), and synthetic CAPEL worlds (`capel_world`).

#![allow(
    dead_code,
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "test helpers fail loudly; each test crate uses some of them"
)]

use std::path::Path;

pub mod capel_world;
pub mod learner;
pub mod sim;

/// Runs the `capel` binary with `args`, asserting it succeeds (its standard error in the
/// failure message), and returns its standard output.
pub fn capel_ok(args: &[&str]) -> String {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_capel"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "capel {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The project's root, where `domains/`, `urdf/` and `tests/fixtures/` are.
pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}
