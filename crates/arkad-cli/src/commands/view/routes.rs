//! What `arkad view` answers to a request, read in full: the checks every request passes
//! (the `Host` against DNS rebinding, the `Origin` against cross-site writes), then the routing
//! table. A pure function of the viewer's state and the request, callable without a socket.

use std::sync::{Mutex, MutexGuard, PoisonError};

use serde_json::Value;

use super::api::{ApiError, Viewer};
use super::assets;
use super::http::{Request, Response};
use super::scene::{mesh_bytes, MESH_ROUTE};

/// The host names of this server: loopback only.
const LOOPBACK_NAMES: [&str; 3] = ["127.0.0.1", "localhost", "[::1]"];

/// Whether `authority` (`host[:port]`) names this server on loopback.
fn is_loopback_authority(authority: &str, port: u16) -> bool {
    LOOPBACK_NAMES
        .iter()
        .any(|name| authority == format!("{name}:{port}") || (port == 80 && authority == *name))
}

/// Whether the Host header names this server on loopback: a page on another site reaching
/// 127.0.0.1 through a rebound DNS name sends its own host name and is refused.
fn host_is_loopback(request: &Request, port: u16) -> bool {
    match request.header("Host") {
        Some(host) => is_loopback_authority(host, port),
        None => true, // HTTP/1.0 without Host: nothing to check
    }
}

/// Whether a request that changes the state comes from the viewer's own page or from no page
/// at all. Browsers send `Origin` with every POST (the page's scheme, host and port) and,
/// recent ones, `Sec-Fetch-Site`; a `text/plain` POST from another site needs no CORS
/// preflight, so without this check any page the user visits could move the robot. curl and
/// scripts send neither header and stay allowed.
fn same_origin(request: &Request, port: u16) -> bool {
    let origin_ok = request.header("Origin").is_none_or(|origin| {
        origin
            .strip_prefix("http://")
            .is_some_and(|authority| is_loopback_authority(authority, port))
    });
    let fetch_site_ok = request
        .header("Sec-Fetch-Site")
        .is_none_or(|site| site.eq_ignore_ascii_case("same-origin") || site == "none");
    origin_ok && fetch_site_ok
}

/// The `name` parameter of a query string (`name=traj.csv&x=1`), undecoded.
fn query_name(query: &str) -> Option<&str> {
    query
        .split('&')
        .find_map(|kv| kv.strip_prefix("name="))
        .filter(|v| !v.is_empty())
}

/// The viewer's state, also after a handler panicked while holding it: every handler checks
/// its input before changing anything, so the state is whole.
fn lock(viewer: &Mutex<Viewer>) -> MutexGuard<'_, Viewer> {
    viewer.lock().unwrap_or_else(PoisonError::into_inner)
}

/// The answer of an API call.
fn answer(r: Result<Value, ApiError>) -> Response {
    match r {
        Ok(v) => Response::json(200, &v),
        Err(e) => Response::error(e.status, e.message),
    }
}

/// The body as UTF-8 text, handed to `f`; 400 when it is not text.
fn with_text(body: &[u8], f: impl FnOnce(&str) -> Result<Value, ApiError>) -> Response {
    match std::str::from_utf8(body) {
        Ok(text) => answer(f(text)),
        Err(_) => Response::error(400, "the body is not UTF-8 text"),
    }
}

fn asset(content_type: &'static str, body: &'static str) -> Response {
    Response {
        status: 200,
        content_type,
        body: body.as_bytes().to_vec(),
        allow: None,
    }
}

/// Answers `request` to the viewer on 127.0.0.1:`port`. Requests other than GET and HEAD
/// change, or may change, the state: they are refused (403) from another origin.
pub fn handle(viewer: &Mutex<Viewer>, port: u16, request: &Request) -> Response {
    if !host_is_loopback(request, port) {
        return Response::error(403, "only requests to 127.0.0.1 or localhost are served");
    }
    let method = request.method.as_str();
    if !matches!(method, "GET" | "HEAD") && !same_origin(request, port) {
        return Response::error(
            403,
            "requests from another site may not change the viewer's state",
        );
    }
    let (path, query) = request
        .target
        .split_once('?')
        .unwrap_or((request.target.as_str(), ""));
    route(viewer, method, path, query, &request.body)
}

/// `GET /api/mesh/ID`: the mesh the server named `ID`, encoded (see `scene.rs`); 404 for any
/// other name. The path is not decoded: `%2e%2e`, `..` or a file name is simply no id.
fn mesh(viewer: &Mutex<Viewer>, id: &str) -> Response {
    // Only the shared handle is taken under the lock; encoding runs without it.
    let found = lock(viewer).scene().mesh(id);
    match found {
        Some(data) => Response {
            status: 200,
            content_type: "application/octet-stream",
            body: mesh_bytes(&data),
            allow: None,
        },
        None => Response::error(404, format!("no such mesh: {id}")),
    }
}

