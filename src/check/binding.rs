//! Binding a scenario to its URDF files: each model's URDF read once, each object's link
//! and joint found in it, every object a lock, relation, block or configuration names
//! resolved to its index. `check` reports what does not resolve; `sim` builds its world
//! from the [`ScenarioBinding`] and validates nothing again.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::Vector3;

use super::words::list;
use crate::syntax::Problem;
use crate::syntax::ast::{ObjectDecl, Scenario};
use crate::syntax::closest;

/// A predicate the simulator computes from the continuous state (beside each object's
/// type and the scene's static relations): the paper's Table I. Part of a scenario's
/// meaning, so `check` knows them; `sim` evaluates them (`SimPredicate::holds`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum SimPredicate {
    /// The object has a joint.
    Joint,
    /// Its joint position is past the `:open-*` threshold.
    JointOpen,
    /// Its joint position is past the `:closed-*` threshold.
    JointClosed,
    /// A blocker stands in its block region.
    Blocked,
    /// It stands in the region where it blocks another object.
    Blocking,
}

impl SimPredicate {
    /// Every simulator predicate, in the order of the relational state.
    pub const ALL: [SimPredicate; 5] = [
        SimPredicate::Joint,
        SimPredicate::JointOpen,
        SimPredicate::JointClosed,
        SimPredicate::Blocked,
        SimPredicate::Blocking,
    ];

    /// The predicate's name in domain and scenario files.
    pub fn name(self) -> &'static str {
        match self {
            SimPredicate::Joint => "joint",
            SimPredicate::JointOpen => "jointOpen",
            SimPredicate::JointClosed => "jointClosed",
            SimPredicate::Blocked => "blocked",
            SimPredicate::Blocking => "blocking",
        }
    }

    /// The predicate called `name`, if the simulator computes it.
    pub fn from_name(name: &str) -> Option<SimPredicate> {
        SimPredicate::ALL.into_iter().find(|p| p.name() == name)
    }
}

/// The static relation the simulator derives from the URDF trees, `(partOf part whole)`.
pub const PART_OF: &str = "partOf";

/// One `(:models ...)` entry with its URDF read.
#[derive(Clone, Debug)]
pub struct UrdfModel {
    /// The instance's name in the scenario.
    pub name: String,
    /// The URDF file, relative paths resolved against the scenario's directory.
    pub path: PathBuf,
    /// The URDF file, parsed.
    pub robot: urdf_rs::Robot,
    /// Where the model's root stands (metres) and its yaw about +Z (degrees).
    pub at: Vector3<f64>,
    /// The yaw about +Z, degrees.
    pub yaw_deg: f64,
    /// A free body (`:free`) rather than an articulation fixed to the world.
    pub free: bool,
}

/// A scenario object's place in its model: indices into the model's URDF links and joints.
#[derive(Clone, Debug)]
pub struct BoundObject {
    /// Index into [`ScenarioBinding::models`].
    pub model: usize,
    /// Index into the model's URDF links.
    pub link: usize,
    /// Index into the model's URDF joints, for an object with `:joint`.
    pub joint: Option<usize>,
}

/// `(lock o2 :while ...)` resolved: the held object and its condition as
/// (positive, predicate, object) literals.
#[derive(Clone, Debug)]
pub struct BoundLock {
    /// The held object, by scenario object index.
    pub object: usize,
    /// The condition's literals: (positive, predicate, object index).
    pub condition: Vec<(bool, String, usize)>,
}

/// `(block o4 :blocks o2 :region ...)` resolved; the region's corners sorted.
#[derive(Clone, Debug)]
pub struct BoundBlock {
    /// The blocking object, by scenario object index.
    pub blocker: usize,
    /// The blocked object, by scenario object index.
    pub blocked: usize,
    /// The region's lower corner, world frame, metres.
    pub min: Vector3<f64>,
    /// The region's upper corner.
    pub max: Vector3<f64>,
}

