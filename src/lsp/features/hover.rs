//! `textDocument/hover`: what a name means, from its declaration, its comments, the
//! learned model or the URDF file.

use lsp_types::{Hover, HoverContents, HoverParams, MarkupContent, MarkupKind};

use super::context::{doc_at, file_model, file_scenario, joint_text, resolve, slice, urdf_of};
use crate::lsp::document::Document;
use crate::lsp::index::Sym;
use crate::lsp::workspace::Workspace;
use crate::syntax::ast::{Domain, Model, OutcomeEffect, Scenario};
use crate::syntax::print_conjunction;

pub(super) fn hover(ws: &Workspace, p: HoverParams) -> Option<Hover> {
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
