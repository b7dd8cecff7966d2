//! `textDocument/completion`: the words that fit where the cursor is, from the forms
//! open around it.

use lsp_types::{CompletionItem, CompletionItemKind, CompletionParams};

use super::context::{doc_at, file_scenario, joint_text, urdf_of};
use crate::lsp::document::Document;
use crate::lsp::workspace::{DomainSource, Workspace};
use crate::syntax::ast::{File, Scenario};
use crate::syntax::property_keys;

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

/// Where completion was asked for: the word begun before the cursor, the forms open
/// around it and what the file and its domain declare.
struct Cursor<'a> {
    doc: &'a Document,
    text: &'a str,
    at: usize,
    /// The text before the word, without trailing blanks.
    before: &'a str,
    /// Whether the word follows a `(`.
    after_paren: bool,
    forms: Vec<(String, Option<String>)>,
    /// The last `:key` of the innermost form.
    key: String,
    file: Option<&'a File>,
    scenario: Option<&'a Scenario>,
    domain: Option<DomainSource>,
}

impl Cursor<'_> {
    /// The word that opens the `n`-th open form from the innermost (`""` past the top).
    fn head(&self, n: usize) -> &str {
        self.forms
            .iter()
            .rev()
            .nth(n)
            .map(|f| f.0.as_str())
            .unwrap_or("")
    }

    /// Names the scenario declares (none in other files).
    fn names(&self, f: &dyn Fn(&Scenario) -> Vec<String>) -> Vec<String> {
        self.scenario.map(f).unwrap_or_default()
    }

    /// The domain's types and predicates.
    fn state_symbols(&self, items: &mut Vec<CompletionItem>) {
        if let Some(d) = &self.domain {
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
    }
}

fn item(label: &str, kind: CompletionItemKind, detail: &str) -> CompletionItem {
    CompletionItem {
        label: label.to_string(),
        kind: Some(kind),
        detail: (!detail.is_empty()).then(|| detail.to_string()),
        ..CompletionItem::default()
    }
}

pub(super) fn completion(ws: &Workspace, p: CompletionParams) -> Vec<CompletionItem> {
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
    let forms = open_forms(text, start);
    let a = ws.analysis(doc);
    let c = Cursor {
        doc,
        text,
        at,
        before,
        after_paren: before.ends_with('('),
        key: forms.last().and_then(|f| f.1.clone()).unwrap_or_default(),
        forms,
        file: a.file.as_ref(),
        scenario: a.file.as_ref().and_then(file_scenario),
        domain: ws.domain_of(doc),
    };
    let mut items: Vec<CompletionItem> = Vec::new();
    if prefix.starts_with(':') {
        properties(&c, &mut items);
    } else if c.after_paren {
        form_heads(&c, &mut items);
    } else {
        values(&c, &mut items);
    }
    let mut seen = std::collections::HashSet::new();
    items.retain(|i| i.label.starts_with(prefix) && seen.insert(i.label.clone()));
    items
}

/// Properties and sections of the form the cursor is in.
fn properties(c: &Cursor<'_>, items: &mut Vec<CompletionItem>) {
    let form = match (c.head(0), c.head(1)) {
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
    let form = if c.after_paren {
        // `(:` opens a section of the enclosing form.
        c.head(0)
    } else {
        form
    };
    let form = if c.head(0) == "action" && c.head(1) != "model" && !c.after_paren {
        "action"
    } else {
        form
    };
    for k in property_keys(form) {
        items.push(item(k, CompletionItemKind::KEYWORD, ""));
    }
}

/// After `(`: the forms that open there.
fn form_heads(c: &Cursor<'_>, items: &mut Vec<CompletionItem>) {
    match c.head(1) {
        "model" => items.push(item("action", CompletionItemKind::KEYWORD, "")),
        "action" if c.head(2) == "model" => {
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
            if c.head(1) == "rule" && c.key == ":action" {
                if let Some(File::Model(m)) = c.file {
                    for x in &m.actions {
                        items.push(item(&x.name.node, CompletionItemKind::METHOD, "action"));
                    }
                }
            } else {
                items.push(item("and", CompletionItemKind::KEYWORD, ""));
                items.push(item("not", CompletionItemKind::KEYWORD, ""));
                c.state_symbols(items);
            }
        }
    }
}

/// A property's value: the scenario's names, URDF names, templates, symbols or objects.
fn values(c: &Cursor<'_>, items: &mut Vec<CompletionItem>) {
    let object_form = c.head(1) == ":objects";
    match c.key.as_str() {
        ":from" => c
            .names(&|s| s.configs.iter().map(|c| c.name.node.clone()).collect())
            .iter()
            .for_each(|n| items.push(item(n, CompletionItemKind::CONSTANT, "config"))),
        ":task" => c
            .names(&|s| s.tasks.iter().map(|c| c.name.node.clone()).collect())
            .iter()
            .for_each(|n| items.push(item(n, CompletionItemKind::EVENT, "task"))),
        ":object" | ":blocks" => c
            .names(&|s| s.objects.iter().map(|c| c.name.node.clone()).collect())
            .iter()
            .for_each(|n| items.push(item(n, CompletionItemKind::VARIABLE, "object"))),
        ":model" if object_form => c
            .names(&|s| s.models.iter().map(|c| c.name.node.clone()).collect())
            .iter()
            .for_each(|n| items.push(item(n, CompletionItemKind::MODULE, "model"))),
        ":link" | ":joint" if object_form => {
            // The URDF names of the model this object names.
            let form_start = c.before.rfind('(').unwrap_or(0);
            let form_text = &c.text[form_start..c.at];
            let model = form_text
                .split(":model")
                .nth(1)
                .and_then(|r| r.split_whitespace().next())
                .unwrap_or_default();
            if let Some(s) = c.scenario
                && let Some((_, _, robot)) = urdf_of(c.doc, s, model)
            {
                if c.key == ":link" {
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
            if let Some(d) = &c.domain {
                for t in &d.domain.actions {
                    items.push(item(
                        &t.name.node,
                        CompletionItemKind::METHOD,
                        "action template",
                    ));
                }
            }
        }
        _ if object_form && !c.head(0).is_empty() && c.key.is_empty() => c.state_symbols(items),
        _ => {
            // Inside an atom: its arguments are objects (or the rule's variables).
            let in_atom = !c.head(0).is_empty()
                && !c.head(0).starts_with(':')
                && !matches!(c.head(0), "and" | "not");
            if in_atom && let Some(s) = c.scenario {
                for o in &s.objects {
                    items.push(item(&o.name.node, CompletionItemKind::VARIABLE, &o.ty.node));
                }
            } else if !in_atom {
                c.state_symbols(items);
            }
        }
    }
}
