//! An open file: its text as the editor has it, edits applied, and the conversions
//! between byte offsets (capel's spans) and LSP positions (lines, UTF-16 columns).

use std::path::{Path, PathBuf};

use lsp_types::{Position, Range, TextDocumentContentChangeEvent, Uri};

use crate::syntax::Span;

/// One open file.
#[derive(Clone, Debug)]
pub struct Document {
    pub uri: Uri,
    pub path: PathBuf,
    pub text: String,
    pub version: i32,
    pub lines: LineIndex,
}

impl Document {
    pub fn new(uri: Uri, text: String, version: i32) -> Self {
        let path = uri_to_path(&uri);
        Document {
            uri,
            path,
            lines: LineIndex::new(&text),
            text,
            version,
        }
    }

    /// Applies the editor's changes in order. A range past the end is clamped to it.
    pub fn apply(&mut self, changes: Vec<TextDocumentContentChangeEvent>, version: i32) {
        for c in changes {
            match c.range {
                None => self.text = c.text,
                Some(r) => {
                    let a = self.lines.offset(&self.text, r.start);
                    let b = self.lines.offset(&self.text, r.end);
                    let (a, b) = (a.min(b), a.max(b));
                    self.text.replace_range(a..b, &c.text);
                }
            }
            self.lines = LineIndex::new(&self.text);
        }
        self.version = version;
    }

    pub fn position(&self, offset: usize) -> Position {
        self.lines.position(&self.text, offset)
    }

    pub fn range(&self, span: Span) -> Range {
        Range::new(self.position(span.start), self.position(span.end))
    }

    pub fn offset(&self, p: Position) -> usize {
        self.lines.offset(&self.text, p)
    }

    /// The file kind by extension: `capel`, `rules` or `scenario`.
    pub fn kind(&self) -> Option<&str> {
        self.path.extension().and_then(|e| e.to_str())
    }
}

/// Where each line starts, in bytes.
#[derive(Clone, Debug, Default)]
pub struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    /// The line starts of `text`.
    pub fn new(text: &str) -> Self {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        LineIndex { starts }
    }

    /// The position of byte `offset` (clamped to the text, and back to a character
    /// boundary).
    pub fn position(&self, text: &str, offset: usize) -> Position {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self
            .starts
            .partition_point(|&s| s <= offset)
            .saturating_sub(1);
        let start = self.starts.get(line).copied().unwrap_or(0).min(offset);
        let col: usize = text[start..offset].chars().map(char::len_utf16).sum();
        Position::new(to_u32(line), to_u32(col))
    }

    /// The range of `span` in `text` (a file that is not open, e.g. a URDF file).
    pub fn range(&self, text: &str, span: Span) -> Range {
        Range::new(
            self.position(text, span.start),
            self.position(text, span.end),
        )
    }

    /// The byte offset of a position; a line past the end is the end of the text, a
    /// column past the end of its line is the line's end.
    pub fn offset(&self, text: &str, p: Position) -> usize {
        let Some(&start) = self.starts.get(p.line as usize) else {
            return text.len();
        };
        let end = self
            .starts
            .get(p.line as usize + 1)
            .map_or(text.len(), |&e| e.saturating_sub(1));
        let line = &text[start..end.max(start)];
        let mut units = 0usize;
        for (i, c) in line.char_indices() {
            if units >= p.character as usize {
                return start + i;
            }
            units += c.len_utf16();
        }
        start + line.len()
    }
}

fn to_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

/// The path a `file:` URI names (percent-decoded); other URIs are taken as paths as
/// they are, so that they name no file on disk.
pub fn uri_to_path(uri: &Uri) -> PathBuf {
    let s = uri.as_str();
    match s.strip_prefix("file://") {
        Some(rest) => {
            // `file://host/path`: only the local host is meant.
            let path = match rest.find('/') {
                Some(i) => &rest[i..],
                None => rest,
            };
            PathBuf::from(percent_decode(path))
        }
        None => PathBuf::from(s),
    }
}

/// The `file:` URI of a path.
pub fn path_to_uri(path: &Path) -> Option<Uri> {
    let abs = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().ok()?.join(path)
    };
    let mut s = String::from("file://");
    for b in abs.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            s.push(b as char);
        } else {
            s.push_str(&format!("%{b:02X}"));
        }
    }
    s.parse().ok()
}

fn percent_decode(s: &str) -> String {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = |b: u8| (b as char).to_digit(16);
        if bytes[i] == b'%'
            && let (Some(h), Some(l)) = (
                bytes.get(i + 1).and_then(|&b| hex(b)),
                bytes.get(i + 2).and_then(|&b| hex(b)),
            )
        {
            out.push((h * 16 + l) as u8);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
#[allow(clippy::panic, reason = "test code: a failure should stop the run")]
mod tests {
    use super::*;

    #[test]
    fn positions_count_utf16_units_and_clamp() {
        let text = "ab\n\u{e9}\u{1f600}x\n";
        let l = LineIndex::new(text);
        let x = text.find('x').unwrap_or_default();
        assert_eq!(l.position(text, x), Position::new(1, 3));
        assert_eq!(l.offset(text, Position::new(1, 3)), x);
        assert_eq!(l.offset(text, Position::new(1, 99)), x + 1);
        assert_eq!(l.offset(text, Position::new(99, 0)), text.len());
        assert_eq!(l.position(text, 999), Position::new(2, 0));
        // Inside the emoji: back to its start.
        assert_eq!(l.position(text, x - 2), Position::new(1, 1));
    }

    #[test]
    fn a_file_uri_round_trips_with_spaces() {
        let p = PathBuf::from("/tmp/a b/c%.capel");
        let uri = path_to_uri(&p).unwrap_or_else(|| panic!("no uri"));
        assert_eq!(uri.as_str(), "file:///tmp/a%20b/c%25.capel");
        assert_eq!(uri_to_path(&uri), p);
    }
}
