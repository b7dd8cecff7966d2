//! `render` draws every object of a scene to SVG and PNG.

#![allow(clippy::unwrap_used, reason = "tests fail loudly")]

use crate::support::sim as common;

use capel::sim::render;

#[test]
fn render_writes_svg_and_png_with_every_object() {
    let scene = common::box_handle();
    let world = scene.world(0).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("scene.svg");
    render(&world, "box-handle", &[], &svg).unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"));
    for label in ["o1 frame", "o2 plane", "o3 handle", "o4 box"] {
        assert!(text.contains(label), "legend lacks {label}");
    }
    let png = dir.path().join("scene.png");
    render(&world, "box-handle", &[], &png).unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..4], b"\x89PNG");
    assert!(render(&world, "box-handle", &[], &dir.path().join("scene.bmp")).is_err());
}
