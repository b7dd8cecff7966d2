//! Step two of the simulator: the push/pull action of the paper (Sec. VI). Fixed grasp on
//! an object; a unit direction in the object's frame plus Gaussian direction noise; the
//! force ramps from zero until the grasp point moves at 1 cm/s, then follows the motion
//! compliantly; aborted at the force limit or the time limit. Hands back a [`Trace`].

use std::collections::BTreeMap;

use nalgebra::Vector3;
use rand::Rng;
use rand_distr::{Distribution, Normal};

use super::abstraction::relational_state;
use super::error::SimError;
use super::types::{ActionSettings, SceneObjectId, TIME_STEP};
use super::world::World;
use crate::experience::Termination;

/// What one action did.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// The name of the grasped object.
    pub object: String,
    /// Commanded unit direction, object frame.
    pub commanded: [f64; 3],
    /// Executed direction after noise, object frame.
    pub executed: [f64; 3],
    /// Why the force stopped.
    pub termination: Termination,
    /// Newtons.
    pub peak_force: f64,
    /// Seconds of force application.
    pub duration: f64,
    /// Path length of the grasp point, metres.
    pub travel: f64,
    /// Physics steps of the action, release included.
    pub steps: u64,
    /// The relational state before the action.
    pub before: Vec<String>,
    /// The relational state after the release.
    pub after: Vec<String>,
    /// Joint positions before the action, by object name.
    pub joints_before: BTreeMap<String, f64>,
    /// Joint positions after the release, by object name.
    pub joints_after: BTreeMap<String, f64>,
}

impl Trace {
    /// Whether the relational state changed.
    pub fn changed(&self) -> bool {
        self.before != self.after
    }
}

/// Rotates unit vector `d` by a Gaussian angle (standard deviation `sigma_deg`) about a
/// uniformly random axis perpendicular to it.
pub fn perturb(d: &Vector3<f64>, sigma_deg: f64, rng: &mut impl Rng) -> Vector3<f64> {
    if sigma_deg <= 0.0 {
        return *d;
    }
    let helper = if d.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = d.cross(&helper).normalize();
    let v = d.cross(&u);
    let phi = rng.random_range(0.0..std::f64::consts::TAU);
    let theta = match Normal::new(0.0, sigma_deg.to_radians()) {
        Ok(n) => n.sample(rng),
        Err(_) => 0.0,
    };
    let p = u * phi.cos() + v * phi.sin();
    (d * theta.cos() + p * theta.sin()).normalize()
}

/// Whether the grasped part's own joint moved to the end of its travel during the action
/// (a latch slid out, a handle turned down): the action has run its course there.
fn reached_limit(q: Option<f64>, q_start: Option<f64>, limits: Option<[f64; 2]>) -> bool {
    let (Some(q), Some(q0), Some([lo, hi])) = (q, q_start, limits) else {
        return false;
    };
    let eps = 0.02 * (hi - lo).abs();
    ((q - lo).abs() < eps && q0 - q > eps) || ((hi - q).abs() < eps && q - q0 > eps)
}

#[derive(PartialEq)]
enum Phase {
    Ramp,
    Moving,
}

/// How the force phase of an action ended.
struct Push {
    termination: Termination,
    /// Newtons.
    peak: f64,
    /// Seconds.
    duration: f64,
    /// Metres.
    travel: f64,
}

