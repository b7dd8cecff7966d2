//! The evaluation protocol on a tiny sweep (box-handle, one dataset of 150 experiences,
//! K in {5, 6}, one init, two strategies): it writes one run file per run, `runs.csv`
//! with the expected rows in order, `summary.md`, the Fig. 5 and Fig. 6 plots; and a sweep
//! restarted after losing a run file reruns exactly that run and rebuilds identical files.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::Path;

use capel::cluster::Strategy;
use capel::eval::{SweepArgs, run_sweep};

fn args(out: &Path) -> SweepArgs {
    SweepArgs {
        scenarios: vec![
            Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/furniture/box-handle.scenario"),
        ],
        domain: None,
        out: out.to_path_buf(),
        datasets: 1,
        ks: vec![5, 6],
        inits: 1,
        strategies: vec![Strategy::ActionOnly, Strategy::CapelSimul],
        experiences: Some(150),
        jobs: Some(2),
        shard: None,
        planning_reps: 2,
        final_models: capel::cluster::FinalModels::Nearest,
        final_alpha: Some(1e-5),
        semantics: capel::logic::Semantics::Pasula,
        prior: 0.0,
        planner: capel::plan::PlannerKind::default(),
    }
}

#[test]
fn tiny_sweep_writes_report_and_resumes_identically() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path();
    assert_eq!(run_sweep(&args(out)).unwrap(), 4);
    assert!(out.join("data/box-handle-1.jsonl").exists());
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 5, "header and four runs:\n{csv}");
    assert!(lines[0].starts_with("scenario,dataset,strategy,K,init,loss,loss_action"));
    // Sorted by strategy in `Strategy::ALL` order (capel-simul first), then K.
    let keys: Vec<String> = lines[1..]
        .iter()
        .map(|l| l.split(',').take(5).collect::<Vec<_>>().join(","))
        .collect();
    assert_eq!(
        keys,
        [
            "box-handle,1,capel-simul,5,1",
            "box-handle,1,capel-simul,6,1",
            "box-handle,1,action-only,5,1",
            "box-handle,1,action-only,6,1"
        ]
    );
    for l in &lines[1..] {
        let f: Vec<&str> = l.split(',').collect();
        for rate in f[11..14].iter().chain(&f[15..17]) {
            let r: f64 = rate.parse().unwrap();
            assert!((0.0..=1.0).contains(&r), "rate {r} in {l}");
        }
    }
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("## box-handle"), "{summary}");
    assert!(summary.contains("| capel-simul | 5 | 1 |"), "{summary}");
    assert!(summary.contains("| action-only | 6 | 1 |"), "{summary}");
    let svg = std::fs::read_to_string(out.join("fig5-box-handle.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("planning success"));
    let png = std::fs::read(out.join("fig5-box-handle.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    // Fig. 6: one clustering per strategy in spherical coordinates.
    for s in ["capel-simul", "action-only"] {
        let svg = std::fs::read_to_string(out.join(format!("fig6-box-handle-{s}.svg"))).unwrap();
        assert!(svg.contains("azimuth") && svg.contains("<circle"), "{s}");
        assert!(out.join(format!("fig6-box-handle-{s}.png")).exists());
    }
    let svg = std::fs::read_to_string(out.join("reliability-box-handle.svg")).unwrap();
    assert!(svg.contains("capel-simul") && svg.contains("ECE"), "{svg}");
    assert!(
        summary.contains("calibration, all runs pooled"),
        "{summary}"
    );

    // Kill one run (its file is gone) and restart: only that run runs again.
    let lost = out.join("runs/box-handle-d1-capel-simul-k6-i1.json");
    std::fs::remove_file(&lost).unwrap();
    std::fs::remove_file(out.join("runs.csv")).unwrap();
    assert_eq!(run_sweep(&args(out)).unwrap(), 1);
    assert!(lost.exists());
    assert_eq!(std::fs::read_to_string(out.join("runs.csv")).unwrap(), csv);
    assert_eq!(
        std::fs::read_to_string(out.join("summary.md")).unwrap(),
        summary
    );
    // A finished sweep runs nothing.
    assert_eq!(run_sweep(&args(out)).unwrap(), 0);
}

#[test]
fn shards_merged_equal_a_single_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole");
    run_sweep(&args(&whole)).unwrap();
    let mut slices = Vec::new();
    for i in 0..3 {
        let d = dir.path().join(format!("slice{i}"));
        // Each slice collects its own copy of the dataset (same seed, same bytes).
        let n = run_sweep(&SweepArgs {
            shard: Some((i, 3)),
            ..args(&d)
        })
        .unwrap();
        assert_eq!(n, [2, 1, 1][i], "slice {i}");
        slices.push(d);
    }
    let merged = dir.path().join("merged");
    assert_eq!(capel::eval::merge(&slices, &merged).unwrap(), 4);
    for f in ["runs.csv", "summary.md"] {
        assert_eq!(
            std::fs::read_to_string(merged.join(f)).unwrap(),
            std::fs::read_to_string(whole.join(f)).unwrap(),
            "{f}"
        );
    }
}
