//! Reading capel files from disk: parse, find the domain a file names, check
//! ([`crate::load`] re-exports all of it and adds the typed loaders).
//!
//! A model or scenario names its domain (`:domain furniture`). The domain is looked up,
//! in order: an explicit `--domain FILE`; the files given on the same command line; then
//! `*.capel` files in the file's directory and each ancestor directory, and in the
//! `domains/*/` folders of those directories (file names in sorted order); then the same
//! from the current directory. Experiences name no domain: for them it is the only
//! domain of the first of those directories that holds any ([`find_only_domain`]).

use std::path::{Path, PathBuf};

use super::binding::ScenarioBinding;
use super::file::check_bound;
use crate::io::read_text;
use crate::syntax::ast::{Domain, File};
use crate::syntax::{Diagnostics, Problem, Source, Span, parse_file, parse_partial, source};

/// A parsed file and where it came from.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The path it was read from (`-`: standard input).
    pub path: PathBuf,
    /// Its text.
    pub text: String,
    /// Its text named by its path, for diagnostics.
    pub src: Source,
    /// The parsed file.
    pub file: File,
}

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

/// The `*.capel` files directly in `dir`, sorted.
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
pub(crate) fn check_loaded_bound(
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
