//! `arkad eval` answers the lines already read together through `arkad::batch`: a pipe fed
//! line by line still gets each answer before it writes the next line, and the same answers
//! as when the lines come at once.

use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

use crate::common::arkad_stdin;

/// How long an answer may take on a loaded two-core machine: far more than one line costs
/// (tens of µs), far less than forever (the old stream wrote nothing before the end of its
/// input or 8 kB of answers).
const ANSWER_WAIT: Duration = Duration::from_secs(60);

#[test]
fn an_interactive_pipe_gets_each_answer_before_writing_the_next_line() {
    let lines = [
        r#"{"q":[0.1,0.2,0.3,-1.5,0.4,1.5,0.5]}"#,
        r#"{"q":[0,0,0,-1.5,0,1.5,0],"qd":[0.1,0.2,0.3,0.4,0.5,0.6,0.7],"qdd":[1,1,1,1,1,1,1],"tau":[1,2,3,4,5,6,7]}"#,
        "not json",
        r#"{"q":[0.3,0.2,0.1,-1.2,0.4,1.1,0.2],"qd":[0.1,0.2,0.3,0.4,0.5,0.6,0.7]}"#,
    ];
    let mut child = Command::new(env!("CARGO_BIN_EXE_arkad"))
        .args(["eval", "panda"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("arkad runs");
    let mut stdin = child.stdin.take().unwrap();
    let stdout = child.stdout.take().unwrap();
    let (send, receive) = mpsc::channel();
    let reader = std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines() {
            if send.send(line.unwrap()).is_err() {
                break;
            }
        }
    });
    let mut got = Vec::new();
    for (k, line) in lines.iter().enumerate() {
        writeln!(stdin, "{line}").unwrap();
        stdin.flush().unwrap();
        let answer = receive
            .recv_timeout(ANSWER_WAIT)
            .unwrap_or_else(|e| panic!("no answer to line {k} while the input stays open: {e}"));
        got.push(answer);
    }
    drop(stdin);
    assert!(child.wait().unwrap().success());
    reader.join().unwrap();
    assert!(receive.try_recv().is_err(), "one answer per line");
    // The same lines piped at once (one group): the same answers, byte for byte.
    let input: String = lines.iter().map(|l| format!("{l}\n")).collect();
    let out = arkad_stdin(&["eval", "panda"], &input);
    assert!(out.status.success());
    let piped: Vec<&str> = std::str::from_utf8(&out.stdout).unwrap().lines().collect();
    assert_eq!(piped, got);
    assert!(got[2].contains("error"));
}
