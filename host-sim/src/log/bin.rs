//! The rins binary log (docs/physics.md §12.3): the text log's twin for long recordings.
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `RINSLOG1` |
//! | 4 | header length L, u32 little-endian |
//! | L | the header, TOML in UTF-8 |
//! | 78 each | records: t_s, dt_s, Δθ xyz, Δv xyz, table angle (f64 LE), seq (u32 LE), status (u16 LE) |
//!
//! The values are the f64 bits themselves: a record reads back bit for bit.

use std::io::{BufRead, Read, Write};

use super::error::{LogError, LogErrorKind as K, Place};
use super::header::RecordCheck;
use super::{LogHeader, LogReader, LogRecord, LogWriter};

pub use rins_telemetry::imu_log::{MAGIC, RECORD_BYTES};
/// The longest header read (1 MiB).
const MAX_HEADER: u32 = 1 << 20;

/// Reads a rins binary log record by record.
pub struct BinReader<R> {
    inner: R,
    header: LogHeader,
    offset: u64,
    check: RecordCheck,
    done: bool,
}

/// Reads into `buf` until it is full or the stream ends; the bytes read.
fn read_full<R: Read>(r: &mut R, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut n = 0;
    while n < buf.len() {
        match r.read(&mut buf[n..]) {
            Ok(0) => break,
            Ok(k) => n += k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(n)
}

impl<R: BufRead> BinReader<R> {
    /// Reads the magic and the header.
    pub fn new(mut inner: R) -> Result<Self, LogError> {
        let mut head = [0u8; 12];
        let n = read_full(&mut inner, &mut head).map_err(|e| LogError::io(Place::Offset(0), &e))?;
        if n < 12 || &head[..8] != MAGIC {
            return Err(LogError::new(
                Place::Offset(0),
                K::MissingHeader("the magic `RINSLOG1` and the header length"),
            ));
        }
        let len = u32::from_le_bytes([head[8], head[9], head[10], head[11]]);
        if len > MAX_HEADER {
            return Err(LogError::header(
                Place::Offset(8),
                "length",
                format!("header length {len} exceeds {MAX_HEADER} bytes"),
            ));
        }
        let mut text = vec![0u8; len as usize];
        let n =
            read_full(&mut inner, &mut text).map_err(|e| LogError::io(Place::Offset(12), &e))?;
        if n < text.len() {
            return Err(LogError::new(
                Place::Offset(12 + n as u64),
                K::MissingHeader("the file ends inside the header"),
            ));
        }
        let text = String::from_utf8(text)
            .map_err(|_| LogError::header(Place::Offset(12), "header", "not UTF-8"))?;
        let header = LogHeader::from_toml(&text, 1).map_err(|mut e| {
            // A binary header's place is its offset; its line is kept in the message.
            if let (Place::Line(l), K::Header { message, .. }) = (e.at, &mut e.kind) {
                *message = format!("header line {l}: {message}");
            }
            e.at = Place::Offset(12);
            e
        })?;
        header.validate(Place::Offset(12))?;
        Ok(Self {
            inner,
            header,
            offset: 12 + u64::from(len),
            check: RecordCheck::new(),
            done: false,
        })
    }
}

pub use rins_telemetry::imu_log::{decode, encode};

impl<R: BufRead> LogReader for BinReader<R> {
    fn header(&self) -> &LogHeader {
        &self.header
    }

    fn format(&self) -> super::LogFormat {
        super::LogFormat::RinsBin
    }

    fn next_record(&mut self) -> Option<Result<LogRecord, LogError>> {
        if self.done {
            return None;
        }
        let at = Place::Offset(self.offset);
        let mut b = [0u8; RECORD_BYTES];
        // The common case: a whole record in the buffer, copied once.
        if let Ok(buf) = self.inner.fill_buf() {
            if let Some(rec) = buf.get(..RECORD_BYTES) {
                b.copy_from_slice(rec);
                self.inner.consume(RECORD_BYTES);
                self.offset += RECORD_BYTES as u64;
                let r = decode(&b);
                return Some(self.check.check(&r, at).map(|()| r));
            }
        }
        let n = match read_full(&mut self.inner, &mut b) {
            Ok(n) => n,
            Err(e) => {
                self.done = true;
                return Some(Err(LogError::io(at, &e)));
            }
        };
        self.offset += n as u64;
        if n == 0 {
            self.done = true;
            return None;
        }
        if n < RECORD_BYTES {
            self.done = true;
            return Some(Err(LogError::new(
                at,
                K::Truncated {
                    bytes: n,
                    expected: RECORD_BYTES,
                },
            )));
        }
        let r = decode(&b);
        Some(self.check.check(&r, at).map(|()| r))
    }

    fn position(&self) -> u64 {
        self.offset
    }
}

/// Writes a rins binary log.
pub struct BinWriter<W: Write> {
    out: W,
}

impl<W: Write> BinWriter<W> {
    /// Writes the magic and the header.
    pub fn new(mut out: W, header: &LogHeader) -> std::io::Result<Self> {
        let text = header.to_toml();
        let len = u32::try_from(text.len()).map_err(std::io::Error::other)?;
        out.write_all(MAGIC)?;
        out.write_all(&len.to_le_bytes())?;
        out.write_all(text.as_bytes())?;
        Ok(Self { out })
    }
}

impl<W: Write> LogWriter for BinWriter<W> {
    fn write_record(&mut self, r: &LogRecord) -> std::io::Result<()> {
        self.out.write_all(&encode(r))
    }

    fn finish(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}
