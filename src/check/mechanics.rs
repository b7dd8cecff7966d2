//! Checks of a bound scenario against its URDF files and the simulator, before anything is
//! simulated: thresholds that overlap or lie outside the joint limits, configuration
//! values outside the limits, locks that can never release, domain predicates the
//! simulator does not compute (and ones it computes that the domain lacks), and action
//! limits that would not bound a simulated action's steps.

use std::collections::BTreeSet;

use super::binding::{BoundLock, PART_OF, ScenarioBinding, SimPredicate};
use super::checker::Checker;
use super::words::list;
use crate::syntax::Problem;
use crate::syntax::ast::{CollectPlan, Domain, JointBound, Scenario};

/// The largest `:force-limit`, newtons: far above any furniture, far below where rapier's
/// single-precision forces lose meaning.
pub const MAX_FORCE_LIMIT: f64 = 1.0e4;
/// The largest `:force-rate`, newtons per second.
pub const MAX_FORCE_RATE: f64 = 1.0e6;
/// The largest `:time-limit`, seconds: a simulated action takes at most this over the time
/// step (60 s is 3,600 physics steps).
pub const MAX_TIME_LIMIT: f64 = 60.0;
/// The largest `:min-speed`, metres per second.
pub const MAX_MIN_SPEED: f64 = 10.0;

/// How far a configuration's joint value may lie outside the URDF limits (rounding).
const LIMIT_SLACK: f64 = 1e-9;

/// The open interval of joint positions where `b` holds.
fn interval(b: JointBound) -> (f64, f64) {
    match b {
        JointBound::Above(x) => (x.get(), f64::INFINITY),
        JointBound::Below(x) => (f64::NEG_INFINITY, x.get()),
    }
}

fn key(b: JointBound, what: &str) -> String {
    match b {
        JointBound::Above(x) => format!("`:{what}-above {:?}`", x.get()),
        JointBound::Below(x) => format!("`:{what}-below {:?}`", x.get()),
    }
}

fn range(lo: f64, hi: f64) -> String {
    match (lo.is_finite(), hi.is_finite()) {
        (true, true) => format!("between {lo:?} and {hi:?}"),
        (true, false) => format!("above {lo:?}"),
        (false, true) => format!("below {hi:?}"),
        (false, false) => "everywhere".to_string(),
    }
}

impl Checker {
    /// Every check of a scenario that needs its binding.
    pub(super) fn mechanics(&mut self, s: &Scenario, d: &Domain, b: &ScenarioBinding) {
        self.thresholds(s, b);
        self.config_limits(s, b);
        self.locks_release(s, b);
        self.simulated_predicates(s, d, b);
    }

