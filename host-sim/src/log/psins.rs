//! The PSINS toolbox's compact text SIMU file (`.imu`, docs/physics.md §12.4).
//!
//! After comment lines (`%`, the first naming "PSINS" and "SIMU") come three header lines:
//! 1. pitch, roll, yaw (deg), VE, VN, VU (m/s): the initial state, maybe inaccurate;
//! 2. latitude, longitude (deg), height (m), t0 (s), the sampling interval (ms), g (m/s²);
//! 3. the gyro scales (arcsec per count) and the accelerometer scales (µg·s per count,
//!    1 µg = 1e-6·g of line 2);
//!
//! then one line per sample of six integer counts (x right, y forward, z up) and, when the
//! header lines have a seventh column, the sample's time dither (µs). Sample k (from 1) ends
//! at `t0 + k·ts + Σ dither·1e-6` and lasts `ts + dither_k·1e-6`.
//!
//! The writer, like the toolbox's, quantises the cumulative sum of each column, so each
//! increment is off by less than one count and the sum of any run of increments by at most
//! ½ count: nothing accumulates. It rounds the sum to the nearest count,
//! `count_k = round(S_k) − round(S_{k−1})`, where the toolbox's `imufile` truncates it
//! towards zero: a truncated sum's remainder takes the sign of the sum, and where a column
//! swings through zero (a rolling ship's level gyros) that rectifies into a drift. Measured
//! on the zero-error moored ship, 2 h at 0.001″ per count: 0.154 m of position with
//! truncation, 0.016 m rounded. The reader reads both alike. The time dither (µs) is rounded
//! the same way.
//!
//! The format has no table angle, sequence number or status: the reader gives a fixed IMU
//! (s = b), numbered from 1, all status clear; the writer refuses a sequence gap, a flagged
//! sample, or (without dither) a period off the nominal.

use std::io::{BufRead, Write};

use rins_core::sensors::{ImuSample, ImuStatus};

use super::error::{excerpt, LogError, LogErrorKind as K, Place};
use super::header::RecordCheck;
use super::{LogHeader, LogReader, LogRecord, LogWriter};

pub use crate::units::ARCSEC;
/// The toolbox's standard gravity g0 (m/s²), the `g` the writer states.
pub const G0: f64 = 9.780_326_771_4;

const COLUMNS: [&str; 7] = ["gx", "gy", "gz", "ax", "ay", "az", "dither_us"];
const HEADER_LINES: [&str; 3] = [
    "line 1: pitch, roll, yaw, VE, VN, VU",
    "line 2: latitude, longitude, height, t0, interval, g",
    "line 3: gyro and accelerometer scales",
];

/// The counts' scales.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PsinsScales {
    /// Gyro: arcsec per count, x y z.
    pub gyro_arcsec: [f64; 3],
    /// Accelerometer: µg·s per count, x y z.
    pub accel_ug_s: [f64; 3],
}

impl Default for PsinsScales {
    /// 0.001″ and 0.01 µg·s per count: 4.8e-9 rad and 9.8e-8 m/s, below a navigation-grade
    /// IMU's noise over one 10 ms sample (ARW 0.002 °/√h: 1.2e-8 rad; 10 µg/√Hz: 9.8e-6 m/s).
    fn default() -> Self {
        Self {
            gyro_arcsec: [0.001; 3],
            accel_ug_s: [0.01; 3],
        }
    }
}

impl PsinsScales {
    /// SI per count of each column: rad, then m/s with 1 µg = 1e-6·`g`.
    pub fn si(&self, g: f64) -> [f64; 6] {
        let [a, b, c] = self.gyro_arcsec.map(|x| x * ARCSEC);
        let [d, e, f] = self.accel_ug_s.map(|x| x * 1e-6 * g);
        [a, b, c, d, e, f]
    }
}

/// Reads a PSINS SIMU file line by line.
pub struct PsinsReader<R> {
    inner: R,
    header: LogHeader,
    scale: [f64; 6],
    ts_s: f64,
    dither: bool,
    k: u64,
    dither_sum_us: i64,
    line: String,
    line_no: u64,
    bytes: u64,
    check: RecordCheck,
    done: bool,
}

