//! `rins-sim export`: a scenario's IMU stream (the samples as the loop receives them, with
//! the encoder's angle) written as a log, so that a replay, or another toolbox, navigates
//! from identical input (docs/physics.md §12).

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use rins_core::attitude::{dcm_from_euler, euler_from_dcm, rodrigues};
use rins_core::sensors::ImuSample;
use rins_core::turntable::TableFault;
use rins_core::Vec3;

use crate::log::bin::BinWriter;
use crate::log::csv::CsvWriter;
use crate::log::psins::{PsinsScales, PsinsWriter};
use crate::log::{LogFormat, LogHeader, LogRecord, LogWriter};
use crate::run::{setup, Parts, Setup, Sink};
use crate::scenario::Scenario;

/// What an export wrote.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ExportSummary {
    /// The format.
    pub format: LogFormat,
    /// Records written.
    pub records: u64,
    /// Samples the plant produced (more than `records` when delivery faults dropped some).
    pub samples: u64,
    /// Table faults the controller latched (time s, fault).
    pub table_faults: Vec<(f64, TableFault)>,
}

/// The header of `sc`'s log: its site, the true initial state, the table axis and the
/// loop's configuration (so a replay configures the loop as `run` does).
pub(crate) fn header(sc: &Scenario, s: &Setup) -> LogHeader {
    let t = &s.truth0;
    let a = t.attitude;
    let mut h = LogHeader::fixed(
        sc.file.imu_rate_hz,
        t.lat_rad.to_degrees(),
        t.lon_rad.to_degrees(),
        t.height_m,
    );
    h.source = format!(
        "rins-sim export of scenario `{}` ({})",
        sc.file.name, sc.source
    );
    h.attitude_deg = [a.pitch_rad, a.roll_rad, a.yaw_rad].map(f64::to_degrees);
    h.v_enu_m_per_s = t.v_enu_m_per_s.into();
    h.table_axis_b = Some(s.cfg.table_axis_b);
    h.table_angle_rad = s.angle;
    h.ins = Some(s.cfg);
    h
}

/// The IMU's own attitude at the start, `C_s^n = C_b^n·C_s^b(θ0)`, for a format without a
/// table angle.
fn sensor_attitude_deg(h: &LogHeader, angle_rad: f64) -> [f64; 3] {
    let [p, r, y] = h.attitude_deg.map(f64::to_radians);
    let c_bn = dcm_from_euler(&rins_core::attitude::Euler {
        pitch_rad: p,
        roll_rad: r,
        yaw_rad: y,
    });
    let axis = Vec3::from(h.table_axis_b.unwrap_or([0.0, 0.0, 1.0]));
    let e = euler_from_dcm(&(c_bn * rodrigues(&axis, angle_rad)));
    [e.pitch_rad, e.roll_rad, e.yaw_rad].map(f64::to_degrees)
}

struct Exporter<'a> {
    out: &'a mut dyn LogWriter,
    error: Option<io::Error>,
    records: u64,
    faults: Vec<(f64, TableFault)>,
}

impl Sink for Exporter<'_> {
    fn table_fault(&mut self, t_s: f64, fault: TableFault) {
        self.faults.push((t_s, fault));
    }
}

impl Exporter<'_> {
    fn write(&mut self, sample: &ImuSample, angle: f64, t_s: f64) {
        if self.error.is_some() {
            return;
        }
        let r = LogRecord {
            t_s,
            sample: *sample,
            table_angle_rad: angle,
        };
        match self.out.write_record(&r) {
            Ok(()) => self.records += 1,
            Err(e) => self.error = Some(e),
        }
    }
}

/// Writes `sc`'s IMU stream in `format` to `out`; `progress(done, total)` as in `run`.
pub fn export(
    sc: &Scenario,
    format: LogFormat,
    scales: PsinsScales,
    out: &mut dyn Write,
    progress: &mut dyn FnMut(u64, u64),
) -> io::Result<ExportSummary> {
    if sc.table.dual.is_some() {
        return Err(io::Error::other(
            "a two-axis table cannot be exported yet: a log carries one encoder angle",
        ));
    }
    let mut s = setup(sc).map_err(|e| io::Error::other(e.to_string()))?;
    let mut h = header(sc, &s);
    let mut writer: Box<dyn LogWriter + '_> = match format {
        LogFormat::RinsCsv => Box::new(CsvWriter::new(out, &h)?),
        LogFormat::RinsBin => Box::new(BinWriter::new(out, &h)?),
        LogFormat::PsinsImu => {
            h.attitude_deg = sensor_attitude_deg(&h, s.angle);
            Box::new(PsinsWriter::new(out, &h, scales, false)?)
        }
    };
    let mut ex = Exporter {
        out: writer.as_mut(),
        error: None,
        records: 0,
        faults: Vec::new(),
    };
    let mut parts = Parts {
        rig: &mut s.rig,
        ctl: &mut s.ctl,
        delivery: &mut s.delivery,
        total: s.total,
        progress,
    };
    parts.drive(&mut ex, |ex, sample, angle, t_s, _| {
        ex.write(sample, angle, t_s)
    });
    if let Some(e) = ex.error.take() {
        return Err(e);
    }
    let (records, faults) = (ex.records, std::mem::take(&mut ex.faults));
    writer.finish()?;
    Ok(ExportSummary {
        format,
        records,
        samples: s.total,
        table_faults: faults,
    })
}

/// [`export`] into the file `path` (through `path.tmp` and a rename, so a failed export
/// leaves no partial log), or standard output for `-`.
pub fn export_to(
    sc: &Scenario,
    format: LogFormat,
    scales: PsinsScales,
    path: &Path,
    progress: &mut dyn FnMut(u64, u64),
) -> io::Result<ExportSummary> {
    if path.as_os_str() == "-" {
        let stdout = io::stdout();
        let mut w = BufWriter::with_capacity(1 << 16, stdout.lock());
        return export(sc, format, scales, &mut w, progress);
    }
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    let result = (|| {
        let mut w = BufWriter::with_capacity(1 << 16, File::create(&tmp)?);
        let s = export(sc, format, scales, &mut w, progress)?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        Ok(s)
    })();
    match result {
        Ok(s) => {
            std::fs::rename(&tmp, path)?;
            Ok(s)
        }
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}
