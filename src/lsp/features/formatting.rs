//! `textDocument/formatting`: the canonical printer's text as one edit.

use lsp_types::{DocumentFormattingParams, Position, Range, TextEdit};

use super::request::Failure;
use crate::lsp::workspace::Workspace;
use crate::syntax::Problem;

pub(super) fn formatting(
    ws: &Workspace,
    p: DocumentFormattingParams,
) -> Result<Vec<TextEdit>, Failure> {
    let Some(doc) = ws.get(&p.text_document.uri) else {
        return Ok(Vec::new());
    };
    match crate::format::format_text(&doc.path, doc.text.clone()) {
        Ok(f) if !f.changed => Ok(Vec::new()),
        Ok(f) => Ok(vec![TextEdit::new(
            Range::new(Position::new(0, 0), doc.position(doc.text.len())),
            f.text,
        )]),
        Err(d) => {
            let syntax: Vec<&Problem> = d
                .problems
                .iter()
                .filter(|p| p.code.starts_with("capel::syntax"))
                .collect();
            let first = syntax.first().copied().or(d.problems.first());
            let at = first.map_or(String::new(), |p| {
                let pos = doc.position(p.span.start);
                format!(": line {}: {}", pos.line + 1, p.message)
            });
            Err(Failure::Refused(if syntax.is_empty() {
                format!("capel fmt refuses this file{at}")
            } else {
                format!(
                    "cannot format a file with {} syntax error{}{at}",
                    syntax.len(),
                    if syntax.len() == 1 { "" } else { "s" }
                )
            }))
        }
    }
}
