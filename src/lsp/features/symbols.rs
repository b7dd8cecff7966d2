//! `textDocument/documentSymbol`: a file's outline.

use lsp_types::{DocumentSymbol, DocumentSymbolParams, SymbolKind};

use crate::lsp::document::Document;
use crate::lsp::workspace::Workspace;
use crate::syntax::ast::{Domain, File, Model, Scenario};
use crate::syntax::{Span, print_conjunction};

/// One outline entry; `None` for an empty name (a file still being written).
#[expect(
    deprecated,
    reason = "`DocumentSymbol::deprecated` must still be written"
)]
fn symbol(
    doc: &Document,
    name: &str,
    detail: Option<String>,
    kind: SymbolKind,
    whole: Span,
    sel: Span,
    children: Vec<DocumentSymbol>,
) -> Option<DocumentSymbol> {
    if name.is_empty() {
        return None;
    }
    let whole = whole.join(sel);
    Some(DocumentSymbol {
        name: name.to_string(),
        detail,
        kind,
        tags: None,
        deprecated: None,
        range: doc.range(whole),
        selection_range: doc.range(sel),
        children: (!children.is_empty()).then_some(children),
    })
}

pub(super) fn symbols(ws: &Workspace, p: DocumentSymbolParams) -> Vec<DocumentSymbol> {
    let Some(doc) = ws.get(&p.text_document.uri) else {
        return Vec::new();
    };
    let a = ws.analysis(doc);
    let Some(file) = &a.file else {
        return Vec::new();
    };
    let top = match file {
        File::Domain(d) => domain(doc, d),
        File::Model(m) => model(doc, m),
        File::Scenario(sc) => scenario(doc, sc),
    };
    top.into_iter().collect()
}

/// A domain with its types, predicates and action templates.
fn domain(doc: &Document, d: &Domain) -> Option<DocumentSymbol> {
    let s = |name: &str, detail: Option<String>, kind, whole: Span, sel: Span, children| {
        symbol(doc, name, detail, kind, whole, sel, children)
    };
    let mut children: Vec<DocumentSymbol> = Vec::new();
    children.extend(d.types.iter().filter_map(|t| {
        s(
            &t.node,
            Some("type".into()),
            SymbolKind::CLASS,
            t.span,
            t.span,
            vec![],
        )
    }));
    children.extend(d.predicates.iter().filter_map(|p| {
        s(
            &p.name.node,
            Some(format!("predicate/{}", p.arity())),
            SymbolKind::FUNCTION,
            p.loc.0,
            p.name.span,
            vec![],
        )
    }));
    children.extend(d.actions.iter().filter_map(|x| {
        s(
            &x.name.node,
            Some("action".into()),
            SymbolKind::METHOD,
            x.loc.0,
            x.name.span,
            vec![],
        )
    }));
    s(
        &d.name.node,
        Some("domain".into()),
        SymbolKind::NAMESPACE,
        d.loc.0,
        d.name.span,
        children,
    )
}

/// A model with its learned actions, each with its rules and default rule.
fn model(doc: &Document, m: &Model) -> Option<DocumentSymbol> {
    let s = |name: &str, detail: Option<String>, kind, whole: Span, sel: Span, children| {
        symbol(doc, name, detail, kind, whole, sel, children)
    };
    let children = m
        .actions
        .iter()
        .filter_map(|x| {
            let rules = x
                .rules
                .iter()
                .enumerate()
                .filter_map(|(i, r)| {
                    let name = r
                        .name
                        .as_ref()
                        .map_or_else(|| format!("rule {}", i + 1), |n| n.node.clone());
                    let sel = r.name.as_ref().map_or(r.action.loc.0, |n| n.span);
                    s(
                        &name,
                        Some(print_conjunction(&r.context)),
                        SymbolKind::FUNCTION,
                        r.loc.0,
                        sel,
                        vec![],
                    )
                })
                .chain(x.default.iter().filter_map(|d| {
                    s(
                        "default",
                        None,
                        SymbolKind::FUNCTION,
                        d.loc.0,
                        d.loc.0,
                        vec![],
                    )
                }))
                .collect();
            let detail = x
                .experiences
                .as_ref()
                .map(|e| format!("{} experiences", e.node));
            s(
                &x.name.node,
                detail,
                SymbolKind::METHOD,
                x.loc.0,
                x.name.span,
                rules,
            )
        })
        .collect();
    s(
        &m.name.node,
        Some("model".into()),
        SymbolKind::MODULE,
        m.loc.0,
        m.name.span,
        children,
    )
}

/// A scenario with its models, objects, configurations, tasks and expectations.
fn scenario(doc: &Document, sc: &Scenario) -> Option<DocumentSymbol> {
    let s = |name: &str, detail: Option<String>, kind, whole: Span, sel: Span, children| {
        symbol(doc, name, detail, kind, whole, sel, children)
    };
    let mut children: Vec<DocumentSymbol> = Vec::new();
    children.extend(sc.models.iter().filter_map(|x| {
        s(
            &x.name.node,
            Some(x.urdf.node.clone()),
            SymbolKind::PACKAGE,
            x.loc.0,
            x.name.span,
            vec![],
        )
    }));
    children.extend(sc.objects.iter().filter_map(|x| {
        s(
            &x.name.node,
            Some(x.ty.node.clone()),
            SymbolKind::OBJECT,
            x.loc.0,
            x.name.span,
            vec![],
        )
    }));
    children.extend(sc.configs.iter().filter_map(|x| {
        s(
            &x.name.node,
            Some("config".into()),
            SymbolKind::CONSTANT,
            x.loc.0,
            x.name.span,
            vec![],
        )
    }));
    children.extend(sc.tasks.iter().filter_map(|x| {
        s(
            &x.name.node,
            Some("task".into()),
            SymbolKind::EVENT,
            x.loc.0,
            x.name.span,
            vec![],
        )
    }));
    children.extend(sc.expectations.iter().filter_map(|x| {
        s(
            &x.name.node,
            Some(x.body.kind().to_string()),
            SymbolKind::PROPERTY,
            x.loc.0,
            x.name.span,
            vec![],
        )
    }));
    s(
        &sc.name.node,
        Some("scenario".into()),
        SymbolKind::MODULE,
        sc.loc.0,
        sc.name.span,
        children,
    )
}
