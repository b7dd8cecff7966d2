//! The wire: `Content-Length` framed JSON-RPC messages on a byte stream. A frame that is
//! not JSON, or not a JSON-RPC message, is handed on as [`Incoming::Malformed`] (the
//! server answers it with an error) and reading goes on with the next frame.

use std::io::{self, BufRead, Read, Write};

use lsp_server::Message;

/// The largest message read; a longer one is skipped unread (a parse error), so memory
/// stays bounded whatever a client sends.
pub const MAX_MESSAGE: usize = 64 << 20;

/// One frame read from the client.
#[derive(Debug)]
pub enum Incoming {
    Message(Message),
    /// A frame that is no JSON-RPC message: the JSON-RPC error code to answer with
    /// (parse error or invalid request), the request id when one could be read, and why.
    Malformed {
        code: i32,
        id: Option<serde_json::Value>,
        reason: String,
    },
}

/// JSON-RPC's "parse error": the frame is not JSON.
pub const PARSE_ERROR: i32 = -32700;
/// JSON-RPC's "invalid request": JSON, but not a request, response or notification.
pub const INVALID_REQUEST: i32 = -32600;

/// Reads the next frame; `Ok(None)` at the end of the stream.
pub fn read<R: BufRead>(input: &mut R) -> io::Result<Option<Incoming>> {
    let mut length: Option<Result<usize, String>> = None;
    let mut bytes = Vec::new();
    let mut any_header = false;
    loop {
        bytes.clear();
        // Header lines are short; a longer one is garbage, read in bounded pieces (and
        // bytes that are no UTF-8 are garbage too, not an end of the session).
        let n = <&mut R as Read>::take(&mut *input, 4096).read_until(b'\n', &mut bytes)?;
        let line = String::from_utf8_lossy(&bytes);
        if n == 0 {
            return Ok(if any_header {
                Some(malformed(
                    PARSE_ERROR,
                    None,
                    "the stream ended inside a header",
                ))
            } else {
                None
            });
        }
        let header = line.trim_end_matches(['\r', '\n']);
        if header.is_empty() {
            if any_header {
                break;
            }
            continue;
        }
        any_header = true;
        if let Some((name, value)) = header.split_once(':')
            && name.trim().eq_ignore_ascii_case("content-length")
        {
            length = Some(
                value
                    .trim()
                    .parse::<usize>()
                    .map_err(|_| format!("`Content-Length: {}` is not a length", value.trim())),
            );
        }
    }
    let length = match length {
        None => {
            return Ok(Some(malformed(
                PARSE_ERROR,
                None,
                "a frame without `Content-Length`",
            )));
        }
        Some(Err(e)) => return Ok(Some(malformed(PARSE_ERROR, None, &e))),
        Some(Ok(n)) => n,
    };
    if length > MAX_MESSAGE {
        let skipped = io::copy(
            &mut <&mut R as Read>::take(&mut *input, length as u64),
            &mut io::sink(),
        )?;
        if (skipped as usize) < length {
            return Ok(None);
        }
        return Ok(Some(malformed(
            PARSE_ERROR,
            None,
            &format!("a message of {length} bytes, over the limit of {MAX_MESSAGE}"),
        )));
    }
    let mut body = vec![0; length];
    if let Err(e) = input.read_exact(&mut body) {
        return match e.kind() {
            io::ErrorKind::UnexpectedEof => Ok(None),
            _ => Err(e),
        };
    }
    Ok(Some(decode(&body)))
}

fn malformed(code: i32, id: Option<serde_json::Value>, reason: &str) -> Incoming {
    Incoming::Malformed {
        code,
        id,
        reason: reason.to_string(),
    }
}

/// A frame's body as a message.
fn decode(body: &[u8]) -> Incoming {
    let value: serde_json::Value = match serde_json::from_slice(body) {
        Ok(v) => v,
        Err(e) => return malformed(PARSE_ERROR, None, &format!("not JSON: {e}")),
    };
    let id = value
        .get("id")
        .filter(|id| id.is_number() || id.is_string())
        .cloned();
    let shaped = match value.get("method") {
        Some(m) => m.is_string(),
        None => id.is_some() && (value.get("result").is_some() || value.get("error").is_some()),
    };
    if !shaped {
        return malformed(
            INVALID_REQUEST,
            id,
            "not a JSON-RPC message: no `method` string, and no response",
        );
    }
    match serde_json::from_value::<Message>(value) {
        Ok(m) => Incoming::Message(m),
        Err(e) => malformed(INVALID_REQUEST, id, &format!("not a JSON-RPC message: {e}")),
    }
}

/// Writes one frame.
pub fn write(output: &mut impl Write, value: &serde_json::Value) -> io::Result<()> {
    let body = serde_json::to_string(value).map_err(io::Error::other)?;
    write!(output, "Content-Length: {}\r\n\r\n{body}", body.len())?;
    output.flush()
}

#[cfg(test)]
#[allow(clippy::panic, reason = "test code: a failure should stop the run")]
mod tests {
    use super::*;

    fn frames(bytes: &[u8]) -> Vec<String> {
        let mut input = io::BufReader::new(bytes);
        let mut out = Vec::new();
        while let Some(f) = read(&mut input).unwrap_or_else(|e| panic!("{e}")) {
            out.push(match f {
                Incoming::Message(Message::Notification(n)) => format!("notification {}", n.method),
                Incoming::Message(m) => format!("message {}", serde_json::json!(m)),
                Incoming::Malformed { code, id, .. } => format!("malformed {code} {id:?}"),
            });
        }
        out
    }

    #[test]
    fn a_bad_frame_is_reported_and_the_next_one_read() {
        let good = r#"{"jsonrpc":"2.0","method":"exit"}"#;
        let odd = r#"{"id":7,"method":5}"#;
        let text = format!(
            "Content-Length: 5\r\n\r\n{{oops\
             Content-Length: {}\r\n\r\n{odd}\
             Content-Type: x\r\n\r\n\
             Content-Length: {}\r\n\r\n{good}",
            odd.len(),
            good.len()
        );
        assert_eq!(
            frames(text.as_bytes()),
            [
                "malformed -32700 None".to_string(),
                "malformed -32600 Some(Number(7))".to_string(),
                "malformed -32700 None".to_string(),
                "notification exit".to_string(),
            ]
        );
    }

    #[test]
    fn a_header_that_is_no_utf8_is_a_parse_error() {
        let good = r#"{"jsonrpc":"2.0","method":"exit"}"#;
        let mut text = b"Content-Length: \xff\xfe\r\n\r\n".to_vec();
        text.extend(format!("Content-Length: {}\r\n\r\n{good}", good.len()).bytes());
        assert_eq!(
            frames(&text),
            ["malformed -32700 None", "notification exit"]
        );
    }

    #[test]
    fn a_truncated_frame_ends_the_stream() {
        assert!(frames(b"Content-Length: 100\r\n\r\n{}").is_empty());
    }
}
