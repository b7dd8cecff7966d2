//! What the requests look up: the document and offset a position names, a file's model or
//! scenario, the URDF files a scenario names, a span's text.

use std::path::{Path, PathBuf};

use lsp_types::TextDocumentPositionParams;

use crate::lsp::document::Document;
use crate::lsp::workspace::Workspace;
use crate::syntax::Span;
use crate::syntax::ast::{File, Model, Scenario};

pub(super) fn doc_at<'a>(
    ws: &'a Workspace,
    p: &TextDocumentPositionParams,
) -> Option<(&'a Document, usize)> {
    let doc = ws.get(&p.text_document.uri)?;
    Some((doc, doc.offset(p.position)))
}

pub(super) fn file_model(f: &File) -> Option<&Model> {
    match f {
        File::Model(m) => Some(m),
        _ => None,
    }
}

pub(super) fn file_scenario(f: &File) -> Option<&Scenario> {
    match f {
        File::Scenario(s) => Some(s),
        _ => None,
    }
}

pub(super) fn resolve(doc: &Document, path: &str) -> PathBuf {
    doc.path.parent().unwrap_or(Path::new(".")).join(path)
}

/// The URDF file of a model instance, read.
pub(super) fn urdf_of(
    doc: &Document,
    s: &Scenario,
    instance: &str,
) -> Option<(PathBuf, String, urdf_rs::Robot)> {
    let m = s.models.iter().find(|m| m.name.node == instance)?;
    let path = resolve(doc, &m.urdf.node);
    let text = crate::load::read_text(&path).ok()?;
    let robot = urdf_rs::read_from_string(&text).ok()?;
    Some((path, text, robot))
}

pub(super) fn joint_text(j: &urdf_rs::Joint) -> String {
    let kind = format!("{:?}", j.joint_type).to_lowercase();
    match j.joint_type {
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic => format!(
            "joint `{}` ({kind}, limits [{}, {}], child link `{}`)",
            j.name, j.limit.lower, j.limit.upper, j.child.link
        ),
        _ => format!("joint `{}` ({kind}, child link `{}`)", j.name, j.child.link),
    }
}

pub(super) fn slice(text: &str, span: Span) -> &str {
    text.get(span.start..span.end.min(text.len()))
        .unwrap_or_default()
}
