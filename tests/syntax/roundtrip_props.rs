//! Property tests: random ASTs survive print -> parse unchanged (up to canonical order),
//! printing is idempotent, and no input, random or mutated, panics the parser or checker.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::Path;

use capel::check::check_file;
use capel::syntax::ast::*;
use capel::syntax::{
    Loc, Real, Spanned, canonical, parse_domain, parse_file, print_file, round_distribution, source,
};
use proptest::prelude::*;

fn sp<T>(x: T) -> Spanned<T> {
    Spanned::unspanned(x)
}

fn name() -> impl Strategy<Value = String> {
    // Names that are not the reserved words `and`, `not`, `noise`.
    "[a-zA-Z_][a-zA-Z0-9_-]{0,6}".prop_filter("reserved", |s| {
        !["and", "not", "noise"].contains(&s.as_str())
    })
}

fn comments() -> impl Strategy<Value = Comments> {
    prop::collection::vec("[a-z0-9(][a-z0-9 ();:.\"-]{0,12}[a-z0-9)]", 0..2).prop_map(Comments)
}

fn real() -> impl Strategy<Value = Real> {
    prop_oneof![
        (-1000.0f64..1000.0).prop_map(Real),
        (-0.002f64..0.002).prop_map(Real),
        Just(Real(0.0))
    ]
}

fn term(vars: Vec<String>) -> impl Strategy<Value = Term> {
    let consts = name().prop_map(|n| Term::constant(&n));
    if vars.is_empty() {
        consts.boxed()
    } else {
        prop_oneof![
            prop::sample::select(vars).prop_map(|v| Term::var(&v)),
            consts
        ]
        .boxed()
    }
}

fn literal(vars: Vec<String>) -> impl Strategy<Value = Literal> {
    (
        name(),
        prop::collection::vec(term(vars), 0..3),
        any::<bool>(),
    )
        .prop_map(|(p, args, positive)| Literal {
            positive,
            atom: Atom::new(&p, args),
        })
}

fn conj(vars: Vec<String>) -> impl Strategy<Value = Conjunction> {
    prop::collection::vec(literal(vars), 0..4).prop_map(Conjunction::new)
}

fn outcomes(vars: Vec<String>) -> impl Strategy<Value = Vec<OutcomeDecl>> {
    (
        prop::collection::vec(conj(vars), 1..4),
        any::<bool>(),
        prop::collection::vec(0.01f64..1.0, 4),
    )
        .prop_map(|(changes, noise, weights)| {
            let n = changes.len() + usize::from(noise);
            let ps = round_distribution(&weights[..n]);
            let mut os: Vec<OutcomeDecl> = changes
                .into_iter()
                .zip(&ps)
                .map(|(c, p)| OutcomeDecl::new(*p, OutcomeEffect::Changes(c)))
                .collect();
            if noise {
                os.push(OutcomeDecl::new(ps[n - 1], OutcomeEffect::Noise));
            }
            os
        })
}

fn rule(action: String) -> impl Strategy<Value = capel::syntax::ast::RuleDecl> {
    let args = prop::collection::vec(name(), 0..3).prop_map(|mut v| {
        v.dedup();
        v
    });
    let deictic_vars = prop::collection::vec(name(), 0..2);
    (args, deictic_vars, prop::option::of(name()), comments()).prop_flat_map(
        move |(args, dvars, rname, cs)| {
            let mut all = args.clone();
            all.extend(dvars.iter().cloned());
            let deictic = dvars
                .iter()
                .map(|v| {
                    conj(all.clone()).prop_map({
                        let v = v.clone();
                        move |restriction| DeicticRef {
                            var: sp(v.clone()),
                            restriction,
                            loc: Loc::default(),
                        }
                    })
                })
                .collect::<Vec<_>>();
            let action = Atom::new(&action, args.iter().map(|a| Term::var(a)).collect());
            (deictic, conj(all.clone()), outcomes(all)).prop_map(
                move |(deictic, context, outcomes)| capel::syntax::ast::RuleDecl {
                    name: rname.clone().map(sp),
                    action: action.clone(),
                    deictic,
                    context,
                    outcomes,
                    comments: cs.clone(),
                    loc: Loc::default(),
                },
            )
        },
    )
}

fn learned_action() -> impl Strategy<Value = LearnedAction> {
    name().prop_flat_map(|n| {
        (
            prop::collection::vec(rule(n.clone()), 0..3),
            prop::option::of(outcomes(vec![]).prop_map(|os| DefaultRuleDecl {
                outcomes: os,
                loc: Loc::default(),
            })),
            prop::option::of([real(), real(), real()]),
            prop::option::of(any::<u32>()),
            prop::option::of(name()),
            comments(),
        )
            .prop_map(
                move |(rules, default, direction, experiences, template, cs)| LearnedAction {
                    name: sp(n.clone()),
                    template: template.map(sp),
                    direction: direction.map(sp),
                    experiences: experiences.map(|e| sp(u64::from(e))),
                    rules,
                    default,
                    comments: cs,
                    loc: Loc::default(),
                },
            )
    })
}

