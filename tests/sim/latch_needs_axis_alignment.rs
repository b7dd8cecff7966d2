//! The latches: binding friction lets a latch move only when pushed almost exactly along
//! its axis, and the two latch types are oriented so that no single direction opens (or
//! closes) both.

use crate::support::sim as common;

use common::*;

const A: f64 = 35.0;

fn axis(sign: f64, extra_deg: f64) -> [f64; 3] {
    let a = (sign * A + extra_deg).to_radians();
    [a.cos(), a.sin(), 0.0]
}

#[test]
fn a_latch_opens_when_pushed_along_its_axis() {
    let scene = latches();
    let t1 = act(&scene, "both-locked", "o4", axis(1.0, 0.0));
    assert!(has(&t1.after, "(jointOpen o4)"), "{t1:#?}");
    let t2 = act(&scene, "both-locked", "o8", axis(-1.0, 0.0));
    assert!(has(&t2.after, "(jointOpen o8)"), "{t2:#?}");
}

#[test]
fn a_latch_stays_shut_when_pushed_30_degrees_off_its_axis() {
    let scene = latches();
    for extra in [-30.0, 30.0] {
        let t = act(&scene, "both-locked", "o4", axis(1.0, extra));
        assert!(has(&t.after, "(jointClosed o4)"), "{extra}: {t:#?}");
        let t = act(&scene, "both-locked", "o8", axis(-1.0, extra));
        assert!(has(&t.after, "(jointClosed o8)"), "{extra}: {t:#?}");
    }
    // Tilted out of the horizontal plane as well.
    let a = A.to_radians();
    let up = 30f64.to_radians();
    let t = act(
        &scene,
        "both-locked",
        "o4",
        [a.cos() * up.cos(), a.sin() * up.cos(), up.sin()],
    );
    assert!(has(&t.after, "(jointClosed o4)"), "{t:#?}");
}

#[test]
fn a_latch_closes_when_pushed_back_along_its_axis() {
    let scene = latches();
    let [x, y, z] = axis(1.0, 0.0);
    let t = act(&scene, "both-unlocked", "o4", [-x, -y, -z]);
    assert!(has(&t.after, "(jointClosed o4)"), "{t:#?}");
}

/// Directions spread evenly over the sphere (a Fibonacci lattice).
fn sphere(n: usize) -> Vec<[f64; 3]> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = golden * i as f64;
            [r * phi.cos(), r * phi.sin(), z]
        })
        .collect()
}

#[test]
fn no_single_direction_opens_or_closes_both_latch_types() {
    let scene = latches();
    let mut dirs = sphere(120);
    // The directions between the two axes, where an overlap would show first.
    for k in -8..=8 {
        dirs.push(axis(0.0, f64::from(k) * 5.0));
    }
    let (mut opened1, mut opened2) = (0, 0);
    for d in &dirs {
        let a = act(&scene, "both-locked", "o4", *d);
        let b = act(&scene, "both-locked", "o8", *d);
        let (oa, ob) = (
            has(&a.after, "(jointOpen o4)"),
            has(&b.after, "(jointOpen o8)"),
        );
        opened1 += usize::from(oa);
        opened2 += usize::from(ob);
        assert!(!(oa && ob), "{d:?} opens both latches");
        let back = [-d[0], -d[1], -d[2]];
        let a = act(&scene, "both-unlocked", "o4", back);
        let b = act(&scene, "both-unlocked", "o8", back);
        assert!(
            !(has(&a.after, "(jointClosed o4)") && has(&b.after, "(jointClosed o8)")),
            "{back:?} closes both latches"
        );
    }
    assert!(
        opened1 > 0 && opened2 > 0,
        "some lattice direction should open each latch: {opened1} {opened2}"
    );
}

#[test]
fn pulling_the_knob_opens_an_unlatched_door_only() {
    let scene = latches();
    let t = act(&scene, "first-unlocked", "o3", [1.0, 0.0, 0.0]);
    assert!(has(&t.after, "(jointOpen o2)"), "{t:#?}");
    let t = act(&scene, "first-unlocked", "o7", [1.0, 0.0, 0.0]);
    assert!(!has(&t.after, "(jointOpen o6)"), "{t:#?}");
}
