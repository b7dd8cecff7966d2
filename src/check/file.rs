//! The entry point of the semantic checks: one parsed file, its domain and its path on
//! disk in; every problem found (and a scenario's URDF binding) out.

use std::path::Path;

use super::binding::ScenarioBinding;
use super::checker::Checker;
use crate::syntax::ast::{Domain, File};
use crate::syntax::{Diagnostics, Source};

/// Checks one parsed file. `domain` is the domain a model or scenario names (`None` when
/// it was not found: that is reported by the loader). `path` is the file's path on disk,
/// used to find the URDF files a scenario names.
pub fn check_file(file: &File, domain: Option<&Domain>, path: &Path, src: &Source) -> Diagnostics {
    check_bound(file, domain, path, src).0
}

/// [`check_file`], also handing back a scenario's binding to its URDF files when every
/// name in it resolved (its checks may still have found other problems).
pub fn check_bound(
    file: &File,
    domain: Option<&Domain>,
    path: &Path,
    src: &Source,
) -> (Diagnostics, Option<ScenarioBinding>) {
    let mut c = Checker {
        src: src.clone(),
        problems: Vec::new(),
        libprada: false,
        binding: None,
    };
    match file {
        File::Domain(d) => c.domain(d),
        File::Model(m) => {
            if let Some(d) = domain {
                c.model(m, d);
            }
        }
        File::Scenario(s) => {
            if let Some(d) = domain {
                c.scenario(s, d, path);
            }
        }
    }
    (Diagnostics::new(c.problems), c.binding)
}
