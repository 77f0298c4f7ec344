//! `--record FILE`: every byte as it was read, and beside it `FILE.events.csv`, the source's
//! connects and disconnects with the byte offset at which they happened (the raw stream has
//! no room for them without changing it).

use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The recording under way.
#[derive(Debug)]
pub struct Recorder {
    path: PathBuf,
    raw: File,
    events: BufWriter<File>,
    bytes: u64,
}

/// The events file beside a recording.
pub fn events_path(path: &Path) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".events.csv");
    PathBuf::from(s)
}

impl Recorder {
    /// Creates `path` (refused if it exists: a recording is never overwritten) and its events
    /// file.
    pub fn create(path: &Path) -> Result<Self, String> {
        let open = |p: &Path| {
            OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(p)
                .map_err(|e| format!("{}: {e} (a recording is never overwritten)", p.display()))
        };
        let raw = open(path)?;
        let ev = events_path(path);
        let mut events = BufWriter::new(open(&ev)?);
        writeln!(events, "t_s,byte_offset,event,detail")
            .and_then(|()| events.flush())
            .map_err(|e| format!("{}: {e}", ev.display()))?;
        Ok(Self {
            path: path.to_path_buf(),
            raw,
            events,
            bytes: 0,
        })
    }

    /// Appends `bytes` to the recording, unbuffered: a crash loses nothing already read.
    pub fn write(&mut self, bytes: &[u8]) -> Result<(), String> {
        self.raw
            .write_all(bytes)
            .map_err(|e| format!("{}: {e}", self.path.display()))?;
        self.bytes += bytes.len() as u64;
        Ok(())
    }

    /// Notes a source event at `t_s` (`connect`, `disconnect`, `end`).
    pub fn event(&mut self, t_s: f64, event: &str, detail: &str) -> Result<(), String> {
        let detail = detail.replace([',', '\n', '\r'], " ");
        writeln!(self.events, "{t_s:.3},{},{event},{detail}", self.bytes)
            .and_then(|()| self.events.flush())
            .map_err(|e| format!("{}: {e}", events_path(&self.path).display()))
    }

    /// Bytes recorded.
    pub fn bytes(&self) -> u64 {
        self.bytes
    }

    /// The recording's path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}
