//! `capel convert` and libPRADA's formats, on libPRADA's own files of the push world
//! (`../shared/peer-push/trainN/`: rules libPRADA learned, its data and symbols): the
//! data reads as the same experiences as the JSON Lines beside it and writes back
//! losslessly; the rules convert to a model `capel check` accepts whose per-example
//! likelihood in capel and under the independent scorer `nid_score.py` equals the
//! libPRADA file's under libPRADA's semantics (to 1e-6); capel models go to libPRADA and
//! back unchanged under `capel diff`. The peer files are required in CI; elsewhere the
//! tests that need them are skipped when they are missing.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::{Path, PathBuf};
use std::process::Command;

use capel::diff::{Tolerance, diff_models};
use capel::experience::{Experience, read_examples, read_experiences};
use capel::libprada::{
    FileKind, detect, domain_to_symbols, experiences_to_sas, model_to_prada, prada_to_model,
    sas_to_experiences, symbols_to_domain,
};
use capel::logic::Symbols;
use capel::rules::RuleSet;
use capel::syntax::ast::{Domain, File, Model};
use capel::syntax::{parse_domain, parse_model, print_checked, source};

use crate::support::root;

fn peer() -> Option<PathBuf> {
    let p = root().join("../shared/peer-push");
    if p.join("nid_score.py").exists() {
        return Some(p);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "CI runs beside shared/: ../shared/peer-push must exist"
    );
    eprintln!("skipped: ../shared/peer-push not found");
    None
}

fn read_domain(path: &Path) -> Domain {
    parse_domain(&std::fs::read_to_string(path).unwrap(), "d").unwrap()
}

const SETS: [&str; 3] = ["train100", "train300", "train1000"];

fn key(e: &Experience) -> (Option<String>, String, Vec<String>, Vec<String>) {
    let mut b = e.before.clone();
    let mut a = e.after.clone();
    b.sort();
    a.sort();
    (e.action.clone(), e.object.clone(), b, a)
}

#[test]
fn libprada_data_reads_as_the_jsonl_beside_it_and_round_trips() {
    let Some(peer) = peer() else { return };
    for set in SETS {
        let dat = std::fs::read_to_string(peer.join(set).join("data.dat")).unwrap();
        assert_eq!(detect(&dat), Some(FileKind::PradaExperiences));
        let read = sas_to_experiences(&dat).unwrap();
        let jsonl = read_experiences(&peer.join(set).join("data.jsonl")).unwrap();
        let want: Vec<_> = jsonl.iter().map(|(e, _)| key(e)).collect();
        let got: Vec<_> = read.iter().map(key).collect();
        assert_eq!(got, want, "{set}: data.dat and data.jsonl differ");
        let back = sas_to_experiences(&experiences_to_sas(&read, "push").unwrap()).unwrap();
        assert_eq!(back, read, "{set}: experiences -> libPRADA -> experiences");
    }
}

#[test]
fn furniture_experiences_get_libprada_numbers_and_come_back_named() {
    let e = Experience {
        scenario: None,
        dataset_seed: None,
        index: None,
        action: None,
        object: "o3".into(),
        direction: [1.0, 0.0, 0.0],
        executed_direction: None,
        before: vec!["(handle o3)".into(), "(jointClosed o3)".into()],
        after: vec!["(handle o3)".into(), "(jointOpen o3)".into()],
        joints_before: None,
        joints_after: None,
        termination: None,
        peak_force: None,
        extra: Default::default(),
    };
    let text = experiences_to_sas(std::slice::from_ref(&e), "push").unwrap();
    // o3 is not a libPRADA number (10..99): numbered, and the numbering kept.
    assert!(text.starts_with("# capel objects: o3=10\n"), "{text}");
    assert!(text.contains("\npush(10)\n"), "{text}");
    assert!(text.contains("handle(10) jointClosed(10)"), "{text}");
    let back = sas_to_experiences(&text).unwrap();
    assert_eq!(back[0].object, "o3");
    assert_eq!(back[0].before, e.before);
    assert_eq!(back[0].after, e.after);
    assert_eq!(back[0].action.as_deref(), Some("push"));
}

/// capel's own per-example likelihoods (p_min 1e-10, as nid_score.py's default) of a
/// converted model on a JSONL file.
fn capel_likelihoods(model: &Model, domain: &Domain, data: &Path) -> Vec<f64> {
    let mut symbols = Symbols::from_domain(domain).unwrap();
    let sets: Vec<RuleSet> = model
        .actions
        .iter()
        .map(|a| RuleSet::from_ast(a, &mut symbols).unwrap())
        .collect();
    let mut sets = sets;
    for (rs, a) in sets.iter_mut().zip(&model.actions) {
        rs.retarget(symbols.action(&a.name.node).unwrap());
    }
    let d = read_examples(data, &mut symbols).unwrap();
    d.examples
        .iter()
        .map(|ex| {
            let rs = sets.iter().find(|r| r.action == ex.action).unwrap();
            rs.likelihood(ex, 1e-10)
        })
        .collect()
}

