//! `arkad view`: its JSON API over real HTTP (4xx answers, loopback binding, surviving bad
//! requests, trajectories written by `arkad traj` / `arkad path`), and an end-to-end test in
//! headless Chromium that moves a slider and reads the pose the page shows.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::*;
use serde_json::{json, Value};

/// A running `arkad view`, stopped when dropped.
struct Viewer {
    child: Child,
    port: u16,
}

impl Drop for Viewer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Starts `arkad view ARGS --port 0` and reads the URL it prints.
fn start(args: &[&str]) -> Viewer {
    let mut child = Command::new(env!("CARGO_BIN_EXE_arkad"))
        .arg("view")
        .args(args)
        .args(["--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("arkad view starts");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let url = line
        .split_whitespace()
        .find(|w| w.starts_with("http://"))
        .unwrap_or_else(|| panic!("no URL in {line:?}"));
    let port = url
        .strip_prefix("http://127.0.0.1:")
        .and_then(|r| r.strip_suffix('/'))
        .unwrap_or_else(|| panic!("not a loopback URL: {url}"))
        .parse()
        .unwrap();
    Viewer { child, port }
}

/// Sends raw bytes, reads until the server closes: (status, body). Status 0 when the server
/// closed without an answer.
fn raw(port: u16, request: &[u8]) -> (u16, String) {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
    s.write_all(request).unwrap();
    let _ = s.shutdown(std::net::Shutdown::Write);
    let mut answer = Vec::new();
    let _ = s.read_to_end(&mut answer);
    let text = String::from_utf8_lossy(&answer).to_string();
    let status = text
        .split_whitespace()
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or(0);
    let body = text
        .split_once("\r\n\r\n")
        .map_or(String::new(), |(_, b)| b.to_string());
    (status, body)
}

/// One HTTP/1.1 request with `Connection: close`.
fn http(port: u16, method: &str, path: &str, body: &str) -> (u16, Value) {
    let request = format!(
        "{method} {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    );
    let (status, body) = raw(port, request.as_bytes());
    let value = serde_json::from_str(&body)
        .unwrap_or_else(|e| panic!("{method} {path}: {status}, not JSON ({e}): {body:?}"));
    (status, value)
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("arkad-cli-view-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// `arkad fk ROBOT --q Q --json`.
fn fk(robot: &str, q: &[f64]) -> Value {
    let q: Vec<String> = q.iter().map(f64::to_string).collect();
    json(&arkad(&["fk", robot, "--q", &q.join(","), "--json"]))
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn binds_to_loopback_only() {
    let v = start(&["puma560"]);
    // Linux lists listening TCP sockets in /proc/net/tcp{,6}: local address as hex IP:port,
    // state 0A = LISTEN. The viewer's must be 127.0.0.1 (0100007F) and nothing on IPv6.
    let port_hex = format!(":{:04X}", v.port);
    let listening = |file: &str| -> Vec<String> {
        std::fs::read_to_string(file)
            .unwrap_or_default()
            .lines()
            .skip(1)
            .filter_map(|l| {
                let cols: Vec<&str> = l.split_whitespace().collect();
                (cols.len() > 3 && cols[1].ends_with(&port_hex) && cols[3] == "0A")
                    .then(|| cols[1].to_string())
            })
            .collect()
    };
    assert_eq!(
        listening("/proc/net/tcp"),
        vec![format!("0100007F{port_hex}")]
    );
    assert!(listening("/proc/net/tcp6").is_empty());
    let (status, _) = http(v.port, "GET", "/api/model", "");
    assert_eq!(status, 200);
}

#[test]
fn bad_requests_get_4xx_with_a_message_and_the_server_goes_on() {
    let v = start(&["panda"]);
    let (_, before) = http(v.port, "GET", "/api/state", "");
    let q_before = before["q"].clone();
    let cases: &[(&str, &str, &str, u16, &str)] = &[
        (
            "POST",
            "/api/joint",
            r#"{"joint": "elbow", "value": 0.1}"#,
            400,
            "unknown joint 'elbow'",
        ),
        (
            "POST",
            "/api/joint",
            r#"{"joint": "panda_joint4", "value": 0.5}"#,
            400,
            "outside its range [-3.0718, -0.0698]",
        ),
        (
            "POST",
            "/api/joint",
            r#"{"joint": "panda_joint1"}"#,
            400,
            "\"value\" must be a number",
        ),
        (
            "POST",
            "/api/state",
            r#"{"q": [0, 0, 0]}"#,
            400,
            "has 7 joints",
        ),
        (
            "POST",
            "/api/state",
            r#"{"q": [0, 0"#,
            400,
            "malformed JSON",
        ),
        ("POST", "/api/state", "[]", 400, "must be a JSON object"),
        (
            "POST",
            "/api/state",
            r#"{"q": [0, 0, 0, 1e999, 0, 0, 0]}"#,
            400,
            "malformed JSON",
        ),
        (
            "POST",
            "/api/trajectory",
            "t,q1\n0,0\n",
            400,
            "1 joint columns",
        ),
        ("GET", "/api/nothing", "", 404, "no such path: /api/nothing"),
        ("DELETE", "/api/state", "", 405, "answers GET, POST only"),
        ("GET", "/api/joint", "", 405, "answers POST only"),
    ];
    for &(method, path, body, status, message) in cases {
        let (got, answer) = http(v.port, method, path, body);
        assert_eq!(got, status, "{method} {path} {body}: {answer}");
        let text = answer["error"].as_str().unwrap_or_default();
        assert!(text.contains(message), "{method} {path}: {text:?}");
    }
    // Not UTF-8, not HTTP, a body cut short, a foreign Host: 4xx or a closed connection.
    let bad_utf8 = format!(
        "POST /api/state HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nConnection: close\r\nContent-Length: 2\r\n\r\n..",
        v.port
    );
    let mut bad_utf8 = bad_utf8.into_bytes();
    let n = bad_utf8.len();
    bad_utf8[n - 2..].copy_from_slice(&[0xff, 0xfe]);
    assert_eq!(raw(v.port, &bad_utf8).0, 400);
    assert!(matches!(
        raw(v.port, b"\x00\x01garbage\r\n\r\n").0,
        0 | 400..=499
    ));
    let short = format!(
        "POST /api/state HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nContent-Length: 1000\r\n\r\n{{\"q\":",
        v.port
    );
    assert!(matches!(raw(v.port, short.as_bytes()).0, 0 | 400..=499));
    let foreign =
        b"GET /api/model HTTP/1.1\r\nHost: attacker.example:80\r\nConnection: close\r\n\r\n";
    assert_eq!(raw(v.port, foreign).0, 403);
    // Still there, in the same state.
    let (status, after) = http(v.port, "GET", "/api/state", "");
    assert_eq!(status, 200);
    assert_eq!(after["q"], q_before);
}

#[test]
fn the_state_is_what_arkad_fk_prints() {
    let v = start(&["puma560"]);
    let q = [0.3, -0.5, 0.6, 0.1, -0.6, 1.2];
    let (status, state) = http(v.port, "POST", "/api/state", &json!({ "q": q }).to_string());
    assert_eq!(status, 200, "{state}");
    let expected = fk("puma560", &q);
    for key in ["pose", "position", "rpy", "quaternion_wxyz", "axis_angle"] {
        assert_eq!(state["ee"][key], expected[key], "{key}");
    }
    // One joint moved by name gives the same as the whole configuration.
    let (_, moved) = http(
        v.port,
        "POST",
        "/api/joint",
        r#"{"joint": "joint3", "value": -0.2}"#,
    );
    let mut q2 = q;
    q2[2] = -0.2;
    assert_eq!(moved["q"], json!(q2));
    assert_eq!(moved["ee"]["pose"], fk("puma560", &q2)["pose"]);
    let m = json(&arkad(&[
        "manipulability",
        "puma560",
        "--q",
        "0.3,-0.5,-0.2,0.1,-0.6,1.2",
        "--json",
    ]));
    assert_eq!(moved["manipulability"]["measure"], m["manipulability"]);
    assert_eq!(
        moved["ellipsoid"]["radii"],
        m["translational"]["velocity_radii"]
    );
}

#[test]
fn trajectories_from_arkad_traj_and_arkad_path_play() {
    let traj = tmp("traj.csv");
    let out = arkad(&[
        "traj",
        "double-s",
        "--q0",
        "0,0,0,0,0,0",
        "--q1",
        "0.5,0.3,-0.4,0.2,0.6,-0.3",
        "--vmax",
        "1",
        "--amax",
        "2",
        "--jmax",
        "10",
        "--csv",
        traj.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let v = start(&["puma560", "--traj", traj.to_str().unwrap()]);
    let (status, t) = http(v.port, "GET", "/api/trajectory", "");
    assert_eq!(status, 200);
    assert_eq!(t["source"], "traj.csv");
    let frames = t["frames"].as_array().unwrap();
    assert!(frames.len() > 10 && frames.len() <= 300);
    let last = &frames[frames.len() - 1];
    assert_eq!(
        floats(&last["state"]["q"]),
        [0.5, 0.3, -0.4, 0.2, 0.6, -0.3]
    );
    assert_eq!(
        last["state"]["ee"]["pose"],
        fk("puma560", &[0.5, 0.3, -0.4, 0.2, 0.6, -0.3])["pose"]
    );

    let path = tmp("path.csv");
    let out = arkad(&[
        "path",
        "arc",
        "puma560",
        "--points",
        "0.36,-0.08,1.35;0.40,-0.03,1.36;0.42,0,1.30",
        "--vmax",
        "0.2",
        "--amax",
        "0.5",
        "--jmax",
        "2",
        "--csv",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let csv = std::fs::read_to_string(&path).unwrap();
    let (status, t) = http(v.port, "POST", "/api/trajectory?name=path.csv", &csv);
    assert_eq!(status, 200, "{t}");
    // The path's end effector follows its points: the first frame starts at the first one.
    let p = floats(&t["frames"][0]["state"]["ee"]["position"]);
    for (a, b) in p.iter().zip([0.36, -0.08, 1.35]) {
        assert!((a - b).abs() < 1e-6, "{p:?}");
    }
    let (_, now) = http(v.port, "GET", "/api/trajectory", "");
    assert_eq!(now["source"], "path.csv");
}

/// A two-joint arm whose base is drawn with three primitives in colours and whose arm names
/// two mesh files that do not exist.
const SHAPES_URDF: &str = r#"<robot name="two">
  <material name="blue"><color rgba="0 0 1 1"/></material>
  <link name="base">
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.2 0.1"/></geometry><material name="blue"/></visual>
    <visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.05" length="0.2"/></geometry>
      <material name="red"><color rgba="1 0 0 1"/></material></visual>
    <visual><geometry><sphere radius="0.04"/></geometry></visual>
    <collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision>
    <collision><geometry><mesh filename="package://nowhere/base.stl"/></geometry></collision>
  </link>
  <link name="arm"><visual><geometry><mesh filename="package://nowhere/arm.stl"/></geometry></visual>
    <visual><geometry><mesh filename="file:///absent/arm.dae" scale="1 1 1"/></geometry></visual></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j2" type="continuous"><parent link="arm"/><child link="tip"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/></joint>
</robot>"#;

#[test]
fn shapes_are_listed_and_links_with_absent_meshes_fall_back_to_sticks() {
    let urdf = tmp("meshes.urdf");
    std::fs::write(&urdf, SHAPES_URDF).unwrap();
    let v = start(&[urdf.to_str().unwrap()]);
    let (_, model) = http(v.port, "GET", "/api/model", "");
    assert_eq!(model["joints"][1]["min"], -std::f64::consts::PI);
    assert_eq!(model["joints"][1]["upper"], Value::Null);
    let geometry = &model["geometry"];
    assert_eq!(geometry["visuals"], 5);
    assert_eq!(geometry["meshes"], 0);
    assert_eq!(geometry["unresolved"], json!(["arm"]));
    let links = geometry["links"].as_array().unwrap();
    assert_eq!(links.len(), 2);
    let base = &links[0]["visuals"];
    assert_eq!(base[0]["type"], "box");
    assert_eq!(floats(&base[0]["size"]), [0.2, 0.2, 0.1]);
    assert_eq!(floats(&base[0]["rgba"]), [0.0, 0.0, 1.0, 1.0]);
    assert_eq!(base[1]["type"], "cylinder");
    assert_eq!(floats(&base[1]["rgba"]), [1.0, 0.0, 0.0, 1.0]);
    assert_eq!(base[1]["origin"][2][3], 0.2);
    assert_eq!(base[2]["rgba"], Value::Null);
    assert_eq!(links[1]["visuals"][0]["mesh"], Value::Null);
    assert_eq!(links[1]["visuals"][0]["uri"], "package://nowhere/arm.stl");
    let (status, state) = http(v.port, "GET", "/api/state", "");
    assert_eq!(status, 200);
    assert_eq!(floats(&state["ee"]["position"]), [0.4, 0.0, 0.3]);
    // The arm's pose, and its stick from its origin to the tip's.
    assert_eq!(floats(&state["link_poses"][1][2]), [0.0, 0.0, 1.0, 0.3]);
    assert_eq!(
        state["fallback_links"],
        json!([[[0.0, 0.0, 0.3], [0.4, 0.0, 0.3]]])
    );
}

#[test]
fn mesh_paths_other_than_the_ids_assigned_are_404() {
    let urdf = tmp("traversal.urdf");
    std::fs::write(&urdf, SHAPES_URDF).unwrap();
    let v = start(&[urdf.to_str().unwrap()]);
    let absolute = urdf.to_str().unwrap().to_string();
    for target in [
        "/api/mesh/0",
        "/api/mesh/../../etc/passwd",
        "/api/mesh/..%2f..%2fetc%2fpasswd",
        "/api/mesh/%2e%2e/%2e%2e/etc/passwd",
        "/api/mesh/%2E%2E%2F%2E%2E%2Fetc%2Fpasswd",
        "/api/mesh//etc/passwd",
        &format!("/api/mesh/{absolute}"),
        &format!("/api/mesh/file://{absolute}"),
        "/api/mesh/package://nowhere/arm.stl",
        "/api/mesh/-1",
        "/api/mesh/4294967296",
        "/../../etc/passwd",
        &absolute,
    ] {
        let request = format!(
            "GET {target} HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nConnection: close\r\n\r\n",
            v.port
        );
        let (status, body) = raw(v.port, request.as_bytes());
        assert!(status == 404 || status == 400, "{target}: {status}");
        assert!(!body.contains("<robot"), "{target}: a file was served");
    }
}

#[test]
fn the_page_needs_no_network() {
    let v = start(&["planar2r"]);
    for path in ["/", "/viewer.js"] {
        let request = format!(
            "GET {path} HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nConnection: close\r\n\r\n",
            v.port
        );
        let (status, body) = raw(v.port, request.as_bytes());
        assert_eq!(status, 200);
        assert!(body.len() > 1000);
        // The only absolute URL is the XHTML namespace name three.js passes to
        // createElementNS, an identifier that is never fetched.
        let mut rest = body.as_str();
        while let Some(i) = rest.find("://") {
            let before = &rest[..i];
            let scheme_start = before
                .rfind(|c: char| !c.is_ascii_alphanumeric())
                .map_or(0, |k| k + 1);
            let url: String = rest[scheme_start..]
                .chars()
                .take_while(|c| !c.is_whitespace() && !"\"'`)".contains(*c))
                .collect();
            assert_eq!(url, "http://www.w3.org/1999/xhtml", "{path}");
            rest = &rest[i + 3..];
        }
        assert!(!body.contains("src=\"//") && !body.contains("href=\"//"));
    }
}

/// Sends `request` and reads the answer without closing the sending side first, as a client
/// that still has a body to send would: (status, body, time to the answer).
fn raw_open(port: u16, request: &[u8]) -> (u16, String, Duration) {
    let start = Instant::now();
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
    s.write_all(request).unwrap();
    let mut answer = Vec::new();
    let _ = s.read_to_end(&mut answer);
    let elapsed = start.elapsed();
    let text = String::from_utf8_lossy(&answer).to_string();
    let status = text
        .split_whitespace()
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or(0);
    let body = text
        .split_once("\r\n\r\n")
        .map_or(String::new(), |(_, b)| b.to_string());
    (status, body, elapsed)
}

#[test]
fn a_huge_declared_body_is_refused_from_its_header() {
    // tiny_http allocated the declared remainder (here 1 TB) to discard it and aborted.
    let v = start(&["puma560"]);
    let request = format!(
        "POST /api/state HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nContent-Length: 1000000000000\r\n\r\n{{",
        v.port
    );
    let (status, body, _) = raw_open(v.port, request.as_bytes());
    assert_eq!(status, 413, "{body}");
    assert!(body.contains("1000000000000 bytes declared"), "{body}");
    // A length too long for any integer, and a chunked body (whose length is unknown).
    let request = format!(
        "POST /api/state HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nContent-Length: 99999999999999999999999999\r\n\r\n{{",
        v.port
    );
    assert_eq!(raw_open(v.port, request.as_bytes()).0, 413);
    let request = format!(
        "POST /api/state HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nTransfer-Encoding: chunked\r\n\r\n1\r\n{{\r\n",
        v.port
    );
    assert_eq!(raw_open(v.port, request.as_bytes()).0, 411);
    let (status, _) = http(v.port, "GET", "/api/state", "");
    assert_eq!(status, 200, "the server is still up");
}

/// Medians of five `GET /api/state` round trips, each checked to take under 5 s.
fn healthy_request_time(port: u16) -> Duration {
    let mut times: Vec<Duration> = (0..5)
        .map(|_| {
            let start = Instant::now();
            let (status, _) = http(port, "GET", "/api/state", "");
            assert_eq!(status, 200);
            let t = start.elapsed();
            assert!(t < Duration::from_secs(5), "a healthy request took {t:?}");
            t
        })
        .collect();
    times.sort();
    times[2]
}

#[test]
fn stalled_clients_do_not_delay_a_healthy_request() {
    // Before, bodies were read on the one serving thread without a timeout: one client that
    // declared 2000 bytes and sent 1 held up every other client.
    let v = start(&["puma560"]);
    let baseline = healthy_request_time(v.port);
    let head = format!(
        "POST /api/state HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nContent-Length: 2000\r\n\r\n{{",
        v.port
    );
    let stalled: Vec<TcpStream> = (0..100)
        .map(|_| {
            let mut s = TcpStream::connect(("127.0.0.1", v.port)).unwrap();
            s.write_all(head.as_bytes()).unwrap();
            s
        })
        .collect();
    // Let the server accept them all and block in their reads.
    std::thread::sleep(Duration::from_millis(300));
    let loaded = healthy_request_time(v.port);
    // The issue's bound; the machine's noise on a loopback round trip is a few ms.
    assert!(
        loaded < baseline + Duration::from_millis(100),
        "100 stalled clients: {loaded:?} against {baseline:?} alone"
    );
    // The stalled clients were served too, in the end: their bodies end short, 400.
    for mut s in stalled {
        s.shutdown(std::net::Shutdown::Write).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
        let mut answer = String::new();
        let _ = s.read_to_string(&mut answer);
        assert!(answer.starts_with("HTTP/1.1 400"), "{answer:?}");
    }
}

#[test]
fn connections_beyond_the_cap_get_503_and_the_server_recovers() {
    let v = start(&["planar2r"]);
    let head = format!("GET /api/state HTTP/1.1\r\nHost: 127.0.0.1:{}\r\n", v.port);
    let mut open = Vec::new();
    for _ in 0..256 {
        let mut s = TcpStream::connect(("127.0.0.1", v.port)).unwrap();
        s.write_all(head.as_bytes()).unwrap();
        open.push(s);
    }
    // The server counts a connection once it has accepted it: give it the time to.
    let mut busy = 0;
    for _ in 0..50 {
        std::thread::sleep(Duration::from_millis(100));
        let request = format!("{head}Connection: close\r\n\r\n");
        let (status, body, elapsed) = raw_open(v.port, request.as_bytes());
        if status == 503 {
            assert!(body.contains("more than 256 connections"), "{body}");
            assert!(elapsed < Duration::from_secs(2), "{elapsed:?}");
            busy += 1;
            break;
        }
    }
    assert_eq!(busy, 1, "the 257th connection was not refused");
    drop(open);
    let deadline = Instant::now() + Duration::from_secs(10);
    loop {
        let request = format!("{head}Connection: close\r\n\r\n");
        if raw_open(v.port, request.as_bytes()).0 == 200 {
            break;
        }
        assert!(
            Instant::now() < deadline,
            "not served after the others closed"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn a_request_not_sent_in_time_gets_408() {
    let v = start(&["planar2r"]);
    let request = format!("GET /api/state HTTP/1.1\r\nHost: 127.0.0.1:{}\r\n", v.port);
    let (status, body, elapsed) = raw_open(v.port, request.as_bytes());
    assert_eq!(status, 408, "{body}");
    // The read timeout is 10 s.
    assert!(
        elapsed >= Duration::from_secs(9) && elapsed < Duration::from_secs(19),
        "{elapsed:?}"
    );
}

#[test]
fn another_sites_page_cannot_change_the_state() {
    let v = start(&["puma560"]);
    let (_, before) = http(v.port, "GET", "/api/state", "");
    let post = |extra: &str, body: &str| {
        let request = format!(
            "POST /api/state HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nConnection: close\r\nContent-Type: text/plain\r\n{extra}Content-Length: {}\r\n\r\n{body}",
            v.port,
            body.len()
        );
        raw(v.port, request.as_bytes())
    };
    let q = r#"{"q": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]}"#;
    for extra in [
        "Origin: http://attacker.example\r\n",
        "Origin: null\r\n",
        &format!("Origin: http://127.0.0.1:{}\r\n", v.port + 1),
        "Sec-Fetch-Site: cross-site\r\n",
        &format!(
            "Origin: http://127.0.0.1:{}\r\nSec-Fetch-Site: cross-site\r\n",
            v.port
        ),
    ] {
        let (status, body) = post(extra, q);
        assert_eq!(status, 403, "{extra}: {body}");
        assert!(body.contains("another site"), "{body}");
    }
    let (_, after) = http(v.port, "GET", "/api/state", "");
    assert_eq!(after["q"], before["q"]);
    // The viewer's own page, and curl (no Origin), are served; so is a GET from anywhere.
    let own = format!(
        "Origin: http://127.0.0.1:{}\r\nSec-Fetch-Site: same-origin\r\n",
        v.port
    );
    assert_eq!(post(&own, q).0, 200);
    assert_eq!(post("", q).0, 200);
    let get = format!(
        "GET /api/model HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nOrigin: http://attacker.example\r\nConnection: close\r\n\r\n",
        v.port
    );
    assert_eq!(raw(v.port, get.as_bytes()).0, 200);
}

// ---------------------------------------------------------------------------------------
// The browser

const CHROMIUM: &str = "/usr/bin/chromium";

/// The panda description of example-robot-data, with its COLLADA and STL meshes; the
/// `package://example-robot-data/…` URIs resolve through the folder of that name above it.
const PANDA_URDF: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../tests/data/robots/example-robot-data/robots/panda_description/urdf/panda.urdf"
);

/// The arm and hand up to the tool centre point (the fingers are locked, their shapes kept).
const PANDA_ARGS: [&str; 3] = [PANDA_URDF, "--ee", "panda_hand_tcp"];

/// The background of the 3-D view (`scene.background` in `viewer/src/main.js`).
const BACKGROUND: [i64; 3] = [0xfb, 0xfc, 0xfd];

/// Polls `expression` (JavaScript, a boolean) until true.
fn wait_for(tab: &headless_chrome::Tab, expression: &str, what: &str) {
    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        let v = tab.evaluate(expression, false).expect("evaluate").value;
        if v == Some(Value::Bool(true)) {
            return;
        }
        assert!(Instant::now() < deadline, "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Where the screenshot goes: `target/tmp/e2e/` (Cargo's CARGO_TARGET_TMPDIR).
fn artefact(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("e2e");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn browser_slider_moves_the_robot_and_the_pose_is_arkad_fk() {
    if !Path::new(CHROMIUM).exists() {
        assert!(
            std::env::var("ARKAD_REQUIRE_BROWSER").as_deref() != Ok("1"),
            "ARKAD_REQUIRE_BROWSER=1 but {CHROMIUM} is missing (apt-get install -y chromium)"
        );
        println!("skipped: chromium not installed ({CHROMIUM} missing)");
        return;
    }
    // A trajectory to play at the end, written by `arkad traj`.
    let q0 = [0.0, 0.0, 0.0, -1.5, 0.0, 1.8, 0.0];
    let q1 = [0.4, -0.3, 0.2, -2.0, 0.3, 1.5, 0.6];
    let list = |q: &[f64]| q.iter().map(f64::to_string).collect::<Vec<_>>().join(",");
    let traj = tmp("panda-traj.csv");
    let out = arkad(&[
        "traj",
        "double-s",
        "--q0",
        &list(&q0),
        "--q1",
        &list(&q1),
        "--vmax",
        "1",
        "--amax",
        "3",
        "--jmax",
        "20",
        "--csv",
        traj.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let mut args = PANDA_ARGS.to_vec();
    args.extend(["--traj", traj.to_str().unwrap()]);
    let v = start(&args);
    let url = format!("http://127.0.0.1:{}/", v.port);
    let args: Vec<&std::ffi::OsStr> = [
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        // WebGL without a GPU: Chromium's software renderer, which it no longer falls back to
        // by itself.
        "--enable-unsafe-swiftshader",
    ]
    .iter()
    .map(std::ffi::OsStr::new)
    .collect();
    let options = headless_chrome::LaunchOptions::default_builder()
        .path(Some(PathBuf::from(CHROMIUM)))
        .headless(true) // --headless
        .sandbox(false) // --no-sandbox
        .enable_gpu(false) // --disable-gpu
        .window_size(Some((1400, 900)))
        .args(args)
        .idle_browser_timeout(Duration::from_secs(120))
        .build()
        .unwrap();
    let browser = headless_chrome::Browser::new(options).expect("chromium starts");
    let tab = browser.new_tab().unwrap();
    tab.set_default_timeout(Duration::from_secs(60));
    tab.navigate_to(&url)
        .unwrap()
        .wait_until_navigated()
        .unwrap();
    wait_for(&tab, "document.body.dataset.ready === 'yes'", "the page");
    assert_eq!(
        tab.evaluate("document.body.dataset.webgl", false)
            .unwrap()
            .value,
        Some(json!("yes")),
        "the 3-D view needs WebGL"
    );
    check_drawing(&tab, v.port);
    // As a user would: drag two sliders (the value changes, then input and change fire).
    set_sliders(&tab, &["panda_joint2", "panda_joint4"], &[0.5, -2.1]);
    wait_for(
        &tab,
        "(() => { const q = JSON.parse(document.body.dataset.q || '[]');
                  return q[1] === 0.5 && q[3] === -2.1; })()",
        "the readout of the moved sliders",
    );
    let q = check_readouts(&tab);
    assert_eq!(q[1], 0.5);
    assert_eq!(q[3], -2.1);
    assert_eq!(
        [q[0], q[2], q[4], q[5], q[6]],
        [q0[0], q0[2], q0[4], q0[5], q0[6]]
    );

    let shot = tab
        .capture_screenshot(
            headless_chrome::protocol::cdp::Page::CaptureScreenshotFormatOption::Png,
            None,
            None,
            true,
        )
        .unwrap();
    assert!(shot.starts_with(b"\x89PNG") && shot.len() > 20_000);
    let file = artefact("view-panda.png");
    std::fs::write(&file, &shot).unwrap();
    println!("screenshot: {}", file.display());

    // Free there: each link in its own colours (panda_link6's first part, its status light,
    // is red of its own).
    let free = check_collision_readout(&tab, &q);
    assert!(free.is_empty(), "{free:?}");
    let own = link_colours(&tab, v.port);
    // Folded onto the base (`arkad collision`: the hand and links 5–7 meet links 0 and 1):
    // exactly the colliding links turn red.
    let folded = [0.0, 1.7, 0.0, -3.0, 0.0, 0.0, 0.0];
    set_sliders(&tab, &PANDA_JOINTS, &folded);
    wait_for(
        &tab,
        &format!(
            "document.body.dataset.q === JSON.stringify({})",
            json!(folded)
        ),
        "the readout of the folded configuration",
    );
    let colliding = check_collision_readout(&tab, &folded);
    check_colliding_red(&own, &link_colours(&tab, v.port), &colliding);
    // Play the trajectory to its end: the page shows its last frame, which is q1.
    tab.evaluate("document.getElementById('traj-play').click()", false)
        .unwrap();
    wait_for(
        &tab,
        &format!("document.body.dataset.q === JSON.stringify({})", json!(q1)),
        "the end of the playback",
    );
    assert_eq!(check_readouts(&tab), q1);
    // Free again at the end of the playback: every link back in its own colours.
    let free = check_collision_readout(&tab, &q1);
    assert!(free.is_empty(), "{free:?}");
    assert_eq!(link_colours(&tab, v.port), own);
}

/// The panda's arm joints, root to tip (the sliders' `data-joint`).
const PANDA_JOINTS: [&str; 7] = [
    "panda_joint1",
    "panda_joint2",
    "panda_joint3",
    "panda_joint4",
    "panda_joint5",
    "panda_joint6",
    "panda_joint7",
];

/// Drags the sliders of `joints` to `values`, as a user would (input, then change).
fn set_sliders(tab: &headless_chrome::Tab, joints: &[&str], values: &[f64]) {
    for (joint, value) in joints.iter().zip(values) {
        tab.evaluate(
            &format!(
                "(() => {{
                    const s = document.querySelector('input.joint-slider[data-joint=\"{joint}\"]');
                    s.value = '{value}';
                    s.dispatchEvent(new Event('input', {{ bubbles: true }}));
                    s.dispatchEvent(new Event('change', {{ bubbles: true }}));
                }})()"
            ),
            false,
        )
        .unwrap();
    }
}

/// The colour each link of `/api/model` is drawn with (`window.arkadLinkColour`: the material
/// of its first visual mesh, hex), keyed by link name; null for a link without visuals.
fn link_colours(tab: &headless_chrome::Tab, port: u16) -> Value {
    let (_, model) = http(port, "GET", "/api/model", "");
    let names: Vec<&str> = model["geometry"]["links"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["link"].as_str().unwrap())
        .collect();
    evaluate_json(
        tab,
        &format!(
            "JSON.stringify(Object.fromEntries({}.map((n) => [n, window.arkadLinkColour(n)])))",
            json!(names)
        ),
    )
}

/// `now` (the colours in a colliding configuration) against `own` (in a free one): the links
/// of `colliding` in the viewer's colliding-link red (`collidingMaterial` in
/// `viewer/src/main.js`), every other link in its own colour; and at least one colliding link
/// whose own colour is not that red, so that the change is seen.
fn check_colliding_red(own: &Value, now: &Value, colliding: &[String]) {
    const RED: &str = "ff0000";
    assert!(!colliding.is_empty());
    let links = own.as_object().unwrap();
    for name in colliding {
        assert_eq!(now[name.as_str()], RED, "{name} collides: {now}");
    }
    for (name, colour) in links {
        if !colliding.contains(name) {
            assert_eq!(&now[name.as_str()], colour, "{name} is free: {now}");
        }
    }
    assert!(
        colliding
            .iter()
            .any(|n| own[n.as_str()].is_string() && own[n.as_str()] != RED),
        "no colliding link changes colour: own {own}, colliding {colliding:?}"
    );
}

/// Reads the configuration and the readouts the page shows, checks them against `arkad fk`
/// and `arkad manipulability` at that configuration, and returns it.
fn check_readouts(tab: &headless_chrome::Tab) -> Vec<f64> {
    let shown: Value = serde_json::from_str(
        tab.evaluate(
            "JSON.stringify({ q: JSON.parse(document.body.dataset.q), text: Object.fromEntries(
                ['ee-x','ee-y','ee-z','ee-roll','ee-pitch','ee-yaw','ee-qw','ee-qx','ee-qy','ee-qz',
                 'manipulability','ellipsoid-r1','ellipsoid-r2','ellipsoid-r3']
                .map((id) => [id, document.getElementById(id).textContent])) })",
            false,
        )
        .unwrap()
        .value
        .unwrap()
        .as_str()
        .unwrap(),
    )
    .unwrap();
    let q = floats(&shown["q"]);
    assert_eq!(q.len(), 7);
    let text = |id: &str| -> f64 {
        shown["text"][id]
            .as_str()
            .unwrap()
            .parse()
            .unwrap_or_else(|_| panic!("{id}: {}", shown["text"][id]))
    };
    // The page prints 6 decimals: it agrees with arkad fk to half a unit in the last one.
    let qs: Vec<String> = q.iter().map(f64::to_string).collect();
    let q_arg = qs.join(",");
    let with_panda = |command: &str| {
        let mut args = vec![command];
        args.extend(PANDA_ARGS);
        args.extend(["--q", &q_arg, "--json"]);
        json(&arkad(&args))
    };
    let expected = with_panda("fk");
    let m = with_panda("manipulability");
    let groups = [
        (
            "position",
            &expected["position"],
            ["ee-x", "ee-y", "ee-z"].as_slice(),
        ),
        (
            "rpy",
            &expected["rpy"],
            ["ee-roll", "ee-pitch", "ee-yaw"].as_slice(),
        ),
        (
            "quaternion",
            &expected["quaternion_wxyz"],
            ["ee-qw", "ee-qx", "ee-qy", "ee-qz"].as_slice(),
        ),
        (
            "ellipsoid",
            &m["translational"]["velocity_radii"],
            ["ellipsoid-r1", "ellipsoid-r2", "ellipsoid-r3"].as_slice(),
        ),
    ];
    for (what, values, ids) in groups {
        for (id, want) in ids.iter().zip(floats(values)) {
            let got = text(id);
            assert!(
                (got - want).abs() <= 5e-7 + 1e-12,
                "{what} {id} at q = {q:?}: page {got}, arkad {want}"
            );
        }
    }
    // The measure is printed with 7 significant digits.
    let w = m["manipulability"].as_f64().unwrap();
    assert!(((text("manipulability") - w) / w).abs() < 1e-6);
    q
}

/// Checks the self-collision readout the page shows at `q` against `arkad collision --json`
/// there: the state, the closest pair and its distance (6 decimals), the colliding links.
/// Returns those links.
fn check_collision_readout(tab: &headless_chrome::Tab, q: &[f64]) -> Vec<String> {
    let shown = evaluate_json(
        tab,
        "JSON.stringify(Object.fromEntries(['collision-state', 'collision-pair', 'collision-distance', 'collision-links']
           .map((id) => [id, document.getElementById(id).textContent])))",
    );
    let qs: Vec<String> = q.iter().map(f64::to_string).collect();
    let mut args = vec!["collision"];
    args.extend(PANDA_ARGS);
    let q_arg = qs.join(",");
    args.extend(["--q", &q_arg, "--json"]);
    let expected = json(&arkad(&args));
    let pairs = expected["pairs"].as_array().unwrap();
    let min = expected["min_distance"].as_f64().unwrap();
    let closest = pairs
        .iter()
        .find(|p| p["distance"].as_f64() == Some(min))
        .unwrap();
    let in_collision = expected["in_collision"].as_bool().unwrap();
    assert_eq!(
        shown["collision-state"],
        if in_collision { "COLLISION" } else { "free" },
        "{shown}"
    );
    let distance: f64 = shown["collision-distance"]
        .as_str()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (distance - min).abs() <= 5e-7 + 1e-12,
        "page {distance}, arkad {min}"
    );
    if !in_collision {
        // Ties are possible only between colliding pairs (distance 0).
        assert_eq!(
            shown["collision-pair"],
            format!(
                "{} – {}",
                closest["a"].as_str().unwrap(),
                closest["b"].as_str().unwrap()
            )
        );
    }
    let mut links: Vec<String> = pairs
        .iter()
        .filter(|p| p["collision"] == json!(true))
        .flat_map(|p| {
            [
                p["a"].as_str().unwrap().to_string(),
                p["b"].as_str().unwrap().to_string(),
            ]
        })
        .collect();
    links.sort();
    links.dedup();
    let listed = if links.is_empty() {
        "–".to_string()
    } else {
        links.join(", ")
    };
    assert_eq!(shown["collision-links"], listed.as_str());
    links
}

/// Evaluates `expression` and parses the JSON string it returns.
fn evaluate_json(tab: &headless_chrome::Tab, expression: &str) -> Value {
    let text = tab.evaluate(expression, false).unwrap().value.unwrap();
    serde_json::from_str(text.as_str().unwrap()).unwrap()
}

/// Checks what the page draws of the panda's meshes: one object per URDF `<visual>`, each
/// mesh fetched once, and, with everything but the visual shapes hidden, pixels other than
/// the background inside the arm's projected bounding box and few outside it.
fn check_drawing(tab: &headless_chrome::Tab, port: u16) {
    let urdf = std::fs::read_to_string(PANDA_URDF).unwrap();
    let doc = roxmltree::Document::parse(&urdf).unwrap();
    let visuals = doc
        .descendants()
        .filter(|n| n.has_tag_name("visual"))
        .count();
    assert_eq!(visuals, 11, "link0–7, the hand and two fingers");
    let (_, model) = http(port, "GET", "/api/model", "");
    assert_eq!(
        model["geometry"]["unresolved"],
        json!([]),
        "every mesh resolves"
    );
    let page = evaluate_json(
        tab,
        "JSON.stringify({ drawn: document.body.dataset.drawnVisuals, unresolved: document.getElementById('unresolved').textContent,
          fetches: performance.getEntriesByType('resource').map((e) => new URL(e.name).pathname).filter((p) => p.startsWith('/api/mesh/')) })",
    );
    assert_eq!(page["drawn"], json!(visuals.to_string()));
    assert_eq!(page["unresolved"], "");
    // Each mesh the server named is fetched, once (the fingers share one file).
    let mut fetched: Vec<String> = serde_json::from_value(page["fetches"].clone()).unwrap();
    let count = fetched.len();
    fetched.sort();
    fetched.dedup();
    assert_eq!(
        fetched.len(),
        count,
        "a mesh was fetched twice: {:?}",
        page["fetches"]
    );
    assert_eq!(json!(count), model["geometry"]["meshes"]);

    // Only the visual shapes: hide the rest and wait for a new frame.
    let frames: u64 = evaluate_json(tab, "JSON.stringify(document.body.dataset.frames)")
        .as_str()
        .unwrap()
        .parse()
        .unwrap();
    tab.evaluate(
        "for (const id of ['show-skeleton', 'show-axes', 'show-frames', 'show-ellipsoid', 'show-grid']) {
           const box = document.getElementById(id);
           if (box.checked) { box.checked = false; box.dispatchEvent(new Event('change')); }
         }",
        false,
    )
    .unwrap();
    wait_for(
        tab,
        &format!("Number(document.body.dataset.frames) > {frames}"),
        "a frame with the visual shapes alone",
    );
    // The arm's bounding box: each visual's box in its link frame (the server's, from the
    // library), placed by the link's pose, its corners projected by the page's camera.
    let (_, state) = http(port, "GET", "/api/state", "");
    let mut corners = Vec::new();
    for (k, link) in model["geometry"]["links"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
    {
        let pose: Vec<Vec<f64>> = serde_json::from_value(state["link_poses"][k].clone()).unwrap();
        for e in link["visuals"].as_array().unwrap() {
            let aabb: [[f64; 3]; 2] = serde_json::from_value(e["aabb"].clone()).unwrap();
            for c in 0..8 {
                let p: Vec<f64> = (0..3).map(|i| aabb[(c >> i) & 1][i]).collect();
                corners.push(
                    (0..3)
                        .map(|r| (0..3).map(|i| pose[r][i] * p[i]).sum::<f64>() + pose[r][3])
                        .collect::<Vec<f64>>(),
                );
            }
        }
    }
    let pixels = evaluate_json(
        tab,
        &format!(
            "(() => {{
              const cam = window.arkadCamera();
              const m = cam.viewProjection; // column-major
              const canvas = document.querySelector('#scene canvas');
              const sx = canvas.width / cam.width, sy = canvas.height / cam.height;
              let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
              for (const [x, y, z] of {corners}) {{
                const w = m[3] * x + m[7] * y + m[11] * z + m[15];
                const px = ((m[0] * x + m[4] * y + m[8] * z + m[12]) / w + 1) / 2 * canvas.width;
                const py = (1 - (m[1] * x + m[5] * y + m[9] * z + m[13]) / w) / 2 * canvas.height;
                x0 = Math.min(x0, px); x1 = Math.max(x1, px); y0 = Math.min(y0, py); y1 = Math.max(y1, py);
              }}
              // Two pixels of antialiasing around the box.
              [x0, y0, x1, y1] = [x0 - 2, y0 - 2, x1 + 2, y1 + 2];
              const c2 = document.createElement('canvas');
              c2.width = canvas.width; c2.height = canvas.height;
              const ctx = c2.getContext('2d');
              ctx.drawImage(canvas, 0, 0);
              const img = ctx.getImageData(0, 0, c2.width, c2.height).data;
              const bg = {bg:?};
              let inside = 0, insideArea = 0, outside = 0, outsideArea = 0;
              for (let y = 0; y < c2.height; y++) for (let x = 0; x < c2.width; x++) {{
                const i = 4 * (y * c2.width + x);
                const differs = Math.abs(img[i] - bg[0]) + Math.abs(img[i + 1] - bg[1]) + Math.abs(img[i + 2] - bg[2]) > 24;
                if (x >= x0 && x <= x1 && y >= y0 && y <= y1) {{ insideArea++; if (differs) inside++; }}
                else {{ outsideArea++; if (differs) outside++; }}
              }}
              return JSON.stringify({{ inside, insideArea, outside, outsideArea, box: [x0, y0, x1, y1], size: [c2.width, c2.height], sx, sy }});
            }})()",
            corners = json!(corners),
            bg = BACKGROUND
        ),
    );
    println!("pixels: {pixels}");
    let f = |k: &str| pixels[k].as_f64().unwrap();
    // The box is on the canvas and the camera shows the whole arm, not a corner of it.
    assert!(
        f("insideArea") > 0.05 * (f("insideArea") + f("outsideArea")),
        "{pixels}"
    );
    // An arm fills a good part of its box (28 % at the start configuration, seen from the
    // front-right: 15 % leaves room for a camera moved a little); outside it only the
    // end-effector triad (at the tool point, partly beyond the hand) may differ (0.3 %).
    assert!(f("inside") > 0.15 * f("insideArea"), "{pixels}");
    assert!(f("outside") < 0.01 * f("outsideArea"), "{pixels}");
    // Back to the default toggles for the rest of the test.
    tab.evaluate(
        "for (const id of ['show-axes', 'show-ellipsoid', 'show-grid']) {
           const box = document.getElementById(id);
           box.checked = true; box.dispatchEvent(new Event('change'));
         }",
        false,
    )
    .unwrap();
}
