//! Malformed experience files end as diagnostics naming the file and line, with a help
//! line, and nothing is learned from them: every file under
//! `tests/fixtures/bad-experiences/` has a good first line and one defect on its second.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::process::Command;

use capel::experience::read_examples;
use capel::load::load_domain;
use capel::logic::Symbols;

use crate::support::root;

/// The problems of one file as (code, the text of its span).
fn problems(file: &str) -> Vec<(String, String)> {
    let domain = load_domain(&root().join("domains/furniture/domain.capel")).unwrap();
    let mut symbols = Symbols::from_domain(&domain).unwrap();
    let name = format!("tests/fixtures/bad-experiences/{file}");
    let path = root().join(&name);
    let text = std::fs::read_to_string(&path).unwrap();
    let diags = read_examples(&path, &mut symbols).expect_err(&name);
    diags
        .problems
        .iter()
        .map(|p| {
            assert!(p.help.is_some(), "{name}: `{}` has no help", p.message);
            assert_eq!(
                p.path(),
                Some(path.display().to_string().as_str()),
                "{name}"
            );
            if !text.is_empty() {
                assert!(
                    p.message.starts_with(&format!("{}:2: ", path.display())),
                    "{name}: {}",
                    p.message
                );
            }
            (
                p.code.to_string(),
                text.get(p.span.start..p.span.end).unwrap_or("").to_string(),
            )
        })
        .collect()
}

fn one(code: &str, span: &str) -> Vec<(String, String)> {
    vec![(code.to_string(), span.to_string())]
}

#[test]
fn directions_must_be_unit_vectors() {
    let direction = one("capel::experience::direction", "\"direction\"");
    for file in [
        "zero-direction.jsonl",
        "long-direction.jsonl",
        "huge-direction.jsonl",
        "subnormal-direction.jsonl",
    ] {
        assert_eq!(problems(file), direction, "{file}");
    }
}

#[test]
fn the_object_must_be_a_name_found_in_the_before_state() {
    let object = one("capel::experience::object", "\"object\"");
    for file in [
        "empty-object.jsonl",
        "object-in-parens.jsonl",
        "object-in-no-atom.jsonl",
    ] {
        assert_eq!(problems(file), object, "{file}");
    }
}

#[test]
fn atoms_need_their_parentheses() {
    assert_eq!(
        problems("atom-without-parens.jsonl"),
        one("capel::experience::atom", "\"before\"")
    );
}

#[test]
fn an_action_cannot_change_an_object_type() {
    let found = problems("type-change.jsonl");
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0].0, "capel::experience::type-change");
    assert!(found[0].1.starts_with("{\"object\""), "{found:?}");
}

#[test]
fn an_empty_file_is_refused() {
    assert_eq!(problems("empty.jsonl"), one("capel::experience::empty", ""));
}

#[test]
fn learn_rules_refuses_an_empty_file_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("model.rules");
    let o = Command::new(env!("CARGO_BIN_EXE_capel"))
        .args([
            "learn-rules",
            "tests/fixtures/bad-experiences/empty.jsonl",
            "--domain",
            "domains/furniture/domain.capel",
            "-o",
        ])
        .arg(&out)
        .current_dir(root())
        .output()
        .unwrap();
    assert_ne!(o.status.code(), Some(0));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.contains("capel::experience::empty"), "{err}");
    assert!(!out.exists());
}

#[test]
fn a_problem_in_a_long_line_shows_a_window_of_it_and_no_neighbouring_lines() {
    // Experiences of a real dataset are 500 to 2,000 bytes a line.
    let atoms: Vec<String> = (0..20).map(|i| format!("\"(joint o{i})\"")).collect();
    let line = |object: &str| {
        format!(
            "{{\"object\": \"{object}\", \"direction\": [1.0, 0.0, 0.0], \"before\": [{a}], \"after\": [{a}]}}\n",
            a = atoms.join(", ")
        )
    };
    let text = format!("{}{}{}", line("o1"), line("nowhere"), line("o2"));
    assert!(text.lines().all(|l| (500..1_000).contains(&l.len())));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("long.jsonl");
    std::fs::write(&path, &text).unwrap();
    let domain = load_domain(&root().join("domains/furniture/domain.capel")).unwrap();
    let mut symbols = Symbols::from_domain(&domain).unwrap();
    let diags = read_examples(&path, &mut symbols).unwrap_err();
    assert_eq!(diags.problems.len(), 1, "{}", diags.render_plain());
    let report = diags.render_plain();
    assert!(report.contains("\"nowhere\""), "{report}");
    assert!(
        !report.contains("\"o1\"") && !report.contains("\"o2\""),
        "{report}"
    );
    assert!(report.lines().all(|l| l.chars().count() < 300), "{report}");
}
