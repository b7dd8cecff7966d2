//! The property engine: `:key value` pairs of an item, read by key with typed access.
//!
//! A builder takes the keys it knows from [`Props`], each through a `p_*` reader that
//! reports a missing or ill-shaped value; whatever is left is an unknown property.

use pest::iterators::Pair;

use super::builder::{Builder, children, ident, span_of};
use super::grammar::Rule as G;
use crate::syntax::ast::{Atom, Conjunction, Ident};
use crate::syntax::diagnostics::Problem;
use crate::syntax::real::Real;
use crate::syntax::span::{Loc, Span, Spanned};

/// A property value as written, before it is given a type.
#[derive(Clone, Debug)]
pub(super) enum Value {
    Int(u64),
    Num(f64),
    Str(String),
    Vec3([f64; 3]),
    Formula(Conjunction),
    List(Vec<Spanned<Value>>),
    Name(String),
}

impl Value {
    fn describe(&self) -> &'static str {
        match self {
            Value::Int(_) => "a whole number",
            Value::Num(_) => "a number",
            Value::Str(_) => "a string",
            Value::Vec3(_) => "three numbers",
            Value::Formula(_) => "a formula",
            Value::List(_) => "a list",
            Value::Name(_) => "a name",
        }
    }
}

/// `:key value` pairs of one item, taken one by one; leftovers are reported as unknown.
pub(super) struct Props {
    /// What the properties belong to, for messages: "a rule", "an object".
    owner: &'static str,
    /// The keys `owner` takes, listed in the help for an unknown one.
    pub known: &'static [&'static str],
    items: Vec<(Spanned<String>, Option<Spanned<Value>>)>,
}

/// The largest magnitude a real may have: the printer's rounding (`x * 10^4`) must
/// stay finite, so `fmt` never writes `inf`.
const MAX_REAL: f64 = 1e300;

/// The item a required property belongs to: "object `o3`", "the lock of `o2`".
#[derive(Clone, Copy)]
pub(super) struct Owner<'a> {
    what: &'static str,
    name: &'a Ident,
}

impl<'a> Owner<'a> {
    pub fn new(what: &'static str, name: &'a Ident) -> Self {
        Owner { what, name }
    }
}

/// An item `(HEAD... :key value...)` being built: where it is and its head tokens.
pub(super) struct Item<'a> {
    pub loc: Loc,
    heads: Vec<Pair<'a, G>>,
}

impl<'a> Item<'a> {
    /// The `i`-th head token, if written.
    pub fn head(&self, i: usize) -> Option<&Pair<'a, G>> {
        self.heads.get(i)
    }

    /// The `i`-th head token as a name (empty when missing).
    pub fn name(&self, i: usize) -> Ident {
        self.head(i).map(ident).unwrap_or_default()
    }
}

