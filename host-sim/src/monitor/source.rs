//! Where the bytes come from: a serial port, a TCP stream, a growing file, standard input, or
//! a finished capture replayed (`replay`). Each reader hands what it reads to [`Sink`] as it
//! arrives, and reconnects by itself when a live source goes away.

use std::io::Read;
use std::net::TcpStream;
use std::path::PathBuf;
use std::time::Duration;

/// What `monitor SOURCE` names.
#[derive(Clone, Debug, PartialEq)]
pub enum SourceSpec {
    /// `-`: standard input, until its end.
    Stdin,
    /// `tcp:HOST:PORT`: a TCP stream (QEMU's `-serial tcp:…,server=on`), reconnected when it
    /// closes.
    Tcp(String),
    /// `serial:PATH[@BAUD]`, or a path under `/dev/`: a serial port, reopened when it goes
    /// away.
    Serial {
        /// Device path.
        path: String,
        /// Baud rate.
        baud: u32,
    },
    /// `file:PATH`, or any other path: a growing file (QEMU's `-serial file:…`), followed
    /// like `tail -f` from its first byte.
    Follow(PathBuf),
    /// `--replay PATH`: a finished capture, paced by its frames' sample counts.
    Replay(PathBuf),
}

/// Receives what a reader reads.
pub trait Sink {
    /// The source is connected.
    fn connected(&self);
    /// Bytes read.
    fn bytes(&self, b: &[u8]);
    /// The source went away (`ended`: for good).
    fn disconnected(&self, why: &str, ended: bool);
    /// The monitor is stopping: readers return.
    fn stopping(&self) -> bool;
}

impl SourceSpec {
    /// Parses SOURCE; `baud` is `--baud`, `replay` is `--replay`.
    pub fn parse(s: &str, baud: u32, replay: bool) -> Result<Self, String> {
        if replay {
            let p = s.strip_prefix("file:").unwrap_or(s);
            if p == "-" || s.starts_with("tcp:") || s.starts_with("serial:") {
                return Err(format!("--replay takes a capture file, not {s}"));
            }
            return Ok(Self::Replay(PathBuf::from(p)));
        }
        if s == "-" {
            return Ok(Self::Stdin);
        }
        if let Some(addr) = s.strip_prefix("tcp:") {
            if addr
                .rsplit_once(':')
                .is_none_or(|(h, p)| h.is_empty() || p.parse::<u16>().is_err())
            {
                return Err(format!(
                    "{s}: expected tcp:HOST:PORT, e.g. tcp:127.0.0.1:4444"
                ));
            }
            return Ok(Self::Tcp(addr.to_string()));
        }
        if let Some(rest) = s.strip_prefix("serial:") {
            let (path, baud) = match rest.rsplit_once('@') {
                Some((p, b)) => (
                    p,
                    b.parse::<u32>().ok().filter(|&b| b > 0).ok_or_else(|| {
                        format!("{s}: the baud rate {b:?} is not a positive integer")
                    })?,
                ),
                None => (rest, baud),
            };
            if path.is_empty() {
                return Err(format!("{s}: expected serial:PATH[@BAUD]"));
            }
            return Ok(Self::Serial {
                path: path.to_string(),
                baud,
            });
        }
        if s.starts_with("/dev/") {
            return Ok(Self::Serial {
                path: s.to_string(),
                baud,
            });
        }
        let p = s.strip_prefix("file:").unwrap_or(s);
        if p.is_empty() {
            return Err("SOURCE is empty: give -, tcp:HOST:PORT, serial:PATH or a file".into());
        }
        Ok(Self::Follow(PathBuf::from(p)))
    }

    /// Its name on the page.
    pub fn name(&self) -> String {
        match self {
            Self::Stdin => "stdin".into(),
            Self::Tcp(a) => format!("tcp:{a}"),
            Self::Serial { path, baud } => format!("serial:{path}@{baud}"),
            Self::Follow(p) => format!("file:{}", p.display()),
            Self::Replay(p) => format!("replay:{}", p.display()),
        }
    }
}

/// How long a reader waits before it tries a lost source again.
const RETRY: Duration = Duration::from_millis(250);
/// How often a followed file is looked at for new bytes.
const POLL: Duration = Duration::from_millis(50);

/// Reads a live source until it ends (stdin; any source with `exit_at_end`) or the sink stops.
pub fn read_live(spec: &SourceSpec, sink: &dyn Sink, exit_at_end: bool) {
    match spec {
        SourceSpec::Stdin => {
            sink.connected();
            let why = pump(&mut std::io::stdin().lock(), sink);
            sink.disconnected(&why, true);
        }
        SourceSpec::Tcp(addr) => reconnecting(sink, exit_at_end, || {
            connect(addr)
                .and_then(|s| {
                    s.set_read_timeout(Some(Duration::from_millis(200)))
                        .map(|()| s)
                })
                .map(|s| Box::new(s) as Box<dyn Read>)
                .map_err(|e| format!("tcp:{addr}: {e}"))
        }),
        SourceSpec::Serial { path, baud } => reconnecting(sink, exit_at_end, || {
            serialport::new(path.as_str(), *baud)
                .timeout(Duration::from_millis(200))
                .open()
                .map(|p| Box::new(p) as Box<dyn Read>)
                .map_err(|e| format!("serial:{path}: {e}"))
        }),
        SourceSpec::Follow(path) => follow(path, sink, exit_at_end),
        SourceSpec::Replay(_) => {}
    }
}

