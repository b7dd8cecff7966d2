//! libPRADA's text, shared by every file kind: variable names, literals, object numbers
//! and capel's atoms.

use super::error::LibpradaError;

/// The most objects libPRADA numbers (10..=99).
pub const MAX_OBJECTS: usize = 90;

/// libPRADA's name of variable `i` (`X Y Z V W U`).
pub(super) fn var_char(i: usize) -> Option<char> {
    ['X', 'Y', 'Z', 'V', 'W', 'U'].get(i).copied()
}

/// A literal of libPRADA text: `-on(X Y)`, `inA(12)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct PLit {
    pub positive: bool,
    pub pred: String,
    pub args: Vec<String>,
}

impl PLit {
    pub fn write(&self) -> String {
        format!(
            "{}{}({})",
            if self.positive { "" } else { "-" },
            self.pred,
            self.args.join(" ")
        )
    }
}

/// The literals of one line of libPRADA text (`box(X) -glued(X) on(X Y)`).
pub(super) fn parse_lits(text: &str, line: usize) -> Result<Vec<PLit>, LibpradaError> {
    let mut out = Vec::new();
    let mut rest = text.trim();
    while !rest.is_empty() {
        let (positive, body) = match rest.strip_prefix('-') {
            Some(b) => (false, b),
            None => (true, rest),
        };
        let open = body
            .find('(')
            .ok_or_else(|| LibpradaError::syntax(line, format!("`{rest}` is not a literal")))?;
        let close = body[open..]
            .find(')')
            .map(|c| c + open)
            .ok_or_else(|| LibpradaError::syntax(line, format!("`{rest}`: no `)`")))?;
        let pred = body[..open].trim();
        if pred.is_empty() || !pred.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(LibpradaError::syntax(
                line,
                format!("`{pred}` is not a symbol name"),
            ));
        }
        let args = body[open + 1..close]
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|a| !a.is_empty())
            .map(str::to_string)
            .collect();
        out.push(PLit {
            positive,
            pred: pred.to_string(),
            args,
        });
        rest = body[close + 1..].trim_start();
    }
    Ok(out)
}

/// Object numbering between capel names and libPRADA's integers.
#[derive(Clone, Debug, Default)]
pub(super) struct Objects {
    /// `(capel name, libPRADA number)`.
    pub pairs: Vec<(String, u32)>,
    /// Whether the numbering is not the plain `oN <-> N` and must be written down.
    pub explicit: bool,
}

impl Objects {
    /// A numbering for `names`: `oN -> N` when every name is of that form with
    /// 10 <= N <= 99, else 10, 11, ... in name order.
    pub fn for_names(names: &[String]) -> Result<Self, LibpradaError> {
        let plain = |n: &str| {
            n.strip_prefix('o')
                .and_then(|d| d.parse::<u32>().ok())
                .filter(|d| (10..=99).contains(d) && n == format!("o{d}"))
        };
        if names.iter().all(|n| plain(n).is_some()) {
            return Ok(Objects {
                pairs: names
                    .iter()
                    .map(|n| (n.clone(), plain(n).unwrap_or_default()))
                    .collect(),
                explicit: false,
            });
        }
        if names.len() > MAX_OBJECTS {
            return Err(LibpradaError::unsupported(
                format!(
                    "{} objects, but libPRADA numbers at most {MAX_OBJECTS} (10..99)",
                    names.len()
                ),
                "split the experiences by scene",
            ));
        }
        let mut sorted = names.to_vec();
        sorted.sort_by_key(|a| natural(a));
        Ok(Objects {
            pairs: sorted.into_iter().zip(10u32..).collect(),
            explicit: true,
        })
    }

    pub fn number(&self, name: &str) -> Option<u32> {
        self.pairs.iter().find(|(n, _)| n == name).map(|(_, i)| *i)
    }

    pub fn name(&self, number: u32) -> String {
        self.pairs
            .iter()
            .find(|(_, i)| *i == number)
            .map_or_else(|| format!("o{number}"), |(n, _)| n.clone())
    }

    /// `# capel objects: o1=10 o2=11`.
    pub fn comment(&self) -> String {
        let parts: Vec<String> = self.pairs.iter().map(|(n, i)| format!("{n}={i}")).collect();
        format!("# capel objects: {}", parts.join(" "))
    }

    /// The numbering of a `# capel objects:` comment line.
    pub fn from_comment(line: &str) -> Option<Self> {
        let rest = line.trim().strip_prefix("# capel objects:")?;
        let mut pairs = Vec::new();
        for p in rest.split_whitespace() {
            let (n, i) = p.split_once('=')?;
            pairs.push((n.to_string(), i.parse().ok()?));
        }
        Some(Objects {
            pairs,
            explicit: true,
        })
    }
}

/// Sort key: `o2` before `o10`.
fn natural(s: &str) -> (String, u64, String) {
    let digits_at = s.find(|c: char| c.is_ascii_digit()).unwrap_or(s.len());
    let (head, tail) = s.split_at(digits_at);
    let end = tail
        .find(|c: char| !c.is_ascii_digit())
        .unwrap_or(tail.len());
    (
        head.to_string(),
        tail[..end].parse().unwrap_or(0),
        tail[end..].to_string(),
    )
}

/// A capel atom `(on o22 o13)` as predicate and arguments.
pub(super) fn split_atom(a: &str) -> Option<(&str, Vec<&str>)> {
    let inner = a.trim().strip_prefix('(')?.strip_suffix(')')?;
    let mut parts = inner.split_whitespace();
    let pred = parts.next()?;
    Some((pred, parts.collect()))
}
