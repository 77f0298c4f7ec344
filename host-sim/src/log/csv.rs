//! The rins text log (docs/physics.md §12.2).
//!
//! ```text
//! # rins-imu-log v1
//! # imu_rate_hz = 100.0
//! # lat_deg = 39.9461
//! # ...                          (the header, TOML, each line behind "# ")
//! t_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dvel_x_m_per_s,dvel_y_m_per_s,dvel_z_m_per_s,table_angle_rad,seq,status
//! 0.01,0.01,1.2e-7,...
//! ```
//!
//! Every f64 is written in its shortest round-trip form, so a record reads back bit for bit.

use std::fmt::Write as _;
use std::io::{BufRead, Write};

use rins_core::sensors::{ImuSample, ImuStatus};

use super::error::{excerpt, LogError, LogErrorKind as K, Place};
use super::header::RecordCheck;
use super::{LogHeader, LogReader, LogRecord, LogWriter};

/// How the first line starts.
pub const FIRST_LINE_PREFIX: &str = "# rins-imu-log";
/// The first line.
pub const FIRST_LINE: &str = "# rins-imu-log v1";
/// The column line.
pub const COLUMNS: [&str; 11] = [
    "t_s",
    "dt_s",
    "dtheta_x_rad",
    "dtheta_y_rad",
    "dtheta_z_rad",
    "dvel_x_m_per_s",
    "dvel_y_m_per_s",
    "dvel_z_m_per_s",
    "table_angle_rad",
    "seq",
    "status",
];

/// Reads a rins text log line by line.
pub struct CsvReader<R> {
    inner: R,
    header: LogHeader,
    line: String,
    line_no: u64,
    bytes: u64,
    check: RecordCheck,
    done: bool,
}

impl<R: BufRead> CsvReader<R> {
    /// Reads the header.
    pub fn new(mut inner: R) -> Result<Self, LogError> {
        let mut line = String::new();
        let mut line_no = 0u64;
        let mut bytes = 0u64;
        let mut toml = String::new();
        let mut next = |line: &mut String, line_no: &mut u64| -> Result<bool, LogError> {
            line.clear();
            let n = inner
                .read_line(line)
                .map_err(|e| LogError::io(Place::Line(*line_no + 1), &e))?;
            *line_no += 1;
            bytes += n as u64;
            Ok(n > 0)
        };
        if !next(&mut line, &mut line_no)? || line.trim_end() != FIRST_LINE {
            return Err(LogError::header(
                Place::Line(1),
                "format",
                format!("the first line must be `{FIRST_LINE}`"),
            ));
        }
        loop {
            if !next(&mut line, &mut line_no)? {
                return Err(LogError::new(
                    Place::Line(line_no),
                    K::MissingHeader("the file ends before the column line"),
                ));
            }
            match line.strip_prefix('#') {
                Some(rest) => {
                    toml.push_str(rest.strip_prefix(' ').unwrap_or(rest));
                    if !toml.ends_with('\n') {
                        toml.push('\n');
                    }
                }
                None => break,
            }
        }
        let header = LogHeader::from_toml(&toml, 2)?;
        header.validate(Place::Line(2))?;
        let cols: Vec<&str> = line.trim_end().split(',').collect();
        if cols != COLUMNS {
            return Err(LogError::header(
                Place::Line(line_no),
                "columns",
                format!("the column line must be `{}`", COLUMNS.join(",")),
            ));
        }
        Ok(Self {
            inner,
            header,
            line,
            line_no,
            bytes,
            check: RecordCheck::new(),
            done: false,
        })
    }
}

fn float(text: &str, column: &'static str, at: Place) -> Result<f64, LogError> {
    text.trim().parse::<f64>().map_err(|_| {
        LogError::new(
            at,
            K::NotNumber {
                column,
                text: excerpt(text),
            },
        )
    })
}

/// One data line.
pub fn parse_line(text: &str, at: Place) -> Result<LogRecord, LogError> {
    let mut fields = [""; 11];
    let mut n = 0usize;
    for f in text.split(',') {
        if n < fields.len() {
            fields[n] = f;
        }
        n += 1;
    }
    if n != fields.len() {
        return Err(LogError::new(
            at,
            K::Columns {
                expected: fields.len(),
                found: n,
            },
        ));
    }
    let mut v = [0.0f64; 9];
    for (i, x) in v.iter_mut().enumerate() {
        *x = float(fields[i], COLUMNS[i], at)?;
    }
    let int = |i: usize| {
        let t = fields[i].trim();
        t.parse::<u64>().map_err(|_| {
            LogError::new(
                at,
                K::NotNumber {
                    column: COLUMNS[i],
                    text: excerpt(t),
                },
            )
        })
    };
    let seq = u32::try_from(int(9)?).map_err(|_| {
        LogError::new(
            at,
            K::NotNumber {
                column: "seq",
                text: excerpt(fields[9].trim()),
            },
        )
    })?;
    let status = u16::try_from(int(10)?).map_err(|_| {
        LogError::new(
            at,
            K::NotNumber {
                column: "status",
                text: excerpt(fields[10].trim()),
            },
        )
    })?;
    Ok(LogRecord {
        t_s: v[0],
        sample: ImuSample {
            dtheta_rad: [v[2], v[3], v[4]],
            dvel_m_per_s: [v[5], v[6], v[7]],
            dt_s: v[1],
            seq,
            status: ImuStatus(status),
        },
        table_angle_rad: v[8],
    })
}

impl<R: BufRead> LogReader for CsvReader<R> {
    fn header(&self) -> &LogHeader {
        &self.header
    }

    fn format(&self) -> super::LogFormat {
        super::LogFormat::RinsCsv
    }

    fn next_record(&mut self) -> Option<Result<LogRecord, LogError>> {
        loop {
            if self.done {
                return None;
            }
            self.line.clear();
            self.line_no += 1;
            let at = Place::Line(self.line_no);
            match self.inner.read_line(&mut self.line) {
                Ok(0) => {
                    self.done = true;
                    return None;
                }
                Ok(n) => self.bytes += n as u64,
                Err(e) => {
                    self.done = true;
                    return Some(Err(LogError::io(at, &e)));
                }
            }
            let text = self.line.trim_end_matches(['\n', '\r']);
            if text.trim().is_empty() {
                continue;
            }
            let r = parse_line(text, at).and_then(|r| self.check.check(&r, at).map(|()| r));
            return Some(r);
        }
    }

    fn position(&self) -> u64 {
        self.bytes
    }
}

/// Writes a rins text log.
pub struct CsvWriter<W: Write> {
    out: W,
    buf: String,
}

impl<W: Write> CsvWriter<W> {
    /// Writes the header.
    pub fn new(mut out: W, header: &LogHeader) -> std::io::Result<Self> {
        let mut s = String::new();
        s.push_str(FIRST_LINE);
        s.push('\n');
        for l in header.to_toml().lines() {
            s.push_str("# ");
            s.push_str(l);
            s.push('\n');
        }
        s.push_str(&COLUMNS.join(","));
        s.push('\n');
        out.write_all(s.as_bytes())?;
        Ok(Self {
            out,
            buf: String::with_capacity(256),
        })
    }
}

impl<W: Write> LogWriter for CsvWriter<W> {
    fn write_record(&mut self, r: &LogRecord) -> std::io::Result<()> {
        let s = &r.sample;
        self.buf.clear();
        for x in r.floats() {
            let _ = write!(self.buf, "{x},");
        }
        let _ = writeln!(self.buf, "{},{}", s.seq, s.status.0);
        self.out.write_all(self.buf.as_bytes())
    }

    fn finish(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}
