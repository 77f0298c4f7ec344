//! Recorded IMU data (docs/physics.md §12): per-sample increments in the sensor frame s with
//! the table angle, read and written as a stream, in three formats:
//! - [`csv`]: rins's own text log, a TOML header in `#` comments and one line per sample;
//! - [`bin`]: its binary twin, the same header and fixed 78-byte little-endian records;
//! - [`psins`]: the PSINS toolbox's compact text SIMU file (`.imu`, integer counts).
//!
//! Readers never hold more than one record: memory does not grow with the log. A bad record
//! is a typed [`LogError`] naming its line (text) or byte offset (binary); the reader goes on
//! with the next one, so the loop sees a sequence gap and bridges or counts it as it does a
//! dropped sample. A bad header ends the read.

pub mod bin;
pub mod csv;
mod error;
mod header;
pub mod psins;

use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

pub use error::{LogError, LogErrorKind, Place};
pub use header::{LogHeader, FORMAT_NAME, FORMAT_VERSION};

pub use rins_telemetry::imu_log::LogRecord;

/// Which of the formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum LogFormat {
    /// PSINS compact text SIMU (`.imu`).
    PsinsImu,
    /// rins text log.
    RinsCsv,
    /// rins binary log.
    RinsBin,
}

impl LogFormat {
    /// The `--format` spelling.
    pub fn name(self) -> &'static str {
        match self {
            Self::PsinsImu => "psins-imu",
            Self::RinsCsv => "rins-csv",
            Self::RinsBin => "rins-bin",
        }
    }
}

/// A source of log records.
pub trait LogReader {
    /// The header.
    fn header(&self) -> &LogHeader;
    /// The format.
    fn format(&self) -> LogFormat;
    /// The next record, `None` at the end. An `Err` is one refused record (or an I/O error,
    /// after which the reader ends).
    fn next_record(&mut self) -> Option<Result<LogRecord, LogError>>;
    /// Bytes consumed so far (for a progress bar).
    fn position(&self) -> u64;
}

/// A sink of log records.
pub trait LogWriter {
    /// Writes one record.
    fn write_record(&mut self, r: &LogRecord) -> std::io::Result<()>;
    /// Flushes everything.
    fn finish(&mut self) -> std::io::Result<()>;
}

/// The format of a stream from its first bytes.
pub fn sniff(first: &[u8]) -> Option<LogFormat> {
    if first.starts_with(bin::MAGIC) {
        return Some(LogFormat::RinsBin);
    }
    let line_end = first
        .iter()
        .position(|&b| b == b'\n')
        .unwrap_or(first.len());
    let line = String::from_utf8_lossy(&first[..line_end]);
    if line.starts_with(csv::FIRST_LINE_PREFIX) {
        Some(LogFormat::RinsCsv)
    } else if line.contains("PSINS") && line.contains("SIMU") {
        Some(LogFormat::PsinsImu)
    } else {
        None
    }
}

/// Opens any of the formats from a reader (recognised by its first bytes).
pub fn open_reader<R: Read + 'static>(inner: R) -> Result<Box<dyn LogReader>, LogError> {
    let mut r = BufReader::with_capacity(1 << 20, inner);
    let first = r
        .fill_buf()
        .map_err(|e| LogError::io(Place::Offset(0), &e))?;
    match sniff(first) {
        Some(LogFormat::RinsBin) => Ok(Box::new(bin::BinReader::new(r)?)),
        Some(LogFormat::RinsCsv) => Ok(Box::new(csv::CsvReader::new(r)?)),
        Some(LogFormat::PsinsImu) => Ok(Box::new(psins::PsinsReader::new(r)?)),
        None => Err(LogError::new(Place::Line(1), LogErrorKind::UnknownFormat)),
    }
}

/// Opens the file at `path`, or standard input for `-`.
pub fn open(path: &Path) -> Result<Box<dyn LogReader>, LogError> {
    if path.as_os_str() == "-" {
        return open_reader(std::io::stdin());
    }
    let f = File::open(path).map_err(|e| LogError::io(Place::Offset(0), &e))?;
    open_reader(f)
}