/// A configuration resolved: joint positions and free-body positions by object.
#[derive(Clone, Debug)]
pub struct BoundConfig {
    /// The configuration's name.
    pub name: String,
    /// Joint positions: (object index, radians or metres).
    pub joints: Vec<(usize, f64)>,
    /// Free-body positions: (object index, world position).
    pub poses: Vec<(usize, Vector3<f64>)>,
}

/// A scenario whose every name resolves: what the simulator builds its world from.
#[derive(Clone, Debug)]
pub struct ScenarioBinding {
    /// The `(:models ...)` entries, URDFs read, in scenario order.
    pub models: Vec<UrdfModel>,
    /// By scenario object order.
    pub objects: Vec<BoundObject>,
    /// The locks, in scenario order.
    pub locks: Vec<BoundLock>,
    /// The blocks, in scenario order.
    pub blocks: Vec<BoundBlock>,
    /// The scenario's `(:relations ...)`, by object index.
    pub relations: Vec<(String, Vec<usize>)>,
    /// The configurations, in scenario order.
    pub configs: Vec<BoundConfig>,
}

impl ScenarioBinding {
    /// The model an object belongs to.
    pub fn model_of(&self, object: usize) -> &UrdfModel {
        &self.models[self.objects[object].model]
    }

    /// The URDF link of an object.
    pub fn link(&self, object: usize) -> &urdf_rs::Link {
        &self.model_of(object).robot.links[self.objects[object].link]
    }

    /// The URDF joint of an object, if it names one.
    pub fn joint(&self, object: usize) -> Option<&urdf_rs::Joint> {
        let o = &self.objects[object];
        o.joint.map(|j| &self.models[o.model].robot.joints[j])
    }

    /// `(partOf a b)` for every object `a` whose link hangs, in its model's URDF tree,
    /// below the link of object `b` with no other object's link between them.
    pub fn part_of(&self) -> Vec<(String, Vec<usize>)> {
        let mut out = Vec::new();
        for (a, o) in self.objects.iter().enumerate() {
            let robot = &self.models[o.model].robot;
            let owner = |link: &str| {
                self.objects
                    .iter()
                    .position(|p| p.model == o.model && robot.links[p.link].name == link)
                    .filter(|&b| b != a)
            };
            let mut link = robot.links[o.link].name.as_str();
            // A URDF tree has fewer joints than links; the bound guards a malformed cycle.
            for _ in 0..=robot.joints.len() {
                let Some(j) = robot.joints.iter().find(|j| j.child.link == link) else {
                    break;
                };
                link = j.parent.link.as_str();
                if let Some(b) = owner(link) {
                    out.push((PART_OF.to_string(), vec![a, b]));
                    break;
                }
            }
        }
        out
    }

    /// The travel `[lower, upper]` of an object's joint from its URDF `<limit>`, for
    /// revolute and prismatic joints (none for continuous, fixed and other joints).
    pub fn joint_limits(&self, object: usize) -> Option<[f64; 2]> {
        let j = self.joint(object)?;
        match j.joint_type {
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic => {
                Some([j.limit.lower, j.limit.upper])
            }
            _ => None,
        }
    }
}

/// Reads the URDF file of every model, in scenario order, each file once (models that
/// share a file share its parse); a model whose file is missing or does not parse is a
/// problem.
#[expect(
    clippy::result_large_err,
    reason = "one result per model of a scenario; the problems are reported as they are"
)]
pub(super) fn read_models(s: &Scenario, base: &Path) -> Vec<Result<UrdfModel, Problem>> {
    let mut parsed: HashMap<PathBuf, Result<urdf_rs::Robot, String>> = HashMap::new();
    s.models
        .iter()
        .map(|m| {
            let file = base.join(&m.urdf.node);
            if !file.is_file() {
                return Err(Problem::error(
                    "capel::check::urdf-missing",
                    format!("URDF file `{}` not found", m.urdf.node),
                    m.urdf.span,
                )
                .label(format!("looked for {}", file.display()))
                .help("URDF paths are relative to the scenario file's directory"));
            }
            let robot = parsed
                .entry(file.clone())
                .or_insert_with(|| urdf_rs::read_file(&file).map_err(|e| e.to_string()))
                .clone();
            match robot {
                Ok(robot) => Ok(UrdfModel {
                    name: m.name.node.clone(),
                    path: normalize(&file),
                    robot,
                    at: Vector3::from(m.at.node.map(|r| r.get())),
                    yaw_deg: m.yaw_deg.get(),
                    free: m.free,
                }),
                Err(e) => Err(Problem::error(
                    "capel::check::urdf",
                    format!("URDF file `{}` does not parse: {e}", m.urdf.node),
                    m.urdf.span,
                )
                .label("invalid URDF")
                .help("check the file with `check_urdf` (Debian package liburdfdom-tools)")),
            }
        })
        .collect()
}

