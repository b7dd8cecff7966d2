//! Step one: text -> pest pairs -> spanned AST. The only module that touches pest.
//!
//! Syntax errors come from pest (one per file: pest stops at the first); errors found
//! while building the AST (unknown or repeated properties, values of the wrong shape,
//! missing clauses) are all collected and reported together.

use pest::Parser as _;
use pest::iterators::Pair;

use super::ast::*;
use super::diagnostics::{Diagnostics, Problem, Source, source};
use super::real::Real;
use super::span::{Loc, Span, Spanned};

#[derive(pest_derive::Parser)]
#[grammar = "../grammar/capel.pest"]
struct CapelParser;

/// Parses one file of any kind. `path` names the file in diagnostics.
pub fn parse_file(text: &str, path: &str) -> Result<File, Diagnostics> {
    let src = source(path, text);
    let mut pairs = match CapelParser::parse(Rule::file, text) {
        Ok(pairs) => pairs,
        Err(_) => return Err(syntax_error(detailed_error(Rule::file, text), &src).into()),
    };
    let mut b = Builder {
        src: src.clone(),
        problems: Vec::new(),
    };
    let mut file = None;
    let mut comments = Vec::new();
    if let Some(file_pair) = pairs.next() {
        for item in file_pair.into_inner() {
            match item.as_rule() {
                Rule::COMMENT => comments.push(comment_text(&item)),
                Rule::domain => file = Some(File::Domain(b.domain(item, take(&mut comments)))),
                Rule::model => file = Some(File::Model(b.model(item, take(&mut comments)))),
                Rule::scenario => {
                    file = Some(File::Scenario(b.scenario(item, take(&mut comments))))
                }
                _ => {}
            }
        }
    }
    let diagnostics = Diagnostics::new(b.problems);
    match file {
        Some(file) => diagnostics.into_result(file),
        None => Err(
            Problem::error("capel::syntax", "empty file", Span::default())
                .in_source(&src)
                .into(),
        ),
    }
}

/// Parses a file that must be a domain.
pub fn parse_domain(text: &str, path: &str) -> Result<Domain, Diagnostics> {
    match parse_file(text, path)? {
        File::Domain(d) => Ok(d),
        other => Err(wrong_kind(&other, "domain", text, path)),
    }
}

/// Parses a file that must be a model (rule file).
pub fn parse_model(text: &str, path: &str) -> Result<Model, Diagnostics> {
    match parse_file(text, path)? {
        File::Model(m) => Ok(m),
        other => Err(wrong_kind(&other, "model", text, path)),
    }
}

/// Parses a file that must be a scenario.
pub fn parse_scenario(text: &str, path: &str) -> Result<Scenario, Diagnostics> {
    match parse_file(text, path)? {
        File::Scenario(s) => Ok(s),
        other => Err(wrong_kind(&other, "scenario", text, path)),
    }
}

/// Parses a goal or condition: a conjunction or a single literal, e.g. from `--goal`.
pub fn parse_formula(text: &str, path: &str) -> Result<Conjunction, Diagnostics> {
    let src = source(path, text);
    let mut pairs = match CapelParser::parse(Rule::formula_input, text) {
        Ok(pairs) => pairs,
        Err(_) => return Err(syntax_error(detailed_error(Rule::formula_input, text), &src).into()),
    };
    let mut b = Builder {
        src,
        problems: Vec::new(),
    };
    let formula = pairs
        .next()
        .and_then(|p| p.into_inner().find(|p| p.as_rule() == Rule::formula));
    let conj = formula.map(|f| b.formula(f)).unwrap_or_default();
    Diagnostics::new(b.problems).into_result(conj)
}

fn wrong_kind(file: &File, expected: &str, text: &str, path: &str) -> Diagnostics {
    let src = source(path, text);
    Problem::error(
        "capel::syntax::kind",
        format!("expected a {expected} file, found a {} file", file.kind()),
        file.name().span,
    )
    .label(format!("this is a {}", file.kind()))
    .help(format!("pass a file that starts with `({expected} ...`"))
    .in_source(&src)
    .into()
}

fn take<T>(v: &mut Vec<T>) -> Vec<T> {
    std::mem::take(v)
}

fn comment_text(pair: &Pair<'_, Rule>) -> String {
    let text = pair
        .clone()
        .into_inner()
        .next()
        .map(|p| p.as_str())
        .unwrap_or("");
    text.strip_prefix(' ')
        .unwrap_or(text)
        .trim_end()
        .to_string()
}

/// A readable name for a grammar rule in "expected ..." messages.
fn token_name(r: Rule) -> String {
    let fixed = match r {
        Rule::name => "a name",
        Rule::variable => "a variable (`?x`)",
        Rule::number => "a number",
        Rule::integer => "a whole number",
        Rule::string | Rule::string_body => "a quoted string",
        Rule::keyword | Rule::property => "a `:keyword`",
        Rule::vector3 => "three numbers `(x y z)`",
        Rule::atom => "an atom `(pred ...)`",
        Rule::negation => "`(not ...)`",
        Rule::literal => "a literal",
        Rule::conjunction => "`(and ...)`",
        Rule::formula => "a formula",
        Rule::noise => "`noise`",
        Rule::outcome => "an outcome `(p CHANGES)`",
        Rule::deictic_ref => "a deictic reference `(?y RESTRICTION)`",
        Rule::rule => "`(rule ...)`",
        Rule::default_rule => "`(default ...)`",
        Rule::learned_action => "`(action ...)`",
        Rule::predicate_decl => "a predicate `(name ?arg ...)`",
        Rule::types => "`(:types ...)`",
        Rule::predicates => "`(:predicates ...)`",
        Rule::action_decl => "`(:action ...)`",
        Rule::domain => "`(domain ...)`",
        Rule::model => "`(model ...)`",
        Rule::scenario => "`(scenario ...)`",
        Rule::list => "a list `( ... )`",
        Rule::EOI => "end of file",
        Rule::action_clause => "`:action`",
        Rule::deictic_clause => "`:deictic`",
        Rule::context_clause => "`:context`",
        Rule::outcomes_clause => "`:outcomes`",
        Rule::model_instance => "a model `(name \"file.urdf\" ...)`",
        Rule::object_decl => "an object `(name type ...)`",
        _ => "",
    };
    if !fixed.is_empty() {
        return fixed.to_string();
    }
    let raw = format!("{r:?}");
    match raw.strip_prefix("kw_") {
        Some("action_key") => "`:action`".to_string(),
        Some(word) => {
            let sections = [
                "types",
                "predicates",
                "deictic",
                "context",
                "outcomes",
                "models",
                "objects",
                "relations",
                "locks",
                "blocks",
                "configs",
                "collect",
                "tasks",
                "expect",
            ];
            if sections.contains(&word) {
                format!("`:{word}`")
            } else {
                format!("`{word}`")
            }
        }
        None => format!("`{}`", raw.replace('_', " ")),
    }
}