fn numbers(text: &str, at: Place, out: &mut [f64; 7]) -> Result<usize, LogError> {
    let mut n = 0;
    for w in text.split_whitespace() {
        if n == out.len() {
            return Err(LogError::new(
                at,
                K::Columns {
                    expected: 7,
                    found: text.split_whitespace().count(),
                },
            ));
        }
        out[n] = w.parse::<f64>().map_err(|_| {
            LogError::new(
                at,
                K::NotNumber {
                    column: "header",
                    text: excerpt(w),
                },
            )
        })?;
        if !out[n].is_finite() {
            return Err(LogError::new(at, K::NotFinite { column: "header" }));
        }
        n += 1;
    }
    Ok(n)
}

impl<R: BufRead> PsinsReader<R> {
    /// Reads the comments and the three header lines.
    pub fn new(mut inner: R) -> Result<Self, LogError> {
        let mut line = String::new();
        let mut line_no = 0u64;
        let mut bytes = 0u64;
        let mut rows = [[0.0f64; 7]; 3];
        let mut widths = [0usize; 3];
        let mut got = 0;
        let mut first = true;
        while got < 3 {
            line.clear();
            let n = inner
                .read_line(&mut line)
                .map_err(|e| LogError::io(Place::Line(line_no + 1), &e))?;
            line_no += 1;
            bytes += n as u64;
            if n == 0 {
                return Err(LogError::new(
                    Place::Line(line_no),
                    K::MissingHeader("the file ends before the three header lines"),
                ));
            }
            if first {
                first = false;
                if !(line.contains("PSINS") && line.contains("SIMU")) {
                    return Err(LogError::header(
                        Place::Line(1),
                        "format",
                        "the first line must name PSINS and SIMU",
                    ));
                }
            }
            let t = line.trim();
            if t.is_empty() || t.starts_with('%') {
                continue;
            }
            let at = Place::Line(line_no);
            // Errors in the header lines end the read: typed as header errors, naming the
            // line's fields.
            let as_header =
                |e: LogError| LogError::header(at, HEADER_LINES[got], e.kind.to_string());
            let w = numbers(t, at, &mut rows[got]).map_err(as_header)?;
            if w != 6 && w != 7 {
                return Err(as_header(LogError::new(
                    at,
                    K::Columns {
                        expected: 6,
                        found: w,
                    },
                )));
            }
            widths[got] = w;
            got += 1;
        }
        let at = Place::Line(line_no);
        if widths.iter().any(|&w| w != widths[0]) {
            return Err(LogError::header(
                at,
                "columns",
                "the three header lines must have the same number of columns",
            ));
        }
        let [l1, l2, l3] = rows;
        let (ts_ms, g) = (l2[4], l2[5]);
        if ts_ms <= 0.0 {
            return Err(LogError::header(
                at,
                "sampling interval (ms)",
                "must be > 0",
            ));
        }
        if g <= 0.0 {
            return Err(LogError::header(at, "g", "must be > 0"));
        }
        if l3[..6].iter().any(|&s| s <= 0.0) {
            return Err(LogError::header(at, "scales", "must be > 0"));
        }
        let scales = PsinsScales {
            gyro_arcsec: [l3[0], l3[1], l3[2]],
            accel_ug_s: [l3[3], l3[4], l3[5]],
        };
        let mut header = LogHeader::fixed(1000.0 / ts_ms, l2[0], l2[1], l2[2]);
        header.source = "PSINS SIMU file".into();
        header.attitude_deg = [l1[0], l1[1], l1[2]];
        header.v_enu_m_per_s = [l1[3], l1[4], l1[5]];
        header.t0_s = l2[3];
        header.validate(at)?;
        Ok(Self {
            inner,
            header,
            scale: scales.si(g),
            ts_s: ts_ms / 1000.0,
            dither: widths[0] == 7,
            k: 0,
            dither_sum_us: 0,
            line,
            line_no,
            bytes,
            check: RecordCheck::new(),
            done: false,
        })
    }

