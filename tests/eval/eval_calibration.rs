//! Calibration of predicted changes: Brier score and expected calibration error on
//! synthetic predictions with hand-computed values, the prediction of single ground
//! actions of the hand-written box-handle model, and that model's calibration over the
//! centroid test against a model whose rules promise what its directions do not do.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::sim as common;

use capel::eval::{Calibration, EvalParams, cases, evaluate, predicted_change};
use capel::execute::planner_for;
use capel::sim::relational_state;
use capel::syntax::{Real, Spanned};

fn measure(pairs: &[(f64, bool, usize)]) -> Calibration {
    let mut c = Calibration::default();
    for &(p, y, times) in pairs {
        for _ in 0..times {
            c.push(p, y);
        }
    }
    c
}

#[test]
fn a_calibrated_predictor_has_zero_ece_and_the_brier_score_of_its_spread() {
    // 0.3 ten times, three happen; 0.8 ten times, eight happen.
    let c = measure(&[
        (0.3, true, 3),
        (0.3, false, 7),
        (0.8, true, 8),
        (0.8, false, 2),
    ]);
    assert_eq!(c.n(), 20);
    assert!(c.ece().abs() < 1e-12, "{}", c.ece());
    // (3·0.49 + 7·0.09 + 8·0.04 + 2·0.64) / 20 = 3.7 / 20.
    assert!((c.brier() - 0.185).abs() < 1e-12, "{}", c.brier());
}

#[test]
fn a_miscalibrated_predictor_has_the_hand_computed_ece_and_brier_score() {
    // 0.9 ten times and 0.05 ten times, half of each happen:
    // ECE = (10·|0.9 - 0.5| + 10·|0.05 - 0.5|) / 20 = 0.425;
    // Brier = (5·0.01 + 5·0.81 + 5·0.0025 + 5·0.9025) / 20 = 0.43125.
    let c = measure(&[
        (0.9, true, 5),
        (0.9, false, 5),
        (0.05, true, 5),
        (0.05, false, 5),
    ]);
    assert!((c.ece() - 0.425).abs() < 1e-12, "{}", c.ece());
    assert!((c.brier() - 0.43125).abs() < 1e-12, "{}", c.brier());
    // Pooling two halves gives the whole.
    let mut a = measure(&[(0.9, true, 5), (0.9, false, 5)]);
    a.add(&measure(&[(0.05, true, 5), (0.05, false, 5)]));
    assert_eq!(
        (a.n(), a.bins.map(|b| b.observed)),
        (c.n(), c.bins.map(|b| b.observed))
    );
    assert!((a.brier() - c.brier()).abs() < 1e-12 && (a.ece() - c.ece()).abs() < 1e-12);
    // A certain predictor that is always right scores zero on both.
    let sure = measure(&[(1.0, true, 4), (0.0, false, 6)]);
    assert_eq!((sure.brier(), sure.ece()), (0.0, 0.0));
}

#[test]
fn hand_model_predictions_and_calibration_on_box_handle() {
    let common::HandModel {
        model,
        domain,
        scenario,
        scene,
    } = common::box_handle_hand_model();

    // In `locked` the handle o3 is closed: c3 (turn down) covers it and opens it with its
    // rule's 0.9; c1 (pull) needs an open handle, so its default rule predicts nothing;
    // c5 needs a box.
    let mut planner = planner_for(&model, &domain, &scene).unwrap();
    let world = scene.world(scene.config_index("locked").unwrap()).unwrap();
    let state = planner.state(&relational_state(&world)).unwrap();
    let o3 = planner.symbols.object("o3").unwrap();
    let ga = |planner: &capel::plan::Planner, k: usize| planner.grounding.action_of(k, o3).unwrap();
    let (c1, c3, c5) = (ga(&planner, 0), ga(&planner, 2), ga(&planner, 4));
    let p = |planner: &mut capel::plan::Planner, a, atom: &str, v| {
        predicted_change(planner, &state, a, atom, v)
    };
    assert!((p(&mut planner, c3, "(jointOpen o3)", true) - 0.9).abs() < 1e-9);
    assert!((p(&mut planner, c3, "(jointClosed o3)", false) - 0.9).abs() < 1e-9);
    assert_eq!(p(&mut planner, c1, "(jointOpen o2)", true), 0.0);
    assert_eq!(p(&mut planner, c5, "(jointOpen o3)", true), 0.0);

    let params = EvalParams {
        seed: 1,
        planning_reps: 1,
        ..EvalParams::default()
    };
    let good = evaluate(&scene, &scenario, &domain, &model, None, &params).unwrap();
    // One pair per execution and case of its configuration: 11 cases x 6 actions x 2
    // graspable objects.
    assert_eq!(cases(&scene).unwrap().len(), 11);
    assert_eq!(good.calibration.n(), 11 * 6 * 2);
    let (b, e) = (good.calibration.brier(), good.calibration.ece());
    assert!(
        (0.0..=1.0).contains(&b) && (0.0..=1.0).contains(&e),
        "{b} {e}"
    );
    println!("hand model on box-handle: Brier {b:.4}, ECE {e:.4}");

    // The same rules with every direction pushing up: the rules still promise openings
    // that the executions do not produce.
    let mut up = model.clone();
    for a in &mut up.actions {
        a.direction = Some(Spanned::unspanned([Real(0.0), Real(0.0), Real(1.0)]));
    }
    let bad = evaluate(&scene, &scenario, &domain, &up, None, &params).unwrap();
    assert_eq!(bad.calibration.n(), good.calibration.n());
    assert!(
        bad.calibration.ece() > e && bad.calibration.brier() > b,
        "up: Brier {} ECE {}; hand: Brier {b} ECE {e}",
        bad.calibration.brier(),
        bad.calibration.ece()
    );
}
