//! `capel check`'s problems as LSP diagnostics (published, not requested).

use std::path::Path;

use lsp_types::{Diagnostic, DiagnosticSeverity, DiagnosticTag, NumberOrString, Range};
use serde_json::json;

use crate::lsp::document::Document;
use crate::lsp::workspace::Workspace;
use crate::syntax::Problem;

/// The problems of `capel check` as LSP diagnostics: the message (and its help on a line
/// of its own), the code, the range of the span; `data` holds the label, the help and
/// the quick fix, as `capel check --format json` prints them.
pub fn diagnostics(ws: &Workspace, doc: &Document) -> Vec<Diagnostic> {
    ws.check(doc).iter().map(|p| diagnostic(doc, p)).collect()
}

pub(super) fn diagnostic(doc: &Document, p: &Problem) -> Diagnostic {
    let here = p.path().is_none_or(|f| Path::new(f) == doc.path);
    let range = if here {
        doc.range(p.span)
    } else {
        Range::default()
    };
    let mut message = p.message.clone();
    if !here && let Some(f) = p.path() {
        message = format!("{f}: {message}");
    }
    if let Some(h) = &p.help {
        message.push_str("\nhelp: ");
        message.push_str(h);
    }
    Diagnostic {
        range,
        severity: Some(if p.is_error() {
            DiagnosticSeverity::ERROR
        } else {
            DiagnosticSeverity::WARNING
        }),
        code: Some(NumberOrString::String(p.code.to_string())),
        source: Some("capel".to_string()),
        message,
        tags: (p.code == "capel::check::unsimulated-predicate")
            .then(|| vec![DiagnosticTag::UNNECESSARY]),
        data: Some(json!({
            "message": p.message,
            "label": p.label,
            "help": p.help,
            "span": { "start": p.span.start, "end": p.span.end },
            "fix": p.fix.as_ref().filter(|_| here).map(|f| json!({
                "range": doc.range(f.span),
                "text": f.text,
            })),
        })),
        ..Diagnostic::default()
    }
}