/// Parses again with pest's error detail on, which also records the literal tokens
/// (`)`, `:action`) that were expected. It costs time, so only failing inputs pay it.
fn detailed_error(start: Rule, text: &str) -> pest::error::Error<Rule> {
    pest::set_error_detail(true);
    let result = CapelParser::parse(start, text);
    pest::set_error_detail(false);
    match result {
        Err(e) => e,
        // INVARIANT: the same input failed a moment ago; report a generic error if not.
        Ok(_) => pest::error::Error::new_from_pos(
            pest::error::ErrorVariant::CustomError {
                message: "syntax error".to_string(),
            },
            pest::Position::from_start(text),
        ),
    }
}

fn syntax_error(e: pest::error::Error<Rule>, src: &Source) -> Problem {
    let literals: Vec<String> = e
        .parse_attempts()
        .map(|a| {
            a.expected_tokens()
                .into_iter()
                .map(|t| t.to_string())
                // Parentheses and `:keywords`; words and number pieces are named by rules.
                .filter(|t| t == "(" || t == ")" || (t.starts_with(':') && t.len() > 1))
                .map(|t| format!("`{t}`"))
                .collect()
        })
        .unwrap_or_default();
    let span = match e.location {
        pest::error::InputLocation::Pos(p) => Span::new(p, p),
        pest::error::InputLocation::Span((a, b)) => Span::new(a, b),
    };
    let text = src.inner();
    // Point at the whole offending token, not just its first byte.
    let end = text[span.start.min(text.len())..]
        .char_indices()
        .find(|&(i, c)| c.is_whitespace() || (i > 0 && (c == '(' || c == ')')))
        .map(|(i, c)| span.start + if i == 0 { c.len_utf8() } else { i })
        .unwrap_or(text.len());
    let span = Span::new(
        span.start.min(text.len()),
        end.max(span.start).min(text.len()),
    );
    let found = if span.start >= text.len() {
        "end of file".to_string()
    } else {
        format!("`{}`", &text[span.start..span.end])
    };
    match e.variant {
        pest::error::ErrorVariant::ParsingError {
            positives,
            negatives,
        } => {
            let mut expected: Vec<String> = positives
                .into_iter()
                .filter(|r| !matches!(r, Rule::COMMENT | Rule::WHITESPACE | Rule::comment_text))
                .map(token_name)
                .collect();
            expected.extend(literals);
            expected.sort();
            expected.dedup();
            let list = match expected.len() {
                0 => String::new(),
                1 => expected[0].clone(),
                _ => {
                    let (last, rest) = expected
                        .split_last()
                        .map(|(l, r)| (l.clone(), r.to_vec()))
                        .unwrap_or_default();
                    format!("{} or {last}", rest.join(", "))
                }
            };
            let unexpected: Vec<String> = negatives.into_iter().map(token_name).collect();
            let message = if list.is_empty() {
                format!("unexpected {found}")
            } else {
                format!("expected {list}, found {found}")
            };
            let mut p = Problem::error("capel::syntax", message, span)
                .label(if list.is_empty() {
                    "not expected here".to_string()
                } else {
                    format!("expected {list}")
                })
                .in_source(src);
            p = p.help(if !unexpected.is_empty() {
                format!("{} cannot appear here", unexpected.join(", "))
            } else if found == "end of file" {
                "a `(` is missing its `)`".to_string()
            } else {
                syntax_help(&found)
            });
            p
        }
        pest::error::ErrorVariant::CustomError { message } => {
            Problem::error("capel::syntax", message, span)
                .label("here")
                .in_source(src)
        }
    }
}

fn syntax_help(found: &str) -> String {
    if found.starts_with("`?") {
        "variables appear as arguments of atoms and in `:deictic` references".to_string()
    } else if found == "`)`" {
        "a form is missing something before its `)`; see README.md for the file formats".to_string()
    } else {
        "see README.md, section \"File formats\", for what may appear here".to_string()
    }
}

/// A property value as written, before it is given a type.
#[derive(Clone, Debug)]
enum Value {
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
struct Props {
    /// What the properties belong to, for messages: "a rule", "an object".
    owner: &'static str,
    items: Vec<(Spanned<String>, Option<Spanned<Value>>)>,
}

struct Builder {
    src: Source,
    problems: Vec<Problem>,
}

fn span_of(pair: &Pair<'_, Rule>) -> Span {
    pair.as_span().into()
}

fn ident(pair: &Pair<'_, Rule>) -> Ident {
    Spanned::new(pair.as_str().to_string(), span_of(pair))
}

/// The children of a pair without keywords (fixed words carry no content).
fn children<'a>(pair: Pair<'a, Rule>) -> impl Iterator<Item = Pair<'a, Rule>> {
    pair.into_inner().filter(|p| !is_keyword(p.as_rule()))
}

/// The fixed words of the grammar (`kw_*` rules).
fn is_keyword(r: Rule) -> bool {
    matches!(
        r,
        Rule::kw_action
            | Rule::kw_action_key
            | Rule::kw_and
            | Rule::kw_block
            | Rule::kw_blocks
            | Rule::kw_collect
            | Rule::kw_config
            | Rule::kw_configs
            | Rule::kw_context
            | Rule::kw_default
            | Rule::kw_deictic
            | Rule::kw_domain
            | Rule::kw_expect
            | Rule::kw_lock
            | Rule::kw_locks
            | Rule::kw_model
            | Rule::kw_models
            | Rule::kw_not
            | Rule::kw_objects
            | Rule::kw_outcomes
            | Rule::kw_predicates
            | Rule::kw_relations
            | Rule::kw_rule
            | Rule::kw_scenario
            | Rule::kw_task
            | Rule::kw_tasks
            | Rule::kw_types
    )
}

impl Builder {
    fn problem(&mut self, p: Problem) {
        self.problems.push(p.in_source(&self.src));
    }

