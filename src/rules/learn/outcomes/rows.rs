//! The rows of one outcome induction (a rule's covered examples with the group of their
//! lifted change) and which rows an outcome explains ([`column`]): from the workspace's
//! per-literal bits when the rows are examples of one of its tables, else row by row.

use crate::logic::{Example, Lit, ObjId, outcome_explains};
use crate::rules::learn::bits::Bits;
use crate::rules::learn::workspace::Workspace;

/// A covered example: its weight and the group (distinct lifted change) it belongs to.
pub(super) struct Row<'e> {
    /// The example.
    pub ex: &'e Example,
    /// The objects the rule's variables name in it.
    pub sub: &'e [ObjId],
    /// Its weight.
    pub weight: f64,
    /// Its group, `None` for a change that does not lift or fell to the 64-outcome cap.
    pub group: Option<usize>,
    /// Whether the change is liftable: a change touching an object the rule does not
    /// bind is explained by no outcome, only by noise.
    pub liftable: bool,
}

/// The rows an outcome explains, by index, ascending.
pub(super) type Column = Vec<u32>;

/// Whether every literal of change `g` is one of outcome `o` (both sorted).
pub(super) fn part_of(g: &[Lit], o: &[Lit]) -> bool {
    g.iter().all(|l| o.binary_search(l).is_ok())
}

/// Rows that are the examples `examples` (the set `set`, ascending) of the workspace's
/// table `t`.
#[derive(Clone, Copy)]
pub(super) struct TableSource<'w, 'e> {
    /// The workspace.
    pub ws: &'w Workspace<'e>,
    /// The table.
    pub t: usize,
    /// The examples, ascending.
    pub examples: &'w [usize],
    /// The same examples as a set.
    pub set: &'w Bits,
}

/// Which rows an outcome explains: from the workspace's per-literal bits when the rows
/// are examples of one of its tables, else by [`outcome_explains`] per row.
pub(super) enum Explainer<'w, 'e> {
    Rows,
    Table(TableRows<'w, 'e>),
}

/// Rows of a [`TableSource`], with the examples of each group and the rows whose
/// change fell to the 64-outcome cap.
pub(super) struct TableRows<'w, 'e> {
    source: TableSource<'w, 'e>,
    by_group: Vec<Bits>,
    capped: Vec<u32>,
}

impl<'w, 'e> Explainer<'w, 'e> {
    /// The explainer of `rows` (in `groups` groups), from `source` when they are the
    /// examples of a workspace table.
    pub fn new(source: Option<TableSource<'w, 'e>>, rows: &[Row<'_>], groups: usize) -> Self {
        let Some(source) = source else {
            return Explainer::Rows;
        };
        let mut by_group = vec![Bits::zeros(source.ws.n()); groups];
        let mut capped = Vec::new();
        for (k, (r, &i)) in rows.iter().zip(source.examples).enumerate() {
            match r.group {
                Some(g) => by_group[g].set(i),
                None if r.liftable => capped.push(k as u32),
                None => {}
            }
        }
        Explainer::Table(TableRows {
            source,
            by_group,
            capped,
        })
    }
}

/// Which rows outcome `o` explains (`groups`: the distinct lifted changes, which rows'
/// `group` numbers). Only rows whose own change is part of `o` can be explained by it,
/// which the group test decides without touching the states.
pub(super) fn column(
    rows: &[Row<'_>],
    groups: &[Vec<Lit>],
    o: &[Lit],
    explainer: &Explainer<'_, '_>,
) -> Column {
    match explainer {
        Explainer::Rows => column_of_rows(rows, groups, o),
        Explainer::Table(table) => column_of_table(rows, groups, o, table),
    }
}

/// [`column`] row by row.
fn column_of_rows(rows: &[Row<'_>], groups: &[Vec<Lit>], o: &[Lit]) -> Column {
    let candidate: Vec<bool> = groups.iter().map(|g| part_of(g, o)).collect();
    let mut out = Vec::new();
    for (k, r) in rows.iter().enumerate() {
        let explained = match r.group {
            Some(g) if groups[g].as_slice() == o => true,
            Some(g) => candidate[g] && outcome_explains(o, r.ex, r.sub),
            None => r.liftable && outcome_explains(o, r.ex, r.sub),
        };
        if explained {
            out.push(k as u32);
        }
    }
    out
}

/// [`column`] from the workspace's bits.
fn column_of_table(
    rows: &[Row<'_>],
    groups: &[Vec<Lit>],
    o: &[Lit],
    table: &TableRows<'_, '_>,
) -> Column {
    let TableRows {
        source:
            TableSource {
                ws,
                t,
                examples,
                set,
            },
        by_group,
        capped,
    } = table;
    // [`outcome_explains`] literal by literal, as bit sets over the examples: a row
    // whose own change `g` is part of `o` is explained when every literal of `o` holds
    // afterwards as it says and none outside `g` changed (its own literals are its
    // changes, one each).
    let mut out = Bits::zeros(ws.n());
    let mut scratch = Bits::zeros(ws.n());
    ws.after_bits(*t, o, set, |after| {
        let mut ok = (*set).clone();
        for bits in after {
            ok.and_with(&bits.ok);
        }
        for (g, members) in groups.iter().zip(by_group) {
            if g.as_slice() == o {
                out.or_with(members);
            } else if part_of(g, o) {
                scratch.assign_and(&ok, members);
                for (l, bits) in o.iter().zip(after) {
                    if g.binary_search(l).is_err() {
                        scratch.and_not_with(&bits.changed);
                    }
                }
                out.or_with(&scratch);
            }
        }
    });
    // Changes dropped by the 64-outcome cap.
    for &k in capped {
        let r = &rows[k as usize];
        if outcome_explains(o, r.ex, r.sub) {
            out.set(examples[k as usize]);
        }
    }
    out.ranks_in(set)
}
