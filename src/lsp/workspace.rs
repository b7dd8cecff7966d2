//! The open files and what the server knows of them: each file parsed once per version,
//! the domain a model or scenario names (an open, edited domain before the one on disk),
//! and the problems `capel check` would report for the text as it is in the editor.

use std::cell::RefCell;
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::rc::Rc;

use lsp_types::Uri;

use super::document::{Document, LineIndex, path_to_uri};
use super::index::Index;
use crate::load::{Loaded, check_loaded, find_domain, parse_text, parse_text_given};
use crate::syntax::ast::{Domain, File};
use crate::syntax::{Problem, parse_partial};

/// A file parsed as far as it goes, and its names.
#[derive(Debug)]
pub struct Analysis {
    pub file: Option<File>,
    pub index: Index,
}

/// A domain with the text its spans point into.
#[derive(Clone, Debug)]
pub struct DomainSource {
    pub path: PathBuf,
    pub uri: Option<Uri>,
    pub text: String,
    pub lines: LineIndex,
    pub domain: Domain,
}

/// A value computed for one version of a file.
type Versioned<T> = (i32, T);

#[derive(Default)]
pub struct Workspace {
    /// By URI, in URI order (so that every walk over them is deterministic).
    pub docs: BTreeMap<String, Document>,
    parsed: RefCell<HashMap<String, (i32, Rc<Analysis>)>>,
    /// Open domains that parse cleanly, as `capel check` takes the files it is given.
    loaded: RefCell<HashMap<String, Versioned<Option<Rc<Loaded>>>>>,
}

impl Workspace {
    pub fn get(&self, uri: &Uri) -> Option<&Document> {
        self.docs.get(uri.as_str())
    }

    pub fn open(&mut self, doc: Document) {
        self.docs.insert(doc.uri.as_str().to_string(), doc);
    }

    pub fn close(&mut self, uri: &Uri) {
        self.docs.remove(uri.as_str());
        self.parsed.borrow_mut().remove(uri.as_str());
        self.loaded.borrow_mut().remove(uri.as_str());
    }

    /// The parse of an open file, once per version.
    pub fn analysis(&self, doc: &Document) -> Rc<Analysis> {
        let key = doc.uri.as_str();
        if let Some((v, a)) = self.parsed.borrow().get(key)
            && *v == doc.version
        {
            return a.clone();
        }
        let partial = parse_partial(&doc.text, &doc.path.display().to_string());
        let index = partial.file.as_ref().map(Index::of).unwrap_or_default();
        let a = Rc::new(Analysis {
            file: partial.file,
            index,
        });
        self.parsed
            .borrow_mut()
            .insert(key.to_string(), (doc.version, a.clone()));
        a
    }

    /// An open file as `capel check` loads it, when it parses without errors.
    fn loaded(&self, doc: &Document) -> Option<Rc<Loaded>> {
        let key = doc.uri.as_str();
        if let Some((v, l)) = self.loaded.borrow().get(key)
            && *v == doc.version
        {
            return l.clone();
        }
        let l = parse_text(&doc.path, doc.text.clone()).ok().map(Rc::new);
        self.loaded
            .borrow_mut()
            .insert(key.to_string(), (doc.version, l.clone()));
        l
    }

    /// The open domain files that parse, in URI order.
    fn open_domains(&self, except: &Document) -> Vec<Rc<Loaded>> {
        self.docs
            .values()
            .filter(|d| d.uri != except.uri && d.kind() == Some("capel"))
            .filter_map(|d| self.loaded(d))
            .filter(|l| matches!(l.file, File::Domain(_)))
            .collect()
    }

    /// What `capel check FILE` reports for the file as the editor has it; the domains
    /// open in the editor come before those on disk.
    pub fn check(&self, doc: &Document) -> Vec<Problem> {
        let domains = self.open_domains(doc);
        let given: Vec<&Loaded> = domains.iter().map(Rc::as_ref).collect();
        match parse_text_given(&doc.path, doc.text.clone(), &given) {
            Err(diags) => diags.problems,
            Ok(l) => {
                let mut all = vec![&l];
                all.extend(given.iter().copied());
                check_loaded(&l, None, &all).1.problems
            }
        }
    }

    /// The domain a file names (its own for a domain file): open first, then on disk.
    pub fn domain_of(&self, doc: &Document) -> Option<DomainSource> {
        let a = self.analysis(doc);
        let name = match a.file.as_ref()? {
            File::Domain(d) => {
                return Some(DomainSource {
                    path: doc.path.clone(),
                    uri: Some(doc.uri.clone()),
                    text: doc.text.clone(),
                    lines: doc.lines.clone(),
                    domain: d.clone(),
                });
            }
            File::Model(m) => m.header.domain.node.clone(),
            File::Scenario(s) => s.domain.node.clone(),
        };
        self.domain_named(&name, &doc.path)
    }

    /// The domain called `name` for a file at `near`: an open domain file first, then
    /// as `capel check` finds it on disk.
    pub fn domain_named(&self, name: &str, near: &Path) -> Option<DomainSource> {
        for d in self.docs.values().filter(|d| d.kind() == Some("capel")) {
            if let Some(File::Domain(dom)) = &self.analysis(d).file
                && dom.name.node == name
            {
                return Some(DomainSource {
                    path: d.path.clone(),
                    uri: Some(d.uri.clone()),
                    text: d.text.clone(),
                    lines: d.lines.clone(),
                    domain: dom.clone(),
                });
            }
        }
        let (path, domain) = find_domain(name, near, &[])?;
        let text = crate::load::read_text(&path).ok()?;
        Some(DomainSource {
            uri: path_to_uri(&path),
            lines: LineIndex::new(&text),
            path,
            text,
            domain,
        })
    }

    /// The open files that belong to domain `name` (the domain itself, and the models
    /// and scenarios that name it), in URI order.
    pub fn members(&self, name: &str) -> Vec<&Document> {
        self.docs
            .values()
            .filter(|d| {
                let a = self.analysis(d);
                match &a.file {
                    Some(File::Domain(x)) => x.name.node == name,
                    Some(File::Model(m)) => m.header.domain.node == name,
                    Some(File::Scenario(s)) => s.domain.node == name,
                    None => false,
                }
            })
            .collect()
    }
}
