//! The box: it blocks the door physically (its collider is in the door's swing) until it
//! is pushed left or right.

use crate::support::sim as common;

use common::*;

#[test]
fn pushing_the_box_left_or_right_unblocks_the_door() {
    let scene = box_handle();
    for dir in [[0.0, 1.0, 0.0], [0.0, -1.0, 0.0]] {
        let t = act(&scene, "unlocked-blocked", "o4", dir);
        assert!(
            has(&t.before, "(blocked o2)") && has(&t.before, "(blocking o4)"),
            "{t:#?}"
        );
        assert!(!has(&t.after, "(blocked o2)"), "push {dir:?}: {t:#?}");
        assert!(!has(&t.after, "(blocking o4)"), "push {dir:?}: {t:#?}");
    }
}

#[test]
fn the_door_cannot_open_through_the_box() {
    let scene = box_handle();
    let t = act(&scene, "unlocked-blocked", "o3", [1.0, 0.0, 0.0]);
    assert!(!has(&t.after, "(jointOpen o2)"), "{t:#?}");
    assert!(t.joints_after["o2"] < 0.1, "{t:#?}");
    assert!(has(&t.after, "(blocked o2)"), "{t:#?}");
}

#[test]
fn once_the_box_is_aside_the_door_opens() {
    let scene = box_handle();
    let t = act(&scene, "unlocked", "o3", [1.0, 0.0, 0.0]);
    assert!(!has(&t.before, "(blocked o2)"), "{t:#?}");
    assert!(has(&t.after, "(jointOpen o2)"), "{t:#?}");
}
