//! `textDocument/definition`: where a name is declared, in capel files or URDF files.

use lsp_types::{GotoDefinitionParams, Location, Range};

use super::context::{doc_at, file_scenario, resolve, urdf_of};
use crate::lsp::document::{LineIndex, path_to_uri};
use crate::lsp::index::{Index, Sym};
use crate::lsp::workspace::Workspace;
use crate::syntax::Span;
use crate::syntax::ast::File;

pub(super) fn definition(ws: &Workspace, p: GotoDefinitionParams) -> Option<Location> {
    let (doc, at) = doc_at(ws, &p.text_document_position_params)?;
    let a = ws.analysis(doc);
    let occ = a.index.at(at)?;
    let here = |sym: &Sym| {
        a.index
            .decl(sym)
            .map(|d| Location::new(doc.uri.clone(), doc.range(d.span)))
    };
    match &occ.sym {
        Sym::Symbol(_) | Sym::Template(_) => {
            let d = ws.domain_of(doc)?;
            let ix = Index::of(&File::Domain(d.domain.clone()));
            let decl = ix.decl(&occ.sym)?;
            Some(Location::new(d.uri?, d.lines.range(&d.text, decl.span)))
        }
        Sym::Domain(name) => {
            let d = ws.domain_named(name, &doc.path)?;
            let span = d.domain.name.span;
            Some(Location::new(d.uri?, d.lines.range(&d.text, span)))
        }
        Sym::Link { instance, name } | Sym::Joint { instance, name } => {
            let s = file_scenario(a.file.as_ref()?)?;
            let (path, text, _) = urdf_of(doc, s, instance)?;
            let tag = if matches!(occ.sym, Sym::Joint { .. }) {
                "joint"
            } else {
                "link"
            };
            let span = urdf_element(&text, tag, name)?;
            Some(Location::new(
                path_to_uri(&path)?,
                LineIndex::new(&text).range(&text, span),
            ))
        }
        Sym::Path(path) => {
            let target = resolve(doc, path);
            target
                .is_file()
                .then(|| path_to_uri(&target))
                .flatten()
                .map(|uri| Location::new(uri, Range::default()))
        }
        Sym::Outcome { .. } | Sym::Variable(_) => None,
        sym => here(sym),
    }
}

/// The span of the name of `<TAG name="NAME"` in a URDF text.
fn urdf_element(text: &str, tag: &str, name: &str) -> Option<Span> {
    let open = format!("<{tag}");
    let mut from = 0;
    while let Some(i) = text[from..].find(&open) {
        let start = from + i + open.len();
        from = start;
        if !text[start..].starts_with(|c: char| c.is_whitespace()) {
            continue;
        }
        let end = text[start..].find('>').map_or(text.len(), |e| start + e);
        let head = &text[start..end];
        for q in ['"', '\''] {
            let attr = format!("name={q}{name}{q}");
            if let Some(k) = head.find(&attr) {
                let s = start + k + "name=".len() + 1;
                return Some(Span::new(s, s + name.len()));
            }
        }
    }
    None
}
