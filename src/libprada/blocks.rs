//! libPRADA rule-file text: `ACTION:`/`CONTEXT:`/`OUTCOMES:` blocks and the `# capel`
//! comments around them, read into [`Block`]s and written from libPRADA literals.

use std::fmt::Write as _;

use super::error::LibpradaError;
use super::text::{PLit, parse_lits};

/// Probabilities are written with this many significant digits (libPRADA writes 3).
const DIGITS: usize = 6;

/// A rule's outcomes other than noise: probability and changes (empty: `<no-change>`).
pub(super) type Outcomes = Vec<(f64, Vec<PLit>)>;

/// A rule block of a libPRADA file.
#[derive(Clone, Debug)]
pub(super) struct Block {
    /// `None` for `default()`.
    pub(super) action: Option<PLit>,
    pub(super) context: Vec<PLit>,
    pub(super) outcomes: Outcomes,
    pub(super) noise: f64,
    /// The restriction sizes a `# capel rule:` comment gave, one per reference.
    pub(super) split: Option<Vec<usize>>,
    /// The comment said the capel rule has no noise outcome.
    pub(super) no_noise: bool,
    pub(super) line: usize,
}

/// A probability as libPRADA text, to [`DIGITS`] significant digits.
pub(super) fn number(p: f64) -> String {
    if p == 0.0 {
        return "0".to_string();
    }
    let s = format!("{:.*e}", DIGITS - 1, p);
    let v: f64 = s.parse().unwrap_or(p);
    format!("{v}")
}

/// The lines of a rule file, read forward.
struct Cursor<'a> {
    lines: Vec<&'a str>,
    /// The index of the next line (the number of the one read last).
    i: usize,
}

impl<'a> Cursor<'a> {
    /// The next non-empty line, trimmed, with its line number.
    fn next(&mut self) -> Option<(usize, &'a str)> {
        while self.i < self.lines.len() {
            let l = self.lines[self.i].trim();
            self.i += 1;
            if !l.is_empty() {
                return Some((self.i, l));
            }
        }
        None
    }

    /// The next line, which must be `header`; `after` is the line before (an error when
    /// the file ends names it).
    fn header(&mut self, header: &str, after: usize) -> Result<(), LibpradaError> {
        match self.next() {
            Some((_, l)) if l == header => Ok(()),
            Some((n, other)) => Err(LibpradaError::syntax(
                n,
                format!("expected `{header}`, found `{other}`"),
            )),
            None => Err(LibpradaError::syntax(
                after,
                format!("the rule ends before `{header}`"),
            )),
        }
    }
}

/// The blocks of a libPRADA rule file and the lines of its `# capel:` comments (the
/// model without its rules, when capel wrote the file).
pub(super) fn parse_blocks(text: &str) -> Result<(Vec<Block>, Vec<String>), LibpradaError> {
    let mut lines = Cursor {
        lines: text.lines().collect(),
        i: 0,
    };
    let mut blocks = Vec::new();
    let mut skeleton = Vec::new();
    let mut split: Option<Vec<usize>> = None;
    let mut no_noise = false;
    while let Some((n, l)) = lines.next() {
        if let Some(rest) = l.strip_prefix("# capel:") {
            skeleton.push(rest.strip_prefix(' ').unwrap_or(rest).to_string());
            continue;
        }
        if let Some(rest) = l.strip_prefix("# capel rule:") {
            (split, no_noise) = rule_marks(rest);
            continue;
        }
        if l.starts_with('#') {
            continue;
        }
        if l != "ACTION:" {
            return Err(LibpradaError::syntax(
                n,
                format!("expected `ACTION:`, found `{l}`"),
            ));
        }
        let mut block = parse_block(&mut lines, n)?;
        block.split = split.take();
        block.no_noise = std::mem::take(&mut no_noise);
        blocks.push(block);
    }
    Ok((blocks, skeleton))
}

/// The marks of a `# capel rule:` comment: `deictic K1 K2 ...` (restriction sizes) and
/// `no-noise`.
fn rule_marks(rest: &str) -> (Option<Vec<usize>>, bool) {
    let words: Vec<&str> = rest.split_whitespace().collect();
    let split = words.iter().position(|w| *w == "deictic").map(|at| {
        words[at + 1..]
            .iter()
            .map_while(|x| x.parse().ok())
            .collect()
    });
    (split, words.contains(&"no-noise"))
}