/// The routing table: one arm per (method, path), then the 405s of known paths.
fn route(viewer: &Mutex<Viewer>, method: &str, path: &str, query: &str, body: &[u8]) -> Response {
    let allow = |methods: &'static str| Response {
        allow: Some(methods),
        ..Response::error(405, format!("{path} answers {methods} only"))
    };
    match (method, path) {
        ("GET", "/" | "/index.html") => asset("text/html; charset=utf-8", assets::INDEX_HTML),
        ("GET", "/viewer.js") => asset("text/javascript; charset=utf-8", assets::VIEWER_JS),
        ("GET", "/favicon.ico") => Response {
            status: 204,
            content_type: "image/x-icon",
            body: Vec::new(),
            allow: None,
        },
        ("GET", "/api/model") => Response::json(200, &lock(viewer).model_json()),
        ("GET", "/api/state") => answer(lock(viewer).state_json()),
        ("POST", "/api/state") => with_text(body, |text| lock(viewer).set_state(text)),
        ("POST", "/api/joint") => with_text(body, |text| lock(viewer).set_joint(text)),
        ("GET", "/api/trajectory") => Response::json(200, &lock(viewer).trajectory_json()),
        ("POST", "/api/trajectory") => with_text(body, |text| {
            let name = query_name(query).unwrap_or("uploaded trajectory");
            lock(viewer).load_trajectory(name, text)
        }),
        ("GET", _) if path.starts_with(MESH_ROUTE) => mesh(viewer, &path[MESH_ROUTE.len()..]),
        (_, "/" | "/index.html" | "/viewer.js" | "/favicon.ico" | "/api/model") => allow("GET"),
        (_, "/api/state" | "/api/trajectory") => allow("GET, POST"),
        (_, "/api/joint") => allow("POST"),
        (_, _) if path.starts_with(MESH_ROUTE) => allow("GET"),
        _ => Response::error(404, format!("no such path: {path}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn query_names_are_read() {
        assert_eq!(query_name("name=a.csv"), Some("a.csv"));
        assert_eq!(query_name("x=1&name=b.csv"), Some("b.csv"));
        assert_eq!(query_name("name="), None);
        assert_eq!(query_name(""), None);
    }

    fn request(method: &str, headers: &[(&str, &str)]) -> Request {
        Request {
            method: method.into(),
            target: "/api/state".into(),
            headers: headers
                .iter()
                .map(|(n, v)| (n.to_string(), v.to_string()))
                .collect(),
            body: Vec::new(),
        }
    }

    #[test]
    fn meshes_are_served_by_their_id_only() {
        let viewer =
            Mutex::new(Viewer::new(super::super::scene::fixtures::model_with_meshes()).unwrap());
        let get = |target: &str, method: &str| {
            let mut r = request(method, &[("Host", "127.0.0.1:8080")]);
            r.target = target.into();
            handle(&viewer, 8080, &r)
        };
        let ok = get("/api/mesh/0", "GET");
        assert_eq!(ok.status, 200);
        assert_eq!(ok.content_type, "application/octet-stream");
        assert_eq!(&ok.body[..4], b"ARKM");
        assert_eq!(ok.body, mesh_bytes(&super::super::scene::fixtures::part()));
        for target in [
            "/api/mesh/1",
            "/api/mesh/",
            "/api/mesh/00",
            "/api/mesh/../../etc/passwd",
            "/api/mesh/%2e%2e/%2e%2e/etc/passwd",
            "/api/mesh/..%2f..%2fetc%2fpasswd",
            "/api/mesh//etc/passwd",
            "/api/mesh/0/../0",
            "/api/mesh/p/base.stl",
            "/api/mesh/package://p/base.stl",
            "/etc/passwd",
            "/../../etc/passwd",
            "/api/meshes/0",
        ] {
            let r = get(target, "GET");
            assert_eq!(r.status, 404, "{target}");
            assert!(!r.body.starts_with(b"ARKM"), "{target}");
        }
        // The query is not part of the id; the path alone names the mesh.
        assert_eq!(get("/api/mesh/0?v=1", "GET").status, 200);
        assert_eq!(get("/api/mesh/0", "POST").status, 405);
    }

    #[test]
    fn only_the_viewers_own_origin_may_change_the_state() {
        let allowed: &[&[(&str, &str)]] = &[
            &[],
            &[("Origin", "http://127.0.0.1:8080")],
            &[("origin", "http://localhost:8080")],
            &[("Sec-Fetch-Site", "same-origin")],
            &[("Sec-Fetch-Site", "none")],
        ];
        for h in allowed {
            assert!(same_origin(&request("POST", h), 8080), "{h:?}");
        }
        let refused: &[&[(&str, &str)]] = &[
            &[("Origin", "http://attacker.example")],
            &[("Origin", "http://127.0.0.1:8081")],
            &[("Origin", "https://127.0.0.1:8080")],
            &[("Origin", "null")],
            &[("Sec-Fetch-Site", "cross-site")],
            &[("Sec-Fetch-Site", "same-site")],
            &[
                ("Origin", "http://127.0.0.1:8080"),
                ("Sec-Fetch-Site", "cross-site"),
            ],
        ];
        for h in refused {
            assert!(!same_origin(&request("POST", h), 8080), "{h:?}");
        }
    }
}
