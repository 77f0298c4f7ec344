//! `rins-sim monitor` from the outside: live sources with bad data and a reconnect, a page
//! that never reads, the server's narrow surface, a followed file, stdin with a summary.
//! Every expected count comes from how the capture was built (`monitor_common`).

mod monitor_common;

use std::io::Write;
use std::net::{TcpListener, TcpStream};
use std::process::{Command, Stdio};
use std::time::Duration;

use monitor_common::{capture, http, raw, slot_frame, start, state, wait_for, wire};

fn n(v: &serde_json::Value, path: &str) -> u64 {
    v.pointer(path)
        .and_then(serde_json::Value::as_u64)
        .unwrap_or_else(|| panic!("{path} in {v}"))
}

/// Byte offsets where frames end (after each 0x00).
fn boundaries(b: &[u8]) -> Vec<usize> {
    b.iter()
        .enumerate()
        .filter(|(_, &x)| x == 0)
        .map(|(i, _)| i + 1)
        .collect()
}

#[test]
fn a_tcp_source_with_bad_data_and_a_reconnect_is_counted_and_recorded_whole() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("monitor-tcp");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let rec = dir.join("rec.bin");
    let c = capture(120, 80);
    let ends = boundaries(&c.bytes);
    // Cut the stream in the middle of the 200th body: that frame is lost to the disconnect.
    let (a, b) = (ends[199], ends[200]);
    let cut = (a + b) / 2;
    let first = &c.bytes[..cut];
    let second = &c.bytes[b..];
    let device = TcpListener::bind("127.0.0.1:0").unwrap();
    let dev = device.local_addr().unwrap().to_string();
    let m = start(
        &[&format!("tcp:{dev}"), "--record", rec.to_str().unwrap()],
        Stdio::null(),
    );
    let (mut s1, _) = device.accept().unwrap();
    s1.write_all(first).unwrap();
    drop(s1);
    // The monitor reconnects by itself.
    let (mut s2, _) = device.accept().unwrap();
    // No third connection: the monitor's next try is refused, not queued.
    drop(device);
    s2.write_all(second).unwrap();
    drop(s2);
    let e = &c.expected;
    let st = wait_for(&m.addr, 20, "both connections decoded", |s| {
        n(s, "/link/disconnects") == 2
    });
    // The body cut by the first disconnect is one frame fewer and one more counter gap; the
    // capture's own cut-off tail is truncated by the second.
    assert_eq!(n(&st, "/link/frames"), e.frames - 1, "{st}");
    assert_eq!(n(&st, "/link/lost"), e.lost + 1, "{st}");
    assert_eq!(n(&st, "/link/truncated"), 2, "{st}");
    assert_eq!(n(&st, "/link/crc_errors"), e.crc_errors, "{st}");
    assert_eq!(n(&st, "/link/junk"), e.junk, "{st}");
    assert_eq!(n(&st, "/link/connects"), 2, "{st}");
    assert_eq!(
        n(&st, "/link/bytes"),
        (first.len() + second.len()) as u64,
        "{st}"
    );
    assert_eq!(st.pointer("/table/fault").unwrap(), "Stall", "{st}");
    // Nothing lost from the recording: exactly the bytes sent, in order.
    let got = std::fs::read(&rec).unwrap();
    assert_eq!(got.len(), first.len() + second.len());
    assert!(
        got[..cut] == *first && got[cut..] == *second,
        "recording = bytes sent"
    );
    let events = std::fs::read_to_string(dir.join("rec.bin.events.csv")).unwrap();
    let kinds: Vec<&str> = events
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap())
        .collect();
    assert_eq!(
        kinds,
        ["connect", "disconnect", "connect", "disconnect"],
        "{events}"
    );
    let offset: usize = events
        .lines()
        .nth(2)
        .unwrap()
        .split(',')
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(offset, cut, "the disconnect is noted at its byte offset");
    drop(m);
    // The recording replayed: its events file puts the disconnect back where it was, so the
    // replay counts what the live session counted.
    let sum = dir.join("replay-summary.json");
    let out = Command::new(env!("CARGO_BIN_EXE_rins-sim"))
        .args([
            "monitor",
            rec.to_str().unwrap(),
            "--replay",
            "--speed",
            "max",
        ])
        .args(["--listen", "127.0.0.1:0", "--exit-at-end", "--summary"])
        .arg(&sum)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r: serde_json::Value = serde_json::from_slice(&std::fs::read(&sum).unwrap()).unwrap();
    assert_eq!(
        r["link"], st["link"],
        "replayed {} vs live {}",
        r["link"], st["link"]
    );
}