fn model() -> impl Strategy<Value = Model> {
    (
        name(),
        name(),
        prop::option::of(name()),
        prop::option::of(any::<u16>()),
        prop::option::of(real()),
        prop::option::of(real()),
        prop::collection::vec(learned_action(), 0..3),
        comments(),
        prop::option::of(any::<u8>()),
        prop::option::of(real()),
    )
        .prop_map(
            |(n, domain, strategy, k, loss, alpha, actions, cs, folds, validation)| Model {
                name: sp(n),
                header: ModelHeader {
                    domain: sp(domain),
                    strategy: strategy.map(sp),
                    k: k.map(|k| sp(u64::from(k))),
                    loss: loss.map(sp),
                    alpha: alpha.map(sp),
                    folds: folds.map(|f| sp(u64::from(f))),
                    validation_ll: validation.map(sp),
                    ..ModelHeader::default()
                },
                actions,
                comments: cs,
                loc: Loc::default(),
            },
        )
}

fn domain() -> impl Strategy<Value = Domain> {
    let decl = || (name(), prop::collection::vec(name(), 0..3), comments());
    (
        name(),
        prop::collection::vec(name(), 0..4),
        prop::collection::vec(decl(), 0..4),
        prop::collection::vec(decl(), 0..3),
        comments(),
    )
        .prop_map(|(n, types, preds, actions, cs)| Domain {
            name: sp(n),
            types: types.into_iter().map(sp).collect(),
            predicates: preds
                .into_iter()
                .map(|(n, ps, c)| PredicateDecl {
                    name: sp(n),
                    params: ps.into_iter().map(sp).collect(),
                    comments: c,
                    loc: Loc::default(),
                })
                .collect(),
            actions: actions
                .into_iter()
                .map(|(n, ps, c)| ActionDecl {
                    name: sp(n),
                    params: ps.into_iter().map(sp).collect(),
                    comments: c,
                    loc: Loc::default(),
                })
                .collect(),
            comments: cs,
            loc: Loc::default(),
        })
}

fn ground_conj() -> impl Strategy<Value = Conjunction> {
    conj(vec![])
}

fn scenario() -> impl Strategy<Value = Scenario> {
    let object = (
        name(),
        name(),
        name(),
        name(),
        prop::option::of(name()),
        prop::option::of(real()),
        any::<bool>(),
        comments(),
    )
        .prop_map(
            |(n, ty, model, link, joint, open, graspable, cs)| ObjectDecl {
                name: sp(n),
                ty: sp(ty),
                model: sp(model),
                link: sp(link),
                joint: joint.map(sp),
                closed: None,
                open: open.map(|x| sp(JointBound::Above(x))),
                graspable,
                binding: None,
                comments: cs,
                loc: Loc::default(),
            },
        );
    let config = (
        name(),
        prop::collection::vec((name(), real()), 0..3),
        prop::collection::vec((name(), [real(), real(), real()]), 0..2),
    )
        .prop_map(|(n, joints, poses)| Config {
            name: sp(n),
            joints: joints
                .into_iter()
                .map(|(o, q)| JointSetting {
                    object: sp(o),
                    position: sp(q),
                    loc: Loc::default(),
                })
                .collect(),
            poses: poses
                .into_iter()
                .map(|(o, at)| PoseSetting {
                    object: sp(o),
                    at: sp(at),
                    loc: Loc::default(),
                })
                .collect(),
            unsettled: false,
            settle_tolerance: None,
            comments: Comments::default(),
            loc: Loc::default(),
        });
    let task = (name(), name(), ground_conj(), 1u64..9).prop_map(|(n, from, goal, m)| Task {
        name: sp(n),
        from: sp(from),
        goal,
        max_actions: sp(m),
        comments: Comments::default(),
        loc: Loc::default(),
    });
    let expectation = (
        name(),
        name(),
        name(),
        ground_conj(),
        (1u64..20, real(), prop::option::of(0u64..9)),
        0u8..4,
        comments(),
    )
        .prop_map(|(n, a, b, effect, (trials, x, seed), kind, cs)| {
            let (trials, seed) = (sp(trials), seed.map(sp));
            let body = match kind {
                0 => Expect::Effect {
                    from: sp(a),
                    object: sp(b),
                    direction: sp([x, Real(0.0), Real(-1.0)]),
                    effect,
                    trials,
                    at_least: sp(Real(0.9)),
                    seed,
                },
                1 => Expect::Never {
                    from: sp(a),
                    object: sp(b),
                    effect,
                    directions: trials,
                    seed,
                },
                2 => Expect::Plan {
                    task: sp(a),
                    model: sp(format!("{b}.rules")),
                    trials,
                    at_least: sp(x),
                    seed,
                },
                _ => Expect::Snapshot {
                    model: sp(format!("snapshots/{b}.rules")),
                    strategy: sp(a),
                    k: trials,
                    seed: sp(3),
                    experiences: seed,
                    tolerance: Some(sp(x)),
                    angle_tolerance: None,
                },
            };
            Expectation {
                name: sp(n),
                body,
                comments: cs,
                loc: Loc::default(),
            }
        });
    let lock = (name(), ground_conj()).prop_map(|(o, condition)| Lock {
        object: sp(o),
        condition,
        comments: Comments::default(),
        loc: Loc::default(),
    });
    (
        name(),
        name(),
        prop::collection::vec(object, 0..4),
        prop::collection::vec(config, 0..3),
        prop::collection::vec(task, 0..3),
        prop::collection::vec(lock, 0..2),
        prop::option::of((any::<u16>(), real())),
        prop::collection::vec(expectation, 0..3),
    )
        .prop_map(
            |(n, domain, objects, configs, tasks, locks, collect, expectations)| Scenario {
                name: sp(n),
                domain: sp(domain),
                models: vec![ModelInstance {
                    name: sp("cab".into()),
                    urdf: sp("cab.urdf".into()),
                    at: sp([Real(0.0), Real(0.5), Real(1.0)]),
                    yaw_deg: sp(Real(90.0)),
                    free: false,
                    comments: Comments::default(),
                    loc: Loc::default(),
                }],
                objects,
                relations: Vec::new(),
                locks,
                blocks: Vec::new(),
                configs,
                collect: collect.map(|(n, noise)| CollectPlan {
                    experiences: Some(sp(u64::from(n))),
                    seed: None,
                    noise_deg: Some(sp(noise)),
                    force_limit: None,
                    force_rate: None,
                    time_limit: None,
                    min_speed: None,
                    chain: None,
                    comments: Comments::default(),
                    loc: Loc::default(),
                }),
                tasks,
                expectations,
                comments: Comments::default(),
                loc: Loc::default(),
            },
        )
}

