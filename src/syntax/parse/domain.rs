//! Domain files: types, predicate declarations and action templates.

use pest::iterators::Pair;

use super::builder::{Builder, Form, Pending, children, comment, ident, span_of, variable};
use super::grammar::Rule as G;
use crate::syntax::ast::{ActionDecl, Comments, Domain, Ident, PredicateDecl};
use crate::syntax::span::Loc;

impl Builder {
    pub(super) fn domain(&mut self, pair: Pair<'_, G>, comments: Comments) -> Domain {
        let form = Form::of(pair);
        let mut d = Domain {
            name: form.name,
            types: Vec::new(),
            predicates: Vec::new(),
            actions: Vec::new(),
            comments,
            loc: form.loc,
        };
        let mut pending = Pending::new();
        for (leading, item) in form.children {
            pending.extend(leading);
            match item.as_rule() {
                G::types => {
                    for t in children(item) {
                        match t.as_rule() {
                            G::COMMENT => pending.push(comment(&t)),
                            _ => d.types.push(ident(&t)),
                        }
                    }
                }
                G::predicates => {
                    for p in children(item) {
                        match p.as_rule() {
                            G::COMMENT => pending.push(comment(&p)),
                            _ => {
                                let (name, params, loc) = signature(p);
                                d.predicates.push(PredicateDecl {
                                    name,
                                    params,
                                    comments: self.attach(&mut pending),
                                    loc,
                                });
                            }
                        }
                    }
                }
                G::action_decl => {
                    let (name, params, loc) = signature(item);
                    d.actions.push(ActionDecl {
                        name,
                        params,
                        comments: self.attach(&mut pending),
                        loc,
                    });
                }
                _ => {}
            }
        }
        d
    }
}

/// `(NAME ?param...)`: a predicate or an action template.
fn signature(pair: Pair<'_, G>) -> (Ident, Vec<Ident>, Loc) {
    let loc = Loc(span_of(&pair));
    let mut name = Ident::default();
    let mut params = Vec::new();
    for p in children(pair) {
        match p.as_rule() {
            G::name => name = ident(&p),
            G::variable => params.push(variable(&p)),
            _ => {}
        }
    }
    (name, params, loc)
}