    fn thresholds(&mut self, s: &Scenario, b: &ScenarioBinding) {
        for (i, o) in s.objects.iter().enumerate() {
            let limits = b.joint_limits(i);
            let joint = o.joint.as_ref().map_or("", |j| j.node.as_str());
            for (bound, what) in [(&o.closed, "closed"), (&o.open, "open")] {
                let (Some(bound), Some([lower, upper])) = (bound, limits) else {
                    continue;
                };
                let (lo, hi) = interval(bound.node);
                if lo.max(lower) >= hi.min(upper) {
                    self.report(
                        Problem::error(
                            "capel::check::threshold-limits",
                            format!(
                                "{} of object `{}` can never hold",
                                key(bound.node, what),
                                o.name.node
                            ),
                            bound.span,
                        )
                        .label(format!("outside [{lower:?}, {upper:?}]"))
                        .help(format!(
                            "joint `{joint}` moves between {lower:?} and {upper:?} (its URDF `<limit>`, radians or metres): put the threshold inside that range"
                        )),
                    );
                }
            }
            let (Some(closed), Some(open)) = (&o.closed, &o.open) else {
                continue;
            };
            let (c0, c1) = interval(closed.node);
            let (o0, o1) = interval(open.node);
            let [lower, upper] = limits.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]);
            let lo = c0.max(o0).max(lower);
            let hi = c1.min(o1).min(upper);
            if lo < hi {
                self.report(
                    Problem::error(
                        "capel::check::threshold-overlap",
                        format!(
                            "object `{}` can be both `jointOpen` and `jointClosed`",
                            o.name.node
                        ),
                        open.span,
                    )
                    .label(format!("overlaps {}", key(closed.node, "closed")))
                    .help(format!(
                        "at a joint position {} both thresholds hold; the open threshold must lie past the closed one, e.g. `:closed-below 0.05 :open-above 0.3`",
                        range(lo, hi)
                    )),
                );
            }
        }
    }

    fn config_limits(&mut self, s: &Scenario, b: &ScenarioBinding) {
        for c in &s.configs {
            for j in &c.joints {
                let Some(i) = s.objects.iter().position(|o| o.name.node == j.object.node) else {
                    continue;
                };
                let Some([lower, upper]) = b.joint_limits(i) else {
                    continue;
                };
                let q = j.position.get();
                if q < lower - LIMIT_SLACK || q > upper + LIMIT_SLACK {
                    let joint = b.joint(i).map_or("", |x| x.name.as_str());
                    self.report(
                        Problem::error(
                            "capel::check::joint-limits",
                            format!(
                                "config `{}` sets `{}` to {q:?}, outside joint `{joint}`'s limits [{lower:?}, {upper:?}]",
                                c.name.node, j.object.node
                            ),
                            j.position.span,
                        )
                        .label("outside the URDF limits")
                        .help(format!(
                            "set a value between {lower:?} and {upper:?}: settling would move the joint back to its limit"
                        )),
                    );
                }
            }
        }
    }

    /// A lock can release once engaged only if its condition has a literal that can change
    /// while it holds: a `jointOpen`/`jointClosed` literal on an object that is not itself
    /// held for good, or a `blocked`/`blocking` literal. Objects held for good are found as
    /// a greatest fixed point, so two locks that wait on each other are caught too.
    fn locks_release(&mut self, s: &Scenario, b: &ScenarioBinding) {
        let stuck = stuck_locks(b);
        let (roots, explained) = root_causes(b, &stuck);
        for (k, (l, decl)) in b.locks.iter().zip(&s.locks).enumerate() {
            if !stuck[k] || (!roots[k] && explained.contains(&l.object)) {
                continue;
            }
            let others: Vec<&str> = l
                .condition
                .iter()
                .map(|(_, _, o)| s.objects[*o].name.node.as_str())
                .filter(|n| *n != decl.object.node)
                .collect::<BTreeSet<_>>()
                .into_iter()
                .collect();
            let why = if others.is_empty() {
                format!(
                    "its condition depends only on `{}` itself, which the lock holds still",
                    decl.object.node
                )
            } else {
                format!(
                    "its condition depends only on parts that stay as they are while it holds ({})",
                    list(&others)
                )
            };
            self.report(
                Problem::error(
                    "capel::check::lock-never-releases",
                    format!(
                        "the lock on `{}` can never release once engaged",
                        decl.object.node
                    ),
                    decl.object.span,
                )
                .label("held for good")
                .help(format!(
                    "{why}; make it depend on another part that can move, e.g. a door held `:while (and (jointClosed o2) (jointClosed o3))` by its handle o3"
                )),
            );
        }
    }

    /// The predicates the simulator computes for this scenario must be declared with their
    /// arity; a domain predicate that no state of the scenario can hold is a warning.
    fn simulated_predicates(&mut self, s: &Scenario, d: &Domain, b: &ScenarioBinding) {
        let mut computed: Vec<(&str, usize, &str)> = Vec::new();
        let any = |f: &dyn Fn(usize) -> bool| (0..s.objects.len()).any(f);
        for p in SimPredicate::ALL {
            let used = match p {
                SimPredicate::Joint => any(&|i| s.objects[i].joint.is_some()),
                SimPredicate::JointOpen => any(&|i| s.objects[i].open.is_some()),
                SimPredicate::JointClosed => any(&|i| s.objects[i].closed.is_some()),
                SimPredicate::Blocked | SimPredicate::Blocking => !s.blocks.is_empty(),
            };
            let why = match p {
                SimPredicate::Joint => "an object has a `:joint`",
                SimPredicate::JointOpen => "an object has an `:open-*` threshold",
                SimPredicate::JointClosed => "an object has a `:closed-*` threshold",
                SimPredicate::Blocked | SimPredicate::Blocking => {
                    "the scenario has `(:blocks ...)`"
                }
            };
            if used {
                computed.push((p.name(), 1, why));
            }
        }
        if !b.part_of().is_empty() {
            computed.push((
                PART_OF,
                2,
                "an object's link hangs below another's in a URDF tree",
            ));
        }
        for (name, arity, why) in &computed {
            let params = if *arity == 1 { "?o" } else { "?part ?whole" };
            let problem = match d.arity_of(name) {
                None => format!(
                    "the simulator computes `{name}` for this scenario, but domain `{}` does not declare it",
                    d.name.node
                ),
                Some(a) if a != *arity => format!(
                    "the simulator computes `{name}` with {arity} argument(s), but domain `{}` declares {a}",
                    d.name.node
                ),
                Some(_) => continue,
            };
            self.report(
                Problem::error("capel::check::simulated-predicate", problem, s.domain.span)
                    .label(format!("`{name}` is not in this domain"))
                    .help(format!(
                        "{why}, so every state holds `{name}` atoms: add `({name} {params})` to `(:predicates ...)` of domain `{}`",
                        d.name.node
                    )),
            );
        }
        let relations: BTreeSet<&str> = s
            .relations
            .iter()
            .map(|r| r.atom.predicate.node.as_str())
            .collect();
        for p in &d.predicates {
            let name = p.name.node.as_str();
            if SimPredicate::from_name(name).is_some()
                || name == PART_OF
                || relations.contains(name)
            {
                continue;
            }
            self.report(
                Problem::error(
                    "capel::check::unsimulated-predicate",
                    format!(
                        "domain `{}` declares `{name}`, which no state of this scenario holds",
                        d.name.node
                    ),
                    s.domain.span,
                )
                .label(format!("`{name}` is never computed"))
                .help(format!(
                    "the simulator computes the types, {}, and `{PART_OF}`; give `{name}` its atoms in `(:relations ...)` or remove it from the domain",
                    list(&SimPredicate::ALL.map(SimPredicate::name))
                ))
                .warning(),
            );
        }
    }

    /// `:force-limit`, `:force-rate`, `:time-limit` and `:min-speed`: finite, positive and
    /// at most their maximum, so that every simulated action ends within a bounded number
    /// of steps and every force stays representable in rapier's single precision.
    pub(super) fn action_limits(&mut self, c: &CollectPlan) {
        for (key, v, max, unit) in [
            (":force-limit", &c.force_limit, MAX_FORCE_LIMIT, "N"),
            (":force-rate", &c.force_rate, MAX_FORCE_RATE, "N/s"),
            (":time-limit", &c.time_limit, MAX_TIME_LIMIT, "s"),
            (":min-speed", &c.min_speed, MAX_MIN_SPEED, "m/s"),
        ] {
            let Some(x) = v else { continue };
            let value = x.node.get();
            let (message, label) = if !value.is_finite() {
                (format!("`{key}` must be a finite number"), "not finite")
            } else if value <= 0.0 {
                (format!("`{key}` must be positive"), "not positive")
            } else if value > max {
                (format!("`{key}` must be at most {max} {unit}"), "too large")
            } else {
                continue;
            };
            self.report(
                Problem::error("capel::check::collect", message, x.span)
                    .label(label)
                    .help(format!(
                        "give `{key}` a value above zero and at most {max} {unit}: a simulated action lasts at most `:time-limit` ({MAX_TIME_LIMIT} s at most), its force ramps at `:force-rate` up to `:force-limit`"
                    )),
            );
        }
    }
}

