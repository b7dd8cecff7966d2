//! `capel check`'s library step: read files from disk, find the domains they name
//! (among the files given, then as the loader finds them), check every file.

use std::path::{Path, PathBuf};

use super::loaded::{Loaded, check_loaded, load_domain, parse_path};
use crate::syntax::Diagnostics;

/// Checks `files`; `domain` is an explicit domain file for models and scenarios.
/// Returns the problems of all files (empty when everything is fine).
pub fn check_paths(files: &[PathBuf], domain: Option<&Path>) -> Diagnostics {
    let mut diags = Diagnostics::default();
    let explicit = match domain.map(load_domain).transpose() {
        Ok(d) => d,
        Err(e) => return e,
    };
    let mut loaded: Vec<Loaded> = Vec::new();
    for f in files {
        match parse_path(f) {
            Ok(l) => loaded.push(l),
            Err(e) => diags.extend(e),
        }
    }
    let given: Vec<&Loaded> = loaded.iter().collect();
    for l in &loaded {
        let (_, d) = check_loaded(l, explicit.as_ref(), &given);
        diags.extend(d);
    }
    diags
}