#[test]
fn pages_that_never_read_or_vanish_do_not_hold_the_decoder() {
    // 20,000 slots (60,000 frames, ~6 MB) through stdin while five pages hold event streams
    // open without reading (their socket buffers fill, their writes time out) and five more
    // connect and vanish.
    let slots = 20_000;
    let mut bytes = Vec::new();
    for k in 1..=slots {
        for j in 0..3 {
            bytes.extend(wire(&slot_frame(3 * (k - 1) + j, k, j, slots + 1)));
        }
    }
    let mut m = start(&["-"], Stdio::piped());
    let idle: Vec<TcpStream> = (0..5)
        .map(|_| {
            let mut s = TcpStream::connect(&m.addr).unwrap();
            write!(s, "GET /events HTTP/1.1\r\nHost: {}\r\n\r\n", m.addr).unwrap();
            s
        })
        .collect();
    for _ in 0..5 {
        let mut s = TcpStream::connect(&m.addr).unwrap();
        write!(s, "GET /events HTTP/1.1\r\nHost: {}\r\n\r\n", m.addr).unwrap();
        drop(s);
    }
    // Ten pieces, 300 ms apart: after each, the decoder has caught up within 3 s (the idle
    // pages' writes time out after 2 s; a decoder waiting on them would fall behind).
    let mut stdin = m.child.stdin.take().unwrap();
    let ends = boundaries(&bytes);
    let per = ends.len() / 10;
    let mut from = 0;
    for i in 1..=10 {
        let to = if i == 10 {
            bytes.len()
        } else {
            ends[i * per - 1]
        };
        stdin.write_all(&bytes[from..to]).unwrap();
        stdin.flush().unwrap();
        let frames = if i == 10 { ends.len() } else { i * per } as u64;
        wait_for(&m.addr, 3, &format!("piece {i} decoded"), |s| {
            n(s, "/link/frames") == frames
        });
        from = to;
        std::thread::sleep(Duration::from_millis(300));
    }
    let st = state(&m.addr);
    assert_eq!(n(&st, "/link/frames"), 3 * u64::from(slots));
    assert_eq!(n(&st, "/link/lost"), 0);
    assert_eq!(n(&st, "/last_seq"), 3 * u64::from(slots) - 1);
    drop(idle);
}