/// Connects to the first address of `addr` that answers within a second.
fn connect(addr: &str) -> std::io::Result<TcpStream> {
    use std::net::ToSocketAddrs;
    let mut last = std::io::Error::new(std::io::ErrorKind::NotFound, "no address");
    for a in addr.to_socket_addrs()? {
        match TcpStream::connect_timeout(&a, Duration::from_secs(1)) {
            Ok(s) => return Ok(s),
            Err(e) => last = e,
        }
    }
    Err(last)
}

/// Opens with `open` and reads until the source goes away; then again, after [`RETRY`],
/// unless `exit_at_end`. A source not there yet is waited for either way.
fn reconnecting(
    sink: &dyn Sink,
    exit_at_end: bool,
    mut open: impl FnMut() -> Result<Box<dyn Read>, String>,
) {
    while !sink.stopping() {
        match open() {
            Ok(mut r) => {
                sink.connected();
                let why = pump(&mut r, sink);
                sink.disconnected(&why, exit_at_end);
                if exit_at_end {
                    return;
                }
            }
            Err(e) => sink.disconnected(&e, false),
        }
        std::thread::sleep(RETRY);
    }
}

/// Reads `r` into the sink until end of stream or an error; returns why it stopped. Read
/// time-outs (a quiet line) are not errors.
fn pump(r: &mut dyn Read, sink: &dyn Sink) -> String {
    let mut buf = [0u8; 4096];
    loop {
        if sink.stopping() {
            return "monitor stopped".into();
        }
        match r.read(&mut buf) {
            Ok(0) => return "end of stream".into(),
            Ok(n) => sink.bytes(buf.get(..n).unwrap_or(&[])),
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock
                        | std::io::ErrorKind::TimedOut
                        | std::io::ErrorKind::Interrupted
                ) => {}
            Err(e) => return e.to_string(),
        }
    }
}

/// Follows a growing file from its first byte. A file that shrinks or is another file now
/// (a new QEMU run truncated it, or one was renamed over it): a disconnect, then the new file
/// from its start. A file that is not there yet is waited for. With `exit_at_end`, the first
/// end of file ends the source.
fn follow(path: &std::path::Path, sink: &dyn Sink, exit_at_end: bool) {
    let name = path.display();
    while !sink.stopping() {
        let mut f = match std::fs::File::open(path) {
            Ok(f) => f,
            Err(e) => {
                sink.disconnected(&format!("file:{name}: {e}"), false);
                std::thread::sleep(RETRY);
                continue;
            }
        };
        sink.connected();
        let mut pos: u64 = 0;
        let mut buf = [0u8; 65536];
        loop {
            if sink.stopping() {
                return;
            }
            match f.read(&mut buf) {
                Ok(0) => {
                    if exit_at_end {
                        sink.disconnected("end of file", true);
                        return;
                    }
                    let now = std::fs::metadata(path);
                    let open_one = f.metadata().ok().map(|m| identity(&m));
                    match now {
                        Ok(m) if m.len() < pos || Some(identity(&m)) != open_one => {
                            sink.disconnected(&format!("file:{name}: replaced"), false);
                            break;
                        }
                        Ok(_) => std::thread::sleep(POLL),
                        Err(e) => {
                            sink.disconnected(&format!("file:{name}: {e}"), false);
                            break;
                        }
                    }
                }
                Ok(n) => {
                    pos += n as u64;
                    sink.bytes(buf.get(..n).unwrap_or(&[]));
                }
                Err(e) => {
                    sink.disconnected(&format!("file:{name}: {e}"), false);
                    break;
                }
            }
        }
    }
}

/// Which file a path names: (device, inode) on Unix; elsewhere only the length tells.
#[cfg(unix)]
fn identity(m: &std::fs::Metadata) -> (u64, u64) {
    use std::os::unix::fs::MetadataExt;
    (m.dev(), m.ino())
}
#[cfg(not(unix))]
fn identity(_: &std::fs::Metadata) -> (u64, u64) {
    (0, 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sources_parse_by_their_prefix() {
        let p = |s: &str| SourceSpec::parse(s, 9600, false);
        assert_eq!(p("-"), Ok(SourceSpec::Stdin));
        assert_eq!(
            p("tcp:127.0.0.1:4444"),
            Ok(SourceSpec::Tcp("127.0.0.1:4444".into()))
        );
        assert_eq!(
            p("tcp:[::1]:4444"),
            Ok(SourceSpec::Tcp("[::1]:4444".into()))
        );
        assert!(p("tcp::4444").is_err() && p("tcp:host").is_err() && p("tcp:h:70000").is_err());
        let serial = |path: &str, baud| SourceSpec::Serial {
            path: path.into(),
            baud,
        };
        assert_eq!(p("/dev/ttyACM0"), Ok(serial("/dev/ttyACM0", 9600)));
        assert_eq!(
            p("serial:/dev/ttyUSB1@921600"),
            Ok(serial("/dev/ttyUSB1", 921_600))
        );
        assert_eq!(p("serial:COM3"), Ok(serial("COM3", 9600)));
        assert!(p("serial:/dev/x@0").is_err() && p("serial:").is_err());
        assert_eq!(p("cap.bin"), Ok(SourceSpec::Follow("cap.bin".into())));
        assert_eq!(p("file:tcp:odd"), Ok(SourceSpec::Follow("tcp:odd".into())));
        assert!(p("").is_err());
        let r = |s: &str| SourceSpec::parse(s, 9600, true);
        assert_eq!(r("cap.bin"), Ok(SourceSpec::Replay("cap.bin".into())));
        assert!(r("-").is_err() && r("tcp:a:1").is_err() && r("serial:/dev/x").is_err());
        assert_eq!(
            SourceSpec::Serial {
                path: "/dev/ttyACM0".into(),
                baud: 115_200
            }
            .name(),
            "serial:/dev/ttyACM0@115200"
        );
    }
}