/// Applies the force to object `obj` along world direction `goal`: ramps it up until the
/// grasp point moves, then regulates it toward the cruise speed, following the motion,
/// until the part has moved, stalled, or a limit is reached. Leaves the force applied.
fn push(
    world: &mut World<'_>,
    obj: SceneObjectId,
    goal: Vector3<f64>,
    settings: &ActionSettings,
) -> Push {
    let mut dir = goal;
    let dt = TIME_STEP;
    let mut force = 0.0_f64;
    let mut peak = 0.0_f64;
    let mut phase = Phase::Ramp;
    let mut t = 0.0;
    let mut travel = 0.0;
    let mut stalled = 0.0;
    let mut point = world.grasp_point(obj);
    let q_start = world.joint_position(obj);
    let limits = world.joint_limits(obj);
    let termination = loop {
        if t >= settings.time_limit {
            break Termination::TimeLimit;
        }
        force = match phase {
            Phase::Ramp => (force + settings.force_rate * dt).min(settings.force_limit),
            // Once moving, the force was regulated at the end of the previous step.
            Phase::Moving => force,
        };
        peak = peak.max(force);
        world.applied = Some((obj, dir * force));
        world.step();
        t += dt;
        let next = world.grasp_point(obj);
        let velocity = (next - point) / dt;
        let speed = velocity.norm();
        travel += (next - point).norm();
        point = next;
        match phase {
            Phase::Ramp => {
                if speed >= settings.min_speed {
                    phase = Phase::Moving;
                } else if force >= settings.force_limit {
                    break Termination::ForceLimit;
                }
            }
            Phase::Moving => {
                if travel >= settings.travel
                    || reached_limit(world.joint_position(obj), q_start, limits)
                {
                    break Termination::Moved;
                }
                if speed < settings.min_speed {
                    stalled += dt;
                    if stalled >= settings.stall_time {
                        break Termination::Moved;
                    }
                } else {
                    stalled = 0.0;
                }
            }
        }
        if phase == Phase::Moving {
            // Regulate toward the cruise speed and follow the motion compliantly.
            let step = settings.force_rate * dt;
            force = if speed < settings.cruise_speed {
                (force + step).min(settings.force_limit)
            } else {
                (force - step).max(0.0)
            };
            if speed >= settings.min_speed {
                let along = velocity / speed;
                let blended = goal * (1.0 - settings.compliance) + along * settings.compliance;
                if blended.norm() > 1e-9 {
                    dir = blended.normalize();
                }
            }
        }
    };
    Push {
        termination,
        peak,
        duration: t,
        travel,
    }
}

/// Executes one action on object `obj`: `direction` (object frame, need not be unit) plus
/// noise drawn from `rng`, with `settings`.
pub fn execute(
    world: &mut World<'_>,
    obj: SceneObjectId,
    direction: Vector3<f64>,
    settings: &ActionSettings,
    rng: &mut impl Rng,
) -> Result<Trace, SimError> {
    let norm = direction.norm();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(SimError::ZeroDirection);
    }
    let commanded = direction / norm;
    let executed = perturb(&commanded, settings.noise_deg, rng);
    let before = relational_state(world);
    let joints_before = world.joint_positions();
    let start_steps = world.steps;

    let goal = world.object_rotation(obj) * executed;
    let Push {
        termination,
        peak,
        duration,
        travel,
    } = push(world, obj, goal, settings);
    world.applied = None;
    world.settle(settings.release);
    Ok(Trace {
        object: world.scene.objects[obj].name.clone(),
        commanded: commanded.into(),
        executed: executed.into(),
        termination,
        peak_force: peak,
        duration,
        travel,
        steps: world.steps - start_steps,
        before,
        after: relational_state(world),
        joints_before,
        joints_after: world.joint_positions(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn direction_noise_has_the_requested_spread_and_stays_unit() {
        let mut rng = rand_chacha::ChaCha12Rng::seed_from_u64(3);
        let d = Vector3::new(0.3, -0.4, 0.866).normalize();
        let n = 4000;
        let mut sum_sq = 0.0;
        for _ in 0..n {
            let e = perturb(&d, 10.0, &mut rng);
            assert!((e.norm() - 1.0).abs() < 1e-9);
            let angle = d.dot(&e).clamp(-1.0, 1.0).acos().to_degrees();
            sum_sq += angle * angle;
        }
        // The angle is |N(0, 10 deg)|, so its root mean square is 10 degrees.
        let rms = (sum_sq / f64::from(n)).sqrt();
        assert!((rms - 10.0).abs() < 0.5, "rms {rms}");
        assert_eq!(perturb(&d, 0.0, &mut rng), d);
    }

    #[test]
    fn a_joint_that_travelled_to_its_limit_has_run_its_course() {
        let lim = Some([0.0, 0.05]);
        assert!(reached_limit(Some(0.0499), Some(0.0), lim));
        assert!(reached_limit(Some(0.0001), Some(0.05), lim));
        assert!(!reached_limit(Some(0.03), Some(0.0), lim));
        // Starting at a limit and staying there is not travel.
        assert!(!reached_limit(Some(0.0), Some(0.0), lim));
        assert!(!reached_limit(Some(0.05), Some(0.05), lim));
        assert!(!reached_limit(Some(0.05), Some(0.0), None));
    }
}