    /// The counts' scales in SI (rad, m/s per count).
    pub fn scale_si(&self) -> [f64; 6] {
        self.scale
    }

    fn parse(&mut self, text: &str, at: Place) -> Result<LogRecord, LogError> {
        let width = if self.dither { 7 } else { 6 };
        let mut c = [0i64; 7];
        let mut n = 0;
        for w in text.split_whitespace() {
            if n < width {
                c[n] = w.parse::<i64>().map_err(|_| {
                    LogError::new(
                        at,
                        K::NotNumber {
                            column: COLUMNS[n],
                            text: excerpt(w),
                        },
                    )
                })?;
            }
            n += 1;
        }
        if n != width {
            return Err(LogError::new(
                at,
                K::Columns {
                    expected: width,
                    found: n,
                },
            ));
        }
        self.k += 1;
        let d = c[6];
        self.dither_sum_us = self.dither_sum_us.saturating_add(d);
        let x = |i: usize| c[i] as f64 * self.scale[i];
        let h = &self.header;
        Ok(LogRecord {
            t_s: h.t0_s + self.k as f64 * self.ts_s + self.dither_sum_us as f64 * 1e-6,
            sample: ImuSample {
                dtheta_rad: [x(0), x(1), x(2)],
                dvel_m_per_s: [x(3), x(4), x(5)],
                dt_s: self.ts_s + d as f64 * 1e-6,
                seq: self.k as u32,
                status: ImuStatus::OK,
            },
            table_angle_rad: 0.0,
        })
    }
}

impl<R: BufRead> LogReader for PsinsReader<R> {
    fn header(&self) -> &LogHeader {
        &self.header
    }

    fn format(&self) -> super::LogFormat {
        super::LogFormat::PsinsImu
    }

    fn next_record(&mut self) -> Option<Result<LogRecord, LogError>> {
        loop {
            if self.done {
                return None;
            }
            let mut line = std::mem::take(&mut self.line);
            line.clear();
            self.line_no += 1;
            let at = Place::Line(self.line_no);
            let read = self.inner.read_line(&mut line);
            let r = match read {
                Ok(0) => {
                    self.done = true;
                    None
                }
                Ok(n) => {
                    self.bytes += n as u64;
                    let t = line.trim();
                    if t.is_empty() || t.starts_with('%') {
                        self.line = line;
                        continue;
                    }
                    Some(
                        self.parse(t, at)
                            .and_then(|r| self.check.check(&r, at).map(|()| r)),
                    )
                }
                Err(e) => {
                    self.done = true;
                    Some(Err(LogError::io(at, &e)))
                }
            };
            self.line = line;
            return r;
        }
    }

    fn position(&self) -> u64 {
        self.bytes
    }
}

/// Writes a PSINS SIMU file.
pub struct PsinsWriter<W: Write> {
    out: W,
    scale: [f64; 6],
    ts_s: f64,
    t0_s: f64,
    dither: bool,
    k: u64,
    sum: [f64; 6],
    fixed: [i64; 6],
    time_us: i64,
    last_seq: Option<u32>,
    buf: String,
}

