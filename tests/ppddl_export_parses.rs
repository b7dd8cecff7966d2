//! The PPDDL export of a model and a task parses with an independent PPDDL parser
//! (pddlgym, installed by `.ci/run`), which sees one operator per rule with
//! probabilistic effects. Outside CI the test is skipped when pddlgym is missing.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::Path;
use std::process::Command;

use capel::export::{ppddl_domain, ppddl_domain_name, ppddl_problem};
use capel::syntax::{parse_domain, parse_formula, parse_model};

fn pddlgym_available() -> bool {
    Command::new("python3")
        .args(["-c", "import pddlgym.parser"])
        .output()
        .is_ok_and(|o| o.status.success())
}

#[test]
fn exported_box_handle_model_parses_with_pddlgym() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let domain = parse_domain(
        &std::fs::read_to_string(root.join("domains/furniture/domain.capel")).unwrap(),
        "d",
    )
    .unwrap();
    let model = parse_model(
        &std::fs::read_to_string(root.join("tests/fixtures/rules/box-handle-hand.rules")).unwrap(),
        "m",
    )
    .unwrap();
    let text = ppddl_domain(&model, &domain);
    assert!(text.contains("(:action c1-r1"), "{text}");
    assert!(
        text.contains("(probabilistic 0.8 (and (not (jointClosed ?y)) (jointOpen ?y)))"),
        "{text}"
    );
    let atoms: Vec<String> = [
        "(frame o1)",
        "(plane o2)",
        "(handle o3)",
        "(box o4)",
        "(joint o2)",
        "(joint o3)",
        "(jointClosed o2)",
        "(jointClosed o3)",
        "(blocked o2)",
        "(blocking o4)",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let goal = parse_formula("(jointOpen o2)", "goal").unwrap();
    let problem = ppddl_problem(
        "open-door",
        &ppddl_domain_name(&model, &domain),
        &["o1", "o2", "o3", "o4"],
        &atoms,
        &goal,
    );

    if !pddlgym_available() {
        assert!(
            std::env::var_os("CI").is_none(),
            "pddlgym must be installed in CI (.ci/run does it)"
        );
        eprintln!("skipped: python3 cannot import pddlgym (pip install pddlgym)");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (d, p) = (
        dir.path().join("domain.pddl"),
        dir.path().join("problem.pddl"),
    );
    std::fs::write(&d, &text).unwrap();
    std::fs::write(&p, &problem).unwrap();
    let script = root.join("tests/ppddl_parse.py");
    let out = Command::new("python3")
        .arg(&script)
        .arg(&d)
        .arg(&p)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "pddlgym rejected the export:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Six actions with one rule each; every operator has a probabilistic effect.
    assert!(stdout.contains("operators 6"), "{stdout}");
    assert!(stdout.contains("probabilistic 6"), "{stdout}");
    assert!(stdout.contains("objects 4"), "{stdout}");
    assert!(stdout.contains("goal and[jointopen(o2"), "{stdout}");
    // Outcome probabilities survive, the noise folded into the implicit no change.
    assert!(stdout.contains("outcomes c1-r1 0.8000 0.2000"), "{stdout}");
}