#[test]
fn libprada_rules_convert_to_models_that_score_identically() {
    let Some(peer) = peer() else { return };
    let domain = read_domain(&peer.join("push.capel"));
    let dir = tempfile::tempdir().unwrap();
    for set in SETS {
        let prada = peer.join(set).join("libprada.rules");
        let text = std::fs::read_to_string(&prada).unwrap();
        assert_eq!(detect(&text), Some(FileKind::PradaRules));
        let (model, notes) = prada_to_model(&text, &domain, set).unwrap();
        // Every libPRADA rule here has at most one deictic variable: read exactly.
        assert!(notes.iter().all(|n| !n.contains("deictic")), "{notes:?}");
        let out = dir.path().join(format!("{set}.rules"));
        let file = File::Model(model.clone());
        let printed = print_checked(&file, &out.display().to_string()).unwrap();
        let diags = capel::check::check_file(
            &file,
            Some(&domain),
            &out,
            &source(&out.display().to_string(), &printed),
        );
        assert!(
            diags.is_empty(),
            "{set}: capel check rejects the conversion: {diags:?}"
        );
        std::fs::write(&out, &printed).unwrap();
        let data = peer.join(set).join("data.jsonl");
        let lik = capel_likelihoods(&parse_model(&printed, "m").unwrap(), &domain, &data);
        let lik_file = dir.path().join(format!("{set}-capel.json"));
        std::fs::write(&lik_file, serde_json::to_string(&lik).unwrap()).unwrap();
        let res = Command::new("python3")
            .arg(root().join("tests/interop/score_match.py"))
            .arg(peer.join("nid_score.py"))
            .arg(&data)
            .arg(&prada)
            .arg(&out)
            .arg(&lik_file)
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&res.stdout);
        assert!(
            res.status.success(),
            "{}",
            String::from_utf8_lossy(&res.stderr)
        );
        eprintln!("{set}: {stdout}");
        let v: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
        for k in ["a_vs_b", "a_vs_capel"] {
            assert_eq!(v[k]["over_1e6"], 0, "{set} {k}: {stdout}");
            assert!(
                v[k]["max_abs_diff"].as_f64().unwrap() <= 1e-6,
                "{set} {k}: {stdout}"
            );
        }
        assert_eq!(v["experiences"].as_u64(), Some(lik.len() as u64));
    }
}

fn round_trip(model: &Model) -> Model {
    let (text, _) = model_to_prada(model).unwrap();
    assert_eq!(detect(&text), Some(FileKind::PradaRules));
    let domain = read_domain(&root().join("domains/furniture/domain.capel"));
    let (back, _) = prada_to_model(&text, &domain, "back").unwrap();
    back
}

#[test]
fn capel_models_go_to_libprada_and_back_unchanged() {
    let mut models: Vec<PathBuf> = vec![
        root().join("tests/fixtures/rules/box-handle-hand.rules"),
        root().join("tests/fixtures/rules/deictic-door.rules"),
        root().join("tests/fixtures/export/latches-hand.rules"),
    ];
    models.extend(
        std::fs::read_dir(root().join("tests/snapshots"))
            .into_iter()
            .flatten()
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|e| e == "rules")),
    );
    let mut checked = 0;
    for path in &models {
        let text = std::fs::read_to_string(path).unwrap();
        let model = parse_model(&text, &path.display().to_string()).unwrap();
        let back = round_trip(&model);
        let d = diff_models(&model, &back, Tolerance::default());
        assert!(d.is_empty(), "{}: {d:?}", path.display());
        checked += 1;
    }
    assert!(checked >= 3);
}

#[test]
fn libprada_rule_files_from_the_peer_round_trip_through_capel() {
    let Some(peer) = peer() else { return };
    let domain = read_domain(&peer.join("push.capel"));
    for set in SETS {
        let text = std::fs::read_to_string(peer.join(set).join("libprada.rules")).unwrap();
        let (model, _) = prada_to_model(&text, &domain, set).unwrap();
        let (prada, _) = model_to_prada(&model).unwrap();
        let (again, _) = prada_to_model(&prada, &domain, set).unwrap();
        assert_eq!(
            capel::syntax::print_model(&again),
            capel::syntax::print_model(&model),
            "{set}"
        );
    }
}

#[test]
fn symbols_convert_to_a_domain_and_back() {
    let Some(peer) = peer() else { return };
    let text = std::fs::read_to_string(peer.join("train100/symbols.dat")).unwrap();
    assert_eq!(detect(&text), Some(FileKind::PradaSymbols));
    let d = symbols_to_domain(&text, "push").unwrap();
    assert_eq!(d.actions.len(), 2, "push and pull, once each");
    assert_eq!(d.predicates.len(), 12);
    assert_eq!(
        d.predicates
            .iter()
            .find(|p| p.name.node == "on")
            .unwrap()
            .arity(),
        2
    );
    let again = symbols_to_domain(
        &domain_to_symbols(&d, &[("push".into(), 1), ("pull".into(), 1)]),
        "push",
    )
    .unwrap();
    assert_eq!(again, d);
}
