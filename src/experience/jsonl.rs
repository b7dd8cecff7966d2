//! JSON Lines: one experience a line. A line that does not parse is a diagnostic naming
//! the file and the line; every bad line of a file is reported at once.

use std::path::Path;

use std::fs::File;
use std::io::{BufRead, BufReader, Read};

use rayon::prelude::*;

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
        let body = Line::body(raw);
        let line = Line {
            number,
            span: Span::new(start, start + body.len()),
        };
        (!body.trim().is_empty()).then_some((line, body))
    }

    /// A line's text without its line break.
    fn body(raw: &str) -> &str {
        raw.trim_end_matches(['\n', '\r'])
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
        match parse_line(body, &line, path) {
            Ok(e) => out.push((e, line)),
            Err(problems) => {
                for (kind, p) in problems {
                    diags.push(kind, p.in_source(&src));
                }
            }
        }
    }
    diags.finish().into_result((out, src))
}

/// One line's experience, or its problems, each with its kind ([`LineProblems::push`]).
fn parse_line(body: &str, line: &Line, path: &str) -> Result<Experience, Vec<(String, Problem)>> {
    match serde_json::from_str::<Experience>(body) {
        Ok(e) => {
            let problems = validate(&e, body, line, path);
            if problems.is_empty() {
                Ok(e)
            } else {
                Err(problems
                    .into_iter()
                    .map(|p| (p.code.to_string(), p))
                    .collect())
            }
        }
        Err(e) => Err(vec![(
            json_error_kind(&e),
            Problem::error(
                "capel::experience::json",
                format!("{path}:{}: not an experience: {e}", line.number),
                json_error_span(line, body, &e),
            )
            .label("here")
            .help(
                "each line is one JSON object with `object`, `direction` ([x, y, z]), `before` and `after` (lists of atoms such as \"(jointClosed o3)\")",
            ),
        )]),
    }
}

/// The longest line an experience file may hold: 64 MiB (an experience is 500 to
/// 2,000 bytes).
pub const MAX_LINE: u64 = 64 << 20;

/// Problems after which reading a file stops: the rest of a file that bad would only
/// repeat them.
pub const MAX_PROBLEMS: usize = 100;

/// Lines read and parsed together by [`stream_experiences`], and the text after which a
/// batch ends: a few MiB in memory at a time.
const BATCH: usize = 2048;
const BATCH_BYTES: usize = 8 << 20;