#[test]
fn the_server_serves_its_page_and_stream_and_nothing_else() {
    let m = start(&["-"], Stdio::piped());
    let a = m.addr.as_str();
    assert!(a.starts_with("127.0.0.1:"), "bound where asked: {a}");
    let (code, page) = http(a, "GET", "/", a, "");
    assert_eq!(code, 200);
    assert!(page.contains("<title>rins monitor</title>"));
    for p in [
        "/monitor.js",
        "/monitor.css",
        "/state",
        "/index.html",
        "/?x=1",
    ] {
        assert_eq!(http(a, "GET", p, a, "").0, 200, "{p}");
    }
    // No file from the disk, no listing, no way around it.
    for p in [
        "/Cargo.toml",
        "/../../../../etc/passwd",
        "/%2e%2e/%2e%2e/etc/passwd",
        "/src/",
        "/page/index.html",
        "/monitor/",
        "//etc/passwd",
        "/events/../Cargo.toml",
    ] {
        let (code, body) = http(a, "GET", p, a, "");
        assert_eq!(code, 404, "{p}: {body}");
        assert!(!body.contains("root:"), "{p}");
    }
    assert_eq!(http(a, "DELETE", "/", a, "").0, 405);
    assert_eq!(http(a, "PUT", "/state", a, "").0, 405);
    // Another Host: a page elsewhere reaching the loopback monitor by DNS rebinding.
    assert_eq!(http(a, "GET", "/state", "attacker.example:80", "").0, 421);
    let port = a.rsplit(':').next().unwrap();
    assert_eq!(http(a, "GET", "/", &format!("localhost:{port}"), "").0, 200);
    // A live source has no replay controls.
    let (code, body) = http(a, "POST", "/control", a, "speed=10");
    assert_eq!(code, 409, "{body}");
    // An oversized head is refused, not read forever.
    let mut s = TcpStream::connect(a).unwrap();
    let _ = write!(
        s,
        "GET / HTTP/1.1\r\nHost: {a}\r\nX: {}\r\n\r\n",
        "y".repeat(20_000)
    );
    let mut resp = String::new();
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    let _ = std::io::Read::read_to_string(&mut s, &mut resp);
    assert!(resp.starts_with("HTTP/1.1 431"), "{resp:.60}");
    // Only the address asked: the same port on another loopback address is not served.
    assert!(TcpStream::connect(format!("127.0.0.2:{port}")).is_err());
    // The event stream starts with a snapshot.
    let mut s = TcpStream::connect(a).unwrap();
    write!(s, "GET /events HTTP/1.1\r\nHost: {a}\r\n\r\n").unwrap();
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    let mut buf = vec![0u8; 4096];
    let mut got = Vec::new();
    while !String::from_utf8_lossy(&got).contains("data: {") {
        let k = std::io::Read::read(&mut s, &mut buf).unwrap();
        assert!(k > 0, "stream closed");
        got.extend_from_slice(&buf[..k]);
    }
    assert!(String::from_utf8_lossy(&got).contains("Content-Type: text/event-stream"));
    drop(m);
}

#[test]
fn a_replay_takes_the_pages_commands_and_refuses_bad_ones() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("monitor-replay");
    std::fs::create_dir_all(&dir).unwrap();
    let cap = dir.join("capture.bin");
    let c = capture(120, 80);
    std::fs::write(&cap, &c.bytes).unwrap();
    let m = start(
        &[cap.to_str().unwrap(), "--replay", "--speed", "1"],
        Stdio::null(),
    );
    let a = m.addr.as_str();
    for bad in [
        "speed=0",
        "speed=-1",
        "speed=nan",
        "speed=inf",
        "faster",
        "",
    ] {
        let (code, body) = http(a, "POST", "/control", a, bad);
        assert_eq!(code, 409, "{bad:?}: {body}");
        assert!(body.contains("expected speed=X"), "{body}");
    }
    let (code, _) = http(a, "POST", "/control", a, &"x".repeat(300));
    assert_eq!(code, 413);
    // Commands only from the monitor's own page: without its header, or from another
    // origin (a cross-site form or script), refused.
    let req = |extra: &str| {
        format!("POST /control HTTP/1.1\r\nHost: {a}\r\n{extra}Content-Length: 8\r\n\r\nspeed=10")
    };
    assert_eq!(raw(a, &req("")), 403);
    assert_eq!(
        raw(
            a,
            &req("X-Rins-Monitor: 1\r\nOrigin: http://attacker.example\r\n")
        ),
        403
    );
    assert_eq!(
        raw(
            a,
            &req(&format!("X-Rins-Monitor: 1\r\nOrigin: http://{a}\r\n"))
        ),
        204
    );
    // At 10× (30 frames a second), pause: no frame in 1 s.
    std::thread::sleep(Duration::from_millis(300));
    assert_eq!(http(a, "POST", "/control", a, "pause").0, 204);
    std::thread::sleep(Duration::from_millis(100));
    let st = state(a);
    assert_eq!(
        st.pointer("/replay/paused"),
        Some(&serde_json::Value::Bool(true)),
        "{st}"
    );
    let before = n(&st, "/link/frames");
    assert!(before > 0, "{st}");
    std::thread::sleep(Duration::from_millis(1000));
    assert_eq!(n(&state(a), "/link/frames"), before, "paused: no frame");
    assert_eq!(http(a, "POST", "/control", a, "resume").0, 204);
    assert_eq!(http(a, "POST", "/control", a, "speed=max").0, 204);
    let st = wait_for(a, 20, "replayed to the end", |s| {
        s.pointer("/source/state").and_then(|v| v.as_str()) == Some("ended")
    });
    assert_eq!(n(&st, "/link/frames"), c.expected.frames);
    assert_eq!(n(&st, "/link/truncated"), 1);
    // Restart (paused, so that it stays at the start): the counters start again from
    // nothing, in a new generation; resumed, they reach the same end.
    let generation = n(&st, "/generation");
    assert_eq!(http(a, "POST", "/control", a, "pause").0, 204);
    assert_eq!(http(a, "POST", "/control", a, "restart").0, 204);
    let st = wait_for(a, 5, "restarted", |s| n(s, "/generation") == generation + 1);
    assert_eq!(n(&st, "/link/frames"), 0, "{st}");
    assert_eq!(http(a, "POST", "/control", a, "resume").0, 204);
    let st = wait_for(a, 20, "replayed again", |s| {
        s.pointer("/source/state").and_then(|v| v.as_str()) == Some("ended")
    });
    assert_eq!(n(&st, "/link/frames"), c.expected.frames);
    assert_eq!(n(&st, "/link/lost"), c.expected.lost);
    assert_eq!(n(&st, "/generation"), generation + 1);
    drop(m);
}

