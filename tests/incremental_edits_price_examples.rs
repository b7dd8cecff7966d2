//! `Fitted` prices adding or removing one example without relearning: its numbers agree
//! with refitting from scratch, and it picks the edit a changed example needs.

#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

mod common;

use capel::logic::{Example, State};
use capel::rules::learn::{Edit, Fitted, LearnParams, learn_rule_set};

#[test]
fn edits_agree_with_refitting_and_fit_the_example() {
    let (mut symbols, truth, _) = common::truth("three-contexts.rules");
    let examples = common::sampled_examples(&truth, &mut symbols, 600, 41);
    let refs: Vec<&Example> = examples.iter().collect();
    let weights = vec![1.0; refs.len()];
    let params = LearnParams {
        alpha: 5.0,
        ..LearnParams::default()
    };
    let report = learn_rule_set(&refs, &weights, truth.action, &symbols, &params);
    let fitted = Fitted::new(report.rule_set.clone(), &refs, &weights, &symbols, params);
    // `Fitted` charges CAPEL's PEN (context and restriction literals); the learner's
    // score charges outcome literals too.
    let pen = params.alpha * report.rule_set.literal_count() as f64;
    assert!((fitted.score() - (report.score.log_likelihood - pen)).abs() < 1e-3);

    // Removing an example: at least as good as refitting the rule set without it.
    for i in [0, 7, 123] {
        let (s, _) = fitted.score_without(i);
        let rest: Vec<&Example> = refs
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != i)
            .map(|(_, e)| *e)
            .collect();
        let mut rs = report.rule_set.clone();
        rs.refit(&rest, &weights[1..], params.p_min);
        let refit = rs.score(&rest, &weights[1..], &params.score_params()).total;
        assert!(s >= refit - 1e-6, "example {i}: {s} < {refit}");
        assert!(
            s >= fitted.score() - 1e-9,
            "example {i}: removing it lowered the score"
        );
    }

    // Adding a copy of a training example: as good as refitting with it.
    let dup = refs[5];
    let (s, _) = fitted.score_with(dup, 1.0);
    let mut more = refs.clone();
    more.push(dup);
    let mut rs = report.rule_set.clone();
    rs.refit(&more, &vec![1.0; more.len()], params.p_min);
    let refit = rs
        .score(&more, &vec![1.0; more.len()], &params.score_params())
        .total;
    assert!(s >= refit - 1e-6, "{s} < {refit}");

    // A closed handle that becomes blocked when pushed: an effect no outcome predicts.
    // The covering rule must grow an outcome rather than call it noise.
    let handle = refs
        .iter()
        .find(|e| {
            matches!(
                report.rule_set.coverage(e),
                capel::rules::Coverage::Rule { .. }
            ) && !e.is_void()
        })
        .unwrap();
    let blocked = symbols.predicate("blocked").unwrap();
    let x = handle.args[0];
    let atom = capel::logic::GroundAtom::new(blocked, &[x]);
    let mut after: Vec<_> = handle.before.atoms().to_vec();
    if handle.before.holds(atom) {
        after.retain(|a| *a != atom);
    } else {
        after.push(atom);
    }
    let odd = Example::new(
        handle.action,
        handle.args.clone(),
        handle.before.clone(),
        State::new(after),
    );
    let (s_odd, edit) = fitted.score_with(&odd, 1.0);
    assert!(matches!(edit, Edit::Outcomes { .. }), "{edit:?}");
    assert!(
        s_odd > fitted.score() - 20.0,
        "{s_odd} vs {}",
        fitted.score()
    );

    // A pushed plane that becomes blocked: only the default rule covers it, so with a
    // small penalty a new rule (or a generalised one) beats calling it noise.
    let cheap = LearnParams {
        alpha: 1e-5,
        ..params
    };
    let fitted = Fitted::new(report.rule_set.clone(), &refs, &weights, &symbols, cheap);
    let plane = refs
        .iter()
        .find(|e| {
            matches!(report.rule_set.coverage(e), capel::rules::Coverage::Default)
                && !e
                    .before
                    .holds(capel::logic::GroundAtom::new(blocked, &[e.args[0]]))
        })
        .unwrap();
    let mut after: Vec<_> = plane.before.atoms().to_vec();
    after.push(capel::logic::GroundAtom::new(blocked, &[plane.args[0]]));
    let odd = Example::new(
        plane.action,
        plane.args.clone(),
        plane.before.clone(),
        State::new(after),
    );
    let (s_new, edit) = fitted.score_with(&odd, 1.0);
    assert!(
        matches!(edit, Edit::NewRule(_) | Edit::DropLiteral { .. }),
        "{edit:?}"
    );
    assert!(
        s_new > fitted.score() - 5.0,
        "{s_new} vs {}",
        fitted.score()
    );
}

#[test]
fn the_default_rule_alone_prices_a_new_rule() {
    let (mut symbols, truth, _) = common::truth("eq1.rules");
    let examples = common::sampled_examples(&truth, &mut symbols, 300, 42);
    let refs: Vec<&Example> = examples.iter().collect();
    let weights = vec![1.0; refs.len()];
    let params = LearnParams::default();
    let mut empty = capel::rules::RuleSet::new(truth.action);
    let voids: Vec<&Example> = refs.iter().copied().filter(|e| e.is_void()).collect();
    empty.refit(&voids, &vec![1.0; voids.len()], params.p_min);
    let fitted = Fitted::new(empty, &voids, &weights, &symbols, params);
    // No change is certain but for the noise floor.
    let n = voids.len() as f64;
    let floor = capel::rules::NOISE_FLOOR;
    let certain = n * (1.0 - floor + floor * params.p_min).ln();
    assert!(
        (fitted.score() - certain).abs() < 1e-9,
        "only unchanged examples: {}",
        fitted.score()
    );
    let opened = refs.iter().find(|e| !e.is_void()).unwrap();
    let (s, edit) = fitted.score_with(opened, 1.0);
    assert!(matches!(edit, Edit::NewRule(_)), "{edit:?}");
    // Calling it noise would cost the default rule's fit with one changed example.
    let noise =
        capel::rules::DefaultRule::fit(n, 1.0, params.p_min).log_likelihood(n, 1.0, params.p_min);
    assert!(s > noise + 5.0, "new rule {s}, noise {noise}");
    let (s, edit) = fitted.score_without(0);
    assert_eq!(edit, Edit::Refit);
    let fewer = (n - 1.0) * (1.0 - floor + floor * params.p_min).ln();
    assert!((s - fewer).abs() < 1e-9, "{s} {fewer}");
}
