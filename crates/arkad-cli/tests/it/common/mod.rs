//! Helpers shared by the CLI test files: run the `arkad` binary, read its JSON, check its
//! one-line errors.
#![allow(dead_code)]

use std::io::Write;
use std::process::{Child, Command, Output, Stdio};

use serde_json::Value;

/// Runs `arkad` with `args`.
pub fn arkad(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_arkad"))
        .args(args)
        .output()
        .expect("arkad runs")
}

/// Runs `arkad` with `args`, feeding `input` on standard input.
pub fn arkad_stdin(args: &[&str], input: &str) -> Output {
    arkad_stdin_bytes(args, input.as_bytes())
}

/// Runs `arkad` with `args`, feeding the bytes `input` (not necessarily UTF-8) on standard
/// input.
pub fn arkad_stdin_bytes(args: &[&str], input: &[u8]) -> Output {
    let mut child = spawn_arkad(args);
    // Written from a thread: an input whose answers outgrow the pipe's buffer would otherwise
    // block both sides (arkad waiting for its output to be read, the test for its input).
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_vec();
    let writer = std::thread::spawn(move || {
        // A command that stops reading early closes the pipe; that is its answer, not a failure.
        let _ = stdin.write_all(&input);
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    out
}

/// Starts `arkad` with `args` and its standard input, output and error piped to the test.
pub fn spawn_arkad(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_arkad"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("arkad runs")
}

/// The standard output of a successful run, as JSON.
pub fn json(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

/// The one readable line a failed run prints on standard error.
pub fn stderr_line(out: &Output) -> String {
    let e = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(
        e.trim_end().lines().count(),
        1,
        "one readable line, got: {e}"
    );
    assert!(
        !e.contains("panicked") && !e.contains("RUST_BACKTRACE"),
        "{e}"
    );
    e
}

/// Asserts that the run exited with `code` and printed one readable line; returns it.
pub fn exits_with(out: &Output, code: i32) -> String {
    assert_eq!(
        out.status.code(),
        Some(code),
        "stdout {} stderr {}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    stderr_line(out)
}
