//! JSON Lines: one experience a line. A line that does not parse is a diagnostic naming
//! the file and the line; every bad line of a file is reported at once.

use std::path::Path;

use std::fs::File;
use std::io::{BufRead, BufReader, Read};

use crate::io::{is_std, write_atomic};
use crate::syntax::{Diagnostics, Problem, Source, Span, is_name, line_source, source};

use super::record::Experience;

/// Where an experience was written: its 1-based line and the line's span.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Line {
    /// The line number, from 1.
    pub number: usize,
    /// The line's bytes in the file.
    pub span: Span,
}

impl Line {
    /// Line `number` of a file, `raw` with its line ending, starting at byte `start`:
    /// the line and its text without the ending, or `None` for a blank line.
    fn of(number: usize, start: usize, raw: &str) -> Option<(Line, &str)> {
        let body = raw.trim_end_matches(['\n', '\r']);
        let line = Line {
            number,
            span: Span::new(start, start + body.len()),
        };
        (!body.trim().is_empty()).then_some((line, body))
    }
}

/// Parses JSON Lines text (blank lines are skipped). `path` names the file in diagnostics.
pub fn parse_experiences(
    text: &str,
    path: &str,
) -> Result<(Vec<(Experience, Line)>, Source), Diagnostics> {
    let src = source(path, text);
    let mut out = Vec::new();
    let mut diags = LineProblems::default();
    let mut offset = 0;
    for (i, raw) in text.split_inclusive('\n').enumerate() {
        let start = offset;
        offset += raw.len();
        let Some((line, body)) = Line::of(i + 1, start, raw) else {
            continue;
        };
        if let Some(e) = parse_line(body, &line, path, &src, &mut diags) {
            out.push((e, line));
        }
    }
    diags.finish().into_result((out, src))
}

/// One line's experience, or its problems (in `src`) added to `diags`.
fn parse_line(
    body: &str,
    line: &Line,
    path: &str,
    src: &Source,
    diags: &mut LineProblems,
) -> Option<Experience> {
    match serde_json::from_str::<Experience>(body) {
        Ok(e) => {
            let problems = validate(&e, body, line, path);
            let ok = problems.is_empty();
            for p in problems {
                diags.push(p.code.to_string(), p.in_source(src));
            }
            ok.then_some(e)
        }
        Err(e) => {
            diags.push(
                json_error_kind(&e),
                Problem::error(
                    "capel::experience::json",
                    format!("{path}:{}: not an experience: {e}", line.number),
                    json_error_span(line, body, &e),
                )
                .label("here")
                .help(
                    "each line is one JSON object with `object`, `direction` ([x, y, z]), `before` and `after` (lists of atoms such as \"(jointClosed o3)\")",
                )
                .in_source(src),
            );
            None
        }
    }
}

/// The longest line an experience file may hold: 64 MiB (an experience is 500 to
/// 2,000 bytes).
pub const MAX_LINE: u64 = 64 << 20;

/// Problems after which reading a file stops: the rest of a file that bad would only
/// repeat them.
pub const MAX_PROBLEMS: usize = 100;

