//! The requests: each takes the workspace and the request's parameters and hands back
//! the answer as JSON. Bad parameters and positions outside a file are answers too
//! (an error, or nothing found), never a panic.

use std::path::{Path, PathBuf};

use lsp_types::{
    CodeAction, CodeActionKind, CodeActionOrCommand, CodeActionParams, CompletionItem,
    CompletionItemKind, CompletionParams, Diagnostic, DiagnosticSeverity, DiagnosticTag,
    DocumentChanges, DocumentFormattingParams, DocumentSymbol, DocumentSymbolParams,
    GotoDefinitionParams, Hover, HoverContents, HoverParams, Location, MarkupContent, MarkupKind,
    NumberOrString, OneOf, OptionalVersionedTextDocumentIdentifier, Position,
    PrepareRenameResponse, Range, RenameParams, SymbolKind, TextDocumentEdit,
    TextDocumentPositionParams, TextEdit, Uri, WorkspaceEdit,
};
use serde::de::DeserializeOwned;
use serde_json::{Value, json};

use super::document::{Document, LineIndex, path_to_uri};
use super::index::{Index, Sym};
use super::workspace::{DomainSource, Workspace};
use crate::syntax::ast::{Domain, File, Model, OutcomeEffect, Scenario};
use crate::syntax::{Problem, Span, print_conjunction, property_keys};

/// Why a request has no answer.
pub enum Failure {
    UnknownMethod,
    Params(String),
    /// The request is understood but cannot be done (formatting a file with a syntax
    /// error).
    Refused(String),
}

fn params<T: DeserializeOwned>(v: Value) -> Result<T, Failure> {
    serde_json::from_value(v).map_err(|e| Failure::Params(format!("invalid parameters: {e}")))
}

fn to_json(v: impl serde::Serialize) -> Result<Value, Failure> {
    serde_json::to_value(v).map_err(|e| Failure::Refused(e.to_string()))
}

/// Answers one request.
pub fn handle(ws: &Workspace, method: &str, p: Value) -> Result<Value, Failure> {
    match method {
        "textDocument/hover" => to_json(hover(ws, params(p)?)),
        "textDocument/definition" => to_json(definition(ws, params(p)?)),
        "textDocument/documentSymbol" => to_json(symbols(ws, params(p)?)),
        "textDocument/completion" => to_json(completion(ws, params(p)?)),
        "textDocument/prepareRename" => to_json(prepare_rename(ws, params(p)?)),
        "textDocument/rename" => to_json(rename(ws, params(p)?)?),
        "textDocument/codeAction" => to_json(code_actions(ws, params(p)?)),
        "textDocument/formatting" => to_json(formatting(ws, params(p)?)?),
        _ => Err(Failure::UnknownMethod),
    }
}

// ---------------------------------------------------------------------------------------
// Diagnostics
// ---------------------------------------------------------------------------------------

/// The problems of `capel check` as LSP diagnostics: the message (and its help on a line
/// of its own), the code, the range of the span; `data` holds the label, the help and
/// the quick fix, as `capel check --format json` prints them.
pub fn diagnostics(ws: &Workspace, doc: &Document) -> Vec<Diagnostic> {
    ws.check(doc).iter().map(|p| diagnostic(doc, p)).collect()
}

fn diagnostic(doc: &Document, p: &Problem) -> Diagnostic {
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

// ---------------------------------------------------------------------------------------
// Hover
// ---------------------------------------------------------------------------------------

fn doc_at<'a>(ws: &'a Workspace, p: &TextDocumentPositionParams) -> Option<(&'a Document, usize)> {
    let doc = ws.get(&p.text_document.uri)?;
    Some((doc, doc.offset(p.position)))
}

