//! Every ```` ```console ```` block of README.md and `docs/src/**/*.md` is a trycmd case:
//! `$ capel ...` runs the binary built for the tests and its output (standard output and
//! error together) must match the lines below it, `...` and `[..]` eliding what varies.
//! Each file's commands run in order in a scratch directory of their own that sees the
//! repository's shipped files through symlinks, so an example can write its outputs
//! without touching the repository. `TRYCMD=overwrite cargo test --test docs` rewrites
//! the expected output in the Markdown files themselves (the CLI reference pages are
//! `capel VERB --help` and regenerate this way when a help text changes).

use std::fs;
use std::path::{Path, PathBuf};

/// What an example may read, relative to the repository root (and so to its directory).
const SHARED: &[&str] = &["domains", "urdf", "tests", "results", "scripts"];

/// README.md and every Markdown file under `docs/src/` that holds a console block.
fn documents(root: &Path) -> Vec<PathBuf> {
    let mut files = vec![root.join("README.md")];
    files.extend(super::markdown_under(&root.join("docs/src")));
    files.retain(|f| {
        let text = fs::read_to_string(f).unwrap();
        text.lines()
            .any(|l| l.trim_start().starts_with("```console"))
    });
    files.sort();
    files
}

#[cfg(unix)]
#[test]
fn command_examples_run_as_written() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scratch = tempfile::tempdir().unwrap();
    let cases = trycmd::TestCases::new();
    cases.register_bin("capel", PathBuf::from(env!("CARGO_BIN_EXE_capel")));
    let mut copies = Vec::new();
    for doc in documents(root) {
        let copy = scratch.path().join(doc.strip_prefix(root).unwrap());
        fs::create_dir_all(copy.parent().unwrap()).unwrap();
        fs::copy(&doc, &copy).unwrap();
        // trycmd runs the commands of `X.md` in `X.in/` when it exists.
        let cwd = copy.with_extension("in");
        fs::create_dir_all(&cwd).unwrap();
        for name in SHARED {
            std::os::unix::fs::symlink(root.join(name), cwd.join(name)).unwrap();
        }
        cases.case(&copy);
        copies.push((doc, copy));
    }
    cases.run();
    if std::env::var_os("TRYCMD").is_some_and(|mode| mode == "overwrite") {
        for (doc, copy) in copies {
            let text = fs::read_to_string(&copy).unwrap();
            if text != fs::read_to_string(&doc).unwrap() {
                fs::write(&doc, text).unwrap();
            }
        }
    }
}
