//! Planning decisions, horizon 5, 500 samples, with each planner (`--planner`: PRADA over
//! every action, PRADA over the relevant ones, depth-bounded expectimax over those): the
//! hand-written box-handle model doubled to 12 actions over 6 objects, and a learned
//! latches model (capel-simul, K = 9) over the two-cabinet scene, from its settled
//! `both-locked` configuration; the kitchen's hand-written model and a model CAPEL learned
//! from 10,000 kitchen experiences (capel-simul, K = 12, collection and clustering seed
//! 1), from `all-locked` towards the handle cabinet's open door.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "bench code: a failure should stop the run"
)]

use std::path::Path;

use capel::logic::State;
use capel::plan::{Planner, PlannerKind, PradaParams, plan};
use capel::syntax::{parse_domain, parse_formula, parse_model};
use criterion::{Criterion, criterion_group, criterion_main};

/// The allocator of the `capel` binary, so that the bench times what `capel plan` and
/// the executor run.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// The hand-written box-handle model, its six actions doubled to twelve.
fn model_text() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text =
        std::fs::read_to_string(root.join("tests/fixtures/rules/box-handle-hand.rules")).unwrap();
    let start = text.find("  (action c1").unwrap();
    let body = &text[start..text.len() - 2];
    let mut twin = body.to_string();
    for i in (1..=6).rev() {
        twin = twin
            .replace(&format!("c{i} "), &format!("c{} ", i + 6))
            .replace(&format!("(c{i} ?"), &format!("(c{} ?", i + 6));
    }
    format!("{}{}\n{})\n", &text[..start], body, twin)
}

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let domain = parse_domain(
        &std::fs::read_to_string(root.join("domains/furniture/domain.capel")).unwrap(),
        "d",
    )
    .unwrap();
    let model = parse_model(&model_text(), "m").unwrap();
    assert_eq!(model.actions.len(), 12);
    let objects = ["o1", "o2", "o3", "o4", "o5", "o6"];
    let mut p = Planner::new(&model, &domain, &objects, &["o3", "o4", "o6"]).unwrap();
    let atoms: Vec<String> = [
        "(frame o1)",
        "(plane o2)",
        "(handle o3)",
        "(box o4)",
        "(plane o5)",
        "(handle o6)",
        "(joint o2)",
        "(joint o3)",
        "(joint o5)",
        "(joint o6)",
        "(jointClosed o2)",
        "(jointClosed o3)",
        "(jointClosed o5)",
        "(jointClosed o6)",
        "(blocked o2)",
        "(blocking o4)",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let start = p.state(&atoms).unwrap();
    bench_decision(
        c,
        "decision_12_actions_6_objects_h5_500",
        &mut p,
        &start,
        "(and (jointOpen o2) (jointOpen o5))",
    );
}

/// One decision (horizon 5, 500 samples, seed 1) from `start` towards `goal`, by each
/// planner.
fn bench_decision(c: &mut Criterion, name: &str, p: &mut Planner, start: &State, goal: &str) {
    let (goal, _) = p.goal(&parse_formula(goal, "goal").unwrap()).unwrap();
    let belief = p.belief(start);
    let instances: usize = p.grounding.actions.iter().map(|a| a.instances.len()).sum();
    eprintln!(
        "{name}: {} ground actions, {instances} ground rule instances",
        p.grounding.actions.len()
    );
    for planner in PlannerKind::ALL {
        let params = PradaParams {
            horizon: 5,
            samples: 500,
            seed: 1,
            planner,
            ..PradaParams::default()
        };
        let relevant = capel::plan::relevant(&p.grounding, &belief, &goal)
            .iter()
            .filter(|&&r| r)
            .count();
        let first = plan(&p.grounding, &belief, &goal, &params);
        eprintln!(
            "{name} {}: {relevant} relevant; first step {:?}, value {:.4}",
            planner.name(),
            first.steps.first().map(|s| p.describe(s.action)),
            first.value
        );
        c.bench_function(&format!("{name}_{}", planner.name()), |b| {
            b.iter(|| plan(&p.grounding, &belief, &goal, &params))
        });
    }
}

fn bench_learned_latches(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let checked =
        capel::load::checked_scenario(&root.join("domains/furniture/latches.scenario"), None)
            .unwrap();
    let scene = capel::sim::Scene::new(&checked).unwrap();
    let text =
        std::fs::read_to_string(root.join("benches/fixtures/latches-learned-k9.rules")).unwrap();
    let model = parse_model(&text, "m").unwrap();
    let mut p = capel::execute::planner_for(&model, &checked.domain, &scene).unwrap();
    let world = scene
        .world(scene.config_index("both-locked").unwrap())
        .unwrap();
    let start = p.state(&capel::sim::relational_state(&world)).unwrap();
    bench_decision(
        c,
        "decision_learned_latches_k9_h5_500",
        &mut p,
        &start,
        "(and (jointOpen o2))",
    );
}

fn bench_kitchen(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let checked =
        capel::load::checked_scenario(&root.join("domains/furniture/kitchen.scenario"), None)
            .unwrap();
    let scene = capel::sim::Scene::new(&checked).unwrap();
    let world = scene
        .world(scene.config_index("all-locked").unwrap())
        .unwrap();
    for (name, file) in [
        (
            "decision_kitchen_hand_h5_500",
            "tests/fixtures/rules/kitchen-hand.rules",
        ),
        (
            "decision_kitchen_learned_k12_h5_500",
            "benches/fixtures/kitchen-learned-k12.rules",
        ),
    ] {
        let text = std::fs::read_to_string(root.join(file)).unwrap();
        let model = parse_model(&text, "m").unwrap();
        let mut p = capel::execute::planner_for(&model, &checked.domain, &scene).unwrap();
        let start = p.state(&capel::sim::relational_state(&world)).unwrap();
        bench_decision(c, name, &mut p, &start, "(and (jointOpen o2))");
    }
}

criterion_group!(benches, bench, bench_learned_latches, bench_kitchen);
criterion_main!(benches);
