//! `capel diff A.rules B.rules [--tolerance T]`: a semantic diff of two models.
//!
//! Exit status as `diff`'s: 0 when the models are equal within the tolerance, 1 when they
//! differ, 2 on error.

use std::path::Path;

use crate::diff::{ModelDiff, Tolerance, diff_models};
use crate::load::{check_loaded, parse_path, wrong_kind};
use crate::syntax::ast::{File, Model};
use crate::syntax::{Diagnostics, Problem};

/// Reads a model for diffing: parsed and checked when its domain can be found (a
/// missing domain is not an error here: two rule files can be compared on their own).
pub fn read_model(path: &Path) -> Result<Model, Diagnostics> {
    let l = parse_path(path)?;
    let (_, diags) = check_loaded(&l, None, &[]);
    let problems: Vec<Problem> = diags
        .problems
        .into_iter()
        .filter(|p| p.code != "capel::check::domain-not-found")
        .collect();
    let diags = Diagnostics::new(problems);
    match l.file {
        File::Model(m) => diags.into_result(m),
        other => Err(wrong_kind(
            "capel::diff::kind",
            path,
            &other,
            "model",
            "`capel diff` compares two rule files (`(model ...)`)",
            &l.src,
        )),
    }
}

/// Diffs the models in two files.
pub fn diff_paths(a: &Path, b: &Path, tol: Tolerance) -> Result<ModelDiff, Diagnostics> {
    let ma = read_model(a);
    let mb = read_model(b);
    match (ma, mb) {
        (Ok(x), Ok(y)) => Ok(diff_models(&x, &y, tol)),
        (Err(mut e), Err(f)) => {
            e.extend(f);
            Err(e)
        }
        (Err(e), _) | (_, Err(e)) => Err(e),
    }
}

/// Runs `capel diff`; `Ok(true)` when the models are equal.
pub fn run(a: &Path, b: &Path, tol: Tolerance) -> miette::Result<bool> {
    let d = diff_paths(a, b, tol)?;
    if d.is_empty() {
        return Ok(true);
    }
    println!("--- {}\n+++ {}", a.display(), b.display());
    print!("{d}");
    Ok(false)
}