/// Finds object `o`'s link and joint in its model (`model`, the model's index and its
/// URDF; `None` when the URDF could not be read, which is reported already).
pub(super) fn bind_object(
    o: &ObjectDecl,
    model: Option<(usize, Option<&UrdfModel>)>,
    model_names: &[&str],
) -> Result<Option<BoundObject>, Vec<Problem>> {
    let Some((index, urdf)) = model else {
        if o.model.node.is_empty() {
            return Ok(None);
        }
        return Err(vec![
            Problem::error(
                "capel::check::unknown-model",
                format!("model `{}` is not in `(:models ...)`", o.model.node),
                o.model.span,
            )
            .label("unknown model")
            .help(format!("the scenario's models are {}", list(model_names))),
        ]);
    };
    let Some(urdf) = urdf else { return Ok(None) };
    let robot = &urdf.robot;
    let mut problems = Vec::new();
    let link = robot.links.iter().position(|l| l.name == o.link.node);
    if link.is_none() {
        let links: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
        problems.push(
            Problem::error(
                "capel::check::urdf-link",
                format!("model `{}` has no link `{}`", o.model.node, o.link.node),
                o.link.span,
            )
            .label("not in the URDF")
            .help(match closest(&o.link.node, &links) {
                Some(l) => format!("did you mean `{l}`? The links are {}", list(&links)),
                None => format!("the links are {}", list(&links)),
            })
            .replace_with(closest(&o.link.node, &links)),
        );
    }
    let mut joint = None;
    if let Some(j) = &o.joint {
        match robot.joints.iter().position(|x| x.name == j.node) {
            None => {
                let joints: Vec<&str> = robot.joints.iter().map(|x| x.name.as_str()).collect();
                problems.push(
                    Problem::error(
                        "capel::check::urdf-joint",
                        format!("model `{}` has no joint `{}`", o.model.node, j.node),
                        j.span,
                    )
                    .label("not in the URDF")
                    .help(match closest(&j.node, &joints) {
                        Some(n) => format!("did you mean `{n}`? The joints are {}", list(&joints)),
                        None => format!("the joints are {}", list(&joints)),
                    })
                    .replace_with(closest(&j.node, &joints)),
                );
            }
            Some(k) => {
                let child = &robot.joints[k].child.link;
                if child != &o.link.node && link.is_some() {
                    problems.push(
                        Problem::error(
                            "capel::check::urdf-joint",
                            format!(
                                "joint `{}` moves link `{child}`, not `{}`",
                                j.node, o.link.node
                            ),
                            j.span,
                        )
                        .label("moves another link")
                        .help(format!(
                            "bind the object to link `{child}`, or name the joint that moves `{}`",
                            o.link.node
                        )),
                    );
                } else {
                    joint = Some(k);
                }
            }
        }
    }
    match link {
        Some(link) if problems.is_empty() => Ok(Some(BoundObject {
            model: index,
            link,
            joint,
        })),
        _ => Err(problems),
    }
}