/// The block after the `ACTION:` line `n` (without the marks of a comment before it).
fn parse_block(lines: &mut Cursor<'_>, n: usize) -> Result<Block, LibpradaError> {
    let (an, action_line) = lines
        .next()
        .ok_or_else(|| LibpradaError::syntax(n, "`ACTION:` without an action"))?;
    let mut action = parse_lits(action_line, an)?;
    if action.len() != 1 {
        return Err(LibpradaError::syntax(an, "expected one action literal"));
    }
    let action = action.remove(0);
    let action = (action.pred != "default").then_some(action);
    lines.header("CONTEXT:", an)?;
    let (cn, ctx_line) = lines
        .next()
        .ok_or_else(|| LibpradaError::syntax(an, "`CONTEXT:` without a line"))?;
    let context = if ctx_line.starts_with("--") {
        Vec::new()
    } else {
        parse_lits(ctx_line, cn)?
    };
    lines.header("OUTCOMES:", cn)?;
    let (outcomes, noise) = parse_outcomes(lines, cn)?;
    Ok(Block {
        action,
        context,
        outcomes,
        noise,
        split: None,
        no_noise: false,
        line: n,
    })
}

/// The outcome lines after `OUTCOMES:` (the context is line `cn`), up to a blank line, a
/// comment or the next `ACTION:`: the outcomes other than noise and the noise.
fn parse_outcomes(lines: &mut Cursor<'_>, cn: usize) -> Result<(Outcomes, f64), LibpradaError> {
    let mut outcomes = Vec::new();
    let mut noise = None;
    while lines.i < lines.lines.len() {
        let l = lines.lines[lines.i].trim();
        if l.is_empty() || l.starts_with('#') || l == "ACTION:" {
            break;
        }
        lines.i += 1;
        let i = lines.i;
        // A reward (`= REWARD r`) is libPRADA's planning annotation: not part of the model.
        let l = l.split(" = REWARD").next().unwrap_or(l);
        let (p, rest) = l.split_once(char::is_whitespace).unwrap_or((l, ""));
        let p: f64 = p
            .parse()
            .map_err(|_| LibpradaError::syntax(i, format!("`{p}` is not a probability")))?;
        let rest = rest.trim();
        if rest.starts_with("<noise>") {
            noise = Some(noise.unwrap_or(0.0) + p);
        } else if rest.starts_with("<no-change>") || rest.is_empty() {
            outcomes.push((p, Vec::new()));
        } else {
            outcomes.push((p, parse_lits(rest, i)?));
        }
    }
    if outcomes.is_empty() && noise.is_none() {
        return Err(LibpradaError::syntax(cn, "a rule without outcomes"));
    }
    // libPRADA reads a file without `<noise>` as noise 1 - sum.
    let noise =
        noise.unwrap_or_else(|| (1.0 - outcomes.iter().map(|(p, _)| p).sum::<f64>()).max(0.0));
    Ok((outcomes, noise))
}

/// Writes block `index` of `total`: the action, the context (`--` when empty), the
/// outcomes and the noise.
pub(super) fn write_block(
    s: &mut String,
    index: usize,
    total: usize,
    action: &str,
    context: &[PLit],
    outcomes: &[(f64, Vec<PLit>)],
    noise: f64,
) {
    let _ = writeln!(s, "# Rule #{index}  ({} out of {total})", index + 1);
    let _ = writeln!(s, "ACTION:\n  {action}\nCONTEXT:");
    if context.is_empty() {
        let _ = writeln!(s, "  --");
    } else {
        let lits: Vec<String> = context.iter().map(PLit::write).collect();
        let _ = writeln!(s, "  {} ", lits.join(" "));
    }
    let _ = writeln!(s, "OUTCOMES:");
    for (p, lits) in outcomes {
        if lits.is_empty() {
            let _ = writeln!(s, "  {} <no-change>", number(*p));
        } else {
            let l: Vec<String> = lits.iter().map(PLit::write).collect();
            let _ = writeln!(s, "  {} {} ", number(*p), l.join(" "));
        }
    }
    let _ = writeln!(s, "  {} <noise>\n", number(noise));
}
