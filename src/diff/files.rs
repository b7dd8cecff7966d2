//! The diff of two model files: each read, parsed and checked when its domain can be
//! found (two rule files can be compared without their domain).

use std::path::Path;

use crate::load::{check_loaded, parse_path, wrong_kind};
use crate::syntax::ast::{File, Model};
use crate::syntax::{Diagnostics, Problem};

use super::models::{ModelDiff, Tolerance, diff_models};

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
