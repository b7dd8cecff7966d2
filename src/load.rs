//! The typed loaders: a checked domain with its symbols, a model with its domain, a
//! scenario bound to its URDF files. Reading, finding a file's domain (in the order
//! [`crate::check`]'s loader documents) and checking are re-exported from there.

use std::path::{Path, PathBuf};

use crate::check::{ScenarioBinding, check_loaded_bound};
use crate::logic::Symbols;
use crate::syntax::ast::{Domain, File, Model, Scenario};
use crate::syntax::{Diagnostics, Problem, Source};

pub use crate::check::{
    Loaded, check_loaded, domain_of, find_domain, find_only_domain, load_domain, parse_path,
    parse_text, parse_text_given, wrong_kind,
};
pub use crate::io::read_text;

/// A domain that passed its checks, with its symbols interned: what learning, planning
/// and evaluation take.
#[derive(Clone, Debug)]
pub struct CheckedDomain {
    /// The domain.
    pub domain: Domain,
    /// Types (unary), predicates and action templates, in declaration order.
    pub symbols: Symbols,
}

/// Interns a checked domain's symbols; a domain beyond capel's symbol limits is a
/// diagnostic with the logic error's code and help.
pub fn domain_symbols(domain: &Domain) -> Result<Symbols, Diagnostics> {
    Symbols::from_domain(domain).map_err(|e| {
        let code = miette::Diagnostic::code(&e).map(|c| c.to_string());
        Problem::error(
            match code.as_deref() {
                Some("capel::logic::arity_limit") => "capel::logic::arity_limit",
                Some("capel::logic::symbol_limit") => "capel::logic::symbol_limit",
                _ => "capel::logic",
            },
            e.to_string(),
            domain.name.span,
        )
        .label("in this domain")
        .help(miette::Diagnostic::help(&e).map_or_else(
            || "check the domain's declarations".to_string(),
            |h| h.to_string(),
        ))
        .into()
    })
}

/// Loads a domain file, checks it and interns its symbols.
pub fn checked_domain(path: &Path) -> Result<CheckedDomain, Diagnostics> {
    let domain = load_domain(path)?;
    let symbols = domain_symbols(&domain)?;
    Ok(CheckedDomain { domain, symbols })
}

/// Loads a model file with its domain (from `domain` if given) and checks both.
pub fn load_model(path: &Path, domain: Option<&Path>) -> Result<(Model, Domain), Diagnostics> {
    let explicit = domain.map(load_domain).transpose()?;
    model_of(parse_path(path)?, explicit.as_ref())
}

/// The model of a parsed file with its domain (`explicit` if given), both checked
/// ([`load_model`] after parsing).
pub fn model_of(l: Loaded, explicit: Option<&Domain>) -> Result<(Model, Domain), Diagnostics> {
    let (found, diags) = check_loaded(&l, explicit, &[]);
    let found = diags.into_result(found)?;
    match (l.file, found) {
        (File::Model(m), Some(d)) => Ok((m, d)),
        (other, _) => Err(wrong_kind(
            "capel::load::kind",
            &l.path,
            &other,
            "model",
            "pass a rule file, the kind that starts with `(model ...`",
            &l.src,
        )),
    }
}

/// A scenario that passed every check, with its domain and its binding to the URDF
/// files: what the simulator, the planner and the evaluation take.
#[derive(Clone, Debug)]
pub struct CheckedScenario {
    /// The scenario.
    pub scenario: Scenario,
    /// Its domain.
    pub domain: Domain,
    /// The scenario file; relative URDF paths are relative to its directory.
    pub path: PathBuf,
    /// Its names resolved in the URDF files, read once.
    pub binding: ScenarioBinding,
    /// The domain's symbols, interned.
    pub symbols: Symbols,
    /// The scenario's text, for diagnostics found later (settle checks).
    pub src: Source,
}

/// Loads a scenario with its domain (from `domain` if given), checks both and binds the
/// scenario to its URDF files (each read once).
pub fn checked_scenario(
    path: &Path,
    domain: Option<&Path>,
) -> Result<CheckedScenario, Diagnostics> {
    let explicit = domain.map(load_domain).transpose()?;
    let l = parse_path(path)?;
    let (found, diags, binding) = check_loaded_bound(&l, explicit.as_ref(), &[]);
    let found = diags.into_result(found)?;
    match (l.file, found, binding) {
        (File::Scenario(scenario), Some(domain), Some(binding)) => Ok(CheckedScenario {
            symbols: domain_symbols(&domain)?,
            scenario,
            domain,
            path: path.to_path_buf(),
            binding,
            src: l.src.clone(),
        }),
        (File::Scenario(s), Some(_), None) => Err(Problem::error(
            "capel::internal",
            format!(
                "scenario `{}` passed its checks but does not bind to its URDF files",
                s.name.node
            ),
            s.name.span,
        )
        .help("this is a bug in capel; please report it with the scenario")
        .in_source(&l.src)
        .into()),
        (other, _, _) => Err(wrong_kind(
            "capel::load::kind",
            path,
            &other,
            "scenario",
            "pass a scenario file, the kind that starts with `(scenario ...`",
            &l.src,
        )),
    }
}

/// Loads a scenario with its domain and checks both (see [`checked_scenario`], which also
/// keeps the scenario's binding). Relative URDF paths in the scenario
/// are relative to the returned directory.
pub fn load_scenario(
    path: &Path,
    domain: Option<&Path>,
) -> Result<(Scenario, Domain, PathBuf), Diagnostics> {
    let c = checked_scenario(path, domain)?;
    let dir = path
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
    Ok((c.scenario, c.domain, dir))
}