impl Builder {
    /// Builds one item `(HEAD... :key value...)`: `build` takes the properties it knows
    /// from `props`, then those left over are reported as unknown to `owner`, whose
    /// `keys` the help lists.
    pub(super) fn item<'a, T>(
        &mut self,
        pair: Pair<'a, G>,
        owner: &'static str,
        keys: &'static [&'static str],
        build: impl FnOnce(&mut Self, &Item<'a>, &mut Props) -> T,
    ) -> T {
        let loc = Loc(span_of(&pair));
        let (props, heads): (Vec<_>, Vec<_>) = children(pair)
            .filter(|p| p.as_rule() != G::COMMENT)
            .partition(|p| p.as_rule() == G::property);
        let mut props = self.props(owner, keys, props.into_iter());
        let value = build(self, &Item { loc, heads }, &mut props);
        props.finish(self);
        value
    }

    /// Reads a property `owner` must have with `read`. A missing one is reported here;
    /// one given with a bad value only by `read`, so one mistake makes one report.
    pub(super) fn need<T>(
        &mut self,
        props: &mut Props,
        key: &str,
        owner: Owner<'_>,
        example: &str,
        read: impl FnOnce(&mut Self, &mut Props, &str) -> Option<T>,
    ) -> Option<T> {
        let given = props.items.iter().any(|(k, _)| k.node == key);
        let value = read(self, props, key);
        if !given {
            self.problem(
                Problem::error(
                    "capel::syntax::missing-property",
                    format!("{} `{}` has no `{key}`", owner.what, owner.name.node),
                    owner.name.span,
                )
                .label(format!("needs `{key}`"))
                .help(format!("add `{key} {example}`")),
            );
        }
        value
    }

    pub(super) fn real(&mut self, pair: &Pair<'_, G>) -> f64 {
        match pair.as_str().parse::<f64>() {
            Ok(x) if x.abs() <= MAX_REAL => x,
            _ => {
                self.problem(
                    Problem::error(
                        "capel::syntax::number",
                        format!("`{}` is out of range", pair.as_str()),
                        span_of(pair),
                    )
                    .label("too large")
                    .help("use a number between -1e300 and 1e300"),
                );
                0.0
            }
        }
    }

    fn value(&mut self, pair: Pair<'_, G>) -> Spanned<Value> {
        let span = span_of(&pair);
        let v = match pair.as_rule() {
            G::integer => match pair.as_str().parse::<u64>() {
                Ok(n) => Value::Int(n),
                Err(_) => Value::Num(self.real(&pair)),
            },
            G::number => Value::Num(self.real(&pair)),
            G::string => Value::Str(
                pair.clone()
                    .into_inner()
                    .next()
                    .map(|p| p.as_str().to_string())
                    .unwrap_or_default(),
            ),
            G::vector3 => {
                let xs: Vec<f64> = children(pair)
                    .filter(|p| p.as_rule() == G::number)
                    .map(|p| self.real(&p))
                    .collect();
                match xs.as_slice() {
                    &[x, y, z] => Value::Vec3([x, y, z]),
                    // INVARIANT: the grammar's `vector3` holds exactly three numbers.
                    _ => Value::List(Vec::new()),
                }
            }
            G::formula => Value::Formula(self.formula(pair)),
            G::list => Value::List(
                children(pair)
                    .filter(|p| p.as_rule() != G::COMMENT)
                    .map(|p| self.value(p))
                    .collect(),
            ),
            _ => Value::Name(pair.as_str().to_string()),
        };
        Spanned::new(v, span)
    }

    pub(super) fn props<'a>(
        &mut self,
        owner: &'static str,
        known: &'static [&'static str],
        pairs: impl Iterator<Item = Pair<'a, G>>,
    ) -> Props {
        let mut items: Vec<(Spanned<String>, Option<Spanned<Value>>)> = Vec::new();
        for pair in pairs {
            let mut inner = pair.into_inner();
            let Some(key) = inner.next() else { continue };
            let key = ident(&key);
            let value = inner
                .find(|p| p.as_rule() != G::COMMENT)
                .map(|v| self.value(v));
            if let Some((first, _)) = items.iter().find(|(k, _)| k.node == key.node) {
                let first = first.span;
                self.problem(
                    Problem::error(
                        "capel::syntax::duplicate-property",
                        format!("`{}` is given twice", key.node),
                        key.span,
                    )
                    .label("given again here")
                    .help(format!(
                        "remove one of the two; the first is at byte {}",
                        first.start
                    )),
                );
                continue;
            }
            items.push((key, value));
        }
        Props {
            owner,
            known,
            items,
        }
    }
}

impl Props {
    /// Drops every property unread, for an item that is reported as a whole.
    pub(super) fn discard(&mut self) {
        self.items.clear();
    }

    /// Where the value of `key` is written (the key itself when it has none).
    pub(super) fn value_span(&self, key: &str) -> Option<Span> {
        let (k, v) = self.items.iter().find(|(k, _)| k.node == key)?;
        Some(v.as_ref().map_or(k.span, |v| v.span))
    }

