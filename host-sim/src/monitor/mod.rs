//! `rins-sim monitor SOURCE`: the firmware's telemetry stream, live, as a web page.
//!
//! - A reader thread ([`source`], or [`replay`] for a finished capture) takes the bytes as
//!   they arrive, records them untouched when asked ([`record`]), and decodes them with the
//!   same splitter as `rins-sim telemetry` into [`state::MonitorState`].
//! - The server ([`http`]) serves one page, compiled into the binary, and an event stream of
//!   snapshots five times a second. Pages only read snapshots: a slow or closed page never
//!   holds the decoder.
//! - Bad data is counted, never fatal: junk, CRC errors, frames cut off by a disconnect, lost
//!   and out-of-order frames each have a counter on the page.

pub mod http;
pub mod record;
pub mod replay;
pub mod source;
pub mod state;

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Instant;

use record::Recorder;
use replay::{Player, ReplayControl};
use source::{Sink, SourceSpec};
use state::{Cursor, MonitorState, RecordingView, ReplayView, Snapshot};

/// What `monitor` was asked to do.
#[derive(Clone, Debug)]
pub struct Options {
    /// The source.
    pub source: SourceSpec,
    /// Address to serve the page on.
    pub listen: String,
    /// Raw recording.
    pub record: Option<PathBuf>,
    /// The firmware's IMU rate (Hz): dates replayed frames by their sample counts.
    pub imu_rate_hz: f64,
    /// Initial replay speed (× real time; `None`: as fast as it can).
    pub speed: Option<f64>,
    /// Exit when the source ends (or first disconnects), instead of serving on.
    pub exit_at_end: bool,
    /// Write the final snapshot here at exit (JSON, without plot points).
    pub summary: Option<PathBuf>,
}

/// The state every thread shares.
pub struct Shared {
    start: Instant,
    state: Mutex<MonitorState>,
    recorder: Mutex<Option<Recorder>>,
    control: Mutex<ReplayControl>,
    stop: AtomicBool,
    name: String,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

impl Shared {
    /// A monitor of `name`, recording into `recorder`.
    pub fn new(name: &str, recorder: Option<Recorder>, speed: Option<f64>) -> Self {
        let mut st = MonitorState::new(name);
        if let Some(r) = &recorder {
            st.set_recording(RecordingView {
                path: r.path().display().to_string(),
                bytes: 0,
                error: None,
            });
        }
        Self {
            start: Instant::now(),
            state: Mutex::new(st),
            recorder: Mutex::new(recorder),
            control: Mutex::new(ReplayControl {
                speed,
                paused: false,
                restart: false,
            }),
            stop: AtomicBool::new(false),
            name: name.to_string(),
        }
    }