/// Reads experiences from `path` (`-`: standard input) as a stream, in batches of 2,048
/// lines or 8 MiB of text parsed on the pool's threads, so that the
/// file's text is never held whole: memory grows with what `keep` keeps. `keep` is
/// called in file order, as reading a line at a time would; it takes each valid
/// experience with its line and returns the problems it finds in it,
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
    let (mut offset, mut number, mut read) = (0, 0, 0);
    let mut batch: Vec<(Line, String)> = Vec::with_capacity(BATCH);
    loop {
        // A batch of lines is read, parsed on the pool's threads, and then taken in
        // file order, so that what is kept and reported is what a line at a time gives.
        // A line that cannot be read ends the batch; it is reported only if the lines
        // before it leave reading going.
        batch.clear();
        let (mut fatal, mut bytes) = (None, 0);
        while batch.len() < BATCH && bytes < BATCH_BYTES {
            let mut buf = Vec::new();
            let n = match (&mut reader).take(MAX_LINE + 1).read_until(b'\n', &mut buf) {
                Ok(n) => n,
                Err(e) => {
                    fatal = Some(cannot_read(e));
                    break;
                }
            };
            if n == 0 {
                break;
            }
            let start = offset;
            offset += n;
            number += 1;
            bytes += n;
            if n as u64 > MAX_LINE {
                fatal = Some(fail(
                    "capel::io::too-large",
                    format!(
                        "{name}:{number}: the line is longer than {} MiB",
                        MAX_LINE >> 20
                    ),
                    "each line holds one experience; check that this is a JSON Lines file",
                ));
                break;
            }
            let Ok(raw) = String::from_utf8(buf) else {
                fatal = Some(fail(
                    "capel::io",
                    format!("{name}:{number}: the line is not UTF-8 text"),
                    "capel's files are UTF-8 text",
                ));
                break;
            };
            if let Some((line, _)) = Line::of(number, start, &raw) {
                batch.push((line, raw));
            }
        }
        let parsed: Vec<Result<Experience, Vec<(String, Problem)>>> = batch
            .par_iter()
            .map(|(line, raw)| parse_line(Line::body(raw), line, &name))
            .collect();
        for ((line, raw), result) in batch.iter().zip(parsed) {
            let src = || line_source(&name, line.number, line.span.start, Line::body(raw));
            let problems = match result {
                Ok(e) => {
                    read += 1;
                    keep(e, line)
                }
                Err(problems) => problems,
            };
            if !problems.is_empty() {
                let src = src();
                for (kind, p) in problems {
                    diags.push(kind, p.in_source(&src));
                }
            }
            if diags.shown() >= MAX_PROBLEMS {
                diags.stopped_at(line.number);
                return diags.finish().into_result(read);
            }
        }
        if let Some(fatal) = fatal {
            return Err(fatal);
        }
        if batch.len() < BATCH && bytes < BATCH_BYTES {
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

    /// A file in the temporary directory, removed when dropped.
    struct TempFile(std::path::PathBuf);

    impl TempFile {
        fn new(name: &str, bytes: &[u8]) -> Self {
            let path = std::env::temp_dir().join(format!("capel-{}-{name}", std::process::id()));
            std::fs::write(&path, bytes).unwrap();
            TempFile(path)
        }
    }

    impl Drop for TempFile {
        fn drop(&mut self) {
            let _ = std::fs::remove_file(&self.0);
        }
    }

    const GOOD: &str =
        "{\"object\":\"o1\",\"direction\":[1,0,0],\"before\":[\"(a o1)\"],\"after\":[]}";

    /// `(message, span)` of every problem.
    fn problems(d: &Diagnostics) -> Vec<(String, Span)> {
        d.problems
            .iter()
            .map(|p| (p.message.clone(), p.span))
            .collect()
    }

    #[test]
    fn batches_report_what_a_line_at_a_time_reports() {
        // Bad lines on both sides of the first batch boundaries, blank lines, and one
        // deep in the file; the stream must report what the whole text's parse does.
        let bad = [
            3,
            BATCH - 1,
            BATCH,
            BATCH + 1,
            BATCH + 2,
            2 * BATCH + 7,
            4500,
        ];
        let lines: Vec<String> = (1..=5000)
            .map(|n| match n {
                _ if n % 2 == 0 && n == BATCH + 2 => String::new(),
                _ if bad.contains(&n) && n % 2 == 0 => "not json".to_string(),
                _ if bad.contains(&n) => "{\"object\":\"o1\"}".to_string(),
                _ if n % 97 == 0 => "   ".to_string(),
                _ => GOOD.to_string(),
            })
            .collect();
        let text = lines.join("\n") + "\n";
        let whole = parse_experiences(&text, "data.jsonl").unwrap_err();
        let file = TempFile::new("batches.jsonl", text.as_bytes());
        let mut kept = Vec::new();
        let streamed = stream_experiences(&file.0, |_, line| {
            kept.push(line.number);
            Vec::new()
        })
        .unwrap_err();
        assert_eq!(problems(&streamed).len(), problems(&whole).len());
        for (s, w) in problems(&streamed).iter().zip(problems(&whole)) {
            assert_eq!(
                s.0.replace(&file.0.display().to_string(), "data.jsonl"),
                w.0
            );
            assert_eq!(s.1, w.1);
        }
        let blank = lines.iter().filter(|l| l.trim().is_empty()).count();
        assert_eq!(kept.len(), 5000 - blank - (bad.len() - 1));
        assert!(kept.windows(2).all(|w| w[0] < w[1]), "kept in file order");
    }

    #[test]
    fn reading_stops_at_the_problem_limit_before_a_later_unreadable_line() {
        // Every experience brings a problem of its own kind, so reading stops at line
        // MAX_PROBLEMS; a line that is not UTF-8 after it, in the same batch or a later
        // one, is never reached, and one before it is reported alone.
        let keep_all_bad = |_: Experience, line: &Line| {
            vec![(
                format!("kind {}", line.number),
                Problem::error("test", format!("line {}", line.number), line.span),
            )]
        };
        for (at, reached) in [(MAX_PROBLEMS + 50, false), (BATCH + 9, false), (50, true)] {
            let mut bytes = Vec::new();
            for n in 1..=BATCH + 20 {
                if n == at {
                    bytes.extend_from_slice(b"\xff\xfe\n");
                } else {
                    bytes.extend_from_slice(GOOD.as_bytes());
                    bytes.push(b'\n');
                }
            }
            let file = TempFile::new(&format!("limit-{at}.jsonl"), &bytes);
            let d = stream_experiences(&file.0, keep_all_bad).unwrap_err();
            if reached {
                assert_eq!(d.problems.len(), 1);
                assert!(d.problems[0].message.contains(":50: the line is not UTF-8"));
            } else {
                assert_eq!(d.problems[0].message, "line 1");
                assert!(
                    d.problems.iter().all(|p| !p.message.contains("UTF-8")),
                    "the unreadable line at {at} is past the stop"
                );
                let last = &d.problems[d.problems.len() - 1].message;
                assert!(
                    last.starts_with(&format!("stopped reading after line {MAX_PROBLEMS}:")),
                    "{last}"
                );
            }
        }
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