impl<W: Write> PsinsWriter<W> {
    /// Writes the comments and the header lines; `dither` adds the seventh column. The
    /// header's attitude must be the IMU's own (s) at the start: the format has no table.
    pub fn new(
        mut out: W,
        header: &LogHeader,
        scales: PsinsScales,
        dither: bool,
    ) -> std::io::Result<Self> {
        let h = header;
        let z = if dither { " 0" } else { "" };
        let [p, r, y] = h.attitude_deg;
        let [ve, vn, vu] = h.v_enu_m_per_s;
        let ts_s = h.dt_s();
        let mut s = String::new();
        s.push_str("% PSINS-format SIMU log file, written by rins-sim export.\n");
        s.push_str(&format!("% source: {}\n", h.source.replace('\n', " ")));
        s.push_str("% header line 1: pitch, roll, yaw (deg), VE, VN, VU (m/s) of the IMU at t0.\n");
        s.push_str("% header line 2: latitude, longitude (deg), height (m), t0 (s), interval (ms), g (m/s^2).\n");
        s.push_str(
            "% header line 3: gyro scales (arcsec/count), accelerometer scales (ug*s/count).\n",
        );
        s.push_str("% samples: gx gy gz ax ay az counts, x-Right y-Forward z-Up");
        s.push_str(if dither {
            ", then the time dither (us).\n"
        } else {
            ".\n"
        });
        if let Some(u) = h.table_axis_b {
            s.push_str(&format!(
                "% the IMU turned on a table about [{}, {}, {}] in b; the increments are the IMU's own.\n",
                u[0], u[1], u[2]
            ));
        }
        s.push_str(&format!(
            "{p:.12} {r:.12} {y:.12} {ve:.12} {vn:.12} {vu:.12}{z}\n"
        ));
        s.push_str(&format!(
            "{:.12} {:.12} {:.6} {:.9} {:.12} {}{z}\n",
            h.lat_deg,
            h.lon_deg,
            h.height_m,
            h.t0_s,
            ts_s * 1000.0,
            G0
        ));
        let g = scales.gyro_arcsec;
        let a = scales.accel_ug_s;
        s.push_str(&format!(
            "{} {} {} {} {} {}{z}\n\n",
            g[0], g[1], g[2], a[0], a[1], a[2]
        ));
        out.write_all(s.as_bytes())?;
        Ok(Self {
            out,
            scale: scales.si(G0),
            ts_s,
            t0_s: h.t0_s,
            dither,
            k: 0,
            sum: [0.0; 6],
            fixed: [0; 6],
            time_us: 0,
            last_seq: None,
            buf: String::with_capacity(128),
        })
    }
}

fn refuse(msg: String) -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::InvalidData, msg)
}

impl<W: Write> LogWriter for PsinsWriter<W> {
    fn write_record(&mut self, r: &LogRecord) -> std::io::Result<()> {
        use std::fmt::Write as _;
        let s = &r.sample;
        self.k += 1;
        if let Some(p) = self.last_seq {
            if s.seq != p.wrapping_add(1) {
                return Err(refuse(format!(
                    "sample {}: sequence {} after {p}: a PSINS SIMU file cannot carry a gap (use rins-bin)",
                    self.k, s.seq
                )));
            }
        }
        self.last_seq = Some(s.seq);
        if !s.status.is_ok() {
            return Err(refuse(format!(
                "sample {}: status {:#x}: a PSINS SIMU file cannot carry a flagged sample (use rins-bin)",
                self.k, s.status.0
            )));
        }
        if !self.dither && (s.dt_s - self.ts_s).abs() > 1e-12 {
            return Err(refuse(format!(
                "sample {}: period {} s is not the nominal {} s: write with the dither column",
                self.k, s.dt_s, self.ts_s
            )));
        }
        let x = [
            s.dtheta_rad[0],
            s.dtheta_rad[1],
            s.dtheta_rad[2],
            s.dvel_m_per_s[0],
            s.dvel_m_per_s[1],
            s.dvel_m_per_s[2],
        ];
        self.buf.clear();
        for (i, xi) in x.iter().enumerate() {
            self.sum[i] += xi / self.scale[i];
            let f = self.sum[i].round() as i64;
            let _ = write!(
                self.buf,
                "{}{}",
                if i > 0 { " " } else { "" },
                f - self.fixed[i]
            );
            self.fixed[i] = f;
        }
        if self.dither {
            let rel = r.t_s - self.t0_s - self.k as f64 * self.ts_s;
            let us = (rel * 1e6).round() as i64;
            let _ = write!(self.buf, " {}", us - self.time_us);
            self.time_us = us;
        }
        self.buf.push('\n');
        self.out.write_all(self.buf.as_bytes())
    }

    fn finish(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}
