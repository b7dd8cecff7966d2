//! Settling: a scene's constructors ([`Scene::new`]) set and settle each configuration
//! once, and the settle checks report every configuration whose joints move more than its
//! tolerance while it settles (a lid that falls shut, a value outside the URDF limits
//! pushed back), as diagnostics on its joint values with the physics behind them.

use std::path::Path;

use super::error::SimError;
use super::scene::{Prepared, Scene, SettledJoint};
use super::types::{SETTLE_SECONDS, SceneObjectId};
use super::world::World;
use crate::check::{BoundConfig, ScenarioBinding, bind};
use crate::load::{CheckedScenario, checked_scenario};
use crate::syntax::ast::{DEFAULT_SETTLE_TOLERANCE, Scenario};
use crate::syntax::{Diagnostics, Problem};

/// Standard gravity, m/s^2 (the simulator's).
const GRAVITY: f64 = 9.81;

impl Scene {
    /// Builds the world of a checked scenario and settles every configuration.
    pub fn new(checked: &CheckedScenario) -> Result<Scene, SimError> {
        Scene::build(&checked.scenario, &checked.binding)
    }

    /// Binds `scenario` (whose URDF paths are relative to `scenario_path`'s directory) to
    /// its URDF files, then builds it as [`Scene::new`] does. Prefer [`Scene::new`] with a
    /// scenario from [`crate::load::checked_scenario`], which reads the URDF files once.
    pub fn load(scenario: &Scenario, scenario_path: &Path) -> Result<Scene, SimError> {
        let binding = bind(scenario, scenario_path)
            .map_err(|problems| SimError::Binding(Diagnostics::new(problems)))?;
        Scene::build(scenario, &binding)
    }

    /// Builds the world of `scenario` from its binding and settles every configuration.
    pub fn build(scenario: &Scenario, binding: &ScenarioBinding) -> Result<Scene, SimError> {
        let (mut scene, template) = Scene::assemble(scenario, binding)?;
        for c in &binding.configs {
            let (prepared, settled) = scene.settle_config(&template, c)?;
            scene.prepared.push(prepared);
            scene.settled.push(settled);
        }
        Ok(scene)
    }

    /// Sets configuration `c` on a copy of `template` and settles it: the settled physics
    /// and, per joint it sets, (object, position set, position after settling).
    fn settle_config(
        &self,
        template: &Prepared,
        c: &BoundConfig,
    ) -> Result<(Prepared, Vec<SettledJoint>), SimError> {
        let mut world = World::start(self, template);
        let mut set = Vec::new();
        for &(i, q) in &c.joints {
            world.set_joint_position(SceneObjectId(i), q)?;
            set.push((SceneObjectId(i), q));
        }
        for &(i, at) in &c.poses {
            world.set_position(SceneObjectId(i), at)?;
        }
        world.settle(SETTLE_SECONDS);
        let settled = set
            .into_iter()
            .map(|(i, q)| (i, q, world.joint_position(i).unwrap_or(f64::NAN)))
            .collect();
        let prepared = Prepared {
            physics: world.physics,
            locks: world.locks,
            steps: world.steps,
        };
        Ok((prepared, settled))
    }
}

/// One joint that did not hold its value through settling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unsettled {
    /// Index into the scenario's configurations.
    pub config: usize,
    /// Index of the configuration's joint setting (`:joints`), in file order.
    pub setting: usize,
    /// The object whose joint the setting sets.
    pub object: SceneObjectId,
    /// The position the configuration sets.
    pub set: f64,
    /// The position after settling.
    pub reached: f64,
    /// The configuration's `:settle-tolerance` (or the default).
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
fn hint(checked: &CheckedScenario, object: SceneObjectId) -> String {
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