    // --- formulas ---------------------------------------------------------------------

    fn term(&mut self, pair: Pair<'_, Rule>) -> Term {
        match pair.as_rule() {
            Rule::variable => {
                let span = span_of(&pair);
                Term::Var(Spanned::new(pair.as_str()[1..].to_string(), span))
            }
            _ => Term::Const(ident(&pair)),
        }
    }

    fn atom(&mut self, pair: Pair<'_, Rule>) -> Atom {
        let loc = Loc(span_of(&pair));
        let mut inner = children(pair).filter(|p| p.as_rule() != Rule::COMMENT);
        let predicate = inner.next().map(|p| ident(&p)).unwrap_or_default();
        let args = inner.map(|p| self.term(p)).collect();
        Atom {
            predicate,
            args,
            loc,
        }
    }

    fn literal(&mut self, pair: Pair<'_, Rule>) -> Literal {
        let inner = children(pair).find(|p| p.as_rule() != Rule::COMMENT);
        match inner {
            Some(p) if p.as_rule() == Rule::negation => {
                let atom = children(p)
                    .find(|p| p.as_rule() == Rule::atom)
                    .map(|a| self.atom(a));
                Literal::neg(atom.unwrap_or_else(|| Atom::new("", vec![])))
            }
            Some(p) => Literal::pos(self.atom(p)),
            None => Literal::pos(Atom::new("", vec![])),
        }
    }

    fn formula(&mut self, pair: Pair<'_, Rule>) -> Conjunction {
        let loc = Loc(span_of(&pair));
        let Some(inner) = children(pair).find(|p| p.as_rule() != Rule::COMMENT) else {
            return Conjunction::default();
        };
        let literals = match inner.as_rule() {
            Rule::conjunction => children(inner)
                .filter(|p| p.as_rule() == Rule::literal)
                .map(|l| self.literal(l))
                .collect(),
            _ => vec![self.literal(inner)],
        };
        Conjunction { literals, loc }
    }

    // --- property values --------------------------------------------------------------