fn hover(ws: &Workspace, p: HoverParams) -> Option<Hover> {
    let (doc, at) = doc_at(ws, &p.text_document_position_params)?;
    let a = ws.analysis(doc);
    let occ = a.index.at(at)?;
    let file = a.file.as_ref()?;
    let text = match &occ.sym {
        Sym::Symbol(name) => {
            let d = ws.domain_of(doc)?;
            symbol_hover(&d.domain, name)?
        }
        Sym::Template(name) => {
            let d = ws.domain_of(doc)?;
            let t = d.domain.action(name)?;
            let params: Vec<String> = t.params.iter().map(|v| format!(" ?{}", v.node)).collect();
            format!(
                "```capel\n(:action {}{})\n```\naction template of domain `{}`{}",
                t.name.node,
                params.concat(),
                d.domain.name.node,
                comments(&t.comments.0)
            )
        }
        Sym::Domain(name) => {
            let d = ws.domain_named(name, &doc.path)?;
            format!(
                "domain `{name}`: {} types, {} predicates, {} actions\n\n{}",
                d.domain.types.len(),
                d.domain.predicates.len(),
                d.domain.actions.len(),
                d.path.display()
            )
        }
        Sym::Action(name) => action_hover(file_model(file)?, name)?,
        Sym::Outcome {
            action,
            rule,
            outcome,
        } => outcome_hover(file_model(file)?, *action, *rule, *outcome)?,
        Sym::Object(name) => object_hover(doc, file_scenario(file)?, name)?,
        Sym::Link { instance, name } | Sym::Joint { instance, name } => {
            let s = file_scenario(file)?;
            let joint = matches!(occ.sym, Sym::Joint { .. });
            urdf_hover(doc, s, instance, name, joint)?
        }
        Sym::Config(name) => {
            let s = file_scenario(file)?;
            let c = s.config(name)?;
            format!(
                "config `{name}`\n\n```capel\n{}\n```",
                slice(&doc.text, c.loc.0)
            )
        }
        Sym::Task(name) => {
            let s = file_scenario(file)?;
            let t = s.task(name)?;
            format!(
                "task `{name}`: from `{}` to `{}` in at most {} actions",
                t.from.node,
                print_conjunction(&t.goal),
                t.max_actions.node
            )
        }
        Sym::Instance(name) => {
            let s = file_scenario(file)?;
            let m = s.models.iter().find(|m| m.name.node == *name)?;
            format!(
                "model `{name}`: `{}` at ({} {} {}), yaw {} deg{}",
                m.urdf.node,
                m.at.node[0],
                m.at.node[1],
                m.at.node[2],
                m.yaw_deg.node,
                if m.free { ", a free body" } else { "" }
            )
        }
        Sym::Path(path) => format!("`{}`", resolve(doc, path).display()),
        Sym::Expectation(_) | Sym::Variable(_) => return None,
    };
    Some(Hover {
        contents: HoverContents::Markup(MarkupContent {
            kind: MarkupKind::Markdown,
            value: text,
        }),
        range: Some(doc.range(occ.span)),
    })
}

fn comments(lines: &[String]) -> String {
    if lines.is_empty() {
        String::new()
    } else {
        format!("\n\n{}", lines.join("\n"))
    }
}

fn symbol_hover(d: &Domain, name: &str) -> Option<String> {
    if d.types.iter().any(|t| t.node == name) {
        return Some(format!(
            "```capel\n({name} ?o)\n```\ntype of domain `{}`, also a unary predicate",
            d.name.node
        ));
    }
    let p = d.predicates.iter().find(|p| p.name.node == name)?;
    let params: Vec<String> = p.params.iter().map(|v| format!(" ?{}", v.node)).collect();
    Some(format!(
        "```capel\n({name}{})\n```\npredicate of domain `{}`{}",
        params.concat(),
        d.name.node,
        comments(&p.comments.0)
    ))
}

fn file_model(f: &File) -> Option<&Model> {
    match f {
        File::Model(m) => Some(m),
        _ => None,
    }
}

fn file_scenario(f: &File) -> Option<&Scenario> {
    match f {
        File::Scenario(s) => Some(s),
        _ => None,
    }
}