/// Reads experiences from `path` (`-`: standard input) as a stream, a line at a time, so
/// that the file's text is never held whole: memory grows with what `keep` keeps. `keep`
/// takes each valid experience with its line and returns the problems it finds in it,
/// each with its kind (what it says without the line number, by which repeated
/// problems are grouped) and its span in the file ([`Line::span`]). Every bad line is
/// reported, each problem shown in a source of its own line; without problems, the
/// number of experiences read.
pub fn stream_experiences(
    path: &Path,
    mut keep: impl FnMut(Experience, &Line) -> Vec<(String, Problem)>,
) -> Result<usize, Diagnostics> {
    let name = path.display().to_string();
    let fail = |code: &'static str, what: String, help: &str| -> Diagnostics {
        Problem::error(code, what, Span::default())
            .help(help)
            .into()
    };
    let cannot_read = |e: std::io::Error| {
        fail(
            "capel::io",
            format!("cannot read `{name}`: {e}"),
            "check the path and the file's permissions",
        )
    };
    let mut reader: Box<dyn BufRead> = if is_std(path) {
        Box::new(BufReader::new(std::io::stdin().lock()))
    } else {
        Box::new(BufReader::with_capacity(
            1 << 20,
            File::open(path).map_err(cannot_read)?,
        ))
    };
    let mut diags = LineProblems::default();
    let (mut buf, mut offset, mut number, mut read) = (Vec::new(), 0, 0, 0);
    loop {
        buf.clear();
        let n = (&mut reader)
            .take(MAX_LINE + 1)
            .read_until(b'\n', &mut buf)
            .map_err(cannot_read)?;
        if n == 0 {
            break;
        }
        let start = offset;
        offset += n;
        number += 1;
        if n as u64 > MAX_LINE {
            return Err(fail(
                "capel::io::too-large",
                format!(
                    "{name}:{number}: the line is longer than {} MiB",
                    MAX_LINE >> 20
                ),
                "each line holds one experience; check that this is a JSON Lines file",
            ));
        }
        let Ok(raw) = std::str::from_utf8(&buf) else {
            return Err(fail(
                "capel::io",
                format!("{name}:{number}: the line is not UTF-8 text"),
                "capel's files are UTF-8 text",
            ));
        };
        let Some((line, body)) = Line::of(number, start, raw) else {
            continue;
        };
        let src = line_source(&name, number, start, body);
        let Some(e) = parse_line(body, &line, &name, &src, &mut diags) else {
            if diags.shown() >= MAX_PROBLEMS {
                diags.stopped_at(number);
                break;
            }
            continue;
        };
        read += 1;
        for (kind, p) in keep(e, &line) {
            diags.push(kind, p.in_source(&src));
        }
        if diags.shown() >= MAX_PROBLEMS {
            diags.stopped_at(number);
            break;
        }
    }
    diags.finish().into_result(read)
}

/// A serde error without its position: the same mistake on every line reads the same.
fn json_error_kind(e: &serde_json::Error) -> String {
    let text = e.to_string();
    match text.rfind(" at line ") {
        Some(i) => text[..i].to_string(),
        None => text,
    }
}

/// Lines a repeated per-line problem is reported for before the rest are counted.
pub const REPEATS_SHOWN: usize = 3;

/// The per-line problems of one file. A problem repeated on many lines (a domain that
/// lacks a predicate every line uses) is reported for its first [`REPEATS_SHOWN`] lines;
/// one more problem, at the last line, counts the others.
#[derive(Default)]
pub struct LineProblems {
    problems: Vec<Problem>,
    /// Per kind of problem: how many lines had it, and the last line not shown.
    repeats: Vec<(String, usize, Option<Problem>)>,
    /// The line reading stopped after, when it stopped before the end.
    stopped: Option<usize>,
}

impl LineProblems {
    /// Adds `p`, a problem of kind `kind` (what it says, without the line).
    pub fn push(&mut self, kind: String, p: Problem) {
        match self.repeats.iter_mut().find(|(k, _, _)| *k == kind) {
            Some((_, n, last)) => {
                *n += 1;
                if *n <= REPEATS_SHOWN {
                    self.problems.push(p);
                } else {
                    *last = Some(p);
                }
            }
            None => {
                self.repeats.push((kind, 1, None));
                self.problems.push(p);
            }
        }
    }

    /// How many problems will be shown.
    pub fn shown(&self) -> usize {
        self.problems.len()
    }

    /// Records that reading stopped after line `number`, with problems enough.
    pub fn stopped_at(&mut self, number: usize) {
        self.stopped = Some(number);
    }