#[test]
fn a_followed_file_is_read_as_it_grows_and_again_when_replaced() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("monitor-follow");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("uart.bin");
    let c = capture(120, 80);
    let ends = boundaries(&c.bytes);
    // Not there yet: the monitor waits for it.
    let m = start(&[path.to_str().unwrap()], Stdio::null());
    std::thread::sleep(Duration::from_millis(300));
    let mut f = std::fs::File::create(&path).unwrap();
    f.write_all(&c.bytes[..ends[99]]).unwrap();
    f.flush().unwrap();
    wait_for(&m.addr, 10, "the first part", |s| {
        n(s, "/link/bytes") == ends[99] as u64
    });
    f.write_all(&c.bytes[ends[99]..ends[299]]).unwrap();
    f.flush().unwrap();
    let st = wait_for(&m.addr, 10, "the growth", |s| {
        n(s, "/link/bytes") == ends[299] as u64
    });
    assert_eq!(n(&st, "/link/connects"), 1);
    // A new run replaces the file with a shorter one: read again from its start.
    drop(f);
    std::fs::write(&path, &c.bytes[..ends[9]]).unwrap();
    let st = wait_for(&m.addr, 10, "the new file", |s| {
        n(s, "/link/connects") == 2 && n(s, "/link/bytes") == (ends[299] + ends[9]) as u64
    });
    assert_eq!(n(&st, "/link/disconnects"), 1);
    drop(m);
}

