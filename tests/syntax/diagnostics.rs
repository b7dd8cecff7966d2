//! Every file under `tests/fixtures/errors/` is rejected. Each starts with lines
//! `; expect: CODE "TEXT"`: the problems found must be exactly those, in order, each with
//! its code and a span over exactly TEXT (`\n` for a line break). The rendered report is
//! snapshotted next to the fixtures.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::Path;

use capel::check::check_paths;

fn expectations(text: &str) -> Vec<(String, String)> {
    text.lines()
        .filter_map(|l| l.strip_prefix("; expect: "))
        .map(|rest| {
            let (code, quoted) = rest.split_once(' ').expect("`; expect: CODE \"TEXT\"`");
            let inner = quoted
                .trim()
                .strip_prefix('"')
                .and_then(|q| q.strip_suffix('"'))
                .expect("quoted span text");
            (
                code.to_string(),
                inner.replace("\\n", "\n").replace("\\\"", "\""),
            )
        })
        .collect()
}

#[test]
fn malformed_inputs_give_diagnostics() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut count = 0;
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../fixtures/errors/snapshots");
    settings.set_prepend_module_to_snapshot(false);
    let _guard = settings.bind_to_scope();
    insta::glob!("../fixtures/errors", "*.*", |path| {
        let name = path.strip_prefix(root).unwrap().display().to_string();
        let text = std::fs::read_to_string(path).unwrap();
        let expected = expectations(&text);
        assert!(!expected.is_empty(), "{name} has no `; expect:` line");

        // Tests run from the crate root, so `name` is the path as a user would type it.
        let diags = check_paths(&[Path::new(&name).to_path_buf()], None);
        assert!(diags.has_errors(), "{name} was accepted");
        let found: Vec<(String, String)> = diags
            .problems
            .iter()
            .map(|p| {
                (
                    p.code.to_string(),
                    text.get(p.span.start..p.span.end).unwrap_or("").to_string(),
                )
            })
            .collect();
        assert_eq!(found, expected, "{name}: problems (code, span text)");
        for p in &diags.problems {
            assert!(p.help.is_some(), "{name}: `{}` has no help", p.message);
            assert_eq!(
                p.path(),
                Some(name.as_str()),
                "{name}: the problem names its file"
            );
        }
        insta::assert_snapshot!(diags.render_plain());
        count += 1;
    });
    assert!(count >= 15, "only {count} malformed inputs");
}