fn action_hover(m: &Model, name: &str) -> Option<String> {
    let a = m.actions.iter().find(|a| a.name.node == name)?;
    let mut lines = vec![format!("learned action `{name}`")];
    if let Some(t) = &a.template {
        lines.push(format!("template `{}`", t.node));
    }
    if let Some(d) = &a.direction {
        lines.push(format!(
            "direction ({} {} {})",
            d.node[0], d.node[1], d.node[2]
        ));
    }
    if let Some(e) = &a.experiences {
        lines.push(format!("{} experiences", e.node));
    }
    lines.push(format!(
        "{} rule{}{}",
        a.rules.len(),
        if a.rules.len() == 1 { "" } else { "s" },
        if a.default.is_some() {
            " and the default rule"
        } else {
            ""
        }
    ));
    Some(lines.join("\n\n"))
}

fn outcome_hover(m: &Model, action: usize, rule: Option<usize>, outcome: usize) -> Option<String> {
    let a = m.actions.get(action)?;
    let (outcomes, of) = match rule {
        Some(r) => {
            let r = a.rules.get(r)?;
            let name = r
                .name
                .as_ref()
                .map_or(String::new(), |n| format!(" `{}`", n.node));
            (
                &r.outcomes,
                format!("rule{name} of action `{}`", a.name.node),
            )
        }
        None => (
            &a.default.as_ref()?.outcomes,
            format!("the default rule of action `{}`", a.name.node),
        ),
    };
    let o = outcomes.get(outcome)?;
    let effect = match &o.effect {
        OutcomeEffect::Noise => "noise".to_string(),
        OutcomeEffect::Changes(c) => print_conjunction(c),
    };
    let mut text = format!(
        "outcome `{effect}` of {of}\n\nprobability {}",
        o.probability.node
    );
    if let Some(s) = &o.support {
        text.push_str(&format!(
            "\n\nsupport: {} experience{}",
            s.node,
            if s.node == 1 { "" } else { "s" }
        ));
        if let Some(e) = &a.experiences {
            text.push_str(&format!(" of the action's {}", e.node));
        }
    }
    Some(text)
}

fn resolve(doc: &Document, path: &str) -> PathBuf {
    doc.path.parent().unwrap_or(Path::new(".")).join(path)
}

