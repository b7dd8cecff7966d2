//! PRADA on the hand-written box-handle model: it plans the paper's task sequences,
//! agrees with exact expectimax on small problems, and says when a goal is out of reach.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::Path;

use capel::logic::State;
use capel::plan::{GLit, Planner, PradaParams, expectimax, first_action_value, plan};
use capel::syntax::{parse_domain, parse_formula, parse_model};

const OBJECTS: [&str; 4] = ["o1", "o2", "o3", "o4"];

/// The hand-written box-handle model over the scene's four objects.
pub(crate) fn planner() -> Planner {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let domain = parse_domain(
        &std::fs::read_to_string(root.join("domains/furniture/domain.capel")).unwrap(),
        "d",
    )
    .unwrap();
    let model = parse_model(
        &std::fs::read_to_string(root.join("tests/fixtures/rules/box-handle-hand.rules")).unwrap(),
        "m",
    )
    .unwrap();
    Planner::new(&model, &domain, &OBJECTS, &["o3", "o4"]).unwrap()
}

/// The scene's static atoms, and `extra`.
pub(crate) fn atoms(extra: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = [
        "(frame o1)",
        "(plane o2)",
        "(handle o3)",
        "(box o4)",
        "(joint o2)",
        "(joint o3)",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    v.extend(extra.iter().map(|s| s.to_string()));
    v
}

/// The task of the paper's Fig. 1: the door locked by its handle and blocked by the box.
fn open_the_locked_blocked_door(p: &mut Planner) -> (State, Vec<GLit>) {
    let start = p
        .state(&atoms(&[
            "(jointClosed o2)",
            "(jointClosed o3)",
            "(blocked o2)",
            "(blocking o4)",
        ]))
        .unwrap();
    let (goal, _) = p
        .goal(&parse_formula("(jointOpen o2)", "goal").unwrap())
        .unwrap();
    (start, goal)
}

fn names(p: &Planner, plan: &capel::plan::Plan) -> Vec<String> {
    plan.steps.iter().map(|s| p.describe(s.action)).collect()
}

#[test]
fn opening_the_blocked_locked_door_moves_the_box_opens_the_handle_and_pulls() {
    let mut p = planner();
    let (start, goal) = open_the_locked_blocked_door(&mut p);
    let plan = plan(
        &p.grounding,
        &p.belief(&start),
        &goal,
        &PradaParams::default(),
    );
    let steps = names(&p, &plan);
    assert!(steps.len() >= 3, "{steps:?}");
    let mut first_two = steps[..2].to_vec();
    first_two.sort();
    assert!(
        first_two == ["c3(o3)", "c5(o4)"] || first_two == ["c3(o3)", "c6(o4)"],
        "the plan should move the box and open the handle first: {steps:?}"
    );
    assert_eq!(steps[2], "c1(o3)", "{steps:?}");
    // Predicted success after pulling: 0.9 (handle) * 0.7 (box) * 0.8 (door).
    assert!(
        (plan.steps[2].goal - 0.9 * 0.7 * 0.8).abs() < 1e-9,
        "{:?}",
        plan.steps[2]
    );
}

#[test]
fn closing_and_locking_reverses_it() {
    let mut p = planner();
    let start = p
        .state(&atoms(&["(jointOpen o2)", "(jointOpen o3)"]))
        .unwrap();
    let (goal, _) = p
        .goal(&parse_formula("(and (jointClosed o2) (jointClosed o3))", "goal").unwrap())
        .unwrap();
    let plan = plan(
        &p.grounding,
        &p.belief(&start),
        &goal,
        &PradaParams::default(),
    );
    let mut steps = names(&p, &plan);
    steps.truncate(2);
    steps.sort();
    assert_eq!(steps, ["c2(o3)", "c4(o3)"]);
    assert!(plan.value > 0.5);
}

#[test]
fn prada_agrees_with_expectimax_on_small_problems() {
    let cases: [(&[&str], &str, usize); 3] = [
        (&["(jointClosed o2)", "(jointOpen o3)"], "(jointOpen o2)", 2),
        (
            &["(jointClosed o2)", "(jointClosed o3)"],
            "(jointOpen o2)",
            3,
        ),
        (
            &["(jointOpen o2)", "(jointOpen o3)"],
            "(and (jointClosed o2) (jointClosed o3))",
            3,
        ),
    ];
    for (extra, goal_text, horizon) in cases {
        let mut p = planner();
        let start = p.state(&atoms(extra)).unwrap();
        let (goal, exact_goal) = p.goal(&parse_formula(goal_text, "goal").unwrap()).unwrap();
        let params = PradaParams {
            horizon,
            samples: 300,
            seed: 2,
            ..PradaParams::default()
        };
        let prada = plan(&p.grounding, &p.belief(&start), &goal, &params);
        let (value, first) = expectimax(
            &p.rule_sets,
            &p.graspable,
            &start,
            &exact_goal,
            horizon,
            params.discount,
        );
        let (ai, o) = first.expect("expectimax finds an action");
        // PRADA's first action is (near-)optimal: the same as expectimax's where that
        // one is clearly best, and of the same exact value where actions tie.
        let chosen = &p.grounding.actions[prada.steps[0].action];
        let q = first_action_value(
            &p.rule_sets,
            &p.graspable,
            chosen.action,
            chosen.object,
            &start,
            &exact_goal,
            horizon,
            params.discount,
        );
        assert!(
            q >= value - 0.01 * value,
            "{goal_text}: PRADA starts with {} (exact value {q}), expectimax with {}({}) ({value})",
            p.describe(prada.steps[0].action),
            p.names[ai],
            p.symbols.object_name(o)
        );
        if (chosen.action, chosen.object) != (ai, o) {
            let q_best = first_action_value(
                &p.rule_sets,
                &p.graspable,
                ai,
                o,
                &start,
                &exact_goal,
                horizon,
                params.discount,
            );
            assert!(
                (q_best - q).abs() < 0.01 * value,
                "{goal_text}: different first actions that do not tie"
            );
        }
        // PRADA scores open-loop sequences on factored beliefs, which treat atoms as
        // independent (after a failed pull it still half-believes the door open): its
        // value is an approximation, here within 10 % of the optimum.
        assert!(
            (value - prada.value).abs() <= 0.1 * value,
            "{goal_text}: PRADA {} vs exact {value}",
            prada.value
        );
    }
}

#[test]
fn a_goal_no_rule_reaches_has_value_zero() {
    let mut p = planner();
    let start = p
        .state(&atoms(&["(jointClosed o2)", "(jointClosed o3)"]))
        .unwrap();
    let (goal, exact_goal) = p
        .goal(&parse_formula("(jointOpen o1)", "goal").unwrap())
        .unwrap();
    assert!(!p.goal_reachable(&goal, &start));
    let plan = plan(
        &p.grounding,
        &p.belief(&start),
        &goal,
        &PradaParams::default(),
    );
    assert_eq!(plan.value, 0.0);
    assert!(plan.steps.is_empty());
    assert_eq!(
        expectimax(&p.rule_sets, &p.graspable, &start, &exact_goal, 3, 0.95).0,
        0.0
    );
}

#[test]
fn planning_is_deterministic_and_a_prada_shortens() {
    let mut p = planner();
    let (start, goal) = open_the_locked_blocked_door(&mut p);
    let params = PradaParams {
        seed: 11,
        ..PradaParams::default()
    };
    let a = plan(&p.grounding, &p.belief(&start), &goal, &params);
    let b = plan(&p.grounding, &p.belief(&start), &goal, &params);
    assert_eq!(a, b);
    let short = plan(
        &p.grounding,
        &p.belief(&start),
        &goal,
        &PradaParams {
            shorten: true,
            ..params
        },
    );
    assert!(short.steps.len() <= a.steps.len());
    assert!(short.value >= a.value - 1e-12);
    assert!(
        short.steps.len() >= 3,
        "the door needs box, handle and pull"
    );
}
