//! Scenario files: URDF models, objects, relations, locks, blocks, configurations, the
//! collection plan, tasks and expectations. Each entry is an item built by
//! [`Builder::item`].

use pest::iterators::Pair;

use super::builder::{Builder, Form, Pending, children, comment, span_of};
use super::grammar::Rule as G;
use super::property::{Owner, Props};
use crate::syntax::ast::{
    Block, CollectPlan, Comments, Config, Expect, Expectation, Ident, JointBound, JointSetting,
    Lock, ModelInstance, ObjectDecl, PoseSetting, Relation, Scenario, Task,
};
use crate::syntax::diagnostics::Problem;
use crate::syntax::real::Real;
use crate::syntax::span::{Loc, Spanned};

pub(super) const SCENARIO_KEYS: &[&str] = &[":domain"];
pub(super) const INSTANCE_KEYS: &[&str] = &[":at", ":yaw-deg", ":free"];
pub(super) const OBJECT_KEYS: &[&str] = &[
    ":model",
    ":link",
    ":joint",
    ":closed-above",
    ":closed-below",
    ":open-above",
    ":open-below",
    ":graspable",
    ":binding",
];
pub(super) const LOCK_KEYS: &[&str] = &[":while"];
pub(super) const BLOCK_KEYS: &[&str] = &[":blocks", ":region"];
pub(super) const CONFIG_KEYS: &[&str] = &[":joints", ":poses", ":unsettled", ":settle-tolerance"];
pub(super) const EFFECT_KEYS: &[&str] = &[
    ":from",
    ":object",
    ":direction",
    ":effect",
    ":trials",
    ":at-least",
    ":seed",
];
pub(super) const NEVER_KEYS: &[&str] = &[":from", ":object", ":effect", ":directions", ":seed"];
pub(super) const PLAN_KEYS: &[&str] = &[":task", ":model", ":trials", ":at-least", ":seed"];
pub(super) const SNAPSHOT_KEYS: &[&str] = &[
    ":model",
    ":strategy",
    ":k",
    ":seed",
    ":experiences",
    ":tolerance",
    ":angle-tolerance",
];
/// The kinds of expectation, in the order docs/src/formats.md#scenario lists them.
pub const EXPECTATION_KINDS: &[&str] = &["effect", "never", "plan", "snapshot"];
/// Trials of an expectation that gives none.
pub const DEFAULT_TRIALS: u64 = 10;
pub(super) const COLLECT_KEYS: &[&str] = &[
    ":experiences",
    ":seed",
    ":noise-deg",
    ":force-limit",
    ":force-rate",
    ":time-limit",
    ":min-speed",
    ":chain",
];
pub(super) const TASK_KEYS: &[&str] = &[":from", ":goal", ":max-actions"];

/// The action limit of a task that gives none (the paper's evaluation uses 5).
pub const DEFAULT_MAX_ACTIONS: u64 = 5;

impl Builder {
    pub(super) fn scenario(&mut self, pair: Pair<'_, G>, comments: Comments) -> Scenario {
        let form = Form::of(pair);
        let mut s = Scenario {
            name: form.name,
            domain: Ident::default(),
            models: Vec::new(),
            objects: Vec::new(),
            relations: Vec::new(),
            locks: Vec::new(),
            blocks: Vec::new(),
            configs: Vec::new(),
            collect: None,
            tasks: Vec::new(),
            expectations: Vec::new(),
            comments,
            loc: form.loc,
        };
        let mut pending = Pending::new();
        for (leading, item) in form.children {
            pending.extend(leading);
            let kind = item.as_rule();
            match kind {
                G::collect => {
                    let comments = self.attach(&mut pending);
                    let c = self.collect(item, comments);
                    if s.collect.is_some() {
                        self.problem(
                            Problem::error(
                                "capel::syntax::duplicate-section",
                                "the scenario has two `:collect` sections",
                                c.loc.0,
                            )
                            .label("second section")
                            .help("merge the two into one"),
                        );
                    } else {
                        s.collect = Some(c);
                    }
                }
                G::models
                | G::objects
                | G::relations
                | G::locks
                | G::blocks
                | G::configs
                | G::tasks
                | G::expects => {
                    for entry in children(item) {
                        if entry.as_rule() == G::COMMENT {
                            pending.push(comment(&entry));
                            continue;
                        }
                        let c = self.attach(&mut pending);
                        match kind {
                            G::models => s.models.push(self.model_instance(entry, c)),
                            G::objects => s.objects.push(self.object(entry, c)),
                            G::relations => s.relations.push(Relation {
                                atom: self.atom(entry),
                                comments: c,
                            }),
                            G::locks => s.locks.push(self.lock(entry, c)),
                            G::blocks => s.blocks.push(self.block(entry, c)),
                            G::configs => s.configs.push(self.config(entry, c)),
                            G::expects => {
                                if let Some(e) = self.expectation(entry, c) {
                                    s.expectations.push(e);
                                }
                            }
                            _ => s.tasks.push(self.task(entry, c)),
                        }
                    }
                }
                _ => {}
            }
        }
        let mut props = self.props("a scenario", SCENARIO_KEYS, form.props.into_iter());
        s.domain = self.p_name(&mut props, ":domain").unwrap_or_else(|| {
            self.problem(
                Problem::error("capel::syntax::missing-property", "the scenario names no domain", s.name.span)
                    .label("this scenario")
                    .help("add `:domain NAME` after the scenario's name, e.g. `(scenario s :domain furniture ...)`"),
            );
            Ident::default()
        });
        props.finish(self);
        s
    }

