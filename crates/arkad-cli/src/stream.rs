//! The JSON-lines streams of `arkad eval`, `arkad ik --batch` and `arkad otg --batch`: one
//! JSON line out for every line in, in order, so that answers pair with requests by line
//! number. A line that is not UTF-8, is empty (or only white space), or is longer than
//! [`MAX_LINE_BYTES`] gets an error record `{"error": "…"}` like any other bad line, and the
//! stream goes on. Lines are read as bytes, so no input ends the stream early.

use std::io::{BufRead, BufReader, BufWriter, Read, Write};

use serde_json::{json, Value};

use crate::{CliError, CliResult};

/// A line longer than this (bytes, without its end of line) gets an error record; it is
/// skipped without being held in memory. A request of a 1000-joint robot is some 100 kB.
pub const MAX_LINE_BYTES: usize = 16 << 20;

/// The error record of a bad line.
pub fn error_record(message: impl Into<String>) -> Value {
    json!({ "error": message.into() })
}

/// The text of one line (without its end of line), or why it is a bad line: not UTF-8, or
/// empty.
pub fn line_text(line: &[u8]) -> Result<&str, String> {
    let text = std::str::from_utf8(line).map_err(|e| {
        format!(
            "the line is not UTF-8 text (invalid byte at column {})",
            e.valid_up_to() + 1
        )
    })?;
    if text.trim().is_empty() {
        return Err("empty line: every line must be one JSON object".into());
    }
    Ok(text)
}

/// What one read from the input gave.
enum LineRead {
    /// A line, now in the buffer (its end of line included, if any).
    Line,
    /// A line over [`MAX_LINE_BYTES`], consumed up to its end of line.
    TooLong,
    /// The end of the input.
    End,
}

fn input_error(e: std::io::Error) -> CliError {
    CliError::Input(format!("reading standard input: {e}"))
}

/// Reads one line into `line` (cleared first), holding at most [`MAX_LINE_BYTES`] + 1 bytes.
fn read_line(input: &mut impl BufRead, line: &mut Vec<u8>) -> Result<LineRead, CliError> {
    line.clear();
    let limit = MAX_LINE_BYTES as u64 + 2; // the bytes allowed, an '\r' and the '\n'
    let n = input
        .by_ref()
        .take(limit)
        .read_until(b'\n', line)
        .map_err(input_error)?;
    if n == 0 {
        return Ok(LineRead::End);
    }
    let ended = line.last() == Some(&b'\n');
    if ended || (n as u64) < limit {
        return Ok(if without_end_of_line(line).len() > MAX_LINE_BYTES {
            LineRead::TooLong
        } else {
            LineRead::Line
        });
    }
    // Over the limit: drop the rest of the line, a buffer at a time.
    loop {
        let buf = input.fill_buf().map_err(input_error)?;
        if buf.is_empty() {
            return Ok(LineRead::TooLong);
        }
        match buf.iter().position(|&b| b == b'\n') {
            Some(i) => {
                input.consume(i + 1);
                return Ok(LineRead::TooLong);
            }
            None => {
                let all = buf.len();
                input.consume(all);
            }
        }
    }
}

/// `line` without its end of line (`\n` or `\r\n`).
fn without_end_of_line(line: &[u8]) -> &[u8] {
    let line = line.strip_suffix(b"\n").unwrap_or(line);
    line.strip_suffix(b"\r").unwrap_or(line)
}

/// The error message of a line over [`MAX_LINE_BYTES`].
fn too_long() -> String {
    format!("the line is longer than {MAX_LINE_BYTES} bytes")
}

/// An input that can tell, without reading, whether a whole line is already in its buffer:
/// what [`answer_groups`] gathers into one group.
pub trait Buffered: BufRead {
    /// Whether the next line is already read (reading it will not wait for more input).
    fn has_line(&self) -> bool;
}

impl<R: Read> Buffered for BufReader<R> {
    fn has_line(&self) -> bool {
        self.buffer().contains(&b'\n')
    }
}

impl Buffered for &[u8] {
    fn has_line(&self) -> bool {
        !self.is_empty()
    }
}

/// One line of a group: its bytes (without the end of line), or the error record's message
/// of a line too long to hold.
pub type GroupLine<'a> = Result<&'a [u8], String>;

/// Answers every line of `input`, a group at a time: one line read (waiting for it if need
/// be), then the lines after it that are already read ([`Buffered::has_line`]), up to `max`;
/// `answer` gives one JSON answer per line of the group, in order; the answers are written
/// one JSON line each on `out` and flushed before the next group is read. A pipe fed line by
/// line so gets each answer before it writes the next line; a file or a fast pipe is
/// answered in groups.
pub fn answer_groups(
    mut input: impl Buffered,
    out: impl Write,
    max: usize,
    mut answer: impl FnMut(&[GroupLine]) -> Vec<Value>,
) -> CliResult {
    let mut out = BufWriter::new(out);
    let (mut lines, mut long): (Vec<Vec<u8>>, Vec<bool>) = (Vec::new(), Vec::new());
    let mut ended = false;
    while !ended {
        let mut n = 0;
        loop {
            if n == lines.len() {
                lines.push(Vec::new());
                long.push(false);
            }
            match read_line(&mut input, &mut lines[n])? {
                LineRead::End => {
                    ended = true;
                    break;
                }
                LineRead::Line => long[n] = false,
                LineRead::TooLong => long[n] = true,
            }
            n += 1;
            if n >= max || !input.has_line() {
                break;
            }
        }
        if n == 0 {
            break;
        }
        let group: Vec<GroupLine> = lines[..n]
            .iter()
            .zip(&long)
            .map(|(line, &long)| {
                if long {
                    Err(too_long())
                } else {
                    Ok(without_end_of_line(line))
                }
            })
            .collect();
        for reply in answer(&group) {
            serde_json::to_writer(&mut out, &reply).map_err(|e| CliError::Output(e.to_string()))?;
            writeln!(out)?;
        }
        out.flush()?;
    }
    Ok(())
}