/// Binds `s` (read from `path`) to its URDF files: every problem of its models, links,
/// joints and object names, or the binding. `check` reports the same problems with the
/// scenario's other checks; this is for a scenario that was not checked.
pub fn bind(s: &Scenario, path: &Path) -> Result<ScenarioBinding, Vec<Problem>> {
    let base = path.parent().unwrap_or(Path::new("."));
    let mut problems = Vec::new();
    let models = read_models(s, base);
    let model_names: Vec<&str> = s.models.iter().map(|m| m.name.node.as_str()).collect();
    let mut objects = Vec::new();
    for o in &s.objects {
        let model = s
            .models
            .iter()
            .position(|m| m.name.node == o.model.node)
            .map(|i| (i, models[i].as_ref().ok()));
        match bind_object(o, model, &model_names) {
            Ok(Some(b)) => objects.push(b),
            Ok(None) => {}
            Err(p) => problems.extend(p),
        }
    }
    let models: Vec<UrdfModel> = models
        .into_iter()
        .filter_map(|m| m.map_err(|p| problems.push(p)).ok())
        .collect();
    let Some(names) = resolve_names(s, &objects) else {
        problems.push(
            Problem::error(
                "capel::check::unknown-object",
                "the scenario names an object it does not declare",
                s.name.span,
            )
            .label("in this scenario")
            .help("run `capel check` on the scenario to see which"),
        );
        return Err(problems);
    };
    if !problems.is_empty() {
        return Err(problems);
    }
    Ok(ScenarioBinding {
        models,
        objects,
        ..names
    })
}

/// Resolves the object names of locks, relations, blocks and configurations (`None` if
/// any is not an object of the scenario, or a lock holds an object without a joint), given the bound objects (`objects`, in scenario
/// order; fewer of them means the scenario was not bound).
pub(super) fn resolve_names(s: &Scenario, objects: &[BoundObject]) -> Option<ScenarioBinding> {
    if objects.len() != s.objects.len() {
        return None;
    }
    let index = |name: &str| s.objects.iter().position(|o| o.name.node == name);
    let mut locks = Vec::new();
    for l in &s.locks {
        let mut condition = Vec::new();
        for lit in &l.condition.literals {
            let arg = lit.atom.args.first()?;
            condition.push((
                lit.positive,
                lit.atom.predicate.node.clone(),
                index(&arg.ident().node)?,
            ));
        }
        let object = index(&l.object.node).filter(|&i| objects[i].joint.is_some())?;
        locks.push(BoundLock { object, condition });
    }
    let mut relations = Vec::new();
    for r in &s.relations {
        let args = r
            .atom
            .args
            .iter()
            .map(|t| index(&t.ident().node))
            .collect::<Option<Vec<_>>>()?;
        relations.push((r.atom.predicate.node.clone(), args));
    }
    let mut blocks = Vec::new();
    for b in &s.blocks {
        let [lo, hi] = b.region.node.map(|c| Vector3::from(c.map(|r| r.get())));
        blocks.push(BoundBlock {
            blocker: index(&b.blocker.node)?,
            blocked: index(&b.blocked.node)?,
            min: lo.inf(&hi),
            max: lo.sup(&hi),
        });
    }
    let mut configs = Vec::new();
    for c in &s.configs {
        let joints = c
            .joints
            .iter()
            .map(|j| Some((index(&j.object.node)?, j.position.get())))
            .collect::<Option<Vec<_>>>()?;
        let poses = c
            .poses
            .iter()
            .map(|p| {
                Some((
                    index(&p.object.node)?,
                    Vector3::from(p.at.node.map(|r| r.get())),
                ))
            })
            .collect::<Option<Vec<_>>>()?;
        configs.push(BoundConfig {
            name: c.name.node.clone(),
            joints,
            poses,
        });
    }
    Some(ScenarioBinding {
        models: Vec::new(),
        objects: objects.to_vec(),
        locks,
        blocks,
        relations,
        configs,
    })
}

/// `a/b/../c` -> `a/c`, without touching the file system (the scenario's directory need
/// not exist for its URDF files to be found).
fn normalize(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::ParentDir if out.file_name().is_some() => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    out
}
