//! The monitor's web server: one page (its HTML, script and style, compiled into the binary),
//! its event stream and a JSON snapshot, nothing else. No path reaches the disk, there is no
//! directory listing, and a request whose `Host` is not the address served is refused (a web
//! page elsewhere cannot reach a loopback monitor by DNS rebinding).
//!
//! Two GET routes and one POST do not need a web framework: requests are parsed by `httparse`
//! (hyper's parser), one thread each, answered and closed; the event stream holds its thread
//! and ends when the page goes away (a write fails or times out), never holding the decoder.

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

use super::state::Cursor;

const PAGE_HTML: &str = include_str!("page/index.html");
const PAGE_JS: &str = include_str!("page/monitor.js");
const PAGE_CSS: &str = include_str!("page/monitor.css");

/// Largest request head read (bytes); more is 431.
const MAX_HEAD: usize = 8192;
/// Time a client has to send its whole request head.
const HEAD_DEADLINE: Duration = Duration::from_secs(5);
/// The header the page's commands carry: a cross-site form cannot send it, and a cross-site
/// script cannot without a CORS preflight this server never grants.
pub const CONTROL_HEADER: &str = "x-rins-monitor";
/// Largest `/control` body (bytes).
const MAX_BODY: usize = 256;
/// Connections served at once; more are answered 503.
const MAX_CONNECTIONS: usize = 32;
/// Event-stream period.
pub const EVENT_PERIOD: Duration = Duration::from_millis(200);
/// A page that takes no bytes for this long is dropped.
const WRITE_TIMEOUT: Duration = Duration::from_secs(2);

/// What the server asks of the monitor.
pub trait App: Send + Sync {
    /// The snapshot JSON after `cursor` (moved on).
    fn snapshot_json(&self, cursor: &mut Cursor) -> String;
    /// A replay command from the page.
    fn control(&self, cmd: &str) -> Result<(), String>;
    /// The monitor is stopping.
    fn stopping(&self) -> bool;
}

/// Binds `addr` (exactly that address: nothing else is listened on).
pub fn bind(addr: &str) -> Result<(TcpListener, SocketAddr), String> {
    let l = TcpListener::bind(addr).map_err(|e| format!("--listen {addr}: {e}"))?;
    let a = l
        .local_addr()
        .map_err(|e| format!("--listen {addr}: {e}"))?;
    Ok((l, a))
}

/// The `Host` values accepted for a server at `addr`: the address itself and, on loopback,
/// `localhost`; `None` (any) when bound to every interface, where the name is not known.
pub fn allowed_hosts(addr: SocketAddr) -> Option<Vec<String>> {
    if addr.ip().is_unspecified() {
        return None;
    }
    let mut v = vec![addr.to_string()];
    if addr.ip().is_loopback() {
        v.push(format!("localhost:{}", addr.port()));
    }
    Some(v)
}

/// Serves until the app stops.
pub fn serve(listener: TcpListener, app: Arc<dyn App>) {
    let hosts = Arc::new(listener.local_addr().ok().and_then(allowed_hosts));
    let active = Arc::new(AtomicUsize::new(0));
    for conn in listener.incoming() {
        if app.stopping() {
            return;
        }
        let Ok(stream) = conn else { continue };
        if active.load(Ordering::SeqCst) >= MAX_CONNECTIONS {
            let mut s = stream;
            let _ = respond(&mut s, 503, "text/plain", b"too many connections\n", &[]);
            continue;
        }
        active.fetch_add(1, Ordering::SeqCst);
        let (app, hosts, active) = (app.clone(), hosts.clone(), active.clone());
        std::thread::spawn(move || {
            let mut s = stream;
            handle(&mut s, app.as_ref(), hosts.as_deref());
            active.fetch_sub(1, Ordering::SeqCst);
        });
    }
}

fn respond(
    s: &mut TcpStream,
    code: u16,
    ctype: &str,
    body: &[u8],
    extra: &[(&str, &str)],
) -> std::io::Result<()> {
    let reason = match code {
        200 => "OK",
        204 => "No Content",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        409 => "Conflict",
        413 => "Payload Too Large",
        421 => "Misdirected Request",
        431 => "Request Header Fields Too Large",
        _ => "Service Unavailable",
    };
    let mut head = format!(
        "HTTP/1.1 {code} {reason}\r\nContent-Type: {ctype}\r\nContent-Length: {}\r\n\
         Cache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n",
        body.len()
    );
    for (k, v) in extra {
        head.push_str(&format!("{k}: {v}\r\n"));
    }
    head.push_str("\r\n");
    s.write_all(head.as_bytes())?;
    s.write_all(body)?;
    s.flush()
}

/// Reads one request head within [`HEAD_DEADLINE`] in all (a client that trickles bytes
/// does not hold its thread); returns it and whatever body bytes came with it.
fn read_head(s: &mut TcpStream) -> Result<(Vec<u8>, usize), u16> {
    let mut buf = vec![0u8; MAX_HEAD];
    let mut n = 0;
    let start = std::time::Instant::now();
    loop {
        let left = HEAD_DEADLINE.saturating_sub(start.elapsed());
        if left.is_zero() || s.set_read_timeout(Some(left)).is_err() {
            return Err(400);
        }
        let Some(room) = buf.get_mut(n..) else {
            return Err(431);
        };
        if room.is_empty() {
            return Err(431);
        }
        match s.read(room) {
            Ok(0) | Err(_) => return Err(400),
            Ok(k) => n += k,
        }
        let got = buf.get(..n).unwrap_or(&[]);
        if let Some(end) = got.windows(4).position(|w| w == b"\r\n\r\n") {
            buf.truncate(n);
            return Ok((buf, end + 4));
        }
    }
}

