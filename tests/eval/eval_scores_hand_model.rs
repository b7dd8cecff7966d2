//! The evaluation tests on hand-made models of box-handle: the hand-written model
//! (directions picked by hand and checked in the simulator) plans and executes both tasks
//! in all four planning repetitions (planning success 1), a model whose every action pushes along (0, 0, 1) scores lower
//! on every test, and all rates lie in [0, 1].

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::sim as common;

use capel::eval::{EvalParams, cases, evaluate, task_sequences};
use capel::syntax::{Real, Spanned};

#[test]
fn hand_model_plans_perfectly_and_a_one_direction_model_does_not() {
    let common::HandModel {
        model,
        domain,
        scenario,
        scene,
    } = common::box_handle_hand_model();

    // The cases of the protocol: 11 changes over the six configurations.
    let c = cases(&scene).unwrap();
    let names: Vec<String> = c
        .iter()
        .map(|c| {
            format!(
                "{} {}{}",
                scene.configs[c.config],
                if c.becomes { "" } else { "not " },
                c.atom
            )
        })
        .collect();
    assert!(
        names.contains(&"locked-blocked not (blocked o2)".to_string()),
        "{names:?}"
    );
    assert!(
        names.contains(&"locked-blocked (jointOpen o3)".to_string()),
        "{names:?}"
    );
    // A locked door is no case; an unlocked, unblocked one is.
    assert!(
        !names.contains(&"locked (jointOpen o2)".to_string()),
        "{names:?}"
    );
    assert!(
        names.contains(&"unlocked (jointOpen o2)".to_string()),
        "{names:?}"
    );
    assert_eq!(c.len(), 11, "{names:?}");
    // Opening the door, then closing and locking it, is one sequence.
    assert_eq!(task_sequences(&scenario), vec![vec![0, 1]]);

    let clusters: Vec<Vec<[f64; 3]>> = model
        .actions
        .iter()
        .map(|a| vec![a.direction.as_ref().unwrap().node.map(|r| r.get())])
        .collect();
    let params = EvalParams::default();
    let good = evaluate(&scene, &scenario, &domain, &model, Some(&clusters), &params).unwrap();
    // Both tasks in each of the four repetitions.
    assert_eq!(good.planning, 1.0, "{good:?}");
    assert_eq!(
        (good.tasks, good.planning_reps, good.episodes.len()),
        (2, 4, 4)
    );

    let mut up = model.clone();
    for a in &mut up.actions {
        a.direction = Some(Spanned::unspanned([Real(0.0), Real(0.0), Real(1.0)]));
    }
    let up_clusters = vec![vec![[0.0, 0.0, 1.0]]; up.actions.len()];
    let bad = evaluate(&scene, &scenario, &domain, &up, Some(&up_clusters), &params).unwrap();
    for s in [&good, &bad] {
        for r in [s.centroid, s.distribution.unwrap(), s.planning] {
            assert!((0.0..=1.0).contains(&r), "{s:?}");
        }
    }
    assert!(bad.planning < good.planning, "{bad:?} vs {good:?}");
    assert!(bad.centroid < good.centroid, "{bad:?} vs {good:?}");
    // Case by case (Fig. 4): one result per case, the mean is the centroid score, and
    // pushing every part straight up does not pull the unlocked door open.
    for s in [&good, &bad] {
        assert_eq!(s.centroid_cases.len(), s.cases);
        let hits = s.centroid_cases.iter().filter(|c| c.success).count();
        assert!((hits as f64 / s.cases as f64 - s.centroid).abs() < 1e-12);
    }
    let opened = |s: &capel::eval::Scores| {
        s.centroid_cases
            .iter()
            .any(|c| c.case == "unlocked: +(jointOpen o2)" && c.success)
    };
    assert!(opened(&good) && !opened(&bad), "{:?}", bad.centroid_cases);
    assert!(bad.distribution < good.distribution, "{bad:?} vs {good:?}");
}