    fn model_instance(&mut self, pair: Pair<'_, G>, comments: Comments) -> ModelInstance {
        self.item(pair, "a model instance", INSTANCE_KEYS, |b, item, props| {
            let urdf = item
                .head(1)
                .map(|p| {
                    Spanned::new(
                        p.clone()
                            .into_inner()
                            .next()
                            .map(|s| s.as_str().to_string())
                            .unwrap_or_default(),
                        span_of(p),
                    )
                })
                .unwrap_or_default();
            ModelInstance {
                name: item.name(0),
                urdf,
                at: b.p_vec3(props, ":at").unwrap_or_default(),
                yaw_deg: b.p_real(props, ":yaw-deg").unwrap_or_default(),
                free: b.p_flag(props, ":free"),
                comments,
                loc: item.loc,
            }
        })
    }

    fn bound(
        &mut self,
        props: &mut Props,
        above: &str,
        below: &str,
    ) -> Option<Spanned<JointBound>> {
        let a = self.p_real(props, above).map(|r| r.map(JointBound::Above));
        let b = self.p_real(props, below).map(|r| r.map(JointBound::Below));
        match (a, b) {
            (Some(a), Some(b)) => {
                self.problem(
                    Problem::error(
                        "capel::syntax::conflicting-property",
                        format!("both `{above}` and `{below}` are given"),
                        b.span,
                    )
                    .label("second bound")
                    .help("a joint state is one side of one threshold: keep one of the two"),
                );
                Some(a)
            }
            (a, b) => a.or(b),
        }
    }

    fn object(&mut self, pair: Pair<'_, G>, comments: Comments) -> ObjectDecl {
        self.item(pair, "an object", OBJECT_KEYS, |b, item, props| {
            let name = item.name(0);
            let model = b
                .need(
                    props,
                    ":model",
                    Owner::new("object", &name),
                    "NAME",
                    Self::p_name,
                )
                .unwrap_or_default();
            let link = b
                .need(
                    props,
                    ":link",
                    Owner::new("object", &name),
                    "LINK",
                    Self::p_name,
                )
                .unwrap_or_default();
            ObjectDecl {
                name,
                ty: item.name(1),
                model,
                link,
                joint: b.p_name(props, ":joint"),
                closed: b.bound(props, ":closed-above", ":closed-below"),
                open: b.bound(props, ":open-above", ":open-below"),
                graspable: b.p_flag(props, ":graspable"),
                binding: b.p_real(props, ":binding"),
                comments,
                loc: item.loc,
            }
        })
    }

    fn lock(&mut self, pair: Pair<'_, G>, comments: Comments) -> Lock {
        self.item(pair, "a lock", LOCK_KEYS, |b, item, props| {
            let object = item.name(0);
            let condition = b
                .need(
                    props,
                    ":while",
                    Owner::new("the lock of", &object),
                    "(jointClosed o3)",
                    Self::p_formula,
                )
                .unwrap_or_default();
            Lock {
                object,
                condition,
                comments,
                loc: item.loc,
            }
        })
    }

    fn block(&mut self, pair: Pair<'_, G>, comments: Comments) -> Block {
        self.item(pair, "a block", BLOCK_KEYS, |b, item, props| {
            let blocker = item.name(0);
            let blocked = b
                .need(
                    props,
                    ":blocks",
                    Owner::new("the block of", &blocker),
                    "OBJECT",
                    Self::p_name,
                )
                .unwrap_or_default();
            let region = b
                .need(
                    props,
                    ":region",
                    Owner::new("the block of", &blocker),
                    "((x0 y0 z0) (x1 y1 z1))",
                    Self::p_region,
                )
                .unwrap_or_default();
            Block {
                blocker,
                blocked,
                region,
                comments,
                loc: item.loc,
            }
        })
    }

