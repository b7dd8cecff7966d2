//! Settle checks: every configuration whose joints move more than its tolerance while it
//! settles (a lid that falls shut, a value outside the URDF limits pushed back), as
//! diagnostics on the configuration's joint values with the physics behind them.

use std::path::Path;

use super::scene::{ObjectId, Scene};
use crate::load::{CheckedScenario, checked_scenario};
use crate::syntax::ast::{DEFAULT_SETTLE_TOLERANCE, Scenario};
use crate::syntax::{Diagnostics, Problem};

/// Standard gravity, m/s^2 (the simulator's).
const GRAVITY: f64 = 9.81;

/// One joint that did not hold its value through settling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unsettled {
    /// Index into the scenario's configurations.
    pub config: usize,
    /// Index of the configuration's joint setting (`:joints`), in file order.
    pub setting: usize,
    pub object: ObjectId,
    pub set: f64,
    pub reached: f64,
    pub tolerance: f64,
}

/// The joints of configuration `config` that moved more than its `:settle-tolerance`
/// while settling, and how many joints it sets.
pub fn unsettled_joints(
    scene: &Scene,
    scenario: &Scenario,
    config: usize,
) -> (Vec<Unsettled>, usize) {
    let tolerance = scenario
        .configs
        .get(config)
        .and_then(|c| c.settle_tolerance.as_ref())
        .map_or(DEFAULT_SETTLE_TOLERANCE, |t| t.get());
    let joints = scene.settled.get(config).map(Vec::as_slice).unwrap_or(&[]);
    let moved = joints
        .iter()
        .enumerate()
        .filter(|(_, (_, set, reached))| {
            let moved = (reached - set).abs();
            moved.is_nan() || moved > tolerance
        })
        .map(|(setting, &(object, set, reached))| Unsettled {
            config,
            setting,
            object,
            set,
            reached,
            tolerance,
        })
        .collect();
    (moved, joints.len())
}

/// The settle check of `capel check --settle` (and of collection and evaluation): every
/// joint of every configuration not marked `:unsettled` that moved more than its
/// tolerance, as a diagnostic on the joint value, with the joint's friction against the
/// gravity torque of its part.
pub fn settle_diagnostics(scene: &Scene, checked: &CheckedScenario) -> Diagnostics {
    let s = &checked.scenario;
    let mut diags = Diagnostics::default();
    for (i, c) in s.configs.iter().enumerate() {
        if c.unsettled {
            continue;
        }
        for u in unsettled_joints(scene, s, i).0 {
            let Some(setting) = c.joints.get(u.setting) else {
                continue;
            };
            let name = &scene.objects[u.object].name;
            diags.push(
                Problem::error(
                    "capel::check::settle",
                    format!(
                        "config `{}` does not hold: `{name}` moves from {:.4} to {:.4} while settling",
                        c.name.node, u.set, u.reached
                    ),
                    setting.position.span,
                )
                .label(format!(
                    "set {:.4}, reached {:.4} (tolerance {})",
                    u.set, u.reached, u.tolerance
                ))
                .help(hint(checked, u.object))
                .in_source(&checked.src),
            );
        }
    }
    diags
}

/// The scene of `checked`, built and settled, refused (with [`settle_diagnostics`]) when
/// a configuration does not hold through settling: it is not what its author set. What
/// collection and evaluation run on.
pub fn settled_scene(checked: &CheckedScenario) -> miette::Result<Scene> {
    let scene = Scene::new(checked)?;
    let settle = settle_diagnostics(&scene, checked);
    if settle.has_errors() {
        return Err(settle.into());
    }
    Ok(scene)
}

/// `capel check --settle` for one scenario file: load and check it (with `domain` if
/// given), build its scene, settling every configuration, and report each configuration
/// that does not hold. `Err` when the scenario does not pass its checks or cannot be
/// built; `Ok` holds the settle problems (empty when every configuration holds).
pub fn check_settled(path: &Path, domain: Option<&Path>) -> miette::Result<Diagnostics> {
    let checked = checked_scenario(path, domain)?;
    let scene = Scene::new(&checked)?;
    Ok(settle_diagnostics(&scene, &checked))
}

/// Why a joint may not hold, from its URDF: its friction against the gravity load of its
/// link (m·g·r for a hinge, r the centre of mass's distance from the joint; m·g for a
/// slide).
fn hint(checked: &CheckedScenario, object: ObjectId) -> String {
    let b = &checked.binding;
    let tail = "or mark the configuration `:unsettled` (a value outside the joint's URDF limits is pushed back to them)";
    let Some(joint) = b.joint(object.index()) else {
        return format!("the part moved: {tail}");
    };
    let link = b.link(object.index());
    let m = link.inertial.mass.value;
    let friction = joint.dynamics.as_ref().map_or(0.0, |d| d.friction);
    let revolute = matches!(
        joint.joint_type,
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous
    );
    if revolute {
        let [x, y, z] = link.inertial.origin.xyz.0;
        let r = (x * x + y * y + z * z).sqrt();
        format!(
            "joint `{}` has friction {friction} N·m; gravity pulls link `{}` ({m} kg, centre of mass {r:.3} m from the joint) with up to m·g·r = {:.3} N·m: raise `<dynamics friction>` above that (and `:force-limit` with it, so that an action still moves the part), {tail}",
            joint.name,
            link.name,
            m * GRAVITY * r
        )
    } else {
        format!(
            "joint `{}` has friction {friction} N; gravity pulls link `{}` ({m} kg) with up to m·g = {:.3} N: raise `<dynamics friction>` above that (and `:force-limit` with it), {tail}",
            joint.name,
            link.name,
            m * GRAVITY
        )
    }
}
