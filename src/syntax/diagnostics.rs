//! Diagnostics: every syntax and semantic error of a file, as miette reports.
//!
//! A [`Problem`] is one error with its file, a labelled span and a help line; a
//! [`Diagnostics`] holds all problems found, so a file's errors are reported at once.

use std::fmt;
use std::sync::Arc;

use miette::{
    Diagnostic, LabeledSpan, MietteError, MietteSpanContents, Severity, SourceCode, SourceSpan,
    SpanContents,
};

use super::span::Span;

/// The text of one file, shared by all problems found in it.
pub type Source = Arc<SourceFile>;

/// Makes the shared source of a file for its diagnostics.
pub fn source(path: &str, text: &str) -> Source {
    Arc::new(SourceFile {
        name: path.to_string(),
        text: text.to_string(),
        offset: 0,
        first_line: 0,
    })
}

/// The source of one line of a file too large to hold whole (a streamed experience
/// file): `text` is line `number` (1-based), which starts at byte `offset` of the file.
/// Problems keep their spans in the file, and are drawn with the line's own number.
pub fn line_source(path: &str, number: usize, offset: usize, text: &str) -> Source {
    Arc::new(SourceFile {
        name: path.to_string(),
        text: text.to_string(),
        offset,
        first_line: number.saturating_sub(1),
    })
}

/// Lines longer than this many bytes (wider than a terminal; a JSON Lines experience is
/// 500 to 2,000) are shown cut around the span, and are not shown as context.
const LONG_LINE: usize = 240;
/// How much of a long line is shown: bytes before the span's start, and in all.
const SHOWN_BEFORE: usize = 60;
const SHOWN: usize = 200;

/// A named file text for miette. A long line (a JSON Lines experience, a fuzzed file) is shown
/// as a window around the span: miette cannot draw a label past column 65,535, and a
/// megabyte of context helps no one. The problem's span itself is kept whole.
#[derive(Debug)]
pub struct SourceFile {
    name: String,
    text: String,
    /// Where `text` starts in the file: 0 for a whole file, a line's start for a
    /// [`line_source`]. Spans are in the file; `text` is read at `span - offset`.
    offset: usize,
    /// The 0-based line of the file `text` starts at.
    first_line: usize,
}

impl SourceFile {
    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn inner(&self) -> &String {
        &self.text
    }

    /// The part of a long line shown for `span`: `None` when the lines the span touches
    /// are short enough to show whole.
    fn window(&self, span: Span) -> Option<(usize, usize)> {
        let text = &self.text;
        let start = span.start.min(text.len());
        let end = span.end.clamp(start, text.len());
        let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = text[end..].find('\n').map_or(text.len(), |i| end + i);
        let longest = text[line_start..line_end]
            .split('\n')
            .map(str::len)
            .max()
            .unwrap_or(0);
        if longest <= LONG_LINE {
            return None;
        }
        let first_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
        let from = floor_char(text, start.saturating_sub(SHOWN_BEFORE).max(line_start));
        let to = ceil_char(text, (from + SHOWN).min(first_end).max(start));
        Some((from, to))
    }

    /// `span` as drawn: cut to the window of a long line.
    fn shown(&self, span: Span) -> Span {
        match self.window(span) {
            Some((_, to)) => Span::new(span.start, span.end.clamp(span.start, to)),
            None => span,
        }
    }
}

fn floor_char(text: &str, mut i: usize) -> usize {
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn ceil_char(text: &str, mut i: usize) -> usize {
    while !text.is_char_boundary(i) {
        i += 1;
    }
    i
}

impl SourceCode for SourceFile {
    fn read_span<'a>(
        &'a self,
        span: &SourceSpan,
        context_lines_before: usize,
        context_lines_after: usize,
    ) -> Result<Box<dyn SpanContents<'a> + 'a>, MietteError> {
        let local = span.offset().saturating_sub(self.offset);
        let span = &SourceSpan::from((local, span.len()));
        let asked = Span::new(local, local + span.len());
        let whole = |before, after| {
            self.text
                .read_span(span, before, after)
                .map(|c| (c.data(), *c.span(), c.line(), c.column(), c.line_count()))
        };
        let (data, at, line, column, line_count) = match self.window(asked) {
            None => {
                let contents = whole(context_lines_before, context_lines_after)?;
                // A long line among the context lines: show the span's lines alone.
                if contents
                    .0
                    .split(|&b| b == b'\n')
                    .any(|l| l.len() > LONG_LINE)
                {
                    whole(0, 0)?
                } else {
                    contents
                }
            }
            Some((from, to)) => {
                let start = asked.start.min(self.text.len());
                let line_start = self.text[..start].rfind('\n').map_or(0, |i| i + 1);
                let line = self.text[..line_start].matches('\n').count();
                let column = self.text[line_start..start].chars().count();
                let data = &self.text.as_bytes()[from..to];
                (data, (from, to - from).into(), line, column, 0)
            }
        };
        let at = SourceSpan::from((at.offset() + self.offset, at.len()));
        let line = line + self.first_line;
        let contents =
            MietteSpanContents::new_named(self.name.clone(), data, at, line, column, line_count)
                .with_language("lisp");
        Ok(Box::new(contents))
    }
}

