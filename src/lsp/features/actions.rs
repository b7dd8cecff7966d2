//! `textDocument/codeAction`: the quick fixes the diagnostics carry.

use std::path::Path;

use lsp_types::{
    CodeAction, CodeActionKind, CodeActionOrCommand, CodeActionParams, DocumentChanges, OneOf,
    OptionalVersionedTextDocumentIdentifier, TextDocumentEdit, TextEdit, WorkspaceEdit,
};

use super::context::slice;
use super::diagnostics::diagnostic;
use crate::lsp::workspace::Workspace;

pub(super) fn code_actions(ws: &Workspace, p: CodeActionParams) -> Vec<CodeActionOrCommand> {
    let Some(doc) = ws.get(&p.text_document.uri) else {
        return Vec::new();
    };
    let want = (doc.offset(p.range.start), doc.offset(p.range.end));
    let mut out = Vec::new();
    for problem in ws.check(doc) {
        let Some(fix) = &problem.fix else { continue };
        if problem.path().is_some_and(|f| Path::new(f) != doc.path) {
            continue;
        }
        let span = problem.span.join(fix.span);
        if span.start > want.1 || want.0 > span.end {
            continue;
        }
        let title = if fix.span.is_empty() {
            format!("Insert the missing `{}`", fix.text)
        } else {
            format!(
                "Replace `{}` with `{}`",
                slice(&doc.text, fix.span),
                fix.text
            )
        };
        let edit = TextDocumentEdit {
            text_document: OptionalVersionedTextDocumentIdentifier {
                uri: doc.uri.clone(),
                version: Some(doc.version),
            },
            edits: vec![OneOf::Left(TextEdit::new(
                doc.range(fix.span),
                fix.text.clone(),
            ))],
        };
        out.push(CodeActionOrCommand::CodeAction(CodeAction {
            title,
            kind: Some(CodeActionKind::QUICKFIX),
            diagnostics: Some(vec![diagnostic(doc, &problem)]),
            edit: Some(WorkspaceEdit {
                document_changes: Some(DocumentChanges::Edits(vec![edit])),
                ..WorkspaceEdit::default()
            }),
            is_preferred: Some(true),
            ..CodeAction::default()
        }));
    }
    out
}
