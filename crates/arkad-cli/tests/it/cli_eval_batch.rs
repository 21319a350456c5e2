//! `arkad eval` answers the lines already read together through `arkad::batch`: a pipe fed
//! line by line still gets each answer before it writes the next line, and the same answers
//! as when the lines come at once.

use std::io::{BufRead, BufReader, Write};
use std::sync::mpsc;
use std::time::Duration;

use crate::common::{self, arkad_stdin};

/// How long an answer may take on a loaded two-core machine: far more than one line costs
/// (tens of µs), far less than forever (the old stream wrote nothing before the end of its
/// input or 8 kB of answers).
const ANSWER_WAIT: Duration = Duration::from_secs(60);

/// Feeds `lines` to one `arkad eval panda` one at a time, each written only after the answer
/// to the one before has been read (so every group holds one line), and returns the answers.
fn answers_one_line_at_a_time(lines: &[String]) -> Vec<String> {
    let mut child = common::spawn_arkad(&["eval", "panda"]);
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
    got
}

/// The same lines piped at once, so that they are read in groups of up to the group size.
fn answers_piped_at_once(lines: &[String]) -> Vec<String> {
    let input: String = lines.iter().map(|l| format!("{l}\n")).collect();
    let out = arkad_stdin(&["eval", "panda"], &input);
    assert!(out.status.success());
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(str::to_owned)
        .collect()
}

#[test]
fn an_interactive_pipe_gets_each_answer_before_writing_the_next_line() {
    let lines: Vec<String> = [
        r#"{"q":[0.1,0.2,0.3,-1.5,0.4,1.5,0.5]}"#,
        r#"{"q":[0,0,0,-1.5,0,1.5,0],"qd":[0.1,0.2,0.3,0.4,0.5,0.6,0.7],"qdd":[1,1,1,1,1,1,1],"tau":[1,2,3,4,5,6,7]}"#,
        "not json",
        r#"{"q":[0.3,0.2,0.1,-1.2,0.4,1.1,0.2],"qd":[0.1,0.2,0.3,0.4,0.5,0.6,0.7]}"#,
    ]
    .map(str::to_owned)
    .to_vec();
    let got = answers_one_line_at_a_time(&lines);
    // The same lines piped at once (one group): the same answers, byte for byte.
    assert_eq!(answers_piped_at_once(&lines), got);
    assert!(got[2].contains("error"));
}

/// A joint vector of the panda that varies with the line number `k` and the slot `j`,
/// inside the joint limits (|q| ≤ 1.5 rad) and away from round numbers.
fn vector(k: usize, j: usize, scale: f64) -> String {
    let v: Vec<String> = (0..7)
        .map(|i| format!("{}", scale * ((k * 7 + i) as f64 * 0.37 + j as f64).sin()))
        .collect();
    format!("[{}]", v.join(","))
}

#[test]
fn hundreds_of_mixed_lines_piped_at_once_answer_as_one_at_a_time() {
    // 600 lines, more than the pipe's buffer of answers and many groups: positions only,
    // full states, states without tau, and bad lines (a wrong length, not JSON) in between,
    // so that groups mix requests and the batch's fallback to the single call is exercised.
    let lines: Vec<String> = (0..600)
        .map(|k| match k % 7 {
            0 | 3 => format!(r#"{{"q":{}}}"#, vector(k, 0, 1.5)),
            1 | 4 => format!(
                r#"{{"q":{},"qd":{},"qdd":{},"tau":{}}}"#,
                vector(k, 0, 1.5),
                vector(k, 1, 1.0),
                vector(k, 2, 1.0),
                vector(k, 3, 5.0)
            ),
            2 => format!(
                r#"{{"q":{},"qd":{}}}"#,
                vector(k, 0, 1.5),
                vector(k, 1, 1.0)
            ),
            5 if k % 3 == 0 => r#"{"q":[0.1,0.2]}"#.to_owned(),
            5 => "{not json".to_owned(),
            _ => format!(
                r#"{{"q":{},"tau":{}}}"#,
                vector(k, 0, 1.5),
                vector(k, 3, 5.0)
            ),
        })
        .collect();
    let piped = answers_piped_at_once(&lines);
    assert_eq!(piped.len(), lines.len(), "one answer per line");
    let errors = piped.iter().filter(|a| a.contains("\"error\"")).count();
    assert_eq!(errors, (0..600).filter(|k| k % 7 == 5).count());
    assert_eq!(piped, answers_one_line_at_a_time(&lines));
}
