//! Typed log errors with their place in the file.

use std::fmt;

/// Where in the log.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Place {
    /// 1-based line of a text log.
    Line(u64),
    /// Byte offset of a binary log.
    Offset(u64),
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Line(n) => write!(f, "line {n}"),
            Self::Offset(n) => write!(f, "byte {n}"),
        }
    }
}

/// What is wrong.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LogErrorKind {
    /// Reading failed (fatal).
    Io(String),
    /// The first bytes are none of the formats (fatal).
    UnknownFormat,
    /// The header ended, or the file, before it was complete (fatal).
    MissingHeader(&'static str),
    /// A header field is wrong (fatal); the key and why.
    Header {
        /// The key (dotted).
        key: String,
        /// Why.
        message: String,
    },
    /// A record with the wrong number of columns.
    Columns {
        /// Columns expected.
        expected: usize,
        /// Columns found.
        found: usize,
    },
    /// A field that is not a number of its type.
    NotNumber {
        /// The column's name.
        column: &'static str,
        /// Its text (at most 40 characters).
        text: String,
    },
    /// A NaN or infinite value.
    NotFinite {
        /// The column's name.
        column: &'static str,
    },
    /// A sample period that is not positive.
    BadPeriod {
        /// The period (s).
        dt_s: f64,
    },
    /// A record's time before the previous record's.
    TimeBackwards {
        /// Its time (s).
        t_s: f64,
        /// The previous record's (s).
        previous_s: f64,
    },
    /// The file ends inside a record.
    Truncated {
        /// Bytes present.
        bytes: usize,
        /// Bytes of a whole record.
        expected: usize,
    },
}

/// A refused record or header: where and why.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct LogError {
    /// Where.
    pub at: Place,
    /// Why.
    pub kind: LogErrorKind,
}

impl LogError {
    /// An error at `at`.
    pub fn new(at: Place, kind: LogErrorKind) -> Self {
        Self { at, kind }
    }

    pub(crate) fn io(at: Place, e: &std::io::Error) -> Self {
        Self::new(at, LogErrorKind::Io(e.to_string()))
    }

    pub(crate) fn header(at: Place, key: &str, message: impl Into<String>) -> Self {
        Self::new(
            at,
            LogErrorKind::Header {
                key: key.to_string(),
                message: message.into(),
            },
        )
    }

    /// True when the reader cannot go on after it (I/O, format, header).
    pub fn is_fatal(&self) -> bool {
        matches!(
            self.kind,
            LogErrorKind::Io(_)
                | LogErrorKind::UnknownFormat
                | LogErrorKind::MissingHeader(_)
                | LogErrorKind::Header { .. }
        )
    }
}

impl fmt::Display for LogErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io(e) => write!(f, "read failed: {e}"),
            Self::UnknownFormat => write!(
                f,
                "not an IMU log: expected a rins log (`# rins-imu-log`, or the binary `RINSLOG1`) or a PSINS SIMU file (first line with `PSINS` and `SIMU`)"
            ),
            Self::MissingHeader(what) => write!(f, "header incomplete: {what}"),
            Self::Header { key, message } => write!(f, "header key `{key}`: {message}"),
            Self::Columns { expected, found } => {
                write!(f, "{found} columns, expected {expected}")
            }
            Self::NotNumber { column, text } => {
                write!(f, "column `{column}`: `{text}` is not a number")
            }
            Self::NotFinite { column } => write!(f, "column `{column}`: not finite"),
            Self::BadPeriod { dt_s } => write!(f, "column `dt_s`: period {dt_s} s is not > 0"),
            Self::TimeBackwards { t_s, previous_s } => write!(
                f,
                "column `t_s`: time {t_s} s goes back from {previous_s} s"
            ),
            Self::Truncated { bytes, expected } => write!(
                f,
                "the file ends inside a record ({bytes} of {expected} bytes)"
            ),
        }
    }
}

impl fmt::Display for LogError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.at, self.kind)
    }
}

impl std::error::Error for LogError {}

/// `text` cut to 40 characters for an error message.
pub(crate) fn excerpt(text: &str) -> String {
    text.chars().take(40).collect()
}