    fn real(&mut self, pair: &Pair<'_, Rule>) -> f64 {
        match pair.as_str().parse::<f64>() {
            Ok(x) if x.is_finite() => x,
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

    fn value(&mut self, pair: Pair<'_, Rule>) -> Spanned<Value> {
        let span = span_of(&pair);
        let v = match pair.as_rule() {
            Rule::integer => match pair.as_str().parse::<u64>() {
                Ok(n) => Value::Int(n),
                Err(_) => Value::Num(self.real(&pair)),
            },
            Rule::number => Value::Num(self.real(&pair)),
            Rule::string => Value::Str(
                pair.clone()
                    .into_inner()
                    .next()
                    .map(|p| p.as_str().to_string())
                    .unwrap_or_default(),
            ),
            Rule::vector3 => {
                let xs: Vec<f64> = children(pair)
                    .filter(|p| p.as_rule() == Rule::number)
                    .map(|p| self.real(&p))
                    .collect();
                match xs.as_slice() {
                    &[x, y, z] => Value::Vec3([x, y, z]),
                    // INVARIANT: the grammar's `vector3` holds exactly three numbers.
                    _ => Value::List(Vec::new()),
                }
            }
            Rule::formula => Value::Formula(self.formula(pair)),
            Rule::list => Value::List(
                children(pair)
                    .filter(|p| p.as_rule() != Rule::COMMENT)
                    .map(|p| self.value(p))
                    .collect(),
            ),
            _ => Value::Name(pair.as_str().to_string()),
        };
        Spanned::new(v, span)
    }

    fn props<'a>(
        &mut self,
        owner: &'static str,
        pairs: impl Iterator<Item = Pair<'a, Rule>>,
    ) -> Props {
        let mut items: Vec<(Spanned<String>, Option<Spanned<Value>>)> = Vec::new();
        for pair in pairs {
            let mut inner = pair.into_inner();
            let Some(key) = inner.next() else { continue };
            let key = ident(&key);
            let value = inner
                .find(|p| p.as_rule() != Rule::COMMENT)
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
        Props { owner, items }
    }
}

impl Props {
    fn take(&mut self, key: &str) -> Option<(Spanned<String>, Option<Spanned<Value>>)> {
        let i = self.items.iter().position(|(k, _)| k.node == key)?;
        Some(self.items.remove(i))
    }

    /// Reports the properties nobody asked for.
    fn finish(self, b: &mut Builder, known: &[&str]) {
        for (key, _) in self.items {
            b.problem(
                Problem::error(
                    "capel::syntax::unknown-property",
                    format!("unknown property `{}` on {}", key.node, self.owner),
                    key.span,
                )
                .label("not a property of this")
                .help(format!("{} takes {}", self.owner, known.join(", "))),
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

    fn p_name(&mut self, props: &mut Props, key: &str) -> Option<Ident> {
        let (k, v) = props.take(key)?;
        let v = self.expect_value(&k, v, "a name")?;
        match &v.node {
            Value::Name(n) => Some(Spanned::new(n.clone(), v.span)),
            _ => {
                self.wrong(&k, &v, "a name");
                None
            }
        }
    }

    fn p_string(&mut self, props: &mut Props, key: &str) -> Option<Spanned<String>> {
        let (k, v) = props.take(key)?;
        let v = self.expect_value(&k, v, "a string")?;
        match &v.node {
            Value::Str(s) => Some(Spanned::new(s.clone(), v.span)),
            _ => {
                self.wrong(&k, &v, "a string");
                None
            }
        }
    }

    fn p_int(&mut self, props: &mut Props, key: &str) -> Option<Spanned<u64>> {
        let (k, v) = props.take(key)?;
        let v = self.expect_value(&k, v, "a whole number")?;
        match &v.node {
            Value::Int(n) => Some(Spanned::new(*n, v.span)),
            _ => {
                self.wrong(&k, &v, "a whole number");
                None
            }
        }
    }

    fn p_real(&mut self, props: &mut Props, key: &str) -> Option<Spanned<Real>> {
        let (k, v) = props.take(key)?;
        let v = self.expect_value(&k, v, "a number")?;
        self.as_real(&k, &v).map(|x| Spanned::new(Real(x), v.span))
    }

    fn as_real(&mut self, k: &Spanned<String>, v: &Spanned<Value>) -> Option<f64> {
        match &v.node {
            Value::Int(n) => Some(*n as f64),
            Value::Num(x) => Some(*x),
            _ => {
                self.wrong(k, v, "a number");
                None
            }
        }
    }

    fn p_vec3(&mut self, props: &mut Props, key: &str) -> Option<Spanned<[Real; 3]>> {
        let (k, v) = props.take(key)?;
        let v = self.expect_value(&k, v, "three numbers")?;
        self.as_vec3(&k, &v)
    }

    fn as_vec3(&mut self, k: &Spanned<String>, v: &Spanned<Value>) -> Option<Spanned<[Real; 3]>> {
        match &v.node {
            Value::Vec3([x, y, z]) => Some(Spanned::new([Real(*x), Real(*y), Real(*z)], v.span)),
            _ => {
                self.wrong(k, v, "three numbers");
                None
            }
        }
    }

    fn p_flag(&mut self, props: &mut Props, key: &str) -> bool {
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

    fn p_formula(&mut self, props: &mut Props, key: &str) -> Option<Conjunction> {
        let (k, v) = props.take(key)?;
        let v = self.expect_value(&k, v, "a formula")?;
        match v.node {
            Value::Formula(c) => Some(c),
            _ => {
                self.wrong(&k, &v, "a formula");
                None
            }
        }
    }

    /// A list value, each element given to `each`.
    fn p_list<T>(
        &mut self,
        props: &mut Props,
        key: &str,
        what: &str,
        mut each: impl FnMut(&mut Self, &Spanned<String>, Spanned<Value>) -> Option<T>,
    ) -> Option<Vec<T>> {
        let (k, v) = props.take(key)?;
        let v = self.expect_value(&k, v, what)?;
        let elems = match v.node {
            Value::List(elems) => elems,
            // `(o2 o3)` parses as an atom; a one-element list `((o2 0.0))` as a list.
            Value::Formula(c) if c.literals.len() == 1 && c.literals[0].positive => {
                atom_as_list(&c.literals[0].atom)
            }
            _ => {
                self.wrong(&k, &v, what);
                return None;
            }
        };
        Some(
            elems
                .into_iter()
                .filter_map(|e| each(self, &k, e))
                .collect(),
        )
    }

    /// `(name NUMBER)` or `(name (x y z))` inside a list.
    fn pair_elem(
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

// --- domains -------------------------------------------------------------------------

impl Builder {
    fn domain(&mut self, pair: Pair<'_, Rule>, leading: Vec<String>) -> Domain {
        let loc = Loc(span_of(&pair));
        let mut d = Domain {
            name: Ident::default(),
            types: Vec::new(),
            predicates: Vec::new(),
            actions: Vec::new(),
            comments: Comments(leading),
            loc,
        };
        let mut pending = Vec::new();
        for item in children(pair) {
            match item.as_rule() {
                Rule::COMMENT => pending.push(comment_text(&item)),
                Rule::name => d.name = ident(&item),
                Rule::types => {
                    for t in children(item) {
                        match t.as_rule() {
                            Rule::COMMENT => pending.push(comment_text(&t)),
                            _ => d.types.push(ident(&t)),
                        }
                    }
                }
                Rule::predicates => {
                    for p in children(item) {
                        match p.as_rule() {
                            Rule::COMMENT => pending.push(comment_text(&p)),
                            _ => {
                                let (name, params, loc) = self.signature(p);
                                d.predicates.push(PredicateDecl {
                                    name,
                                    params,
                                    comments: Comments(take(&mut pending)),
                                    loc,
                                });
                            }
                        }
                    }
                }
                Rule::action_decl => {
                    let (name, params, loc) = self.signature(item);
                    d.actions.push(ActionDecl {
                        name,
                        params,
                        comments: Comments(take(&mut pending)),
                        loc,
                    });
                }
                _ => {}
            }
        }
        d
    }

    fn signature(&mut self, pair: Pair<'_, Rule>) -> (Ident, Vec<Ident>, Loc) {
        let loc = Loc(span_of(&pair));
        let mut name = Ident::default();
        let mut params = Vec::new();
        for p in children(pair) {
            match p.as_rule() {
                Rule::name => name = ident(&p),
                Rule::variable => {
                    params.push(Spanned::new(p.as_str()[1..].to_string(), span_of(&p)))
                }
                _ => {}
            }
        }
        (name, params, loc)
    }
}

// --- models --------------------------------------------------------------------------

const MODEL_KEYS: &[&str] = &[
    ":domain",
    ":data",
    ":strategy",
    ":k",
    ":seed",
    ":iterations",
    ":alpha",
    ":beta",
    ":p-min",
    ":eff",
    ":loss",
    ":loss-action",
    ":loss-likelihood",
    ":loss-penalty",
    ":loss-eff",
    ":final",
    ":final-loss",
    ":final-loss-likelihood",
    ":final-alpha",
    ":folds",
    ":validation-ll",
    ":default-cost",
];
const ACTION_KEYS: &[&str] = &[":template", ":direction", ":experiences"];

impl Builder {
    fn model(&mut self, pair: Pair<'_, Rule>, leading: Vec<String>) -> Model {
        let loc = Loc(span_of(&pair));
        let head_span = span_of(&pair);
        let mut name = Ident::default();
        let mut props = Vec::new();
        let mut actions = Vec::new();
        let mut pending = Vec::new();
        for item in children(pair) {
            match item.as_rule() {
                Rule::COMMENT => pending.push(comment_text(&item)),
                Rule::name => name = ident(&item),
                Rule::property => props.push(item),
                Rule::learned_action => actions.push(self.learned_action(item, take(&mut pending))),
                _ => {}
            }
        }
        let mut props = self.props("a model", props.into_iter());
        let domain = self.p_name(&mut props, ":domain");
        let header = ModelHeader {
            domain: domain.unwrap_or_else(|| {
                self.problem(
                    Problem::error("capel::syntax::missing-property", "the model names no domain", name.span)
                        .label("this model")
                        .help("add `:domain NAME` after the model's name, e.g. `(model m :domain furniture ...)`"),
                );
                Ident::default()
            }),
            data: self.p_string(&mut props, ":data"),
            strategy: self.p_name(&mut props, ":strategy"),
            k: self.p_int(&mut props, ":k"),
            seed: self.p_int(&mut props, ":seed"),
            iterations: self.p_int(&mut props, ":iterations"),
            alpha: self.p_real(&mut props, ":alpha"),
            beta: self.p_real(&mut props, ":beta"),
            p_min: self.p_real(&mut props, ":p-min"),
            eff: self.p_name(&mut props, ":eff"),
            loss: self.p_real(&mut props, ":loss"),
            loss_action: self.p_real(&mut props, ":loss-action"),
            loss_likelihood: self.p_real(&mut props, ":loss-likelihood"),
            loss_penalty: self.p_real(&mut props, ":loss-penalty"),
            loss_eff: self.p_real(&mut props, ":loss-eff"),
            final_models: self.p_name(&mut props, ":final"),
            final_loss: self.p_real(&mut props, ":final-loss"),
            final_loss_likelihood: self.p_real(&mut props, ":final-loss-likelihood"),
            final_alpha: self.p_real(&mut props, ":final-alpha"),
            folds: self.p_int(&mut props, ":folds"),
            validation_ll: self.p_real(&mut props, ":validation-ll"),
            default_cost: self.p_name(&mut props, ":default-cost"),
        };
        props.finish(self, MODEL_KEYS);
        let _ = head_span;
        Model {
            name,
            header,
            actions,
            comments: Comments(leading),
            loc,
        }
    }

    fn learned_action(&mut self, pair: Pair<'_, Rule>, leading: Vec<String>) -> LearnedAction {
        let loc = Loc(span_of(&pair));
        let mut name = Ident::default();
        let mut props = Vec::new();
        let mut rules = Vec::new();
        let mut default: Option<DefaultRule> = None;
        let mut pending = Vec::new();
        for item in children(pair) {
            match item.as_rule() {
                Rule::COMMENT => pending.push(comment_text(&item)),
                Rule::name => name = ident(&item),
                Rule::property => props.push(item),
                Rule::rule => rules.push(self.rule(item, take(&mut pending))),
                Rule::default_rule => {
                    let span = span_of(&item);
                    let d = self.default_rule(item);
                    if let Some(first) = &default {
                        self.problem(
                            Problem::error(
                                "capel::syntax::duplicate-default",
                                format!("action `{}` has two default rules", name.node),
                                span,
                            )
                            .label("second default rule")
                            .help(format!(
                                "keep one; the first starts at byte {}",
                                first.loc.0.start
                            )),
                        );
                    } else {
                        default = Some(d);
                    }
                }
                _ => {}
            }
        }
        let mut props = self.props("an action", props.into_iter());
        let a = LearnedAction {
            name,
            template: self.p_name(&mut props, ":template"),
            direction: self.p_vec3(&mut props, ":direction"),
            experiences: self.p_int(&mut props, ":experiences"),
            rules,
            default,
            comments: Comments(leading),
            loc,
        };
        props.finish(self, ACTION_KEYS);
        a
    }

    fn rule(&mut self, pair: Pair<'_, Rule>, leading: Vec<String>) -> super::ast::Rule {
        let span = span_of(&pair);
        let mut name = None;
        let mut action: Option<Atom> = None;
        let mut deictic: Option<Vec<DeicticRef>> = None;
        let mut context: Option<Conjunction> = None;
        let mut outcomes: Option<Vec<Outcome>> = None;
        let mut seen: Vec<(&'static str, Span)> = Vec::new();
        for item in children(pair) {
            let clause = match item.as_rule() {
                Rule::name => {
                    name = Some(ident(&item));
                    continue;
                }
                Rule::action_clause => ":action",
                Rule::deictic_clause => ":deictic",
                Rule::context_clause => ":context",
                Rule::outcomes_clause => ":outcomes",
                _ => continue,
            };
            let item_span = span_of(&item);
            if let Some((_, first)) = seen.iter().find(|(c, _)| *c == clause) {
                let first = *first;
                self.problem(
                    Problem::error(
                        "capel::syntax::duplicate-clause",
                        format!("the rule has two `{clause}` clauses"),
                        item_span,
                    )
                    .label("second clause")
                    .help(format!(
                        "merge them into the first, at byte {}",
                        first.start
                    )),
                );
                continue;
            }
            seen.push((clause, item_span));
            match item.as_rule() {
                Rule::action_clause => {
                    action = children(item)
                        .find(|p| p.as_rule() == Rule::atom)
                        .map(|a| self.atom(a))
                }
                Rule::deictic_clause => {
                    deictic = Some(
                        children(item)
                            .filter(|p| p.as_rule() == Rule::deictic_ref)
                            .map(|d| self.deictic_ref(d))
                            .collect(),
                    )
                }
                Rule::context_clause => {
                    context = children(item)
                        .find(|p| p.as_rule() == Rule::formula)
                        .map(|f| self.formula(f))
                }
                Rule::outcomes_clause => outcomes = Some(self.outcomes(item)),
                _ => {}
            }
        }
        let action = action.unwrap_or_else(|| {
            self.problem(
                Problem::error(
                    "capel::syntax::missing-clause",
                    "the rule has no `:action` clause",
                    Span::new(span.start, span.start + 5),
                )
                .label("this rule")
                .help("add `:action (ACTION ?x)` naming the action and its arguments"),
            );
            Atom::new("", vec![])
        });
        let outcomes = outcomes.unwrap_or_else(|| {
            self.problem(
                Problem::error(
                    "capel::syntax::missing-clause",
                    "the rule has no `:outcomes` clause",
                    Span::new(span.start, span.start + 5),
                )
                .label("this rule")
                .help("add `:outcomes ((1.0 (and ...)))` with the rule's outcomes"),
            );
            Vec::new()
        });
        super::ast::Rule {
            name,
            action,
            deictic: deictic.unwrap_or_default(),
            context: context.unwrap_or_default(),
            outcomes,
            comments: Comments(leading),
            loc: Loc(span),
        }
    }

    fn deictic_ref(&mut self, pair: Pair<'_, Rule>) -> DeicticRef {
        let loc = Loc(span_of(&pair));
        let mut var = Ident::default();
        let mut restriction = Conjunction::default();
        for p in children(pair) {
            match p.as_rule() {
                Rule::variable => var = Spanned::new(p.as_str()[1..].to_string(), span_of(&p)),
                Rule::formula => restriction = self.formula(p),
                _ => {}
            }
        }
        DeicticRef {
            var,
            restriction,
            loc,
        }
    }

    fn outcomes(&mut self, pair: Pair<'_, Rule>) -> Vec<Outcome> {
        let mut out = Vec::new();
        for o in children(pair).filter(|p| p.as_rule() == Rule::outcome) {
            let loc = Loc(span_of(&o));
            let mut probability = Spanned::new(Real(0.0), Span::default());
            let mut effect = OutcomeEffect::Changes(Conjunction::default());
            for p in children(o) {
                match p.as_rule() {
                    Rule::number => probability = Spanned::new(Real(self.real(&p)), span_of(&p)),
                    Rule::noise => effect = OutcomeEffect::Noise,
                    Rule::formula => effect = OutcomeEffect::Changes(self.formula(p)),
                    _ => {}
                }
            }
            out.push(Outcome {
                probability,
                effect,
                loc,
            });
        }
        out
    }

    fn default_rule(&mut self, pair: Pair<'_, Rule>) -> DefaultRule {
        let loc = Loc(span_of(&pair));
        let outcomes = children(pair)
            .find(|p| p.as_rule() == Rule::outcomes_clause)
            .map(|o| self.outcomes(o))
            .unwrap_or_default();
        DefaultRule { outcomes, loc }
    }
}

// --- scenarios -----------------------------------------------------------------------

const SCENARIO_KEYS: &[&str] = &[":domain"];
const INSTANCE_KEYS: &[&str] = &[":at", ":yaw-deg", ":free"];
const OBJECT_KEYS: &[&str] = &[
    ":model",
    ":link",
    ":joint",
    ":closed-above",
    ":closed-below",
    ":open-above",
    ":open-below",
    ":graspable",
    ":binding",
];
const LOCK_KEYS: &[&str] = &[":while"];
const BLOCK_KEYS: &[&str] = &[":blocks", ":region"];
const CONFIG_KEYS: &[&str] = &[":joints", ":poses", ":unsettled", ":settle-tolerance"];
const EFFECT_KEYS: &[&str] = &[
    ":from",
    ":object",
    ":direction",
    ":effect",
    ":trials",
    ":at-least",
    ":seed",
];
const NEVER_KEYS: &[&str] = &[":from", ":object", ":effect", ":directions", ":seed"];
const PLAN_KEYS: &[&str] = &[":task", ":model", ":trials", ":at-least", ":seed"];
const SNAPSHOT_KEYS: &[&str] = &[
    ":model",
    ":strategy",
    ":k",
    ":seed",
    ":experiences",
    ":tolerance",
    ":angle-tolerance",
];
/// The kinds of expectation, in the order the README lists them.
pub const EXPECTATION_KINDS: &[&str] = &["effect", "never", "plan", "snapshot"];
/// Trials of an expectation that gives none.
pub const DEFAULT_TRIALS: u64 = 10;
const COLLECT_KEYS: &[&str] = &[
    ":experiences",
    ":seed",
    ":noise-deg",
    ":force-limit",
    ":force-rate",
    ":time-limit",
    ":min-speed",
    ":chain",
];
const TASK_KEYS: &[&str] = &[":from", ":goal", ":max-actions"];

/// The action limit of a task that gives none (the paper's evaluation uses 5).
pub const DEFAULT_MAX_ACTIONS: u64 = 5;

impl Builder {
    fn scenario(&mut self, pair: Pair<'_, Rule>, leading: Vec<String>) -> Scenario {
        let loc = Loc(span_of(&pair));
        let mut s = Scenario {
            name: Ident::default(),
            domain: Ident::default(),
            models: Vec::new(),
            objects: Vec::new(),
            relations: Vec::new(),
            locks: Vec::new(),
            blocks: Vec::new(),
            configs: Vec::new(),
            collect: None,
            tasks: Vec::new(),
            expectations: Vec::new(),
            comments: Comments(leading),
            loc,
        };
        let mut props = Vec::new();
        let mut pending: Vec<String> = Vec::new();
        for item in children(pair) {
            let kind = item.as_rule();
            match kind {
                Rule::COMMENT => pending.push(comment_text(&item)),
                Rule::name => s.name = ident(&item),
                Rule::property => props.push(item),
                Rule::collect => {
                    let c = self.collect(item, Comments(take(&mut pending)));
                    if s.collect.is_some() {
                        self.problem(
                            Problem::error(
                                "capel::syntax::duplicate-section",
                                "the scenario has two `:collect` sections",
                                c.loc.0,
                            )
                            .label("second section")
                            .help("merge the two into one"),
                        );
                    } else {
                        s.collect = Some(c);
                    }
                }
                Rule::models
                | Rule::objects
                | Rule::relations
                | Rule::locks
                | Rule::blocks
                | Rule::configs
                | Rule::tasks
                | Rule::expects => {
                    for entry in children(item) {
                        if entry.as_rule() == Rule::COMMENT {
                            pending.push(comment_text(&entry));
                            continue;
                        }
                        let c = Comments(take(&mut pending));
                        match kind {
                            Rule::models => s.models.push(self.model_instance(entry, c)),
                            Rule::objects => s.objects.push(self.object(entry, c)),
                            Rule::relations => s.relations.push(Relation {
                                atom: self.atom(entry),
                                comments: c,
                            }),
                            Rule::locks => s.locks.push(self.lock(entry, c)),
                            Rule::blocks => s.blocks.push(self.block(entry, c)),
                            Rule::configs => s.configs.push(self.config(entry, c)),
                            Rule::expects => {
                                if let Some(e) = self.expectation(entry, c) {
                                    s.expectations.push(e);
                                }
                            }
                            _ => s.tasks.push(self.task(entry, c)),
                        }
                    }
                }
                _ => {}
            }
        }
        let mut props = self.props("a scenario", props.into_iter());
        s.domain = self.p_name(&mut props, ":domain").unwrap_or_else(|| {
            self.problem(
                Problem::error("capel::syntax::missing-property", "the scenario names no domain", s.name.span)
                    .label("this scenario")
                    .help("add `:domain NAME` after the scenario's name, e.g. `(scenario s :domain furniture ...)`"),
            );
            Ident::default()
        });
        props.finish(self, SCENARIO_KEYS);
        s
    }

    /// Name and property pairs of an item `(NAME [NAME|STRING] PROPERTY...)`.
    fn item<'a>(&mut self, pair: Pair<'a, Rule>) -> (Vec<Pair<'a, Rule>>, Vec<Pair<'a, Rule>>) {
        let (props, heads): (Vec<_>, Vec<_>) = children(pair)
            .filter(|p| p.as_rule() != Rule::COMMENT)
            .partition(|p| p.as_rule() == Rule::property);
        (heads, props)
    }

    fn required<T>(
        &mut self,
        value: Option<T>,
        owner: &Ident,
        what: &str,
        key: &str,
        example: &str,
    ) -> Option<T> {
        if value.is_none() {
            self.problem(
                Problem::error(
                    "capel::syntax::missing-property",
                    format!("{what} `{}` has no `{key}`", owner.node),
                    owner.span,
                )
                .label(format!("needs `{key}`"))
                .help(format!("add `{key} {example}`")),
            );
        }
        value
    }

    fn model_instance(&mut self, pair: Pair<'_, Rule>, comments: Comments) -> ModelInstance {
        let loc = Loc(span_of(&pair));
        let (heads, props) = self.item(pair);
        let name = heads.first().map(ident).unwrap_or_default();
        let urdf = heads
            .get(1)
            .map(|p| {
                Spanned::new(
                    p.clone()
                        .into_inner()
                        .next()
                        .map(|s| s.as_str().to_string())
                        .unwrap_or_default(),
                    span_of(p),
                )
            })
            .unwrap_or_default();
        let mut props = self.props("a model instance", props.into_iter());
        let m = ModelInstance {
            name,
            urdf,
            at: self.p_vec3(&mut props, ":at").unwrap_or_default(),
            yaw_deg: self.p_real(&mut props, ":yaw-deg").unwrap_or_default(),
            free: self.p_flag(&mut props, ":free"),
            comments,
            loc,
        };
        props.finish(self, INSTANCE_KEYS);
        m
    }

    fn bound(
        &mut self,
        props: &mut Props,
        above: &str,
        below: &str,
    ) -> Option<Spanned<JointBound>> {
        let a = self.p_real(props, above).map(|r| r.map(JointBound::Above));
        let b = self.p_real(props, below).map(|r| r.map(JointBound::Below));
        match (a, b) {
            (Some(a), Some(b)) => {
                self.problem(
                    Problem::error(
                        "capel::syntax::conflicting-property",
                        format!("both `{above}` and `{below}` are given"),
                        b.span,
                    )
                    .label("second bound")
                    .help("a joint state is one side of one threshold: keep one of the two"),
                );
                Some(a)
            }
            (a, b) => a.or(b),
        }
    }

    fn object(&mut self, pair: Pair<'_, Rule>, comments: Comments) -> ObjectDecl {
        let loc = Loc(span_of(&pair));
        let (heads, props) = self.item(pair);
        let name = heads.first().map(ident).unwrap_or_default();
        let ty = heads.get(1).map(ident).unwrap_or_default();
        let mut props = self.props("an object", props.into_iter());
        let model = self.p_name(&mut props, ":model");
        let model = self
            .required(model, &name, "object", ":model", "NAME")
            .unwrap_or_default();
        let link = self.p_name(&mut props, ":link");
        let link = self
            .required(link, &name, "object", ":link", "LINK")
            .unwrap_or_default();
        let o = ObjectDecl {
            name,
            ty,
            model,
            link,
            joint: self.p_name(&mut props, ":joint"),
            closed: self.bound(&mut props, ":closed-above", ":closed-below"),
            open: self.bound(&mut props, ":open-above", ":open-below"),
            graspable: self.p_flag(&mut props, ":graspable"),
            binding: self.p_real(&mut props, ":binding"),
            comments,
            loc,
        };
        props.finish(self, OBJECT_KEYS);
        o
    }

    fn lock(&mut self, pair: Pair<'_, Rule>, comments: Comments) -> Lock {
        let loc = Loc(span_of(&pair));
        let (heads, props) = self.item(pair);
        let object = heads.first().map(ident).unwrap_or_default();
        let mut props = self.props("a lock", props.into_iter());
        let condition = self.p_formula(&mut props, ":while");
        let condition = self
            .required(
                condition,
                &object,
                "the lock of",
                ":while",
                "(jointClosed o3)",
            )
            .unwrap_or_default();
        props.finish(self, LOCK_KEYS);
        Lock {
            object,
            condition,
            comments,
            loc,
        }
    }

    fn block(&mut self, pair: Pair<'_, Rule>, comments: Comments) -> Block {
        let loc = Loc(span_of(&pair));
        let (heads, props) = self.item(pair);
        let blocker = heads.first().map(ident).unwrap_or_default();
        let mut props = self.props("a block", props.into_iter());
        let blocked = self.p_name(&mut props, ":blocks");
        let blocked = self
            .required(blocked, &blocker, "the block of", ":blocks", "OBJECT")
            .unwrap_or_default();
        let region = self
            .p_list(&mut props, ":region", "two corners", |b, k, e| {
                b.as_vec3(k, &e)
            })
            .and_then(|v| match v.as_slice() {
                [lo, hi] => Some(Spanned::new([lo.node, hi.node], lo.span.join(hi.span))),
                _ => None,
            });
        let region = self
            .required(
                region,
                &blocker,
                "the block of",
                ":region",
                "((x0 y0 z0) (x1 y1 z1))",
            )
            .unwrap_or_default();
        props.finish(self, BLOCK_KEYS);
        Block {
            blocker,
            blocked,
            region,
            comments,
            loc,
        }
    }

    fn config(&mut self, pair: Pair<'_, Rule>, comments: Comments) -> Config {
        let loc = Loc(span_of(&pair));
        let (heads, props) = self.item(pair);
        let name = heads.first().map(ident).unwrap_or_default();
        let mut props = self.props("a config", props.into_iter());
        let joints = self
            .p_list(&mut props, ":joints", "joint positions", |b, k, e| {
                let span = e.span;
                let (object, v) = b.pair_elem(k, e, "joint positions")?;
                let position = b.as_real(k, &v).map(|x| Spanned::new(Real(x), v.span))?;
                Some(JointSetting {
                    object,
                    position,
                    loc: Loc(span),
                })
            })
            .unwrap_or_default();
        let poses = self
            .p_list(&mut props, ":poses", "positions", |b, k, e| {
                let span = e.span;
                let (object, v) = b.pair_elem(k, e, "positions")?;
                let at = b.as_vec3(k, &v)?;
                Some(PoseSetting {
                    object,
                    at,
                    loc: Loc(span),
                })
            })
            .unwrap_or_default();
        let unsettled = self.p_flag(&mut props, ":unsettled");
        let settle_tolerance = self.p_real(&mut props, ":settle-tolerance");
        props.finish(self, CONFIG_KEYS);
        Config {
            name,
            joints,
            poses,
            unsettled,
            settle_tolerance,
            comments,
            loc,
        }
    }

    fn expectation(&mut self, pair: Pair<'_, Rule>, comments: Comments) -> Option<Expectation> {
        let loc = Loc(span_of(&pair));
        let (heads, props) = self.item(pair);
        let kind = heads.first().map(ident).unwrap_or_default();
        let name = heads.get(1).map(ident).unwrap_or_default();
        let mut props = self.props("an expectation", props.into_iter());
        let trials = |b: &mut Self, props: &mut Props| {
            b.p_int(props, ":trials")
                .unwrap_or_else(|| Spanned::unspanned(DEFAULT_TRIALS))
        };
        let at_least = |b: &mut Self, props: &mut Props| {
            b.p_real(props, ":at-least")
                .unwrap_or_else(|| Spanned::unspanned(Real(1.0)))
        };
        let (body, keys) = match kind.node.as_str() {
            "effect" | "never" => {
                let from = self.p_name(&mut props, ":from");
                let from = self.required(from, &name, "expectation", ":from", "CONFIG");
                let object = self.p_name(&mut props, ":object");
                let object = self.required(object, &name, "expectation", ":object", "o3");
                let effect = self.p_formula(&mut props, ":effect");
                let effect = self.required(
                    effect,
                    &name,
                    "expectation",
                    ":effect",
                    "(and (jointOpen o3))",
                );
                let seed = self.p_int(&mut props, ":seed");
                if kind.node == "effect" {
                    let direction = self.p_vec3(&mut props, ":direction");
                    let direction = self.required(
                        direction,
                        &name,
                        "expectation",
                        ":direction",
                        "(0.0 0.0 -1.0)",
                    );
                    let body = Expect::Effect {
                        from: from?,
                        object: object?,
                        direction: direction?,
                        effect: effect?,
                        trials: trials(self, &mut props),
                        at_least: at_least(self, &mut props),
                        seed,
                    };
                    (body, EFFECT_KEYS)
                } else {
                    let directions = self
                        .p_int(&mut props, ":directions")
                        .unwrap_or_else(|| Spanned::unspanned(DEFAULT_TRIALS));
                    let body = Expect::Never {
                        from: from?,
                        object: object?,
                        effect: effect?,
                        directions,
                        seed,
                    };
                    (body, NEVER_KEYS)
                }
            }
            "plan" => {
                let task = self.p_name(&mut props, ":task");
                let task = self.required(task, &name, "expectation", ":task", "TASK");
                let model = self.p_string(&mut props, ":model");
                let model = self.required(model, &name, "expectation", ":model", "\"model.rules\"");
                let body = Expect::Plan {
                    task: task?,
                    model: model?,
                    trials: trials(self, &mut props),
                    at_least: at_least(self, &mut props),
                    seed: self.p_int(&mut props, ":seed"),
                };
                (body, PLAN_KEYS)
            }
            "snapshot" => {
                let model = self.p_string(&mut props, ":model");
                let model = self.required(
                    model,
                    &name,
                    "expectation",
                    ":model",
                    "\"snapshots/model.rules\"",
                );
                let strategy = self.p_name(&mut props, ":strategy");
                let strategy =
                    self.required(strategy, &name, "expectation", ":strategy", "capel-simul");
                let k = self.p_int(&mut props, ":k");
                let k = self.required(k, &name, "expectation", ":k", "9");
                let seed = self.p_int(&mut props, ":seed");
                let seed = self.required(seed, &name, "expectation", ":seed", "1");
                let body = Expect::Snapshot {
                    model: model?,
                    strategy: strategy?,
                    k: k?,
                    seed: seed?,
                    experiences: self.p_int(&mut props, ":experiences"),
                    tolerance: self.p_real(&mut props, ":tolerance"),
                    angle_tolerance: self.p_real(&mut props, ":angle-tolerance"),
                };
                (body, SNAPSHOT_KEYS)
            }
            _ => {
                self.problem(
                    Problem::error(
                        "capel::syntax::expectation",
                        format!("`{}` is not a kind of expectation", kind.node),
                        kind.span,
                    )
                    .label("unknown kind")
                    .help(format!(
                        "write `(KIND NAME ...)` with KIND one of {}",
                        EXPECTATION_KINDS
                            .iter()
                            .map(|k| format!("`{k}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )),
                );
                return None;
            }
        };
        props.finish(self, keys);
        Some(Expectation {
            name,
            body,
            comments,
            loc,
        })
    }

    fn collect(&mut self, pair: Pair<'_, Rule>, comments: Comments) -> CollectPlan {
        let loc = Loc(span_of(&pair));
        let (_, props) = self.item(pair);
        let mut props = self.props("the collection plan", props.into_iter());
        let c = CollectPlan {
            experiences: self.p_int(&mut props, ":experiences"),
            seed: self.p_int(&mut props, ":seed"),
            noise_deg: self.p_real(&mut props, ":noise-deg"),
            force_limit: self.p_real(&mut props, ":force-limit"),
            force_rate: self.p_real(&mut props, ":force-rate"),
            time_limit: self.p_real(&mut props, ":time-limit"),
            min_speed: self.p_real(&mut props, ":min-speed"),
            chain: self.p_real(&mut props, ":chain"),
            comments,
            loc,
        };
        props.finish(self, COLLECT_KEYS);
        c
    }

    fn task(&mut self, pair: Pair<'_, Rule>, comments: Comments) -> Task {
        let loc = Loc(span_of(&pair));
        let (heads, props) = self.item(pair);
        let name = heads.first().map(ident).unwrap_or_default();
        let mut props = self.props("a task", props.into_iter());
        let from = self.p_name(&mut props, ":from");
        let from = self
            .required(from, &name, "task", ":from", "CONFIG")
            .unwrap_or_default();
        let goal = self.p_formula(&mut props, ":goal");
        let goal = self
            .required(goal, &name, "task", ":goal", "(and (jointOpen o2))")
            .unwrap_or_default();
        let max_actions = self
            .p_int(&mut props, ":max-actions")
            .unwrap_or_else(|| Spanned::unspanned(DEFAULT_MAX_ACTIONS));
        props.finish(self, TASK_KEYS);
        Task {
            name,
            from,
            goal,
            max_actions,
            comments,
            loc,
        }
    }
}
