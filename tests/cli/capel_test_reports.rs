//! `capel test`: expectations in scenario files catch furniture that does not do what its
//! author meant, say what happened instead, and keep learned-model snapshots.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::support::root;

fn capel(args: &[&str], threads: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_capel"))
        .args(args)
        .current_dir(root())
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .unwrap()
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

#[test]
fn a_lock_that_never_releases_is_caught_before_any_simulation() {
    let out = capel(
        &["test", "tests/fixtures/errors/lock-never-releases.scenario"],
        "2",
    );
    assert_ne!(out.status.code(), Some(0));
    // `capel check` finds the root cause (the handle held by its own closed state), and
    // not the door that waits on it; nothing is simulated.
    let err = String::from_utf8(out.stderr.clone()).unwrap();
    assert_eq!(
        err.matches("capel::check::lock-never-releases").count(),
        1,
        "{err}"
    );
    assert!(err.contains("the lock on `o3` can never release"), "{err}");
    assert!(!stdout(&out).contains("PASS"), "{}", stdout(&out));
}

#[test]
fn a_configuration_that_does_not_hold_fails_its_settle_check_with_the_values() {
    let out = capel(
        &[
            "test",
            "tests/fixtures/expect/config-does-not-hold.scenario",
            "--format",
            "json",
        ],
        "2",
    );
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let items = v.as_array().unwrap();
    let bad = items
        .iter()
        .find(|o| o["name"] == "settle-lid-open")
        .unwrap();
    assert_eq!(bad["passed"], false);
    assert_eq!(bad["kind"], "settle");
    let detail = bad["detail"][0].as_str().unwrap();
    assert!(
        detail.starts_with("joint of `o2`: set 1.0000, reached -0.0006"),
        "{detail}"
    );
    let good = items.iter().find(|o| o["name"] == "settle-closed").unwrap();
    assert_eq!(good["passed"], true);
}

/// A scratch copy of a small scenario with a snapshot expectation.
fn snapshot_scenario(dir: &Path) -> PathBuf {
    let urdf = root().join("urdf/cabinet_handle.urdf");
    let text = format!(
        r#"(scenario snap
  :domain furniture
  (:models
    (cabinet "{}" :at (0.0 0.0 0.0) :yaw-deg 0.0))
  (:objects
    (o1 frame :model cabinet :link frame)
    (o2 plane :model cabinet :link door :joint door_hinge :closed-below 0.05 :open-above 0.3)
    (o3 handle :model cabinet :link handle :joint handle_joint :closed-above -0.1 :open-below -0.4 :graspable))
  (:locks
    (lock o2 :while (and (jointClosed o2) (jointClosed o3))))
  (:configs
    (config locked :joints ((o2 0.0) (o3 0.0)))
    (config unlocked :joints ((o2 0.0) (o3 -0.6))))
  (:collect :experiences 120 :seed 2 :noise-deg 10.0 :force-limit 40.0 :force-rate 50.0 :time-limit 5.0 :min-speed 0.01)
  (:expect
    (snapshot handle-k3 :model "snap-k3.rules" :strategy capel-simul :k 3 :seed 1)))
"#,
        urdf.display()
    );
    let path = dir.join("snap.scenario");
    std::fs::write(&path, text).unwrap();
    std::fs::copy(
        root().join("domains/furniture/domain.capel"),
        dir.join("domain.capel"),
    )
    .unwrap();
    path
}

#[test]
fn a_changed_snapshot_fails_with_its_diff_until_accepted() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = snapshot_scenario(dir.path());
    let s = scenario.to_str().unwrap();
    let snap = dir.path().join("snap-k3.rules");

    // No snapshot yet: the expectation fails and says so.
    let out = capel(&["test", s], "2");
    assert_eq!(out.status.code(), Some(1), "{}", stdout(&out));
    assert!(stdout(&out).contains("no snapshot"), "{}", stdout(&out));
    assert!(!snap.exists());

    // --accept writes it; the next run passes.
    let out = capel(&["test", s, "--accept"], "2");
    assert_eq!(out.status.code(), Some(0), "{}", stdout(&out));
    assert!(snap.exists());
    let out = capel(&["test", s], "2");
    assert_eq!(out.status.code(), Some(0), "{}", stdout(&out));

    // Edit one probability of the committed snapshot: the run fails with the diff.
    let text = std::fs::read_to_string(&snap).unwrap();
    let start = text.find("(default :outcomes ((").unwrap() + "(default :outcomes ".len();
    // Past the noise outcome (and its `:support`) and the list's closing parenthesis.
    let noise = start + text[start..].find("noise").unwrap();
    let end = noise + text[noise..].find(')').unwrap() + "))".len();
    let edited = format!(
        "{}((0.2 (and)) (0.8 noise)){}",
        &text[..start],
        &text[end..]
    );
    assert_ne!(edited, text);
    std::fs::write(&snap, &edited).unwrap();
    let out = capel(&["test", s, "--review"], "2");
    assert_eq!(out.status.code(), Some(1));
    let review = stdout(&out);
    assert!(
        review.contains("FAIL snap handle-k3 (snapshot)"),
        "{review}"
    );
    assert!(review.contains("--- snap-k3.rules (snapshot)"), "{review}");
    assert!(
        review.contains("~ "),
        "the diff names the changed outcome: {review}"
    );
    // Byte-identical reports with one and two threads.
    let one = capel(&["test", s, "--format", "json"], "1");
    let two = capel(&["test", s, "--format", "json"], "2");
    assert_eq!(one.stdout, two.stdout);
    // Accepting again restores a passing run.
    assert_eq!(capel(&["test", s, "--accept"], "2").status.code(), Some(0));
    assert_eq!(capel(&["test", s], "2").status.code(), Some(0));
}

#[test]
fn the_shipped_scenarios_meet_their_expectations_and_report_junit() {
    let dir = tempfile::tempdir().unwrap();
    let junit = dir.path().join("report.xml");
    let out = capel(
        &["test", "domains/", "--junit", junit.to_str().unwrap()],
        "2",
    );
    assert_eq!(out.status.code(), Some(0), "{}", stdout(&out));
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert!(xml.contains("<testsuite name=\"box-handle\""), "{xml}");
    assert!(xml.contains("<testsuite name=\"latches\""), "{xml}");
    assert!(xml.contains("failures=\"0\""), "{xml}");
    assert!(!xml.contains("<failure"), "{xml}");
    // Every mechanism of the shipped scenarios has an expectation.
    let text = stdout(&out);
    for name in [
        "unlock-handle",
        "lock-handle",
        "open-door",
        "close-door",
        "box-left",
        "box-right",
        "unlock-latch1",
        "unlock-latch2",
        "lock-latch1",
        "lock-latch2",
        "open-first",
        "open-second",
        "close-first",
        "close-second",
        "pull-out",
        "push-in",
    ] {
        assert!(
            text.contains(&format!(" {name} (")),
            "no expectation {name}: {text}"
        );
    }
}