/// The URDF file of a model instance, read.
fn urdf_of(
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

fn joint_text(j: &urdf_rs::Joint) -> String {
    let kind = format!("{:?}", j.joint_type).to_lowercase();
    match j.joint_type {
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic => format!(
            "joint `{}` ({kind}, limits [{}, {}], child link `{}`)",
            j.name, j.limit.lower, j.limit.upper, j.child.link
        ),
        _ => format!("joint `{}` ({kind}, child link `{}`)", j.name, j.child.link),
    }
}

fn object_hover(doc: &Document, s: &Scenario, name: &str) -> Option<String> {
    let o = s.object(name)?;
    let mut lines = vec![format!(
        "object `{name}`: type `{}`, model `{}`, link `{}`",
        o.ty.node, o.model.node, o.link.node
    )];
    if let Some(j) = &o.joint {
        let urdf = urdf_of(doc, s, &o.model.node);
        match urdf
            .as_ref()
            .and_then(|(_, _, r)| r.joints.iter().find(|x| x.name == j.node))
        {
            Some(joint) => lines.push(joint_text(joint)),
            None => lines.push(format!("joint `{}`", j.node)),
        }
    }
    let bound = |b: &crate::syntax::ast::JointBound| match b {
        crate::syntax::ast::JointBound::Above(x) => format!("above {x}"),
        crate::syntax::ast::JointBound::Below(x) => format!("below {x}"),
    };
    if let Some(c) = &o.closed {
        lines.push(format!("closed {}", bound(&c.node)));
    }
    if let Some(c) = &o.open {
        lines.push(format!("open {}", bound(&c.node)));
    }
    if o.graspable {
        lines.push("graspable".to_string());
    }
    Some(lines.join("\n\n"))
}

fn urdf_hover(
    doc: &Document,
    s: &Scenario,
    instance: &str,
    name: &str,
    joint: bool,
) -> Option<String> {
    let (path, _, robot) = urdf_of(doc, s, instance)?;
    let text = if joint {
        joint_text(robot.joints.iter().find(|j| j.name == name)?)
    } else {
        robot.links.iter().find(|l| l.name == name)?;
        let parent = robot.joints.iter().find(|j| j.child.link == name);
        match parent {
            Some(j) => format!("link `{name}`, moved by {}", joint_text(j)),
            None => format!("link `{name}`, the root of its model"),
        }
    };
    Some(format!("{text}\n\n{}", path.display()))
}

// ---------------------------------------------------------------------------------------
// Go to definition
// ---------------------------------------------------------------------------------------

fn definition(ws: &Workspace, p: GotoDefinitionParams) -> Option<Location> {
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

impl LineIndex {
    fn range(&self, text: &str, span: Span) -> Range {
        Range::new(
            self.position(text, span.start),
            self.position(text, span.end),
        )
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

// ---------------------------------------------------------------------------------------
// Document symbols
// ---------------------------------------------------------------------------------------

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

fn symbols(ws: &Workspace, p: DocumentSymbolParams) -> Vec<DocumentSymbol> {
    let Some(doc) = ws.get(&p.text_document.uri) else {
        return Vec::new();
    };
    let a = ws.analysis(doc);
    let Some(file) = &a.file else {
        return Vec::new();
    };
    let s = |name: &str, detail: Option<String>, kind, whole: Span, sel: Span, children| {
        symbol(doc, name, detail, kind, whole, sel, children)
    };
    let top = match file {
        File::Domain(d) => {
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
        File::Model(m) => {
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
        File::Scenario(sc) => {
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
    };
    top.into_iter().collect()
}

// ---------------------------------------------------------------------------------------
// Completion
// ---------------------------------------------------------------------------------------

/// The forms open at `at`, outermost first: for each, the word after its `(` and the
/// last `:key` written in it before `at`.
fn open_forms(text: &str, at: usize) -> Vec<(String, Option<String>)> {
    let mut forms: Vec<(String, Option<String>)> = Vec::new();
    let mut chars = text[..at].char_indices().peekable();
    let word_at = |i: usize| -> String {
        text[i..at]
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | ':' | '?'))
            .collect()
    };
    let mut expect_head = false;
    while let Some((i, c)) = chars.next() {
        match c {
            ';' => {
                while chars.peek().is_some_and(|&(_, c)| c != '\n') {
                    chars.next();
                }
            }
            '"' => {
                for (_, c) in chars.by_ref() {
                    if c == '"' || c == '\n' {
                        break;
                    }
                }
            }
            '(' => {
                forms.push((String::new(), None));
                expect_head = true;
            }
            ')' => {
                forms.pop();
                expect_head = false;
            }
            c if c.is_whitespace() => {}
            _ => {
                let w = word_at(i);
                let len = w.len().max(1);
                if let Some(top) = forms.last_mut() {
                    if expect_head {
                        top.0 = w.clone();
                    } else if w.starts_with(':') {
                        top.1 = Some(w.clone());
                    }
                }
                expect_head = false;
                for _ in 1..w.chars().count().min(len) {
                    chars.next();
                }
            }
        }
    }
    forms
}

fn completion(ws: &Workspace, p: CompletionParams) -> Vec<CompletionItem> {
    let Some((doc, at)) = doc_at(ws, &p.text_document_position) else {
        return Vec::new();
    };
    let text = &doc.text;
    let start = text[..at]
        .char_indices()
        .rev()
        .take_while(|(_, c)| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | ':' | '?'))
        .last()
        .map_or(at, |(i, _)| i);
    let prefix = &text[start..at];
    let before = text[..start].trim_end();
    let after_paren = before.ends_with('(');
    let forms = open_forms(text, start);
    let a = ws.analysis(doc);
    let domain = ws.domain_of(doc);
    let item = |label: &str, kind: CompletionItemKind, detail: &str| CompletionItem {
        label: label.to_string(),
        kind: Some(kind),
        detail: (!detail.is_empty()).then(|| detail.to_string()),
        ..CompletionItem::default()
    };
    let mut items: Vec<CompletionItem> = Vec::new();
    let head = |n: usize| {
        forms
            .iter()
            .rev()
            .nth(n)
            .map(|f| f.0.as_str())
            .unwrap_or("")
    };
    let key = forms.last().and_then(|f| f.1.clone()).unwrap_or_default();
    let scenario = a.file.as_ref().and_then(file_scenario);
    let names = |f: &dyn Fn(&Scenario) -> Vec<String>| scenario.map(f).unwrap_or_default();
    let state_symbols = |items: &mut Vec<CompletionItem>| {
        if let Some(d) = &domain {
            for t in &d.domain.types {
                items.push(item(&t.node, CompletionItemKind::CLASS, "type"));
            }
            for p in &d.domain.predicates {
                items.push(item(
                    &p.name.node,
                    CompletionItemKind::FUNCTION,
                    &format!("predicate/{}", p.arity()),
                ));
            }
        }
    };
    if prefix.starts_with(':') {
        // Properties and sections of the form the cursor is in.
        let form = match (head(0), head(1)) {
            (h, _) if h.starts_with(':') && h != ":collect" => match h {
                ":models" => "instance",
                ":objects" => "object",
                _ => "",
            },
            (":collect", _) => "collect",
            (_, ":models") => "instance",
            (_, ":objects") => "object",
            (h, _) => h,
        };
        let form = if after_paren {
            // `(:` opens a section of the enclosing form.
            head(0)
        } else {
            form
        };
        let form = if head(0) == "action" && head(1) != "model" && !after_paren {
            "action"
        } else {
            form
        };
        for k in property_keys(form) {
            items.push(item(k, CompletionItemKind::KEYWORD, ""));
        }
    } else if after_paren {
        match head(1) {
            "model" => items.push(item("action", CompletionItemKind::KEYWORD, "")),
            "action" if head(2) == "model" => {
                items.push(item("rule", CompletionItemKind::KEYWORD, ""));
                items.push(item("default", CompletionItemKind::KEYWORD, ""));
            }
            ":locks" => items.push(item("lock", CompletionItemKind::KEYWORD, "")),
            ":blocks" => items.push(item("block", CompletionItemKind::KEYWORD, "")),
            ":configs" => items.push(item("config", CompletionItemKind::KEYWORD, "")),
            ":tasks" => items.push(item("task", CompletionItemKind::KEYWORD, "")),
            ":expect" => {
                for k in crate::syntax::EXPECTATION_KINDS {
                    items.push(item(k, CompletionItemKind::KEYWORD, ""));
                }
            }
            "" => {
                for k in ["domain", "model", "scenario"] {
                    items.push(item(k, CompletionItemKind::KEYWORD, ""));
                }
            }
            _ => {
                if head(1) == "rule" && key == ":action" {
                    if let Some(File::Model(m)) = a.file.as_ref() {
                        for x in &m.actions {
                            items.push(item(&x.name.node, CompletionItemKind::METHOD, "action"));
                        }
                    }
                } else {
                    items.push(item("and", CompletionItemKind::KEYWORD, ""));
                    items.push(item("not", CompletionItemKind::KEYWORD, ""));
                    state_symbols(&mut items);
                }
            }
        }
    } else {
        let object_form = head(1) == ":objects";
        match key.as_str() {
            ":from" => names(&|s| s.configs.iter().map(|c| c.name.node.clone()).collect())
                .iter()
                .for_each(|n| items.push(item(n, CompletionItemKind::CONSTANT, "config"))),
            ":task" => names(&|s| s.tasks.iter().map(|c| c.name.node.clone()).collect())
                .iter()
                .for_each(|n| items.push(item(n, CompletionItemKind::EVENT, "task"))),
            ":object" | ":blocks" => {
                names(&|s| s.objects.iter().map(|c| c.name.node.clone()).collect())
                    .iter()
                    .for_each(|n| items.push(item(n, CompletionItemKind::VARIABLE, "object")))
            }
            ":model" if object_form => {
                names(&|s| s.models.iter().map(|c| c.name.node.clone()).collect())
                    .iter()
                    .for_each(|n| items.push(item(n, CompletionItemKind::MODULE, "model")))
            }
            ":link" | ":joint" if object_form => {
                // The URDF names of the model this object names.
                let form_start = before.rfind('(').unwrap_or(0);
                let form_text = &text[form_start..at];
                let model = form_text
                    .split(":model")
                    .nth(1)
                    .and_then(|r| r.split_whitespace().next())
                    .unwrap_or_default();
                if let Some(s) = scenario
                    && let Some((_, _, robot)) = urdf_of(doc, s, model)
                {
                    if key == ":link" {
                        for l in &robot.links {
                            items.push(item(&l.name, CompletionItemKind::FIELD, "link"));
                        }
                    } else {
                        for j in &robot.joints {
                            items.push(item(&j.name, CompletionItemKind::FIELD, &joint_text(j)));
                        }
                    }
                }
            }
            ":template" => {
                if let Some(d) = &domain {
                    for t in &d.domain.actions {
                        items.push(item(
                            &t.name.node,
                            CompletionItemKind::METHOD,
                            "action template",
                        ));
                    }
                }
            }
            _ if object_form && !head(0).is_empty() && key.is_empty() => state_symbols(&mut items),
            _ => {
                // Inside an atom: its arguments are objects (or the rule's variables).
                let in_atom = !head(0).is_empty()
                    && !head(0).starts_with(':')
                    && !matches!(head(0), "and" | "not");
                if in_atom && let Some(s) = scenario {
                    for o in &s.objects {
                        items.push(item(&o.name.node, CompletionItemKind::VARIABLE, &o.ty.node));
                    }
                } else if !in_atom {
                    state_symbols(&mut items);
                }
            }
        }
    }
    let mut seen = std::collections::HashSet::new();
    items.retain(|i| i.label.starts_with(prefix) && seen.insert(i.label.clone()));
    items
}

// ---------------------------------------------------------------------------------------
// Rename
// ---------------------------------------------------------------------------------------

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

fn prepare_rename(ws: &Workspace, p: TextDocumentPositionParams) -> Option<PrepareRenameResponse> {
    let (doc, at) = doc_at(ws, &p)?;
    let a = ws.analysis(doc);
    let occ = a.index.at(at).filter(|o| renamable(&o.sym))?;
    Some(PrepareRenameResponse::Range(doc.range(occ.span)))
}

/// Whether `s` is a name the grammar reads as one.
fn valid_name(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-'))
        && !matches!(s, "and" | "not" | "noise")
}

fn rename(ws: &Workspace, p: RenameParams) -> Result<Option<WorkspaceEdit>, Failure> {
    let Some((doc, at)) = doc_at(ws, &p.text_document_position) else {
        return Ok(None);
    };
    if !valid_name(&p.new_name) {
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

// ---------------------------------------------------------------------------------------
// Code actions
// ---------------------------------------------------------------------------------------

fn code_actions(ws: &Workspace, p: CodeActionParams) -> Vec<CodeActionOrCommand> {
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

fn slice(text: &str, span: Span) -> &str {
    text.get(span.start..span.end.min(text.len()))
        .unwrap_or_default()
}

// ---------------------------------------------------------------------------------------
// Formatting
// ---------------------------------------------------------------------------------------

fn formatting(ws: &Workspace, p: DocumentFormattingParams) -> Result<Vec<TextEdit>, Failure> {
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
