//! HTTP/1.1 on the wire for `arkad view`: reading one request from a stream (the request line
//! and headers parsed by `httparse`, the body bounded by its declared `Content-Length` before
//! any of it is read) and writing one response. Generic over `Read + Write`, so the same code
//! answers a socket ([`super::server`]) and bytes in memory ([`answer_bytes`], for the fuzz
//! target). One request per connection: every response says `Connection: close`.

use std::io::{Read, Write};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;
use std::time::Instant;

use serde_json::{json, Value};

use super::api::Viewer;
use super::routes::handle;

/// Request bodies (a trajectory CSV is the largest) are refused above this size (bytes),
/// from the `Content-Length` header, before any of the body is read.
pub const MAX_BODY_BYTES: u64 = 64 << 20;

/// The request line and headers together are refused above this size (bytes): a browser's
/// are under 8 KiB.
pub const MAX_HEAD_BYTES: usize = 64 << 10;

/// Headers beyond this count are refused (431).
const MAX_HEADERS: usize = 64;

/// Bytes asked of the stream per read.
const READ_CHUNK: usize = 64 << 10;

/// One request, read in full: what [`handle`] answers.
#[derive(Debug, Clone, Default)]
pub struct Request {
    /// The method as sent (`GET`, `POST`, …; HTTP methods are case-sensitive).
    pub method: String,
    /// The request target: the path and the query string (`/api/trajectory?name=a.csv`).
    pub target: String,
    /// The headers in order, names as sent, values as text (invalid UTF-8 replaced).
    pub headers: Vec<(String, String)>,
    /// The body: exactly `Content-Length` bytes.
    pub body: Vec<u8>,
}

impl Request {
    /// The value of the first header called `name` (ASCII case-insensitive).
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }
}

/// What the viewer answers: status, content type, body, and the methods a path allows (for
/// a 405).
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    /// The HTTP status code.
    pub status: u16,
    /// The `Content-Type` header.
    pub content_type: &'static str,
    /// The body, sent with a `Content-Length` (never chunked: it is in memory anyway).
    pub body: Vec<u8>,
    /// The `Allow` header of a 405 answer.
    pub allow: Option<&'static str>,
}

impl Response {
    /// A JSON answer.
    pub fn json(status: u16, v: &Value) -> Self {
        Self {
            status,
            content_type: "application/json",
            body: v.to_string().into_bytes(),
            allow: None,
        }
    }

    /// An error: `{"error": message}`.
    pub fn error(status: u16, message: impl Into<String>) -> Self {
        Self::json(status, &json!({ "error": message.into() }))
    }

    /// The response as bytes on the wire, headers and body.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut head = format!(
            "HTTP/1.1 {} {}\r\nContent-Type: {}\r\nContent-Length: {}\r\n\
             Cache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n",
            self.status,
            reason(self.status),
            self.content_type,
            self.body.len()
        );
        if let Some(allow) = self.allow {
            head.push_str(&format!("Allow: {allow}\r\n"));
        }
        head.push_str("\r\n");
        let mut bytes = head.into_bytes();
        bytes.extend_from_slice(&self.body);
        bytes
    }
}

/// The reason phrase of each status the viewer sends (RFC 9110 §15).
fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        204 => "No Content",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        408 => "Request Timeout",
        411 => "Length Required",
        413 => "Content Too Large",
        431 => "Request Header Fields Too Large",
        500 => "Internal Server Error",
        503 => "Service Unavailable",
        505 => "HTTP Version Not Supported",
        _ => "",
    }
}

/// Why no request could be read: an answer to send, or nothing (the client sent nothing, or
/// went away).
pub enum ReadFailure {
    /// Answer this, then close.
    Answer(Response),
    /// Close without an answer.
    Silent,
}

impl From<Response> for ReadFailure {
    fn from(r: Response) -> Self {
        ReadFailure::Answer(r)
    }
}

/// The request line and headers, parsed, and where the body starts in the buffer.
struct Head {
    request: Request,
    head_len: usize,
    content_length: u64,
    expect_continue: bool,
}

/// Parses the head at the start of `buf`: `Ok(None)` while it is incomplete.
fn parse_head(buf: &[u8]) -> Result<Option<Head>, Response> {
    let mut headers = [httparse::EMPTY_HEADER; MAX_HEADERS];
    let mut parsed = httparse::Request::new(&mut headers);
    let head_len = match parsed.parse(buf) {
        Ok(httparse::Status::Complete(n)) => n,
        Ok(httparse::Status::Partial) => return Ok(None),
        Err(httparse::Error::TooManyHeaders) => {
            return Err(Response::error(
                431,
                format!("more than {MAX_HEADERS} headers"),
            ))
        }
        Err(httparse::Error::Version) => {
            return Err(Response::error(
                505,
                "only HTTP/1.0 and HTTP/1.1 are served",
            ))
        }
        Err(e) => return Err(Response::error(400, format!("malformed request: {e}"))),
    };
    let request = Request {
        method: parsed.method.unwrap_or_default().to_string(),
        target: parsed.path.unwrap_or_default().to_string(),
        headers: parsed
            .headers
            .iter()
            .map(|h| {
                (
                    h.name.to_string(),
                    String::from_utf8_lossy(h.value).trim().to_string(),
                )
            })
            .collect(),
        body: Vec::new(),
    };
    if request.header("Transfer-Encoding").is_some() {
        return Err(Response::error(
            411,
            "send the body with a Content-Length, not a Transfer-Encoding",
        ));
    }
    let content_length = content_length(&request)?;
    let expect_continue = request
        .header("Expect")
        .is_some_and(|e| e.eq_ignore_ascii_case("100-continue"));
    Ok(Some(Head {
        request,
        head_len,
        content_length,
        expect_continue,
    }))
}