    /// The problems to show: each kind's first [`REPEATS_SHOWN`] lines, then one counting
    /// the rest, and where reading stopped, if it stopped early.
    pub fn finish(mut self) -> Diagnostics {
        for (kind, n, last) in self.repeats {
            if let Some(last) = last {
                let more = n - REPEATS_SHOWN;
                let plural = if more == 1 { "" } else { "s" };
                self.problems.push(Problem {
                    message: format!("{more} more line{plural} with the same problem: {kind}"),
                    label: "the last of them".to_string(),
                    ..last
                });
            }
        }
        if let (Some(number), Some(last)) = (self.stopped, self.problems.last().cloned()) {
            self.problems.push(Problem {
                message: format!(
                    "stopped reading after line {number}: {MAX_PROBLEMS} problems are enough to go on with"
                ),
                label: "the last line read".to_string(),
                help: Some("fix these, then check the file again".to_string()),
                ..last
            });
        }
        Diagnostics::new(self.problems)
    }
}

/// How far a direction's length may be from 1.
pub const UNIT_TOLERANCE: f64 = 1e-6;

/// The span of `"key"` in a line, or the whole line.
fn key_span(line: &Line, body: &str, key: &str) -> Span {
    match body.find(&format!("\"{key}\"")) {
        Some(at) => Span::new(line.span.start + at, line.span.start + at + key.len() + 2),
        None => line.span,
    }
}

/// What serde cannot see in a parsed experience: unit directions, an object name that
/// is a name and appears in the before-state, atoms written `(pred args...)`.
fn validate(e: &Experience, body: &str, line: &Line, path: &str) -> Vec<Problem> {
    let mut out = Vec::new();
    let at = |key: &str| key_span(line, body, key);
    let n = line.number;
    for (key, d) in [
        ("direction", Some(e.direction)),
        ("executed_direction", e.executed_direction),
    ] {
        let Some(d) = d else { continue };
        let length = d.iter().map(|x| x * x).sum::<f64>().sqrt();
        let what = if d.iter().any(|x| !x.is_finite()) || !length.is_finite() {
            "has a component too large to be a direction".to_string()
        } else if length == 0.0 {
            "is the zero vector".to_string()
        } else if (length - 1.0).abs() > UNIT_TOLERANCE {
            format!("is not a unit vector (length {length})")
        } else {
            continue;
        };
        out.push(
            Problem::error(
                "capel::experience::direction",
                format!("{path}:{n}: `{key}` [{}, {}, {}] {what}", d[0], d[1], d[2]),
                at(key),
            )
            .label("not a unit direction")
            .help(format!(
                "write `{key}` as a unit vector in the grasped object's frame (length 1 within {UNIT_TOLERANCE}), e.g. [1.0, 0.0, 0.0]"
            )),
        );
    }
    if !is_name(&e.object) {
        out.push(
            Problem::error(
                "capel::experience::object",
                format!("{path}:{n}: `object` {:?} is not an object name", e.object),
                at("object"),
            )
            .label("not a name")
            .help("name the grasped object as in the scenario, e.g. \"o3\" (letters, digits, `_` and `-`, not starting with a digit)"),
        );
    }
    for (key, atoms) in [("before", &e.before), ("after", &e.after)] {
        for a in atoms {
            let inner = a.strip_prefix('(').and_then(|r| r.strip_suffix(')'));
            let ok = inner.is_some_and(|i| {
                let mut words = i.split_whitespace();
                words.next().is_some_and(is_name) && words.all(is_name)
            });
            if !ok {
                out.push(
                    Problem::error(
                        "capel::experience::atom",
                        format!("{path}:{n}: `{key}` holds {a:?}, not a ground atom"),
                        at(key),
                    )
                    .label("in this state")
                    .help("write each atom as `(predicate object ...)` with its parentheses, e.g. \"(jointClosed o3)\""),
                );
            }
        }
    }
    let mentions = |atom: &String| {
        atom.trim_start_matches('(')
            .trim_end_matches(')')
            .split_whitespace()
            .skip(1)
            .any(|w| w == e.object)
    };
    if is_name(&e.object) && !e.before.iter().any(mentions) {
        out.push(
            Problem::error(
                "capel::experience::object",
                format!(
                    "{path}:{n}: object `{}` is in no atom of the before-state",
                    e.object
                ),
                at("object"),
            )
            .label("in no atom")
            .help("the before-state lists every true atom, the grasped object's type among them, e.g. \"(handle o3)\""),
        );
    }
    out
}