fn round_trip(file: File) -> Result<(), TestCaseError> {
    let text = print_file(&file);
    let back = parse_file(&text, "generated")
        .map_err(|d| TestCaseError::fail(format!("{}\n{text}", d.render_plain())))?;
    prop_assert_eq!(&back, &canonical(&file), "printed:\n{}", text);
    prop_assert_eq!(print_file(&back), text);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn random_models_round_trip(m in model()) {
        round_trip(File::Model(m))?;
    }

    #[test]
    fn random_domains_round_trip(d in domain()) {
        round_trip(File::Domain(d))?;
    }

    #[test]
    fn random_scenarios_round_trip(s in scenario()) {
        round_trip(File::Scenario(s))?;
    }
}

fn fixture_texts() -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let mut texts = Vec::new();
    for kind in ["domain", "rules", "scenario", "errors"] {
        let mut paths: Vec<_> = std::fs::read_dir(root.join(kind))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.is_file())
            .collect();
        paths.sort();
        for p in paths {
            if p.extension().is_some_and(|e| e != "urdf") {
                texts.push(std::fs::read_to_string(p).unwrap());
            }
        }
    }
    texts
}

/// Parses and checks `text` against the furniture domain; any outcome but a panic is fine.
fn parse_and_check(text: &str) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let domain_text = std::fs::read_to_string(root.join("domains/furniture/domain.capel")).unwrap();
    let domain = parse_domain(&domain_text, "domain.capel").unwrap();
    let path = root.join("tests/fixtures/scenario/mutated.scenario");
    if let Ok(file) = parse_file(text, "mutated") {
        let _ = check_file(&file, Some(&domain), &path, &source("mutated", text));
        let _ = print_file(&file);
    }
}

const TOKENS: &[&str] = &[
    "(",
    ")",
    "(and",
    "(not",
    ":action",
    ":outcomes",
    "?x",
    "noise",
    "1e999",
    "-",
    "\"",
    ";",
    "0.5",
    "\n",
    "é",
    ":joints",
    "((o2 0.0))",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn random_text_never_panics(text in "[ -~\\n\\t]{0,200}") {
        parse_and_check(&text);
    }

    #[test]
    fn mutated_fixtures_never_panic(
        which in any::<prop::sample::Index>(),
        edits in prop::collection::vec((any::<prop::sample::Index>(), 0usize..12, prop::sample::select(TOKENS), 0u8..3), 1..4),
    ) {
        let texts = fixture_texts();
        let mut text = texts[which.index(texts.len())].clone();
        for (at, len, token, kind) in edits {
            let chars: Vec<char> = text.chars().collect();
            let i = at.index(chars.len().max(1)).min(chars.len());
            let j = (i + len).min(chars.len());
            let (head, tail): (String, String) = (chars[..i].iter().collect(), chars[j..].iter().collect());
            text = match kind {
                0 => format!("{head}{tail}"),
                1 => format!("{head}{token}{tail}"),
                _ => format!("{head}{token}{}", chars[i..].iter().collect::<String>()),
            };
        }
        parse_and_check(&text);
    }
}