fn handle(s: &mut TcpStream, app: &dyn App, hosts: Option<&[String]>) {
    let _ = s.set_read_timeout(Some(Duration::from_secs(5)));
    let _ = s.set_write_timeout(Some(WRITE_TIMEOUT));
    let (buf, head_len) = match read_head(s) {
        Ok(x) => x,
        Err(code) => {
            let _ = respond(s, code, "text/plain", b"bad request\n", &[]);
            return;
        }
    };
    let mut headers = [httparse::EMPTY_HEADER; 32];
    let mut req = httparse::Request::new(&mut headers);
    if !matches!(req.parse(&buf), Ok(httparse::Status::Complete(_))) {
        let _ = respond(s, 400, "text/plain", b"bad request\n", &[]);
        return;
    }
    let header = |name: &str| {
        req.headers
            .iter()
            .find(|h| h.name.eq_ignore_ascii_case(name))
            .and_then(|h| std::str::from_utf8(h.value).ok())
    };
    if let Some(allowed) = hosts {
        if !header("host").is_some_and(|h| allowed.iter().any(|a| a.eq_ignore_ascii_case(h))) {
            let _ = respond(
                s,
                421,
                "text/plain",
                b"this monitor answers only to the address it serves\n",
                &[],
            );
            return;
        }
    }
    let method = req.method.unwrap_or("");
    let path = req.path.unwrap_or("").split('?').next().unwrap_or("");
    let content_length = header("content-length").and_then(|v| v.trim().parse::<usize>().ok());
    const CSP: (&str, &str) = (
        "Content-Security-Policy",
        "default-src 'self'; connect-src 'self'; img-src 'self' data:",
    );
    let r = match (method, path) {
        ("GET", "/" | "/index.html") => respond(
            s,
            200,
            "text/html; charset=utf-8",
            PAGE_HTML.as_bytes(),
            &[CSP],
        ),
        ("GET", "/monitor.js") => respond(
            s,
            200,
            "text/javascript; charset=utf-8",
            PAGE_JS.as_bytes(),
            &[],
        ),
        ("GET", "/monitor.css") => {
            respond(s, 200, "text/css; charset=utf-8", PAGE_CSS.as_bytes(), &[])
        }
        ("GET", "/state") => {
            let json = app.snapshot_json(&mut Cursor::default());
            respond(s, 200, "application/json", json.as_bytes(), &[])
        }
        ("GET", "/events") => {
            events(s, app);
            Ok(())
        }
        ("POST", "/control") => {
            let len = content_length.unwrap_or(0);
            let same_origin = header("origin").is_none_or(|o| {
                let o = o.trim_start_matches("http://");
                hosts.is_none_or(|a| a.iter().any(|h| h.eq_ignore_ascii_case(o)))
            });
            if header(CONTROL_HEADER).is_none() || !same_origin {
                respond(
                    s,
                    403,
                    "text/plain",
                    b"commands come from the monitor's own page\n",
                    &[],
                )
            } else if len > MAX_BODY {
                respond(s, 413, "text/plain", b"command too long\n", &[])
            } else {
                let _ = s.set_read_timeout(Some(Duration::from_secs(2)));
                let mut body = buf.get(head_len..).unwrap_or(&[]).to_vec();
                while body.len() < len {
                    let mut chunk = [0u8; MAX_BODY];
                    match s.read(&mut chunk) {
                        Ok(0) | Err(_) => break,
                        Ok(k) => body.extend_from_slice(chunk.get(..k).unwrap_or(&[])),
                    }
                }
                body.truncate(len);
                match app.control(&String::from_utf8_lossy(&body)) {
                    Ok(()) => respond(s, 204, "text/plain", b"", &[]),
                    Err(e) => respond(s, 409, "text/plain", format!("{e}\n").as_bytes(), &[]),
                }
            }
        }
        ("GET" | "POST", _) => respond(
            s,
            404,
            "text/plain",
            b"not found: this monitor serves /, /events and /state only\n",
            &[],
        ),
        _ => respond(
            s,
            405,
            "text/plain",
            b"method not allowed\n",
            &[("Allow", "GET, POST")],
        ),
    };
    let _ = r;
}

/// The event stream: a snapshot every [`EVENT_PERIOD`] (new plot points only), until the page
/// goes away.
fn events(s: &mut TcpStream, app: &dyn App) {
    let head = "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\n\
                X-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\nretry: 1000\n\n";
    if s.write_all(head.as_bytes()).is_err() {
        return;
    }
    let mut cursor = Cursor::default();
    while !app.stopping() {
        let json = app.snapshot_json(&mut cursor);
        let msg = format!("data: {json}\n\n");
        if s.write_all(msg.as_bytes())
            .and_then(|()| s.flush())
            .is_err()
        {
            return;
        }
        std::thread::sleep(EVENT_PERIOD);
    }
}