#[test]
fn stdin_to_its_end_gives_the_summary_and_a_recording_is_never_overwritten() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("monitor-stdin");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let sum = dir.join("summary.json");
    let rec = dir.join("rec.bin");
    let c = capture(120, 80);
    let mut child = Command::new(env!("CARGO_BIN_EXE_rins-sim"))
        .args(["monitor", "-", "--listen", "127.0.0.1:0", "--exit-at-end"])
        .arg("--summary")
        .arg(&sum)
        .arg("--record")
        .arg(&rec)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(&c.bytes).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let s: serde_json::Value = serde_json::from_slice(&std::fs::read(&sum).unwrap()).unwrap();
    let e = &c.expected;
    assert_eq!(n(&s, "/link/frames"), e.frames);
    assert_eq!(n(&s, "/link/lost"), e.lost);
    assert_eq!(n(&s, "/link/crc_errors"), e.crc_errors);
    assert_eq!(n(&s, "/link/junk"), e.junk);
    assert_eq!(n(&s, "/link/truncated"), e.truncated);
    assert_eq!(n(&s, "/last_seq"), u64::from(e.last_seq));
    assert_eq!(s.pointer("/source/state").unwrap(), "ended");
    let angle = s.pointer("/table/angle_deg").unwrap().as_f64().unwrap();
    assert!((angle - e.table_angle_deg).abs() < 1e-9, "{angle}");
    assert_eq!(std::fs::read(&rec).unwrap(), c.bytes);
    // Again into the same recording: refused, naming the file, and the old one kept.
    let out = Command::new(env!("CARGO_BIN_EXE_rins-sim"))
        .args(["monitor", "-", "--listen", "127.0.0.1:0", "--exit-at-end"])
        .arg("--record")
        .arg(&rec)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("rec.bin") && err.contains("never overwritten"),
        "{err}"
    );
    assert_eq!(std::fs::read(&rec).unwrap(), c.bytes);
}

#[test]
fn bad_command_lines_are_refused_with_the_reason() {
    for (args, says) in [
        (vec!["tcp:nohost"], "tcp:HOST:PORT"),
        (vec!["tcp:127.0.0.1:99999"], "tcp:HOST:PORT"),
        (vec!["serial:/dev/ttyUSB0@fast"], "baud"),
        (vec!["-", "--replay"], "--replay takes a capture file"),
        (vec!["x.bin", "--replay", "--speed", "0"], "--speed"),
        (vec!["-", "--listen", "256.0.0.1:80"], "--listen"),
        (
            vec!["/nonexistent/capture.bin", "--replay"],
            "/nonexistent/capture.bin",
        ),
        (
            vec!["x.bin", "--replay", "--record", "y.bin"],
            "already a recording",
        ),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_rins-sim"))
            .arg("monitor")
            .args(&args)
            .stdin(Stdio::null())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

#[test]
fn a_serial_port_is_read_like_any_other() {
    // A pseudo-terminal stands in for the USB serial port (python3's pty module: no device,
    // no root); the serialport crate opens it by path and sets its baud rate.
    use std::io::BufRead;
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("monitor-serial");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let cap = dir.join("capture.bin");
    let sum = dir.join("summary.json");
    let c = capture(120, 80);
    std::fs::write(&cap, &c.bytes).unwrap();
    let script =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/monitor_common/pty_feed.py");
    let mut feeder = Command::new("python3")
        .arg(&script)
        .arg(&cap)
        .arg("0.5")
        .stdout(Stdio::piped())
        .spawn()
        .expect("python3 runs");
    let mut dev = String::new();
    std::io::BufReader::new(feeder.stdout.take().unwrap())
        .read_line(&mut dev)
        .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_rins-sim"))
        .args(["monitor", &format!("serial:{}@921600", dev.trim())])
        .args(["--listen", "127.0.0.1:0", "--exit-at-end", "--summary"])
        .arg(&sum)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let _ = feeder.wait();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s: serde_json::Value = serde_json::from_slice(&std::fs::read(&sum).unwrap()).unwrap();
    let e = &c.expected;
    assert_eq!(n(&s, "/link/frames"), e.frames, "{s}");
    assert_eq!(n(&s, "/link/lost"), e.lost);
    assert_eq!(n(&s, "/link/crc_errors"), e.crc_errors);
    assert_eq!(n(&s, "/link/junk"), e.junk);
    // The cut-off last frame, when the port went away.
    assert_eq!(n(&s, "/link/truncated"), e.truncated);
    assert_eq!(n(&s, "/link/bytes"), c.bytes.len() as u64);
    assert!(s["source"]["name"]
        .as_str()
        .unwrap()
        .starts_with("serial:/dev/"));
}