/// The declared body length: 0 without the header; 413 above [`MAX_BODY_BYTES`] (digits too
/// many for a u64 included); 400 when malformed or declared twice differently.
fn content_length(request: &Request) -> Result<u64, Response> {
    let mut declared = None;
    for (_, value) in request
        .headers
        .iter()
        .filter(|(n, _)| n.eq_ignore_ascii_case("Content-Length"))
    {
        if value.is_empty() || !value.bytes().all(|b| b.is_ascii_digit()) {
            return Err(Response::error(
                400,
                format!("Content-Length {value:?} is not a byte count"),
            ));
        }
        // All digits: the only parse failure left is overflow, which is too large anyway.
        let n = value.parse::<u64>().unwrap_or(u64::MAX);
        if declared.is_some_and(|d| d != n) {
            return Err(Response::error(400, "two different Content-Length headers"));
        }
        declared = Some(n);
    }
    let n = declared.unwrap_or(0);
    if n > MAX_BODY_BYTES {
        return Err(Response::error(
            413,
            format!("the body ({n} bytes declared) is larger than {MAX_BODY_BYTES} bytes"),
        ));
    }
    Ok(n)
}

/// Reads one request from `stream`, giving up (408) at `deadline`. The head is bounded by
/// [`MAX_HEAD_BYTES`] and the body by its declared length, checked against
/// [`MAX_BODY_BYTES`] before it is read, so memory stays bounded whatever the client sends.
pub fn read_request<S: Read + Write>(
    stream: &mut S,
    deadline: Option<Instant>,
) -> Result<Request, ReadFailure> {
    let mut buf = Vec::new();
    let mut chunk = vec![0u8; READ_CHUNK];
    let head = loop {
        if let Some(head) = parse_head(&buf)? {
            break head;
        }
        if buf.len() > MAX_HEAD_BYTES {
            return Err(Response::error(
                431,
                format!("the request head is larger than {MAX_HEAD_BYTES} bytes"),
            )
            .into());
        }
        match read_some(stream, &mut chunk, deadline)? {
            0 if buf.is_empty() => return Err(ReadFailure::Silent),
            0 => return Err(Response::error(400, "the request ends inside its head").into()),
            n => buf.extend_from_slice(&chunk[..n]),
        }
    };
    let Head {
        mut request,
        head_len,
        content_length,
        expect_continue,
    } = head;
    // Within MAX_BODY_BYTES, so it fits a usize.
    let wanted = usize::try_from(content_length).unwrap_or(usize::MAX);
    if expect_continue && buf.len() - head_len < wanted {
        stream
            .write_all(b"HTTP/1.1 100 Continue\r\n\r\n")
            .map_err(|_| ReadFailure::Silent)?;
    }
    let mut body = buf.split_off(head_len);
    body.truncate(wanted);
    while body.len() < wanted {
        let ask = (wanted - body.len()).min(READ_CHUNK);
        match read_some(stream, &mut chunk[..ask], deadline)? {
            0 => {
                return Err(Response::error(
                    400,
                    format!(
                        "the body ends after {} of its {wanted} declared bytes",
                        body.len()
                    ),
                )
                .into())
            }
            n => body.extend_from_slice(&chunk[..n]),
        }
    }
    request.body = body;
    Ok(request)
}

/// One read, mapping a timeout (the stream's own, or `deadline` passed) to a 408 answer and
/// any other failure to a silent close.
fn read_some<S: Read>(
    stream: &mut S,
    chunk: &mut [u8],
    deadline: Option<Instant>,
) -> Result<usize, ReadFailure> {
    let timed_out =
        || ReadFailure::Answer(Response::error(408, "the request was not sent in time"));
    if deadline.is_some_and(|d| Instant::now() >= d) {
        return Err(timed_out());
    }
    loop {
        match stream.read(chunk) {
            Ok(n) => return Ok(n),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) =>
            {
                return Err(timed_out())
            }
            Err(_) => return Err(ReadFailure::Silent),
        }
    }
}

/// Reads one request from `stream`, answers it with [`handle`] and writes the answer: the whole
/// exchange of one connection. Returns whether the request was read to its end (if not,
/// unread bytes may still be on their way). A panic in a handler (a bug) answers 500 and the
/// server goes on.
pub fn exchange<S: Read + Write>(
    stream: &mut S,
    viewer: &Mutex<Viewer>,
    port: u16,
    deadline: Option<Instant>,
) -> bool {
    let (response, complete) = match read_request(stream, deadline) {
        Ok(request) => {
            let response = catch_unwind(AssertUnwindSafe(|| handle(viewer, port, &request)))
                .unwrap_or_else(|_| Response::error(500, "internal error (see the terminal)"));
            (response, true)
        }
        Err(ReadFailure::Answer(response)) => (response, false),
        Err(ReadFailure::Silent) => return false,
    };
    // The client may have gone; nothing to do about it.
    let _ = stream
        .write_all(&response.to_bytes())
        .and_then(|()| stream.flush());
    complete
}

/// Bytes in, bytes out: a request as a client would send it.
struct InMemory<'a> {
    input: &'a [u8],
    output: Vec<u8>,
}

impl Read for InMemory<'_> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        self.input.read(buf)
    }
}

impl Write for InMemory<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.output.write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The bytes the viewer on `port` answers to the bytes `input` of one connection, without a
/// socket: the path of a real request (head limits, body limits, routing, handlers), for the
/// fuzz target.
pub fn answer_bytes(viewer: &Mutex<Viewer>, port: u16, input: &[u8]) -> Vec<u8> {
    let mut stream = InMemory {
        input,
        output: Vec::new(),
    };
    exchange(&mut stream, viewer, port, None);
    stream.output
}
