//! Scenarios built in Rust for the simulator tests (the same values as
//! `domains/furniture/*.scenario`), and small helpers to run one action.

#![allow(dead_code, clippy::panic, clippy::unwrap_used, reason = "test helpers fail loudly")]

use std::path::PathBuf;

use capel::sim::{Scene, Trace, execute};
use capel::syntax::ast::*;
use capel::syntax::{Loc, Real, Spanned};
use rand::SeedableRng;

pub fn id(s: &str) -> Ident {
    Spanned::unspanned(s.to_string())
}

fn r3(v: [f64; 3]) -> Spanned<[Real; 3]> {
    Spanned::unspanned(v.map(Real))
}

fn model(name: &str, urdf: &str, at: [f64; 3], free: bool) -> ModelInstance {
    ModelInstance {
        name: id(name),
        urdf: Spanned::unspanned(urdf.to_string()),
        at: r3(at),
        yaw_deg: Spanned::unspanned(Real(0.0)),
        free,
        loc: Loc::default(),
    }
}

struct Obj<'a> {
    name: &'a str,
    ty: &'a str,
    model: &'a str,
    link: &'a str,
    joint: Option<&'a str>,
    closed: Option<JointBound>,
    open: Option<JointBound>,
    graspable: bool,
    binding: Option<f64>,
}

fn object(o: Obj<'_>) -> ObjectDecl {
    ObjectDecl {
        name: id(o.name),
        ty: id(o.ty),
        model: id(o.model),
        link: id(o.link),
        joint: o.joint.map(id),
        closed: o.closed.map(Spanned::unspanned),
        open: o.open.map(Spanned::unspanned),
        graspable: o.graspable,
        binding: o.binding.map(|b| Spanned::unspanned(Real(b))),
        loc: Loc::default(),
    }
}

fn frame(name: &str, model: &str) -> ObjectDecl {
    object(Obj {
        name,
        ty: "frame",
        model,
        link: "frame",
        joint: None,
        closed: None,
        open: None,
        graspable: false,
        binding: None,
    })
}

fn door(name: &str, model: &str) -> ObjectDecl {
    object(Obj {
        name,
        ty: "plane",
        model,
        link: "door",
        joint: Some("door_hinge"),
        closed: Some(JointBound::Below(Real(0.05))),
        open: Some(JointBound::Above(Real(0.3))),
        graspable: false,
        binding: None,
    })
}

fn latch(name: &str, ty: &str, model: &str) -> ObjectDecl {
    object(Obj {
        name,
        ty,
        model,
        link: "latch",
        joint: Some("latch_joint"),
        closed: Some(JointBound::Below(Real(0.01))),
        open: Some(JointBound::Above(Real(0.03))),
        graspable: true,
        binding: Some(3.0),
    })
}

fn lock(object: &str, closed: &str) -> Lock {
    Lock {
        object: id(object),
        condition: Conjunction::new(vec![Literal::pos(Atom::new(
            "jointClosed",
            vec![Term::constant(closed)],
        ))]),
        loc: Loc::default(),
    }
}

fn config(name: &str, joints: &[(&str, f64)], poses: &[(&str, [f64; 3])]) -> Config {
    Config {
        name: id(name),
        joints: joints
            .iter()
            .map(|(o, q)| JointSetting {
                object: id(o),
                position: Spanned::unspanned(Real(*q)),
                loc: Loc::default(),
            })
            .collect(),
        poses: poses
            .iter()
            .map(|(o, at)| PoseSetting {
                object: id(o),
                at: r3(*at),
                loc: Loc::default(),
            })
            .collect(),
        loc: Loc::default(),
    }
}

fn plan(n: u64) -> CollectPlan {
    CollectPlan {
        experiences: Some(Spanned::unspanned(n)),
        seed: Some(Spanned::unspanned(1)),
        noise_deg: Some(Spanned::unspanned(Real(10.0))),
        force_limit: Some(Spanned::unspanned(Real(40.0))),
        force_rate: Some(Spanned::unspanned(Real(50.0))),
        time_limit: Some(Spanned::unspanned(Real(5.0))),
        min_speed: Some(Spanned::unspanned(Real(0.01))),
        loc: Loc::default(),
    }
}

/// Where the scenario files live: URDF paths are relative to this directory.
pub fn scenario_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("domains/furniture")
        .join(format!("{name}.scenario"))
}

pub const BOX_FRONT: [f64; 3] = [0.14, 0.0, 0.09];
pub const BOX_LEFT: [f64; 3] = [0.14, 0.45, 0.09];
pub const BOX_RIGHT: [f64; 3] = [0.14, -0.45, 0.09];
pub const HANDLE_OPEN: f64 = -0.6;
pub const DOOR_OPEN: f64 = 1.0;
pub const LATCH_OPEN: f64 = 0.045;

