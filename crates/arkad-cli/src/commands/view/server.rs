//! The sockets of `arkad view`: binds to loopback and serves every connection on its own
//! thread, at most [`MAX_CONNECTIONS`] at once, each with read and write timeouts and a
//! deadline for its request, so that a client that stalls holds up only itself. The viewer's
//! state is shared behind a lock, taken only while a handler runs (never while a body is read).

use std::io::Read;
use std::net::{Shutdown, TcpListener, TcpStream};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use super::api::Viewer;
use super::http::{exchange, Response};

/// Connections served at once; one more is answered 503 and closed. Far above what a browser
/// opens (six per host), and a thread each, so memory stays bounded.
pub const MAX_CONNECTIONS: usize = 256;

/// A read that waits this long for a byte gives up (408).
const READ_TIMEOUT: Duration = Duration::from_secs(10);

/// A write to a client that does not read gives up after this long.
const WRITE_TIMEOUT: Duration = Duration::from_secs(10);

/// The whole request (head and body) must arrive within this time: a 64 MiB body takes well
/// under a second on loopback, and a client trickling a byte per read timeout is cut off.
const REQUEST_DEADLINE: Duration = Duration::from_secs(60);

/// After answering, what the client still sends (a body refused unread) is read and dropped
/// for at most this long and this many bytes, so that closing the socket does not reset the
/// connection before the client has read the answer.
const LINGER: Duration = Duration::from_secs(1);
const LINGER_BYTES: u64 = 1 << 20;

/// The listening server and the port it got.
pub struct Listening {
    listener: TcpListener,
    /// The port bound on 127.0.0.1 (the one asked for, or the free one picked for 0).
    pub port: u16,
}

/// Binds 127.0.0.1:`port` (0: a free port).
pub fn bind(port: u16) -> Result<Listening, String> {
    let listener = TcpListener::bind(("127.0.0.1", port))
        .map_err(|e| format!("cannot listen on 127.0.0.1:{port}: {e}"))?;
    let port = listener
        .local_addr()
        .map_err(|e| format!("the server has no address: {e}"))?
        .port();
    Ok(Listening { listener, port })
}

/// Counts a connection as active until dropped.
struct Active(Arc<AtomicUsize>);

impl Drop for Active {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Serves connections until the process ends.
pub fn serve(listening: Listening, viewer: Viewer) {
    let Listening { listener, port } = listening;
    let viewer = Arc::new(Mutex::new(viewer));
    let active = Arc::new(AtomicUsize::new(0));
    for stream in listener.incoming() {
        let Ok(stream) = stream else {
            // Out of file descriptors, say: wait for connections to close rather than spin.
            std::thread::sleep(Duration::from_millis(10));
            continue;
        };
        if active.load(Ordering::SeqCst) >= MAX_CONNECTIONS {
            refuse(stream);
            continue;
        }
        active.fetch_add(1, Ordering::SeqCst);
        let guard = Active(Arc::clone(&active));
        let viewer = Arc::clone(&viewer);
        // If no thread can be started, the closure (the stream and the guard) is dropped: the
        // connection closes and stops counting.
        let _ = std::thread::Builder::new()
            .name("arkad-view".into())
            .spawn(move || {
                let _guard = guard;
                serve_connection(stream, &viewer, port);
            });
    }
}

/// Answers 503 on the accepting thread, without reading: the answer fits the empty send
/// buffer of a new socket, so this does not block.
fn refuse(mut stream: TcpStream) {
    let _ = stream.set_write_timeout(Some(Duration::from_millis(100)));
    let busy = Response::error(
        503,
        format!("more than {MAX_CONNECTIONS} connections at once"),
    );
    let _ = std::io::Write::write_all(&mut stream, &busy.to_bytes());
}

/// One connection: one request and its answer, then a lingering close.
fn serve_connection(mut stream: TcpStream, viewer: &Mutex<Viewer>, port: u16) {
    if stream.set_read_timeout(Some(READ_TIMEOUT)).is_err()
        || stream.set_write_timeout(Some(WRITE_TIMEOUT)).is_err()
    {
        return; // no timeouts, no service: the connection closes
    }
    let deadline = Instant::now() + REQUEST_DEADLINE;
    let complete = exchange(&mut stream, viewer, port, Some(deadline));
    let _ = stream.shutdown(Shutdown::Write);
    if !complete {
        let _ = stream.set_read_timeout(Some(LINGER));
        let start = Instant::now();
        let mut sink = [0u8; 16 << 10];
        let mut left = (&stream).take(LINGER_BYTES);
        while start.elapsed() < LINGER {
            match left.read(&mut sink) {
                Ok(0) | Err(_) => break,
                Ok(_) => {}
            }
        }
    }
}
