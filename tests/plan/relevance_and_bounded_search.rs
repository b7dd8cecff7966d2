//! The planner's relevance analysis and its depth-bounded expectimax, on the hand-written
//! box-handle model: what can matter to a goal is what regression over the rules finds,
//! the bounded search has the exact planner's value, and restricting it to the relevant
//! actions loses nothing on these tasks.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use capel::plan::{Budget, PlannerKind, PradaParams, bounded, expectimax, plan, relevant};
use capel::syntax::parse_formula;

use super::prada_plans_box_handle::{atoms, planner};

const LOCKED_BLOCKED: [&str; 4] = [
    "(jointClosed o2)",
    "(jointClosed o3)",
    "(blocked o2)",
    "(blocking o4)",
];

#[test]
fn regression_finds_unblocking_unlocking_and_opening_and_nothing_else() {
    let mut p = planner();
    let start = p.state(&atoms(&LOCKED_BLOCKED)).unwrap();
    let (goal, _) = p
        .goal(&parse_formula("(jointOpen o2)", "goal").unwrap())
        .unwrap();
    let mask = relevant(&p.grounding, &p.belief(&start), &goal);
    let mut names: Vec<String> = (0..mask.len())
        .filter(|&a| mask[a])
        .map(|a| p.describe(a))
        .collect();
    names.sort();
    // c1 pulls the door open (needs an open handle and no block), c3 turns the handle
    // down, c5 and c6 push the box away. Closing the door (c2), turning the handle up
    // (c4) and every action on the wrong object cannot help.
    assert_eq!(names, ["c1(o3)", "c3(o3)", "c5(o4)", "c6(o4)"]);

    // Once the door is open, nothing needs doing.
    let open = p
        .state(&atoms(&["(jointOpen o2)", "(jointOpen o3)"]))
        .unwrap();
    let mask = relevant(&p.grounding, &p.belief(&open), &goal);
    assert!(mask.iter().all(|&m| !m), "{mask:?}");

    // Closing and locking needs the door pushed shut and the handle turned up.
    let (goal, _) = p
        .goal(&parse_formula("(and (jointClosed o2) (jointClosed o3))", "goal").unwrap())
        .unwrap();
    let mask = relevant(&p.grounding, &p.belief(&open), &goal);
    let names: Vec<String> = (0..mask.len())
        .filter(|&a| mask[a])
        .map(|a| p.describe(a))
        .collect();
    assert_eq!(names, ["c2(o3)", "c4(o3)"]);
}

#[test]
fn bounded_search_has_the_exact_value_over_all_and_over_relevant_actions() {
    let cases: [(&[&str], &str, usize); 4] = [
        (&["(jointClosed o2)", "(jointOpen o3)"], "(jointOpen o2)", 2),
        (&LOCKED_BLOCKED, "(jointOpen o2)", 3),
        (&LOCKED_BLOCKED, "(jointOpen o2)", 5),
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
        let b = p.belief(&start);
        let discount = 0.95;
        let (value, _) = expectimax(
            &p.rule_sets,
            &p.graspable,
            &start,
            &exact_goal,
            horizon,
            discount,
        );
        let all: Vec<usize> = (0..p.grounding.actions.len()).collect();
        let mask = relevant(&p.grounding, &b, &goal);
        let some: Vec<usize> = all.iter().copied().filter(|&a| mask[a]).collect();
        assert!(some.len() < all.len(), "{goal_text}: {some:?}");
        for actions in [&all, &some] {
            let got = bounded(
                &p.grounding,
                &b,
                &goal,
                actions,
                horizon,
                discount,
                Budget::default(),
            )
            .expect("a known state within the budget");
            assert!(
                (got.value - value).abs() < 1e-9,
                "{goal_text}, horizon {horizon}, {} actions: {} vs expectimax {value}",
                actions.len(),
                got.value
            );
            assert!(!got.steps.is_empty());
        }
        // A budget too small to finish gives up rather than guess.
        assert!(
            bounded(
                &p.grounding,
                &b,
                &goal,
                &all,
                horizon,
                discount,
                Budget { expansions: 3 }
            )
            .is_none()
        );
    }
}

#[test]
fn every_planner_plans_the_locked_blocked_door_and_repeats_itself() {
    let mut p = planner();
    let start = p.state(&atoms(&LOCKED_BLOCKED)).unwrap();
    let (goal, _) = p
        .goal(&parse_formula("(jointOpen o2)", "goal").unwrap())
        .unwrap();
    for planner in PlannerKind::ALL {
        let params = PradaParams {
            seed: 7,
            planner,
            ..PradaParams::default()
        };
        let first = plan(&p.grounding, &p.belief(&start), &goal, &params);
        let again = plan(&p.grounding, &p.belief(&start), &goal, &params);
        assert_eq!(first, again, "{}", planner.name());
        let steps: Vec<String> = first.steps.iter().map(|s| p.describe(s.action)).collect();
        assert!(
            steps.iter().any(|s| s == "c1(o3)") && first.steps.last().unwrap().goal > 0.5,
            "{}: {steps:?}",
            planner.name()
        );
    }
}
