//! A collected dataset is useful for learning: every graspable object type changes the
//! relational state in some experiences, and most actions of each type do not (the
//! paper's void effects). Prints the effect histogram (non-void fraction per type).

#![allow(clippy::unwrap_used, reason = "tests fail loudly")]

use crate::support::sim as common;

use std::collections::BTreeMap;

use capel::sim::collect;

fn histogram(name: &str, n: u64) -> BTreeMap<String, (usize, usize)> {
    let scene = common::scene(name);
    let data = collect(&scene, n, 11).unwrap();
    let mut h: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    for e in &data.experiences {
        let i = scene.object_index(&e.object).unwrap();
        let entry = h.entry(scene.objects[i].ty.clone()).or_default();
        entry.0 += usize::from(e.before != e.after);
        entry.1 += 1;
    }
    for (ty, (changed, all)) in &h {
        println!(
            "{name} {ty}: {changed}/{all} = {:.2} non-void",
            *changed as f64 / *all as f64
        );
    }
    h
}

#[test]
fn every_graspable_type_changes_the_state_in_box_handle_data() {
    let h = histogram("box-handle", 240);
    for ty in ["handle", "box"] {
        let (changed, all) = h[ty];
        assert!(changed > 0 && changed < all, "{ty}: {changed}/{all}");
    }
}

#[test]
fn every_graspable_type_changes_the_state_in_latch_data() {
    let h = histogram("latches", 240);
    for ty in ["knob", "latch1", "latch2"] {
        let (changed, all) = h[ty];
        assert!(changed > 0 && changed < all, "{ty}: {changed}/{all}");
    }
}
