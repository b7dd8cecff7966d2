//! Golden tests over `tests/fixtures/{domain,rules,scenario}/`: every file checks clean,
//! round-trips through the printer, formats idempotently, and its printed form is
//! snapshotted next to it.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::Path;

use capel::check::check_paths;
use capel::syntax::{canonical, parse_file, print_checked, print_file};

fn relative(path: &Path) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    path.strip_prefix(root)
        .unwrap_or(path)
        .display()
        .to_string()
}

/// Snapshots live beside their fixtures, in `tests/fixtures/<kind>/snapshots/`.
fn in_fixture_dir(kind: &str, f: impl FnOnce()) {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(format!("../fixtures/{kind}/snapshots"));
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(f);
}

fn golden(path: &Path) {
    let name = relative(path);
    let text = std::fs::read_to_string(path).unwrap();
    let diags = check_paths(&[path.to_path_buf()], None);
    assert!(
        diags.is_empty(),
        "{name} does not check clean:\n{}",
        diags.render_plain()
    );

    let file = parse_file(&text, &name).unwrap();
    let printed = print_checked(&file, &name).unwrap();
    let back = parse_file(&printed, &name).unwrap();
    assert_eq!(back, canonical(&file), "{name}: parse(print(x)) != x");
    assert_eq!(print_file(&back), printed, "{name}: fmt is not idempotent");
    insta::assert_snapshot!(printed);
}

#[test]
fn domain_files_round_trip() {
    in_fixture_dir("domain", || {
        insta::glob!("../fixtures/domain", "*.capel", golden)
    });
}

#[test]
fn rule_files_round_trip() {
    in_fixture_dir("rules", || {
        insta::glob!("../fixtures/rules", "*.rules", golden)
    });
}

#[test]
fn scenario_files_round_trip() {
    in_fixture_dir("scenario", || {
        insta::glob!("../fixtures/scenario", "*.scenario", golden)
    });
}

#[test]
fn project_domains_are_canonical_and_check_clean() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/furniture");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    // Learned-model snapshots (`capel test`) are project files too.
    paths.extend(
        std::fs::read_dir(dir.join("snapshots"))
            .unwrap()
            .map(|e| e.unwrap().path()),
    );
    for path in paths.into_iter().filter(|p| p.is_file()) {
        let text = std::fs::read_to_string(&path).unwrap();
        let name = relative(&path);
        let diags = check_paths(std::slice::from_ref(&path), None);
        assert!(diags.is_empty(), "{name}:\n{}", diags.render_plain());
        let file = parse_file(&text, &name).unwrap();
        assert_eq!(
            print_file(&file),
            text,
            "{name} is not in canonical form: run `capel fmt --write {name}`"
        );
    }
}
