//! The rotary handle: the door opens when pulled along its normal only while the handle is
//! open; a locked door does not move even at the force limit; pushing the handle down
//! opens it.

use crate::support::sim as common;

use capel::experience::Termination;
use common::*;

#[test]
fn pulling_the_handle_along_the_door_normal_opens_the_door_only_when_the_handle_is_open() {
    let scene = box_handle();
    let open = act(&scene, "unlocked", "o3", [1.0, 0.0, 0.0]);
    assert!(has(&open.after, "(jointOpen o2)"), "{open:#?}");
    assert!(!has(&open.after, "(jointClosed o2)"), "{open:#?}");

    let locked = act(&scene, "locked", "o3", [1.0, 0.0, 0.0]);
    assert!(has(&locked.after, "(jointClosed o2)"), "{locked:#?}");
    assert!(!has(&locked.after, "(jointOpen o2)"), "{locked:#?}");
}

#[test]
fn a_locked_door_does_not_move_at_the_force_limit() {
    let scene = box_handle();
    let t = act(&scene, "locked", "o3", [1.0, 0.0, 0.0]);
    assert_eq!(t.termination, Termination::ForceLimit, "{t:#?}");
    assert!(t.peak_force >= scene.settings.force_limit - 1e-9, "{t:#?}");
    let moved = (t.joints_after["o2"] - t.joints_before["o2"]).abs();
    assert!(moved < 0.01, "door moved {moved} rad: {t:#?}");
}

#[test]
fn pushing_the_handle_down_opens_it() {
    let scene = box_handle();
    let t = act(&scene, "locked", "o3", [0.0, 0.0, -1.0]);
    assert!(has(&t.before, "(jointClosed o3)"), "{t:#?}");
    assert!(has(&t.after, "(jointOpen o3)"), "{t:#?}");
    assert!(!has(&t.after, "(jointClosed o3)"), "{t:#?}");
    // And pushing it up closes it again.
    let back = act(&scene, "unlocked", "o3", [0.0, 0.0, 1.0]);
    assert!(has(&back.after, "(jointClosed o3)"), "{back:#?}");
}

#[test]
fn pushing_the_open_door_back_closes_it() {
    let scene = box_handle();
    let t = act(&scene, "open-unlocked", "o3", [-1.0, 0.0, 0.0]);
    assert!(has(&t.before, "(jointOpen o2)"), "{t:#?}");
    assert!(has(&t.after, "(jointClosed o2)"), "{t:#?}");
}