/// One error in one file.
#[derive(Clone)]
pub struct Problem {
    /// A stable code, e.g. `capel::syntax`, `capel::check::arity`.
    pub code: &'static str,
    /// Lowercase, user names in backticks.
    pub message: String,
    /// The text the problem is about (empty: the file as a whole).
    pub span: Span,
    /// What the span shows.
    pub label: String,
    /// How to fix it.
    pub help: Option<String>,
    /// Error or warning.
    pub severity: Severity,
    /// The file the span points into, when known.
    pub src: Option<Source>,
    /// A machine-applicable fix, when one is certain enough to offer (an editor's quick
    /// fix): the nearest known name for a misspelled one, the missing `)`.
    pub fix: Option<Box<Fix>>,
}

/// Replace the text of `span` with `text` (an empty span inserts).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Fix {
    /// The text replaced.
    pub span: Span,
    /// The text to put there.
    pub text: String,
}

impl Problem {
    /// An error with `code` and `message` at `span`, with no label, help or source yet.
    pub fn error(code: &'static str, message: impl Into<String>, span: Span) -> Self {
        Problem {
            code,
            message: message.into(),
            span,
            label: String::new(),
            help: None,
            severity: Severity::Error,
            src: None,
            fix: None,
        }
    }

    /// Offers `name` in place of the problem's span (the nearest known name).
    pub fn replace_with(mut self, name: Option<&str>) -> Self {
        self.fix = name.map(|n| {
            Box::new(Fix {
                span: self.span,
                text: n.to_string(),
            })
        });
        self
    }

    /// Offers `fix`.
    pub fn fix(mut self, fix: Fix) -> Self {
        self.fix = Some(Box::new(fix));
        self
    }

    /// Sets what the span shows.
    pub fn label(mut self, label: impl Into<String>) -> Self {
        self.label = label.into();
        self
    }

    /// Sets how to fix it.
    pub fn help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// Makes it a warning: reported, but the file still loads.
    pub fn warning(mut self) -> Self {
        self.severity = Severity::Warning;
        self
    }

    /// Places it in `src`, the file its span points into.
    pub fn in_source(mut self, src: &Source) -> Self {
        self.src = Some(src.clone());
        self
    }

    /// The file this problem is in, if known.
    pub fn path(&self) -> Option<&str> {
        self.src.as_ref().map(|s| s.name())
    }

    /// Whether it is an error rather than a warning.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

impl fmt::Debug for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Problem")
            .field("code", &self.code)
            .field("message", &self.message)
            .field("span", &(self.span.start..self.span.end))
            .field("label", &self.label)
            .field("help", &self.help)
            .finish()
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Problem {}

impl Diagnostic for Problem {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        Some(Box::new(self.code))
    }

    fn severity(&self) -> Option<Severity> {
        Some(self.severity)
    }

    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn fmt::Display>)
    }

    fn source_code(&self) -> Option<&dyn SourceCode> {
        self.src.as_ref().map(|s| s.as_ref() as &dyn SourceCode)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let src = self.src.as_ref()?;
        let label = (!self.label.is_empty()).then(|| self.label.clone());
        Some(Box::new(std::iter::once(LabeledSpan::new_with_span(
            label,
            src.shown(self.span),
        ))))
    }
}

/// All problems found in one or more files. Its `Display` says how many there are; the
/// problems render as related diagnostics.
#[derive(Clone, Debug, Default)]
pub struct Diagnostics {
    /// The problems, in the order found.
    pub problems: Vec<Problem>,
}

impl Diagnostics {
    /// The diagnostics of `problems`.
    pub fn new(problems: Vec<Problem>) -> Self {
        Diagnostics { problems }
    }

    /// Whether there are no problems at all.
    pub fn is_empty(&self) -> bool {
        self.problems.is_empty()
    }

    /// Whether any problem is an error (warnings alone are not).
    pub fn has_errors(&self) -> bool {
        self.problems.iter().any(Problem::is_error)
    }

    /// Appends `other`'s problems.
    pub fn extend(&mut self, other: Diagnostics) {
        self.problems.extend(other.problems);
    }

    /// Appends one problem.
    pub fn push(&mut self, p: Problem) {
        self.problems.push(p);
    }

    /// `Ok(value)` when no problem is an error.
    pub fn into_result<T>(self, value: T) -> Result<T, Diagnostics> {
        if self.has_errors() {
            Err(self)
        } else {
            Ok(value)
        }
    }

    /// Renders every problem as miette does on a terminal without colour: the form the
    /// snapshot tests keep.
    pub fn render_plain(&self) -> String {
        let handler =
            miette::GraphicalReportHandler::new_themed(miette::GraphicalTheme::unicode_nocolor())
                .with_width(100)
                .with_links(false);
        let mut out = String::new();
        for p in &self.problems {
            // INVARIANT: writing into a String cannot fail.
            let _ = handler.render_report(&mut out, p);
        }
        out
    }
}

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let errors = self.problems.iter().filter(|p| p.is_error()).count();
        let files: Vec<&str> = {
            let mut v: Vec<&str> = self.problems.iter().filter_map(Problem::path).collect();
            v.dedup();
            v
        };
        let plural = if errors == 1 { "" } else { "s" };
        match files.as_slice() {
            [one] => write!(f, "{errors} error{plural} in `{one}`"),
            _ => write!(f, "{errors} error{plural}"),
        }
    }
}

impl std::error::Error for Diagnostics {}

impl Diagnostic for Diagnostics {
    fn related<'a>(&'a self) -> Option<Box<dyn Iterator<Item = &'a dyn Diagnostic> + 'a>> {
        Some(Box::new(self.problems.iter().map(|p| p as &dyn Diagnostic)))
    }
}

impl From<Problem> for Diagnostics {
    fn from(p: Problem) -> Self {
        Diagnostics { problems: vec![p] }
    }
}