    fn take(&mut self, key: &str) -> Option<(Spanned<String>, Option<Spanned<Value>>)> {
        let i = self.items.iter().position(|(k, _)| k.node == key)?;
        Some(self.items.remove(i))
    }

    /// Reports the properties nobody asked for.
    pub(super) fn finish(self, b: &mut Builder) {
        for (key, _) in self.items {
            b.problem(
                Problem::error(
                    "capel::syntax::unknown-property",
                    format!("unknown property `{}` on {}", key.node, self.owner),
                    key.span,
                )
                .label("not a property of this")
                .help(format!("{} takes {}", self.owner, self.known.join(", ")))
                .replace_with(crate::syntax::nearest::closest(&key.node, self.known)),
            );
        }
    }
}

/// Typed access to property values; each reports a wrong shape as a problem.
impl Builder {
    fn expect_value(
        &mut self,
        key: &Spanned<String>,
        value: Option<Spanned<Value>>,
        what: &str,
    ) -> Option<Spanned<Value>> {
        if value.is_none() {
            self.problem(
                Problem::error(
                    "capel::syntax::missing-value",
                    format!("`{}` needs a value", key.node),
                    key.span,
                )
                .label(format!("expected {what} after this"))
                .help(format!("write `{} VALUE` with {what}", key.node)),
            );
        }
        value
    }

    fn wrong(&mut self, key: &Spanned<String>, value: &Spanned<Value>, what: &str) {
        self.problem(
            Problem::error(
                "capel::syntax::value",
                format!("`{}` takes {what}, not {}", key.node, value.node.describe()),
                value.span,
            )
            .label(format!("expected {what}"))
            .help(format!("write `{} {}`", key.node, example_of(what))),
        );
    }

    /// Takes `key` and reads its value with `read`, which gives `None` for a value that
    /// is not `what`; a missing or ill-shaped value is reported.
    fn p_as<T>(
        &mut self,
        props: &mut Props,
        key: &str,
        what: &str,
        read: impl FnOnce(&mut Self, &Spanned<String>, Spanned<Value>) -> Result<T, Spanned<Value>>,
    ) -> Option<T> {
        let (k, v) = props.take(key)?;
        let v = self.expect_value(&k, v, what)?;
        match read(self, &k, v) {
            Ok(t) => Some(t),
            Err(v) => {
                self.wrong(&k, &v, what);
                None
            }
        }
    }

    pub(super) fn p_name(&mut self, props: &mut Props, key: &str) -> Option<Ident> {
        self.p_as(props, key, "a name", |_, _, v| match v.node {
            Value::Name(n) => Ok(Spanned::new(n, v.span)),
            _ => Err(v),
        })
    }

    pub(super) fn p_string(&mut self, props: &mut Props, key: &str) -> Option<Spanned<String>> {
        self.p_as(props, key, "a string", |_, _, v| match v.node {
            Value::Str(s) => Ok(Spanned::new(s, v.span)),
            _ => Err(v),
        })
    }

    pub(super) fn p_int(&mut self, props: &mut Props, key: &str) -> Option<Spanned<u64>> {
        self.p_as(props, key, "a whole number", |_, _, v| match v.node {
            Value::Int(n) => Ok(Spanned::new(n, v.span)),
            _ => Err(v),
        })
    }

    pub(super) fn p_real(&mut self, props: &mut Props, key: &str) -> Option<Spanned<Real>> {
        let (k, v) = props.take(key)?;
        let v = self.expect_value(&k, v, "a number")?;
        self.as_real(&k, &v).map(|x| Spanned::new(Real(x), v.span))
    }

    pub(super) fn as_real(&mut self, k: &Spanned<String>, v: &Spanned<Value>) -> Option<f64> {
        match &v.node {
            Value::Int(n) => Some(*n as f64),
            Value::Num(x) => Some(*x),
            _ => {
                self.wrong(k, v, "a number");
                None
            }
        }
    }

