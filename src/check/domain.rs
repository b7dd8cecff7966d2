//! Domain checks: every symbol declared once, parameters distinct.

use super::checker::Checker;
use crate::syntax::Problem;
use crate::syntax::ast::{Domain, Ident};

impl Checker {
    pub(super) fn domain(&mut self, d: &Domain) {
        let symbols = d.types.iter().chain(d.predicates.iter().map(|p| &p.name));
        self.unique("state symbol", symbols);
        self.unique("action", d.actions.iter().map(|a| &a.name));
        for (name, params) in d
            .predicates
            .iter()
            .map(|p| (&p.name, &p.params))
            .chain(d.actions.iter().map(|a| (&a.name, &a.params)))
        {
            self.distinct_params(name, params);
        }
    }

    fn distinct_params(&mut self, owner: &Ident, params: &[Ident]) {
        for (i, p) in params.iter().enumerate() {
            if params[..i].iter().any(|q| q.node == p.node) {
                self.report(
                    Problem::error(
                        "capel::check::duplicate",
                        format!("`{}` has two parameters named `?{}`", owner.node, p.node),
                        p.span,
                    )
                    .label("repeated parameter")
                    .help("give every parameter its own name"),
                );
            }
        }
    }
}