    fn now_s(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    /// The snapshot now, after `cursor`.
    pub fn snapshot(&self, cursor: &mut Cursor) -> Snapshot {
        let now = self.now_s();
        let ctl = *lock(&self.control);
        let mut s = lock(&self.state).snapshot(now, cursor);
        if let Some(r) = s.replay.as_mut() {
            // The controls as set now (the player applies them at its next step).
            r.speed = ctl.speed;
            r.paused = ctl.paused;
        }
        s
    }

    /// Stops every thread at its next look.
    pub fn stop(&self) {
        self.stop.store(true, Ordering::SeqCst);
    }

    /// Writes to the recording; the first failure ends it (a recording with a hole in it
    /// would misplace every offset after), and the page shows why.
    fn record(&self, f: impl FnOnce(&mut Recorder) -> Result<(), String>) {
        let mut rec = lock(&self.recorder);
        let Some(r) = rec.as_mut() else { return };
        let res = f(r);
        let bytes = r.bytes();
        let path = r.path().display().to_string();
        if res.is_err() {
            *rec = None;
        }
        drop(rec);
        let mut st = lock(&self.state);
        let error = st
            .recording()
            .and_then(|p| p.error.clone())
            .or_else(|| res.err());
        st.set_recording(RecordingView { path, bytes, error });
    }
}

impl Sink for Shared {
    fn connected(&self) {
        let t = self.now_s();
        self.record(|r| r.event(t, "connect", ""));
        lock(&self.state).connected();
    }
    fn bytes(&self, b: &[u8]) {
        self.record(|r| r.write(b));
        let t = self.now_s();
        lock(&self.state).ingest(b, t);
    }
    fn disconnected(&self, why: &str, ended: bool) {
        let t = self.now_s();
        let was = lock(&self.state).source_state();
        if was == "connected" || ended {
            self.record(|r| r.event(t, if ended { "end" } else { "disconnect" }, why));
        }
        lock(&self.state).disconnected(why, ended);
    }
    fn stopping(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }
}

impl Player for Shared {
    fn control(&self) -> ReplayControl {
        *lock(&self.control)
    }
    fn restarted(&self) {
        lock(&self.control).restart = false;
    }
    fn play(&self, bytes: &[u8], done: u64, total: u64, ctl: ReplayControl) {
        {
            let mut st = lock(&self.state);
            if st.source_state() != "connected" {
                st.connected();
            }
            st.set_replay(ReplayView {
                speed: ctl.speed,
                paused: ctl.paused,
                done_bytes: done,
                total_bytes: total,
            });
        }
        Sink::bytes(self, bytes);
    }
    fn reset(&self) {
        let mut st = lock(&self.state);
        *st = st.restarted();
    }
    fn finished(&self) {
        lock(&self.state).disconnected("end of capture", true);
    }
    fn cut(&self) {
        let mut st = lock(&self.state);
        st.disconnected("recorded disconnect", false);
        st.connected();
    }
    fn stopping(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }
}

impl http::App for Shared {
    fn snapshot_json(&self, cursor: &mut Cursor) -> String {
        serde_json::to_string(&self.snapshot(cursor))
            .unwrap_or_else(|e| format!("{{\"error\":{:?}}}", e.to_string()))
    }
    fn control(&self, cmd: &str) -> Result<(), String> {
        if !self.name.starts_with("replay:") {
            return Err("not a replay: the source is live".into());
        }
        let mut c = lock(&self.control);
        let mut next = *c;
        next.apply(cmd)?;
        *c = next;
        Ok(())
    }
    fn stopping(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }
}

/// Runs the monitor: binds, prints the address, reads the source, serves the page. Returns
/// when the source ends with `exit_at_end`, else never (until the process is stopped).
pub fn run(opts: &Options) -> Result<Snapshot, String> {
    let cuts = match &opts.source {
        SourceSpec::Replay(p) => replay::recorded_cuts(p),
        _ => Vec::new(),
    };
    let capture = match &opts.source {
        SourceSpec::Replay(p) => {
            if opts.record.is_some() {
                return Err("--record with --replay: the capture is already a recording".into());
            }
            Some(std::fs::read(p).map_err(|e| format!("{}: {e}", p.display()))?)
        }
        _ => None,
    };
    let recorder = opts.record.as_deref().map(Recorder::create).transpose()?;
    let (listener, addr) = http::bind(&opts.listen)?;
    let shared = Arc::new(Shared::new(&opts.source.name(), recorder, opts.speed));
    let scope = if addr.ip().is_loopback() {
        "loopback only; --listen ADDR:PORT to serve elsewhere"
    } else {
        "NOT loopback: anyone who reaches this address sees the stream"
    };
    println!(
        "monitor: {} -> http://{addr}/ ({scope})",
        opts.source.name()
    );
    {
        use std::io::Write;
        let _ = std::io::stdout().flush();
    }
    let server = shared.clone();
    std::thread::spawn(move || http::serve(listener, server));
    match &capture {
        Some(bytes) => replay::play(
            bytes,
            &cuts,
            opts.imu_rate_hz,
            shared.as_ref(),
            opts.exit_at_end,
        ),
        None => source::read_live(&opts.source, shared.as_ref(), opts.exit_at_end),
    }
    if !opts.exit_at_end {
        // The source ended for good (stdin, or a finished replay that was not restarted):
        // the page keeps showing the last state.
        loop {
            std::thread::sleep(std::time::Duration::from_secs(3600));
        }
    }
    let mut end = Cursor::default();
    let mut last = shared.snapshot(&mut end);
    last.points.clear();
    last.align_points.clear();
    shared.stop();
    if let Some(p) = &opts.summary {
        let json = serde_json::to_string_pretty(&last).map_err(|e| e.to_string())?;
        crate::output::write_atomic(p, json.as_bytes())
            .map_err(|e| format!("{}: {e}", p.display()))?;
    }
    Ok(last)
}