    pub(super) fn p_vec3(&mut self, props: &mut Props, key: &str) -> Option<Spanned<[Real; 3]>> {
        let (k, v) = props.take(key)?;
        let v = self.expect_value(&k, v, "three numbers")?;
        self.as_vec3(&k, &v)
    }

    pub(super) fn as_vec3(
        &mut self,
        k: &Spanned<String>,
        v: &Spanned<Value>,
    ) -> Option<Spanned<[Real; 3]>> {
        match &v.node {
            Value::Vec3([x, y, z]) => Some(Spanned::new([Real(*x), Real(*y), Real(*z)], v.span)),
            _ => {
                self.wrong(k, v, "three numbers");
                None
            }
        }
    }

    pub(super) fn p_flag(&mut self, props: &mut Props, key: &str) -> bool {
        match props.take(key) {
            None => false,
            Some((_, None)) => true,
            Some((k, Some(v))) => {
                self.problem(
                    Problem::error(
                        "capel::syntax::value",
                        format!("`{}` is a flag and takes no value", k.node),
                        v.span,
                    )
                    .label("remove this")
                    .help(format!("write just `{}`", k.node)),
                );
                true
            }
        }
    }

    pub(super) fn p_formula(&mut self, props: &mut Props, key: &str) -> Option<Conjunction> {
        self.p_as(props, key, "a formula", |_, _, v| match v.node {
            Value::Formula(c) => Ok(c),
            _ => Err(v),
        })
    }

    /// A list value, each element given to `each`.
    pub(super) fn p_list<T>(
        &mut self,
        props: &mut Props,
        key: &str,
        what: &str,
        mut each: impl FnMut(&mut Self, &Spanned<String>, Spanned<Value>) -> Option<T>,
    ) -> Option<Vec<T>> {
        self.p_as(props, key, what, |b, k, v| {
            let elems = match v.node {
                Value::List(elems) => elems,
                // `(o2 o3)` parses as an atom; a one-element list `((o2 0.0))` as a list.
                Value::Formula(c) if c.literals.len() == 1 && c.literals[0].positive => {
                    atom_as_list(&c.literals[0].atom)
                }
                _ => return Err(v),
            };
            Ok(elems.into_iter().filter_map(|e| each(b, k, e)).collect())
        })
    }

    /// `(name NUMBER)` or `(name (x y z))` inside a list.
    pub(super) fn pair_elem(
        &mut self,
        k: &Spanned<String>,
        e: Spanned<Value>,
        what: &str,
    ) -> Option<(Ident, Spanned<Value>)> {
        let elems = match &e.node {
            Value::List(elems) if elems.len() == 2 => elems.clone(),
            Value::Formula(c) if c.literals.len() == 1 => atom_as_list(&c.literals[0].atom),
            _ => Vec::new(),
        };
        match elems.as_slice() {
            [
                Spanned {
                    node: Value::Name(n),
                    span,
                },
                v,
            ] => Some((Spanned::new(n.clone(), *span), v.clone())),
            _ => {
                self.wrong(k, &e, what);
                None
            }
        }
    }
}

fn atom_as_list(atom: &Atom) -> Vec<Spanned<Value>> {
    let mut v = vec![Spanned::new(
        Value::Name(atom.predicate.node.clone()),
        atom.predicate.span,
    )];
    v.extend(
        atom.args
            .iter()
            .map(|t| Spanned::new(Value::Name(t.ident().node.clone()), t.ident().span)),
    );
    v
}

fn example_of(what: &str) -> &'static str {
    match what {
        "a name" => "some-name",
        "a string" => "\"path/to/file\"",
        "a whole number" => "5",
        "a number" => "0.5",
        "three numbers" => "(0.0 0.0 1.0)",
        "a formula" => "(and (jointOpen o2))",
        "joint positions" => "((o2 0.0) (o3 -0.5))",
        "positions" => "((o4 (0.5 0.0 0.15)))",
        "two corners" => "((0.3 -0.2 0.0) (0.8 0.2 0.5))",
        _ => "VALUE",
    }
}