/// The column serde reports, as a one-character span inside the line.
fn json_error_span(line: &Line, body: &str, e: &serde_json::Error) -> Span {
    let col = e.column().saturating_sub(1).min(body.len());
    let at = line.span.start + col;
    if body.is_empty() {
        line.span
    } else {
        Span::new(
            at.min(line.span.end.saturating_sub(1)),
            (at + 1).min(line.span.end),
        )
    }
}

/// Reads a `.jsonl` file as a stream ([`stream_experiences`]): its experiences with their
/// lines, or every bad line's problems.
pub fn read_experiences(path: &Path) -> Result<Vec<(Experience, Line)>, Diagnostics> {
    let mut out = Vec::new();
    stream_experiences(path, |e, line| {
        out.push((e, *line));
        Vec::new()
    })?;
    Ok(out)
}

/// One compact JSON object per line, in the given order.
pub fn to_jsonl(experiences: &[Experience]) -> Result<String, serde_json::Error> {
    let mut out = String::new();
    for e in experiences {
        out.push_str(&serde_json::to_string(e)?);
        out.push('\n');
    }
    Ok(out)
}

/// Writes experiences as JSON Lines, atomically.
pub fn write_experiences(path: &Path, experiences: &[Experience]) -> miette::Result<()> {
    let text = to_jsonl(experiences).map_err(|e| {
        miette::miette!("cannot serialise experiences for `{}`: {e}", path.display())
    })?;
    write_atomic(path, text.as_bytes()).map_err(|e| {
        miette::miette!(
            help = "check that the directory exists and is writable",
            "cannot write `{}`: {e}",
            path.display()
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reports_every_bad_line_with_its_number() {
        let text = "{\"object\":\"o1\",\"direction\":[1,0,0],\"before\":[\"(a o1)\"],\"after\":[]}\n\nnot json\n{\"object\":\"o1\"}\n";
        let d = parse_experiences(text, "data.jsonl").unwrap_err();
        assert_eq!(d.problems.len(), 2);
        assert!(
            d.problems[0].message.starts_with("data.jsonl:3:"),
            "{}",
            d.problems[0].message
        );
        assert!(
            d.problems[1].message.starts_with("data.jsonl:4:"),
            "{}",
            d.problems[1].message
        );
    }

    #[test]
    fn a_repeated_problem_is_shown_three_times_then_counted() {
        let text = "{\"object\":\"o1\"}\n".repeat(100);
        let d = parse_experiences(&text, "data.jsonl").unwrap_err();
        assert_eq!(d.problems.len(), REPEATS_SHOWN + 1);
        let last = &d.problems[REPEATS_SHOWN];
        assert!(
            last.message.starts_with("97 more lines"),
            "{}",
            last.message
        );
        let last_line = text.len() - "{\"object\":\"o1\"}\n".len();
        assert!(
            last.span.start >= last_line,
            "at the last line: {:?}",
            last.span
        );
    }

    #[test]
    fn round_trips_and_keeps_unknown_fields() {
        let text = "{\"object\":\"o1\",\"direction\":[1.0,0.0,0.0],\"before\":[\"(a o1)\"],\"after\":[],\"colour\":\"red\"}\n";
        let (exps, _) = parse_experiences(text, "d.jsonl").unwrap();
        assert_eq!(exps[0].1.number, 1);
        let back = to_jsonl(&[exps[0].0.clone()]).unwrap();
        assert!(back.contains("\"colour\":\"red\""));
        let (again, _) = parse_experiences(&back, "d.jsonl").unwrap();
        assert_eq!(again[0].0, exps[0].0);
    }
}