pub fn box_handle_scenario() -> Scenario {
    Scenario {
        name: id("box-handle"),
        domain: id("furniture"),
        models: vec![
            model(
                "cabinet",
                "../../urdf/cabinet_handle.urdf",
                [0.0, 0.0, 0.0],
                false,
            ),
            model("box", "../../urdf/box.urdf", BOX_FRONT, true),
        ],
        objects: vec![
            frame("o1", "cabinet"),
            door("o2", "cabinet"),
            object(Obj {
                name: "o3",
                ty: "handle",
                model: "cabinet",
                link: "handle",
                joint: Some("handle_joint"),
                closed: Some(JointBound::Above(Real(-0.1))),
                open: Some(JointBound::Below(Real(-0.4))),
                graspable: true,
                binding: None,
            }),
            object(Obj {
                name: "o4",
                ty: "box",
                model: "box",
                link: "box",
                joint: None,
                closed: None,
                open: None,
                graspable: true,
                binding: None,
            }),
        ],
        locks: vec![lock("o2", "o3")],
        blocks: vec![Block {
            blocker: id("o4"),
            blocked: id("o2"),
            region: Spanned::unspanned([
                [Real(0.0), Real(-0.28), Real(0.0)],
                [Real(0.4), Real(0.28), Real(0.5)],
            ]),
            loc: Loc::default(),
        }],
        configs: vec![
            config(
                "locked-blocked",
                &[("o2", 0.0), ("o3", 0.0)],
                &[("o4", BOX_FRONT)],
            ),
            config(
                "unlocked-blocked",
                &[("o2", 0.0), ("o3", HANDLE_OPEN)],
                &[("o4", BOX_FRONT)],
            ),
            config("locked", &[("o2", 0.0), ("o3", 0.0)], &[("o4", BOX_LEFT)]),
            config(
                "unlocked",
                &[("o2", 0.0), ("o3", HANDLE_OPEN)],
                &[("o4", BOX_RIGHT)],
            ),
            config(
                "open",
                &[("o2", DOOR_OPEN), ("o3", HANDLE_OPEN)],
                &[("o4", BOX_LEFT)],
            ),
            config(
                "open-locked",
                &[("o2", DOOR_OPEN), ("o3", 0.0)],
                &[("o4", BOX_RIGHT)],
            ),
        ],
        collect: Some(plan(500)),
        tasks: vec![],
        loc: Loc::default(),
    }
}

pub fn latches_scenario() -> Scenario {
    let l = LATCH_OPEN;
    let d = DOOR_OPEN;
    Scenario {
        name: id("latches"),
        domain: id("furniture"),
        models: vec![
            model(
                "cabinet1",
                "../../urdf/cabinet_latch1.urdf",
                [0.0, 0.0, 0.0],
                false,
            ),
            model(
                "cabinet2",
                "../../urdf/cabinet_latch2.urdf",
                [0.0, 0.8, 0.0],
                false,
            ),
        ],
        objects: vec![
            frame("o1", "cabinet1"),
            door("o2", "cabinet1"),
            object(Obj {
                name: "o3",
                ty: "knob",
                model: "cabinet1",
                link: "knob",
                joint: None,
                closed: None,
                open: None,
                graspable: true,
                binding: None,
            }),
            latch("o4", "latch1", "cabinet1"),
            frame("o5", "cabinet2"),
            door("o6", "cabinet2"),
            object(Obj {
                name: "o7",
                ty: "knob",
                model: "cabinet2",
                link: "knob",
                joint: None,
                closed: None,
                open: None,
                graspable: true,
                binding: None,
            }),
            latch("o8", "latch2", "cabinet2"),
        ],
        locks: vec![lock("o2", "o4"), lock("o6", "o8")],
        blocks: vec![],
        configs: vec![
            config(
                "locked",
                &[("o2", 0.0), ("o4", 0.0), ("o6", 0.0), ("o8", 0.0)],
                &[],
            ),
            config(
                "unlocked",
                &[("o2", 0.0), ("o4", l), ("o6", 0.0), ("o8", l)],
                &[],
            ),
            config(
                "unlocked1",
                &[("o2", 0.0), ("o4", l), ("o6", 0.0), ("o8", 0.0)],
                &[],
            ),
            config(
                "unlocked2",
                &[("o2", 0.0), ("o4", 0.0), ("o6", 0.0), ("o8", l)],
                &[],
            ),
            config("open", &[("o2", d), ("o4", l), ("o6", d), ("o8", l)], &[]),
            config(
                "open1",
                &[("o2", d), ("o4", l), ("o6", 0.0), ("o8", 0.0)],
                &[],
            ),
            config(
                "open2",
                &[("o2", 0.0), ("o4", 0.0), ("o6", d), ("o8", l)],
                &[],
            ),
        ],
        collect: Some(plan(1000)),
        tasks: vec![],
        loc: Loc::default(),
    }
}

pub fn box_handle() -> Scene {
    match Scene::load(&box_handle_scenario(), &scenario_path("box-handle")) {
        Ok(s) => s,
        Err(e) => panic!("box-handle scene: {e:?}"),
    }
}

pub fn latches() -> Scene {
    match Scene::load(&latches_scenario(), &scenario_path("latches")) {
        Ok(s) => s,
        Err(e) => panic!("latches scene: {e:?}"),
    }
}

/// Runs one action without direction noise from configuration `config`.
pub fn act(scene: &Scene, config: &str, object: &str, dir: [f64; 3]) -> Trace {
    let mut settings = scene.settings.clone();
    settings.noise_deg = 0.0;
    let c = scene.config_index(config).unwrap();
    let o = scene.object_index(object).unwrap();
    let mut world = scene.world(c).unwrap();
    let mut rng = rand_chacha::ChaCha12Rng::seed_from_u64(7);
    execute(
        &mut world,
        o,
        nalgebra::Vector3::new(dir[0], dir[1], dir[2]),
        &settings,
        &mut rng,
    )
    .unwrap()
}

pub fn has(atoms: &[String], atom: &str) -> bool {
    atoms.iter().any(|a| a == atom)
}
