//! Reading capel files from disk: parse, find the domain a file names, check.
//!
//! A model or scenario names its domain (`:domain furniture`). The domain is looked up,
//! in order: an explicit `--domain FILE`; the files given on the same command line; then
//! `*.capel` files in the file's directory and each ancestor directory, and in the
//! `domains/*/` folders of those directories (file names in sorted order); then the same
//! from the current directory. Experiences name no domain: for them it is the only
//! domain of the first of those directories that holds any ([`find_only_domain`]).

use std::path::{Path, PathBuf};

use crate::check::{ScenarioBinding, check_bound};
use crate::logic::Symbols;
use crate::syntax::ast::{Domain, File, Model, Scenario};
use crate::syntax::{Diagnostics, Problem, Source, Span, parse_file, parse_partial, source};

/// A parsed file and where it came from.
#[derive(Clone, Debug)]
pub struct Loaded {
    pub path: PathBuf,
    pub text: String,
    pub src: Source,
    pub file: File,
}

pub use crate::io::read_text;

/// Reads and parses one file (no semantic checks). When the file has syntax errors, what
/// did parse is checked too, so that one mistake does not hide the others: the errors
/// then hold the problems of both.
pub fn parse_path(path: &Path) -> Result<Loaded, Diagnostics> {
    parse_text(path, read_text(path)?)
}

/// [`parse_path`] of `text`, already read from `path` (standard input can be read only
/// once).
pub fn parse_text(path: &Path, text: String) -> Result<Loaded, Diagnostics> {
    parse_text_given(path, text, &[])
}

/// [`parse_text`], a file with syntax errors checked against the domains among `given`
/// first (as [`check_loaded`] looks them up): an editor's open, unsaved files.
pub fn parse_text_given(
    path: &Path,
    text: String,
    given: &[&Loaded],
) -> Result<Loaded, Diagnostics> {
    let name = path.display().to_string();
    let partial = parse_partial(&text, &name);
    let loaded = |file| Loaded {
        path: path.to_path_buf(),
        src: source(&name, &text),
        text: text.clone(),
        file,
    };
    match partial.file.clone() {
        Some(file) if !partial.problems.has_errors() => Ok(loaded(file)),
        Some(file) => {
            let (_, checked) = check_loaded(&loaded(file), None, given);
            let mut diags = partial.independent(checked);
            diags.problems.splice(0..0, partial.problems.problems);
            Err(diags)
        }
        None => Err(partial.problems),
    }
}

/// Finds the domain named `name` for the file at `near` (see the module docs).
pub fn find_domain(name: &str, near: &Path, given: &[&Loaded]) -> Option<(PathBuf, Domain)> {
    for l in given {
        if let File::Domain(d) = &l.file
            && d.name.node == name
        {
            return Some((l.path.clone(), d.clone()));
        }
    }
    for dir in search_dirs(near) {
        for (c, d) in domains_in(&dir) {
            if d.name.node == name {
                return Some((c, d));
            }
        }
    }
    None
}

/// The directories searched for a domain near `near`, in order (see the module docs).
fn search_dirs(near: &Path) -> Vec<PathBuf> {
    let start = near.parent().map(Path::to_path_buf).unwrap_or_default();
    let start = if start.as_os_str().is_empty() {
        PathBuf::from(".")
    } else {
        start
    };
    let start = start.canonicalize().unwrap_or(start);
    let cwd = std::env::current_dir()
        .ok()
        .and_then(|d| d.canonicalize().ok());
    start
        .ancestors()
        .map(Path::to_path_buf)
        .chain(
            cwd.iter()
                .flat_map(|c| c.ancestors().map(Path::to_path_buf).collect::<Vec<_>>()),
        )
        .collect()
}

/// The domains in `dir`'s `*.capel` files and in its `domains/*/` folders.
fn domains_in(dir: &Path) -> Vec<(PathBuf, Domain)> {
    let mut candidates = capel_files(dir);
    if let Ok(entries) = std::fs::read_dir(dir.join("domains")) {
        let mut subdirs: Vec<PathBuf> = entries
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.is_dir())
            .collect();
        subdirs.sort();
        for s in subdirs {
            candidates.extend(capel_files(&s));
        }
    }
    candidates
        .into_iter()
        .filter_map(|c| {
            let text = read_text(&c).ok()?;
            match parse_file(&text, &c.display().to_string()) {
                Ok(File::Domain(d)) => Some((c, d)),
                _ => None,
            }
        })
        .collect()
}

