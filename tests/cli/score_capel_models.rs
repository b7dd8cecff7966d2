//! `capel score` on a model `capel learn` wrote: each experience of the template action
//! is scored by the learned action whose direction is nearest its commanded one (the
//! experiences each printed rule set was learned from, `--final nearest`), so a CAPEL
//! model's held-out log-likelihood can be measured.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::{capel_ok, sim};

#[test]
fn a_capel_model_scores_held_out_pushes_by_their_nearest_action() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let scenario = sim::scenario_path("box-handle");
    let scenario = scenario.to_str().unwrap();
    capel_ok(&[
        "collect",
        scenario,
        "-n",
        "200",
        "--seed",
        "1",
        "-o",
        &path("train.jsonl"),
    ]);
    capel_ok(&[
        "collect",
        scenario,
        "-n",
        "100",
        "--seed",
        "2",
        "-o",
        &path("test.jsonl"),
    ]);
    let domain = sim::scenario_path("domain");
    let domain = domain.with_extension("capel");
    capel_ok(&[
        "learn",
        &path("train.jsonl"),
        "--domain",
        domain.to_str().unwrap(),
        "--k",
        "4",
        "--seed",
        "1",
        "-o",
        &path("model.rules"),
    ]);
    let json = capel_ok(&[
        "score",
        &path("model.rules"),
        &path("test.jsonl"),
        "--domain",
        domain.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let score: serde_json::Value = serde_json::from_str(&json).unwrap();

    // Which action each held-out push goes to: the nearest learned direction.
    let model = std::fs::read_to_string(path("model.rules")).unwrap();
    let directions: Vec<[f64; 3]> = model
        .lines()
        .filter_map(|l| l.split(":direction (").nth(1))
        .map(|rest| {
            let v: Vec<f64> = rest
                .split(')')
                .next()
                .unwrap()
                .split_whitespace()
                .map(|x| x.parse().unwrap())
                .collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    assert_eq!(directions.len(), 4);
    let mut expected = [0u64; 4];
    for line in std::fs::read_to_string(path("test.jsonl")).unwrap().lines() {
        let e: serde_json::Value = serde_json::from_str(line).unwrap();
        let d: Vec<f64> = e["direction"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        // sim_action = max(0, a . d), the first centroid on a tie.
        let dot = |a: &[f64; 3]| (a[0] * d[0] + a[1] * d[1] + a[2] * d[2]).max(0.0);
        let k = (0..4).fold(0, |b, k| {
            if dot(&directions[k]) > dot(&directions[b]) {
                k
            } else {
                b
            }
        });
        expected[k] += 1;
    }
    let actions = score["actions"].as_array().unwrap();
    let got: Vec<u64> = (1..=4)
        .map(|k| {
            actions
                .iter()
                .find(|a| a["action"] == format!("c{k}"))
                .map_or(0, |a| a["experiences"].as_u64().unwrap())
        })
        .collect();
    assert_eq!(got, expected, "{json}");
    assert_eq!(score["total"]["experiences"], 100);
    let total = score["total"]["total_ll"].as_f64().unwrap();
    let sum: f64 = actions
        .iter()
        .map(|a| a["total_ll"].as_f64().unwrap())
        .sum();
    assert!(
        total < 0.0 && (total - sum).abs() < 1e-9 * total.abs(),
        "{total} {sum}"
    );
}