    /// `((x0 y0 z0) (x1 y1 z1))`: two opposite corners of a box.
    fn p_region(&mut self, props: &mut Props, key: &str) -> Option<Spanned<[[Real; 3]; 2]>> {
        let at = props.value_span(key);
        let corners = self.p_list(props, key, "two corners", |b, k, e| b.as_vec3(k, &e))?;
        match corners.as_slice() {
            [lo, hi] => Some(Spanned::new([lo.node, hi.node], lo.span.join(hi.span))),
            _ => {
                self.problem(
                    Problem::error(
                        "capel::syntax::value",
                        format!("`{key}` takes two corners, not {}", corners.len()),
                        at.unwrap_or_default(),
                    )
                    .label("expected two corners")
                    .help(format!("write `{key} ((x0 y0 z0) (x1 y1 z1))`")),
                );
                None
            }
        }
    }

    fn config(&mut self, pair: Pair<'_, G>, comments: Comments) -> Config {
        self.item(pair, "a config", CONFIG_KEYS, |b, item, props| {
            let joints = b
                .p_list(props, ":joints", "joint positions", |b, k, e| {
                    let span = e.span;
                    let (object, v) = b.pair_elem(k, e, "joint positions")?;
                    let position = b.as_real(k, &v).map(|x| Spanned::new(Real(x), v.span))?;
                    Some(JointSetting {
                        object,
                        position,
                        loc: Loc(span),
                    })
                })
                .unwrap_or_default();
            let poses = b
                .p_list(props, ":poses", "positions", |b, k, e| {
                    let span = e.span;
                    let (object, v) = b.pair_elem(k, e, "positions")?;
                    let at = b.as_vec3(k, &v)?;
                    Some(PoseSetting {
                        object,
                        at,
                        loc: Loc(span),
                    })
                })
                .unwrap_or_default();
            Config {
                name: item.name(0),
                joints,
                poses,
                unsettled: b.p_flag(props, ":unsettled"),
                settle_tolerance: b.p_real(props, ":settle-tolerance"),
                comments,
                loc: item.loc,
            }
        })
    }

    fn expectation(&mut self, pair: Pair<'_, G>, comments: Comments) -> Option<Expectation> {
        // The keys depend on the kind; the kind's own list replaces this one.
        self.item(pair, "an expectation", EFFECT_KEYS, |b, item, props| {
            let kind = item.name(0);
            let name = item.name(1);
            let Some(body) = b.expect_body(&kind, &name, props) else {
                // An expectation that cannot be built is reported once, as a whole.
                props.discard();
                return None;
            };
            Some(Expectation {
                name,
                body,
                comments,
                loc: item.loc,
            })
        })
    }