/// The domain of a file that names none (experiences): the only domain of the first
/// directory searched (as for [`find_domain`]) that holds any.
pub fn find_only_domain(near: &Path) -> Result<Domain, Diagnostics> {
    for dir in search_dirs(near) {
        let mut found = domains_in(&dir);
        found.dedup_by(|a, b| a.1.name.node == b.1.name.node);
        match found.len() {
            0 => continue,
            1 => {
                let (path, _) = found.remove(0);
                return load_domain(&path);
            }
            _ => {
                let names: Vec<String> = found
                    .iter()
                    .map(|(p, d)| format!("`{}` ({})", d.name.node, p.display()))
                    .collect();
                return Err(Problem::error(
                    "capel::load::domain-ambiguous",
                    format!(
                        "no `--domain` given and `{}` holds several domains: {}",
                        dir.display(),
                        names.join(", ")
                    ),
                    Span::default(),
                )
                .help("pass `--domain FILE`")
                .into());
            }
        }
    }
    Err(Problem::error(
        "capel::load::domain-not-found",
        format!("no `--domain` given and no domain found near `{}`", near.display()),
        Span::default(),
    )
    .help("pass `--domain FILE`, or put the domain's `*.capel` file beside the data or in a parent's `domains/*/`")
    .into())
}

fn capel_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .filter_map(|e| e.ok())
                .map(|e| e.path())
                .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "capel"))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
}

/// The domain name a model or scenario refers to.
fn domain_ref(file: &File) -> Option<&crate::syntax::ast::Ident> {
    match file {
        File::Domain(_) => None,
        File::Model(m) => Some(&m.header.domain),
        File::Scenario(s) => Some(&s.domain),
    }
}

/// Resolves the domain of a loaded file and checks it. `explicit` is a `--domain` file.
pub fn check_loaded(
    l: &Loaded,
    explicit: Option<&Domain>,
    given: &[&Loaded],
) -> (Option<Domain>, Diagnostics) {
    let (domain, diags, _) = check_loaded_bound(l, explicit, given);
    (domain, diags)
}

/// [`check_loaded`], with a scenario's binding to its URDF files.
fn check_loaded_bound(
    l: &Loaded,
    explicit: Option<&Domain>,
    given: &[&Loaded],
) -> (Option<Domain>, Diagnostics, Option<ScenarioBinding>) {
    let mut diags = Diagnostics::default();
    let domain = match domain_ref(&l.file) {
        None => None,
        Some(name) => match explicit.filter(|d| d.name.node == name.node) {
            Some(d) => Some(d.clone()),
            None => match find_domain(&name.node, &l.path, given) {
                Some((_, d)) => Some(d),
                None => {
                    if !name.node.is_empty() {
                        diags.push(
                            Problem::error("capel::check::domain-not-found", format!("domain `{}` not found", name.node), name.span)
                                .label("no such domain")
                                .help(format!(
                                    "pass `--domain FILE`, or put a `{}.capel`-style file holding `(domain {} ...)` beside this file, in a parent directory, or in a parent's `domains/*/`",
                                    name.node, name.node
                                ))
                                .in_source(&l.src),
                        );
                    }
                    None
                }
            },
        },
    };
    let (checked, binding) = check_bound(&l.file, domain.as_ref(), &l.path, &l.src);
    diags.extend(checked);
    (domain, diags, binding)
}

/// The diagnostic for a file of another kind than the command needs.
pub fn wrong_kind(
    code: &'static str,
    path: &Path,
    file: &File,
    expected: &str,
    help: &str,
    src: &Source,
) -> Diagnostics {
    Problem::error(
        code,
        format!(
            "`{}` is a {} file, not a {expected}",
            path.display(),
            file.kind()
        ),
        file.name().span,
    )
    .label(format!("not a {expected}"))
    .help(help)
    .in_source(src)
    .into()
}

/// Loads a domain file and checks it.
pub fn load_domain(path: &Path) -> Result<Domain, Diagnostics> {
    domain_of(parse_path(path)?)
}

/// The domain of a parsed file, checked ([`load_domain`] after parsing).
pub fn domain_of(l: Loaded) -> Result<Domain, Diagnostics> {
    let (_, diags) = check_loaded(&l, None, &[]);
    match l.file {
        File::Domain(d) => diags.into_result(d),
        other => Err(wrong_kind(
            "capel::load::kind",
            &l.path,
            &other,
            "domain",
            "pass the domain file, the one that starts with `(domain ...`",
            &l.src,
        )),
    }
}

/// A domain that passed its checks, with its symbols interned: what learning, planning
/// and evaluation take.
#[derive(Clone, Debug)]
pub struct CheckedDomain {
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
    pub scenario: Scenario,
    pub domain: Domain,
    /// The scenario file; relative URDF paths are relative to its directory.
    pub path: PathBuf,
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