/// Answers every line of `input` with `answer` (given the line's bytes, without the end of
/// line), one JSON line each on `out`, in order.
pub fn answer_lines(
    mut input: impl BufRead,
    out: impl Write,
    mut answer: impl FnMut(&[u8]) -> Value,
) -> CliResult {
    let mut out = BufWriter::new(out);
    let mut line = Vec::new();
    loop {
        let reply = match read_line(&mut input, &mut line)? {
            LineRead::End => break,
            LineRead::Line => answer(without_end_of_line(&line)),
            LineRead::TooLong => error_record(too_long()),
        };
        serde_json::to_writer(&mut out, &reply).map_err(|e| CliError::Output(e.to_string()))?;
        writeln!(out)?;
    }
    out.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn answers(input: &[u8]) -> Vec<Value> {
        let mut out = Vec::new();
        answer_lines(input, &mut out, |line| match line_text(line) {
            Ok(text) => json!({ "echo": text }),
            Err(e) => error_record(e),
        })
        .unwrap();
        String::from_utf8(out)
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect()
    }

    /// The groups `answer_groups` makes of `input` (their sizes) and the answers.
    fn groups(input: impl Buffered, max: usize) -> (Vec<usize>, Vec<Value>) {
        let (mut sizes, mut out) = (Vec::new(), Vec::new());
        answer_groups(input, &mut out, max, |lines| {
            sizes.push(lines.len());
            lines
                .iter()
                .map(
                    |l| match l.clone().and_then(|l| line_text(l).map(str::to_owned)) {
                        Ok(text) => json!({ "echo": text }),
                        Err(e) => error_record(e),
                    },
                )
                .collect()
        })
        .unwrap();
        let answers = String::from_utf8(out)
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        (sizes, answers)
    }

    #[test]
    fn groups_hold_the_lines_already_read() {
        // All of a slice is read: groups of `max`.
        let (sizes, a) = groups(&b"a\nb\n\nc\nd"[..], 2);
        assert_eq!(sizes, [2, 2, 1]);
        assert_eq!(a.len(), 5);
        assert_eq!((&a[0]["echo"], &a[4]["echo"]), (&json!("a"), &json!("d")));
        assert!(a[2]["error"].as_str().unwrap().starts_with("empty line"));
        // A buffer of 4 bytes holds "a\nb\n", then "cc\nd", then "d\n": a group ends where
        // the buffer has no whole line.
        let reader = BufReader::with_capacity(4, &b"a\nb\ncc\ndd\n"[..]);
        let (sizes, a) = groups(reader, 64);
        assert_eq!(sizes, [2, 1, 1]);
        assert_eq!(a[3]["echo"], "dd");
        let mut input = vec![b'x'; MAX_LINE_BYTES + 1];
        input.extend_from_slice(b"\nnext\n");
        let (_, a) = groups(&input[..], 64);
        assert!(a[0]["error"].as_str().unwrap().contains("longer than"));
        assert_eq!(a[1]["echo"], "next");
    }

    #[test]
    fn every_line_gets_one_answer() {
        let a = answers(b"a\r\n\n\xff\xfe\nb");
        assert_eq!(a.len(), 4);
        assert_eq!(a[0]["echo"], "a");
        assert!(a[1]["error"].as_str().unwrap().starts_with("empty line"));
        assert!(a[2]["error"].as_str().unwrap().contains("not UTF-8"));
        assert_eq!(a[3]["echo"], "b");
    }

    #[test]
    fn an_over_long_line_is_skipped_to_its_end() {
        let mut input = vec![b'x'; MAX_LINE_BYTES + 10];
        input.extend_from_slice(b"\nnext\n");
        let a = answers(&input);
        assert_eq!(a.len(), 2);
        assert!(a[0]["error"].as_str().unwrap().contains("longer than"));
        assert_eq!(a[1]["echo"], "next");
        // Exactly at the limit, with a CRLF, is still a line; one byte more is not.
        let mut input = vec![b'y'; MAX_LINE_BYTES];
        input.extend_from_slice(b"\r\n");
        assert!(answers(&input)[0]["echo"].is_string());
        let mut input = vec![b'y'; MAX_LINE_BYTES + 1];
        input.extend_from_slice(b"\n");
        assert!(answers(&input)[0]["error"].is_string());
    }
}
