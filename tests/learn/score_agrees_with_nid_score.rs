//! `capel score` against the independent scorer `nid_score.py` (stdlib Python, copied
//! into `tests/fixtures/push/`): on a model capel learns from the push world's first
//! 100 experiences and on a hand translation of libPRADA's rules for the same data,
//! under both binding semantics and both ways of pricing the default rule, every number
//! must agree. Without `python3` the test is skipped, except under `CI=true`, where it
//! fails.

#![allow(
    clippy::unwrap_used,
    clippy::panic,
    reason = "test code: a failure should stop the run"
)]

use std::path::{Path, PathBuf};
use std::process::Command;

use capel::logic::Binding;
use capel::rules::files::{LearnRulesOptions, ScoreOptions, learn_rules_model, score_files};
use capel::rules::learn::{AlphaSearch, LearnParams};
use capel::rules::{DefaultPricing, ModelScore};

fn push(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/push")
        .join(name)
}

/// `nid_score.py --json` with extra arguments, or `None` when python3 is missing
/// outside CI.
fn nid(rules: &Path, data: &Path, extra: &[&str]) -> Option<serde_json::Value> {
    let out = Command::new("python3")
        .arg(push("nid_score.py"))
        .arg(rules)
        .arg(data)
        .args(extra)
        .arg("--json")
        .output();
    match out {
        Ok(o) => {
            assert!(
                o.status.success(),
                "nid_score.py failed: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            Some(serde_json::from_slice(&o.stdout).unwrap())
        }
        Err(e) => {
            if std::env::var("CI").as_deref() == Ok("true") {
                panic!("python3 is needed under CI: {e}");
            }
            eprintln!("skipped: python3 not found ({e})");
            None
        }
    }
}

fn ours(
    model: &Path,
    data: &Path,
    alpha: f64,
    p_min: f64,
    b: Binding,
    d: DefaultPricing,
) -> ModelScore {
    score_files(&ScoreOptions {
        model,
        data,
        domain: Some(&push("push.capel")),
        alpha: Some(alpha),
        p_min: Some(p_min),
        binding: b,
        default: d,
    })
    .unwrap()
}

/// A scoring case: name, model, alpha, p_min, binding, pricing, nid_score.py options.
type Case<'a> = (
    &'a str,
    &'a Path,
    f64,
    f64,
    Binding,
    DefaultPricing,
    Vec<&'a str>,
);

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

fn assert_agree(what: &str, s: &ModelScore, n: &serde_json::Value) {
    let t = &s.total;
    let f = |k: &str| n[k].as_f64().unwrap();
    let u = |k: &str| n[k].as_u64().unwrap() as usize;
    assert_eq!(t.experiences, u("experiences"), "{what}: experiences");
    assert_eq!(t.rules, u("rules"), "{what}: rules");
    assert_eq!(
        t.context_literals,
        u("ctx_literals"),
        "{what}: context literals"
    );
    assert_eq!(
        t.outcome_literals,
        u("out_literals"),
        "{what}: outcome literals"
    );
    assert_eq!(t.zero, u("zero"), "{what}: zero");
    for (ours, key) in [
        (t.total_ll, "total_ll"),
        (t.mean_ll, "mean_ll"),
        (t.score, "score"),
        (t.noise_only, "noise_only"),
        (t.default_share, "default"),
    ] {
        assert!(close(ours, f(key)), "{what}: {key} {ours} vs {}", f(key));
    }
}

#[test]
fn scores_agree_on_learned_and_translated_models() {
    let data = push("train100.jsonl");
    let dir = tempfile::tempdir().unwrap();
    let learned = dir.path().join("learned.rules");
    let model = learn_rules_model(&LearnRulesOptions {
        data: &data,
        domain: &capel::load::load_domain(&push("push.capel")).unwrap(),
        params: LearnParams::default(),
        auto: Some(AlphaSearch::default()),
        name: "learned".into(),
    })
    .unwrap();
    let text = capel::syntax::print_checked(
        &capel::syntax::ast::File::Model(model),
        &learned.display().to_string(),
    )
    .unwrap();
    std::fs::write(&learned, text).unwrap();
    let hand = push("train100-libprada-hand.rules");

    let cases: [Case<'_>; 6] = [
        (
            "learned",
            &learned,
            0.5,
            1e-10,
            Binding::Ordered,
            DefaultPricing::Model,
            vec![],
        ),
        (
            "learned, prada default",
            &learned,
            2.0,
            1e-6,
            Binding::Ordered,
            DefaultPricing::Prada,
            vec!["--alpha", "2", "--p-min", "1e-6", "--default", "prada"],
        ),
        (
            "learned, joint",
            &learned,
            0.5,
            1e-10,
            Binding::Joint,
            DefaultPricing::Model,
            vec!["--binding", "prada"],
        ),
        (
            "libPRADA by hand, joint",
            &hand,
            0.5,
            1e-10,
            Binding::Joint,
            DefaultPricing::Model,
            vec!["--binding", "prada"],
        ),
        (
            "libPRADA by hand, ordered",
            &hand,
            0.5,
            1e-10,
            Binding::Ordered,
            DefaultPricing::Model,
            vec!["--binding", "capel"],
        ),
        (
            "libPRADA by hand, joint, prada default",
            &hand,
            0.5,
            1e-10,
            Binding::Joint,
            DefaultPricing::Prada,
            vec!["--binding", "prada", "--default", "prada"],
        ),
    ];
    for (what, model, alpha, p_min, b, d, extra) in cases {
        let s = ours(model, &data, alpha, p_min, b, d);
        let mut args: Vec<&str> = vec!["--alpha", "0.5", "--p-min", "1e-10"];
        if extra.contains(&"--alpha") {
            args.clear();
        }
        args.extend(extra);
        let Some(n) = nid(model, &data, &args) else {
            return;
        };
        assert_agree(what, &s, &n);
    }

    // The translation gives what libPRADA's own file gives, up to its printed
    // probabilities (the noise outcome took their rounding error of <= 0.001).
    let joint = ours(
        &hand,
        &data,
        0.5,
        1e-10,
        Binding::Joint,
        DefaultPricing::Model,
    );
    let Some(native) = nid(&push("train100-libprada.rules"), &data, &[]) else {
        return;
    };
    let diff = (joint.total.total_ll - native["total_ll"].as_f64().unwrap()).abs();
    assert!(diff < 0.1, "hand translation off by {diff}");
    assert_eq!(joint.total.rules, 21);
}
