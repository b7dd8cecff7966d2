//! `textDocument/prepareRename` and `textDocument/rename`: a name renamed everywhere it
//! is used, across the open files and the domain.

use lsp_types::{
    DocumentChanges, OneOf, OptionalVersionedTextDocumentIdentifier, PrepareRenameResponse,
    RenameParams, TextDocumentEdit, TextDocumentPositionParams, TextEdit, Uri, WorkspaceEdit,
};

use super::context::doc_at;
use super::request::Failure;
use crate::lsp::document::LineIndex;
use crate::lsp::index::{Index, Sym};
use crate::lsp::workspace::{DomainSource, Workspace};
use crate::syntax::ast::File;
use crate::syntax::reads_as_name;

fn renamable(sym: &Sym) -> bool {
    matches!(
        sym,
        Sym::Symbol(_)
            | Sym::Object(_)
            | Sym::Config(_)
            | Sym::Task(_)
            | Sym::Instance(_)
            | Sym::Action(_)
    )
}

pub(super) fn prepare_rename(
    ws: &Workspace,
    p: TextDocumentPositionParams,
) -> Option<PrepareRenameResponse> {
    let (doc, at) = doc_at(ws, &p)?;
    let a = ws.analysis(doc);
    let occ = a.index.at(at).filter(|o| renamable(&o.sym))?;
    Some(PrepareRenameResponse::Range(doc.range(occ.span)))
}

pub(super) fn rename(ws: &Workspace, p: RenameParams) -> Result<Option<WorkspaceEdit>, Failure> {
    let Some((doc, at)) = doc_at(ws, &p.text_document_position) else {
        return Ok(None);
    };
    if !reads_as_name(&p.new_name) {
        return Err(Failure::Params(format!(
            "`{}` is not a name: a letter or `_`, then letters, digits, `_` or `-`",
            p.new_name
        )));
    }
    let a = ws.analysis(doc);
    let Some(occ) = a.index.at(at).filter(|o| renamable(&o.sym)) else {
        return Ok(None);
    };
    let sym = occ.sym.clone();
    let edits_in = |index: &Index,
                    lines: &LineIndex,
                    text: &str|
     -> Vec<OneOf<TextEdit, lsp_types::AnnotatedTextEdit>> {
        index
            .all(&sym)
            .map(|o| OneOf::Left(TextEdit::new(lines.range(text, o.span), p.new_name.clone())))
            .collect()
    };
    let mut changes: Vec<TextDocumentEdit> = Vec::new();
    let mut push = |uri: Uri, version: Option<i32>, edits: Vec<_>| {
        if !edits.is_empty() {
            changes.push(TextDocumentEdit {
                text_document: OptionalVersionedTextDocumentIdentifier { uri, version },
                edits,
            });
        }
    };
    match &sym {
        Sym::Symbol(_) => {
            // Across the open files of the domain, and the domain file itself.
            let d: Option<DomainSource> = ws.domain_of(doc);
            let name = d.as_ref().map(|d| d.domain.name.node.clone());
            let members = name
                .as_deref()
                .map(|n| ws.members(n))
                .unwrap_or_else(|| vec![doc]);
            for m in &members {
                let ma = ws.analysis(m);
                push(
                    m.uri.clone(),
                    Some(m.version),
                    edits_in(&ma.index, &m.lines, &m.text),
                );
            }
            if let Some(d) = d
                && d.uri.as_ref().is_some_and(|u| ws.get(u).is_none())
                && let Some(uri) = d.uri.clone()
            {
                let ix = Index::of(&File::Domain(d.domain.clone()));
                push(uri, None, edits_in(&ix, &d.lines, &d.text));
            }
        }
        _ => push(
            doc.uri.clone(),
            Some(doc.version),
            edits_in(&a.index, &doc.lines, &doc.text),
        ),
    }
    Ok(Some(WorkspaceEdit {
        document_changes: Some(DocumentChanges::Edits(changes)),
        ..WorkspaceEdit::default()
    }))
}