/// Whether lock `l` can release while the objects in `frozen` stay as they are.
fn can_release(l: &BoundLock, frozen: &BTreeSet<usize>) -> bool {
    l.condition
        .iter()
        .any(|(_, pred, o)| match SimPredicate::from_name(pred) {
            Some(SimPredicate::Blocked | SimPredicate::Blocking) => true,
            Some(SimPredicate::JointOpen | SimPredicate::JointClosed) => !frozen.contains(o),
            _ => false,
        })
}

/// By lock, whether it is held for good: the objects held for good are the greatest
/// fixed point of "locked, and its lock cannot release while they stay".
fn stuck_locks(b: &ScenarioBinding) -> Vec<bool> {
    let mut frozen: BTreeSet<usize> = b.locks.iter().map(|l| l.object).collect();
    loop {
        let next: BTreeSet<usize> = frozen
            .iter()
            .copied()
            .filter(|&x| {
                b.locks
                    .iter()
                    .any(|l| l.object == x && !can_release(l, &frozen))
            })
            .collect();
        if next == frozen {
            break;
        }
        frozen = next;
    }
    b.locks
        .iter()
        .map(|l| frozen.contains(&l.object) && !can_release(l, &frozen))
        .collect()
}

/// The other objects whose joints lock `l`'s condition reads.
fn waits_on(l: &BoundLock) -> BTreeSet<usize> {
    l.condition
        .iter()
        .filter(|(_, pred, o)| {
            *o != l.object
                && matches!(
                    SimPredicate::from_name(pred),
                    Some(SimPredicate::JointOpen | SimPredicate::JointClosed)
                )
        })
        .map(|(_, _, o)| *o)
        .collect()
}

/// The root causes among the stuck locks, reported alone: by lock, whether it waits on
/// itself only; and the objects whose locks wait only on roots (explained by them).
fn root_causes(b: &ScenarioBinding, stuck: &[bool]) -> (Vec<bool>, BTreeSet<usize>) {
    let mut explained: BTreeSet<usize> = BTreeSet::new();
    let mut roots = vec![false; b.locks.len()];
    for (k, l) in b.locks.iter().enumerate() {
        if stuck[k] && waits_on(l).is_empty() {
            roots[k] = true;
            explained.insert(l.object);
        }
    }
    loop {
        let before = explained.len();
        for (k, l) in b.locks.iter().enumerate() {
            let on = waits_on(l);
            if stuck[k] && !on.is_empty() && on.is_subset(&explained) {
                explained.insert(l.object);
            }
        }
        if explained.len() == before {
            break;
        }
    }
    (roots, explained)
}