    /// The body of an expectation of `kind`; sets the keys that kind takes.
    fn expect_body(&mut self, kind: &Ident, name: &Ident, props: &mut Props) -> Option<Expect> {
        let (body, keys) = match kind.node.as_str() {
            "effect" | "never" => self.effect_expect(kind, name, props)?,
            "plan" => self.plan_expect(name, props)?,
            "snapshot" => self.snapshot_expect(name, props)?,
            _ => {
                self.problem(
                    Problem::error(
                        "capel::syntax::expectation",
                        format!("`{}` is not a kind of expectation", kind.node),
                        kind.span,
                    )
                    .label("unknown kind")
                    .help(format!(
                        "write `(KIND NAME ...)` with KIND one of {}",
                        EXPECTATION_KINDS
                            .iter()
                            .map(|k| format!("`{k}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )),
                );
                return None;
            }
        };
        props.known = keys;
        Some(body)
    }

    /// An expectation's `:trials`, 10 when absent.
    fn trials(&mut self, props: &mut Props) -> Spanned<u64> {
        self.p_int(props, ":trials")
            .unwrap_or_else(|| Spanned::unspanned(DEFAULT_TRIALS))
    }

    /// An expectation's `:at-least` rate, 1 when absent.
    fn at_least(&mut self, props: &mut Props) -> Spanned<Real> {
        self.p_real(props, ":at-least")
            .unwrap_or_else(|| Spanned::unspanned(Real(1.0)))
    }

    /// An `effect` or `never` expectation, with the keys it takes.
    fn effect_expect(
        &mut self,
        kind: &Ident,
        name: &Ident,
        props: &mut Props,
    ) -> Option<(Expect, &'static [&'static str])> {
        let from = self.need(
            props,
            ":from",
            Owner::new("expectation", name),
            "CONFIG",
            Self::p_name,
        );
        let object = self.need(
            props,
            ":object",
            Owner::new("expectation", name),
            "o3",
            Self::p_name,
        );
        let effect = self.need(
            props,
            ":effect",
            Owner::new("expectation", name),
            "(and (jointOpen o3))",
            Self::p_formula,
        );
        let seed = self.p_int(props, ":seed");
        if kind.node == "effect" {
            let direction = self.need(
                props,
                ":direction",
                Owner::new("expectation", name),
                "(0.0 0.0 -1.0)",
                Self::p_vec3,
            );
            let body = Expect::Effect {
                from: from?,
                object: object?,
                direction: direction?,
                effect: effect?,
                trials: self.trials(props),
                at_least: self.at_least(props),
                seed,
            };
            Some((body, EFFECT_KEYS))
        } else {
            let directions = self
                .p_int(props, ":directions")
                .unwrap_or_else(|| Spanned::unspanned(DEFAULT_TRIALS));
            let body = Expect::Never {
                from: from?,
                object: object?,
                effect: effect?,
                directions,
                seed,
            };
            Some((body, NEVER_KEYS))
        }
    }

    /// A `plan` expectation, with the keys it takes.
    fn plan_expect(
        &mut self,
        name: &Ident,
        props: &mut Props,
    ) -> Option<(Expect, &'static [&'static str])> {
        let task = self.need(
            props,
            ":task",
            Owner::new("expectation", name),
            "TASK",
            Self::p_name,
        );
        let model = self.need(
            props,
            ":model",
            Owner::new("expectation", name),
            "\"model.rules\"",
            Self::p_string,
        );
        let body = Expect::Plan {
            task: task?,
            model: model?,
            trials: self.trials(props),
            at_least: self.at_least(props),
            seed: self.p_int(props, ":seed"),
        };
        Some((body, PLAN_KEYS))
    }

    /// A `snapshot` expectation, with the keys it takes.
    fn snapshot_expect(
        &mut self,
        name: &Ident,
        props: &mut Props,
    ) -> Option<(Expect, &'static [&'static str])> {
        let model = self.need(
            props,
            ":model",
            Owner::new("expectation", name),
            "\"snapshots/model.rules\"",
            Self::p_string,
        );
        let strategy = self.need(
            props,
            ":strategy",
            Owner::new("expectation", name),
            "capel-simul",
            Self::p_name,
        );
        let k = self.need(
            props,
            ":k",
            Owner::new("expectation", name),
            "9",
            Self::p_int,
        );
        let seed = self.need(
            props,
            ":seed",
            Owner::new("expectation", name),
            "1",
            Self::p_int,
        );
        let body = Expect::Snapshot {
            model: model?,
            strategy: strategy?,
            k: k?,
            seed: seed?,
            experiences: self.p_int(props, ":experiences"),
            tolerance: self.p_real(props, ":tolerance"),
            angle_tolerance: self.p_real(props, ":angle-tolerance"),
        };
        Some((body, SNAPSHOT_KEYS))
    }

    fn collect(&mut self, pair: Pair<'_, G>, comments: Comments) -> CollectPlan {
        self.item(
            pair,
            "the collection plan",
            COLLECT_KEYS,
            |b, item, props| CollectPlan {
                experiences: b.p_int(props, ":experiences"),
                seed: b.p_int(props, ":seed"),
                noise_deg: b.p_real(props, ":noise-deg"),
                force_limit: b.p_real(props, ":force-limit"),
                force_rate: b.p_real(props, ":force-rate"),
                time_limit: b.p_real(props, ":time-limit"),
                min_speed: b.p_real(props, ":min-speed"),
                chain: b.p_real(props, ":chain"),
                comments,
                loc: item.loc,
            },
        )
    }

    fn task(&mut self, pair: Pair<'_, G>, comments: Comments) -> Task {
        self.item(pair, "a task", TASK_KEYS, |b, item, props| {
            let name = item.name(0);
            let from = b
                .need(
                    props,
                    ":from",
                    Owner::new("task", &name),
                    "CONFIG",
                    Self::p_name,
                )
                .unwrap_or_default();
            let goal = b
                .need(
                    props,
                    ":goal",
                    Owner::new("task", &name),
                    "(and (jointOpen o2))",
                    Self::p_formula,
                )
                .unwrap_or_default();
            let max_actions = b
                .p_int(props, ":max-actions")
                .unwrap_or_else(|| Spanned::unspanned(DEFAULT_MAX_ACTIONS));
            Task {
                name,
                from,
                goal,
                max_actions,
                comments,
                loc: item.loc,
            }
        })
    }
}
