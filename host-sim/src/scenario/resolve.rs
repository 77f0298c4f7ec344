//! Validation and resolution of a parsed file into the simulation's inputs (SI units).

use nalgebra::{Matrix3, Vector3};
use rins_core::attitude::Euler;
use rins_core::strapdown::Vertical;
use rins_core::turntable::dual::DualSchedule;
use rins_core::turntable::{Schedule, ScheduleError, ScheduleField, Segment};

use super::error::{line_of_entry, line_of_key, ScenarioError};
use super::file::{Gyro, ScenarioFile, SchemeName, Sine, TrajectoryKind, VerticalName};
use crate::imu::{ImuErrors, TriadErrors};
use crate::table::ScriptedFault;
use crate::truth::{Motion, ShipMotion, Trajectory};

use crate::units::{ARCSEC, DEG, UG};

/// The turntable part of a scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct TableSetup {
    /// The validated schedule (axis included).
    pub schedule: Schedule,
    /// Servo tick rate (Hz).
    pub control_rate_hz: f64,
    /// IMU samples per servo tick.
    pub samples_per_tick: u32,
    /// Servo bandwidth (Hz).
    pub bandwidth_hz: f64,
    /// Rate limit of the drive (rad/s): 2× the schedule's, at least 10 °/s.
    pub max_rate_rad_per_s: f64,
    /// Acceleration limit of the drive (rad/s²): 4× the schedule's, at least 10 °/s².
    pub max_accel_rad_per_s2: f64,
    /// Encoder bits per turn (0 ideal).
    pub encoder_bits: u8,
    /// Once-per-turn encoder error (rad).
    pub encoder_error_rad: f64,
    /// Power-on angle (rad).
    pub start_angle_rad: f64,
    /// Scripted faults.
    pub faults: Vec<ScriptedFault>,
    /// A two-axis table's schedule (`schedule` is then at rest about its outer axis).
    pub dual: Option<DualSchedule>,
    /// A two-axis table with `control_rate_hz` given: both gimbals servo-driven by the
    /// two-axis controller (`crate::dual_rig`), `faults` the inner one's.
    pub dual_servo: bool,
    /// The outer gimbal's scripted faults (two-axis tables only).
    pub outer_faults: Vec<ScriptedFault>,
}

impl TableSetup {
    /// The simulated drive's parameters (`crate::table::SimTable`), starting at
    /// `start_angle_rad`: a single-axis table's own, each gimbal of a two-axis one 0.
    pub fn params(&self, start_angle_rad: f64) -> crate::table::TableParams {
        crate::table::TableParams {
            dt_s: 1.0 / self.control_rate_hz,
            max_rate_rad_per_s: self.max_rate_rad_per_s,
            max_accel_rad_per_s2: self.max_accel_rad_per_s2,
            bandwidth_hz: self.bandwidth_hz,
            encoder_bits: self.encoder_bits,
            encoder_error_rad: self.encoder_error_rad,
            start_angle_rad,
        }
    }
}

/// A validated scenario.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// As written.
    pub file: ScenarioFile,
    /// Where it came from (for messages).
    pub source: String,
    /// Duration (s).
    pub duration_s: f64,
    /// Initial position.
    pub lat_rad: f64,
    /// Initial longitude.
    pub lon_rad: f64,
    /// Truth trajectory.
    pub trajectory: Trajectory,
    /// IMU errors in s.
    pub errors: ImuErrors,
    /// Accelerometer lever arm in s (m).
    pub lever_arm_s_m: [f64; 3],
    /// Turntable.
    pub table: TableSetup,
    /// Vertical channel.
    pub vertical: Vertical,
    /// Initial alignment, when the INS must find its own attitude.
    pub align: Option<AlignSetup>,
    /// Values accepted but implausible for a rotary INS (`resolve::plausibility`); the
    /// command line prints them as warnings.
    pub warnings: Vec<ScenarioError>,
}

/// The `[align]` section and the aiding, in SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlignSetup {
    /// Moored (swaying) base; else static.
    pub moored: bool,
    /// Coarse alignment (s).
    pub coarse_s: f64,
    /// Fine alignment (s).
    pub fine_s: f64,
    /// σ of a zero-velocity component (m/s).
    pub zero_velocity_sigma_m_per_s: f64,
    /// σ of the known quay position (m).
    pub position_sigma_m: f64,
    /// Error of the given initial position, [east, north] (m).
    pub position_error_m: [f64; 2],
    /// Filter period (s).
    pub filter_period_s: f64,
    /// Early end of fine alignment: heading σ (rad).
    pub heading_sigma_done_rad: Option<f64>,
    /// Prior σ of each drift component (rad/s).
    pub drift_sigma_rad_per_s: f64,
    /// Prior σ of each bias component (m/s²).
    pub bias_sigma_m_per_s2: f64,
    /// Heading assumed before the coarse solution (rad).
    pub yaw_guess_rad: f64,
    /// Position fixes after alignment: (interval s, σ m).
    pub fixes: Option<(f64, f64)>,
}

pub(crate) struct Ctx<'a> {
    src: &'a str,
    file: &'a str,
}

impl Ctx<'_> {
    pub(crate) fn err(&self, table: Option<&str>, key: &str, message: String) -> ScenarioError {
        ScenarioError {
            file: self.file.to_string(),
            line: line_of_key(self.src, table, key),
            key: table.map_or_else(|| key.to_string(), |t| format!("{t}.{key}")),
            message,
        }
    }

    /// [`Self::err`] at the `n`-th (from 0) `[[table.key]]` entry's line.
    fn err_entry(&self, table: &str, key: &str, n: usize, message: String) -> ScenarioError {
        ScenarioError {
            line: line_of_entry(self.src, Some(table), key, n),
            ..self.err(Some(table), key, message)
        }
    }

    /// [`Self::check`] of the `n`-th (from 0) `[[table.key]]` entry.
    fn check_entry(
        &self,
        ok: bool,
        table: &str,
        key: &str,
        n: usize,
        why: &str,
    ) -> Result<(), ScenarioError> {
        if ok {
            Ok(())
        } else {
            Err(self.err_entry(table, key, n, why.to_string()))
        }
    }

    fn check(
        &self,
        ok: bool,
        table: Option<&str>,
        key: &str,
        why: &str,
    ) -> Result<(), ScenarioError> {
        if ok {
            Ok(())
        } else {
            Err(self.err(table, key, why.to_string()))
        }
    }

    fn finite(&self, v: &[f64], table: Option<&str>, key: &str) -> Result<(), ScenarioError> {
        self.check(
            v.iter().all(|x| x.is_finite()),
            table,
            key,
            "must be finite",
        )
    }
}

pub(crate) fn diag(v: [f64; 3], scale: f64) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::from(v)) * scale
}

/// The triad matrix `diag(scale factor)·1e-6 + off-diagonal misalignments` (arcsec), as the
/// loader builds `[gyro]` and `[accel]`'s.
pub(crate) fn triad_matrix(
    scale_factor_ppm: [f64; 3],
    misalignment_arcsec: [f64; 6],
) -> Matrix3<f64> {
    diag(scale_factor_ppm, 1e-6) + off_diag(misalignment_arcsec, ARCSEC)
}

/// Off-diagonal `[xy, xz, yx, yz, zx, zy]` into a matrix.
pub(crate) fn off_diag(m: [f64; 6], scale: f64) -> Matrix3<f64> {
    let [xy, xz, yx, yz, zx, zy] = m.map(|x| x * scale);
    Matrix3::new(0.0, xy, xz, yx, 0.0, yz, zx, zy, 0.0)
}

fn motion(s: Sine) -> Motion {
    Motion {
        amplitude: s[0],
        period_s: s[1],
    }
}

fn gyro_errors(g: &Gyro, ctx: &Ctx) -> Result<TriadErrors, ScenarioError> {
    let t = Some("gyro");
    ctx.finite(&g.drift_deg_per_h, t, "drift_deg_per_h")?;
    ctx.finite(&g.scale_factor_ppm, t, "scale_factor_ppm")?;
    ctx.finite(&g.misalignment_arcsec, t, "misalignment_arcsec")?;
    for (k, v) in [
        ("arw_deg_per_sqrt_h", g.arw_deg_per_sqrt_h),
        ("bias_instability_deg_per_h", g.bias_instability_deg_per_h),
        (
            "rate_random_walk_deg_per_h_per_sqrt_h",
            g.rate_random_walk_deg_per_h_per_sqrt_h,
        ),
    ] {
        ctx.check(
            v.iter().all(|x| x.is_finite() && *x >= 0.0),
            t,
            k,
            "must be finite and ≥ 0",
        )?;
    }
    let gm = g.bias_instability_deg_per_h.iter().any(|x| *x > 0.0);
    ctx.check(
        !gm || (g.bias_correlation_s.is_finite() && g.bias_correlation_s > 0.0),
        t,
        "bias_correlation_s",
        "must be > 0 when bias_instability_deg_per_h is set",
    )?;
    let q = g.quantisation_arcsec;
    ctx.check(
        q.is_finite() && q >= 0.0,
        t,
        "quantisation_arcsec",
        "must be finite and ≥ 0",
    )?;
    let deg_per_h = crate::units::DEG_PER_H;
    Ok(TriadErrors {
        bias: Vector3::from(g.drift_deg_per_h) * deg_per_h,
        matrix: triad_matrix(g.scale_factor_ppm, g.misalignment_arcsec),
        random_walk: Vector3::from(g.arw_deg_per_sqrt_h) * (DEG / 60.0),
        gm_sigma: Vector3::from(g.bias_instability_deg_per_h) * deg_per_h,
        gm_tau_s: g.bias_correlation_s,
        bias_walk: Vector3::from(g.rate_random_walk_deg_per_h_per_sqrt_h) * (deg_per_h / 60.0),
        lsb: q * ARCSEC,
    })
}

fn schedule_error(e: ScheduleError, f: &ScenarioFile, ctx: &Ctx) -> ScenarioError {
    let seq = f.table.scheme == SchemeName::Sequence;
    let key = match (e.field, seq) {
        (ScheduleField::Axis, _) => "axis",
        (ScheduleField::Segments, _) => "sequence",
        (ScheduleField::Rate, false) => "rate_deg_per_s",
        (ScheduleField::Accel, false) => "accel_deg_per_s2",
        (ScheduleField::DwellTime, false) => "dwell_s",
        (ScheduleField::Angle, _) | (_, true) => "sequence",
    };
    let what = match e.problem {
        rins_core::turntable::ScheduleProblem::NonFinite => "must be finite",
        rins_core::turntable::ScheduleProblem::NotPositive => "must be non-zero and positive",
        rins_core::turntable::ScheduleProblem::Negative => "must be ≥ 0",
        rins_core::turntable::ScheduleProblem::TooLarge => "is too large",
        rins_core::turntable::ScheduleProblem::TooSmall => {
            "is too small (at least 1e-6 rad/s or rad/s²)"
        }
        rins_core::turntable::ScheduleProblem::NotUnit => "must be a unit vector (within 1e-6)",
        rins_core::turntable::ScheduleProblem::Empty => "needs at least one step",
        rins_core::turntable::ScheduleProblem::OverCapacity => "has too many steps (at most 32)",
        rins_core::turntable::ScheduleProblem::ContinuousNotLast => {
            "`continuous` must be the last step"
        }
        rins_core::turntable::ScheduleProblem::ZeroCycle => "lasts no time",
    };
    let msg = match e.segment {
        Some(i) if seq => format!("step {} ({:?}): {what}", i + 1, e.field),
        _ => what.to_string(),
    };
    ctx.err(Some("table"), key, msg)
}

fn build_schedule(f: &ScenarioFile, ctx: &Ctx) -> Result<Schedule, ScenarioError> {
    let t = &f.table;
    for (key, given) in [("inner_axis", t.inner_axis), ("outer_axis", t.outer_axis)] {
        if given.is_some() {
            return Err(ctx.err(
                Some("table"),
                key,
                "is for a two-axis scheme (`dual-16-position`); a single-axis table takes `axis`"
                    .into(),
            ));
        }
    }
    let axis = t.axis.ok_or_else(|| {
        ctx.err(
            Some("table"),
            "axis",
            "is missing: give the table axis in b, a unit vector".into(),
        )
    })?;
    ctx.finite(&axis, Some("table"), "axis")?;
    let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    ctx.check(
        (n - 1.0).abs() <= 1e-6,
        Some("table"),
        "axis",
        &format!("must be a unit vector within 1e-6 (its length is {n})"),
    )?;
    let (w, a) = (t.rate_deg_per_s * DEG, t.accel_deg_per_s2 * DEG);
    let s = match t.scheme {
        SchemeName::None => Schedule::none(axis),
        SchemeName::Continuous => Schedule::continuous(axis, w, a),
        SchemeName::Reversing => Schedule::reversing(axis, w, a),
        SchemeName::FourPosition => Schedule::four_position(axis, w, a, t.dwell_s),
        SchemeName::EightPosition => Schedule::eight_position(axis, w, a, t.dwell_s),
        SchemeName::FourPositionReversing => {
            Schedule::four_position_reversing(axis, w, a, t.dwell_s)
        }
        SchemeName::EightPositionReversing => {
            Schedule::eight_position_reversing(axis, w, a, t.dwell_s)
        }
        SchemeName::Dual16Position => {
            return Err(ctx.err(
                Some("table"),
                "scheme",
                "is a two-axis scheme (resolved by scenario::dual)".into(),
            ))
        }
        SchemeName::Sequence => {
            let mut segs = Vec::new();
            for (i, st) in t.sequence.iter().enumerate() {
                let rate = st.rate_deg_per_s.unwrap_or(t.rate_deg_per_s) * DEG;
                let accel = st.accel_deg_per_s2.unwrap_or(t.accel_deg_per_s2) * DEG;
                let seg = match (st.rotate_deg, st.dwell_s, st.continuous) {
                    (Some(r), None, false) => Segment::Rotate {
                        angle_rad: r * DEG,
                        rate_rad_per_s: rate,
                        accel_rad_per_s2: accel,
                    },
                    (None, Some(d), false) => Segment::Dwell { time_s: d },
                    (None, None, true) => Segment::Continuous {
                        rate_rad_per_s: rate,
                        accel_rad_per_s2: accel,
                    },
                    _ => {
                        return Err(ctx.err(
                            Some("table"),
                            "sequence",
                            format!(
                            "step {}: give exactly one of rotate_deg, dwell_s, continuous = true",
                            i + 1
                        ),
                        ))
                    }
                };
                segs.push(seg);
            }
            Schedule::new(axis, &segs)
        }
    };
    s.map_err(|e| schedule_error(e, f, ctx))
}

/// Validates `f` (read from `src` in `file`) and resolves it.
pub(crate) fn resolve(f: ScenarioFile, src: &str, file: &str) -> Result<Scenario, ScenarioError> {
    let ctx = Ctx { src, file };
    let d = f.duration_h;
    ctx.check(
        d.is_finite() && d > 0.0 && d <= 1000.0,
        None,
        "duration_h",
        "must be in (0, 1000]",
    )?;
    let r = f.imu_rate_hz;
    ctx.check(
        r.is_finite() && r > 0.0 && r <= 10_000.0,
        None,
        "imu_rate_hz",
        "must be in (0, 10000]",
    )?;
    ctx.check(
        (1..=5).contains(&f.samples_per_update),
        None,
        "samples_per_update",
        "must be 1 … 5",
    )?;
    let c = f.csv_interval_s;
    ctx.check(
        c.is_finite() && c > 0.0,
        None,
        "csv_interval_s",
        "must be > 0",
    )?;
    let s = Some("site");
    let lat = f.site.lat_deg;
    ctx.check(
        lat.is_finite() && lat.abs() <= 89.9,
        s,
        "lat_deg",
        "must be within ±89.9",
    )?;
    let lon = f.site.lon_deg;
    ctx.check(
        lon.is_finite() && lon.abs() <= 180.0,
        s,
        "lon_deg",
        "must be within ±180",
    )?;
    let h = f.site.height_m;
    ctx.check(
        h.is_finite() && h.abs() < 1e5,
        s,
        "height_m",
        "must be within ±100 km",
    )?;
    let at = Some("attitude");
    let p = f.attitude.pitch_deg;
    ctx.check(
        p.is_finite() && p.abs() < 90.0,
        at,
        "pitch_deg",
        "must be within ±90",
    )?;
    ctx.finite(&[f.attitude.roll_deg], at, "roll_deg")?;
    ctx.finite(&[f.attitude.yaw_deg], at, "yaw_deg")?;
    let attitude = Euler {
        pitch_rad: p * DEG,
        roll_rad: f.attitude.roll_deg * DEG,
        yaw_rad: f.attitude.yaw_deg * DEG,
    };
    let tr = &f.trajectory;
    let tt = Some("trajectory");
    for (k, sine) in [
        ("roll", tr.roll),
        ("pitch", tr.pitch),
        ("yaw", tr.yaw),
        ("heave", tr.heave),
        ("sway", tr.sway),
        ("surge", tr.surge),
    ] {
        ctx.finite(&sine, tt, k)?;
        ctx.check(
            sine[0] == 0.0 || sine[1] >= 2.0,
            tt,
            k,
            "needs [amplitude, period_s] with a period ≥ 2 s",
        )?;
        // Roll and pitch within ±45°, yaw within ±180°, displacements within ±100 m.
        let max = match k {
            "roll" | "pitch" => 45.0,
            "yaw" => 180.0,
            _ => 100.0,
        };
        ctx.check(
            sine[0].abs() <= max,
            tt,
            k,
            &format!("amplitude must be within ±{max}"),
        )?;
    }
    let v = tr.speed_m_per_s;
    ctx.check(
        v.is_finite() && (0.0..=50.0).contains(&v),
        tt,
        "speed_m_per_s",
        "must be in [0, 50]",
    )?;
    let (lat_rad, lon_rad) = (lat * DEG, lon * DEG);
    let trajectory = match tr.kind {
        TrajectoryKind::Static => Trajectory::fixed(lat_rad, lon_rad, h, attitude),
        TrajectoryKind::Ship => Trajectory::ship(
            lat_rad,
            lon_rad,
            h,
            attitude,
            ShipMotion {
                roll: motion(tr.roll),
                pitch: motion(tr.pitch),
                yaw: motion(tr.yaw),
                heave: motion(tr.heave),
                sway: motion(tr.sway),
                surge: motion(tr.surge),
                speed_m_per_s: v,
            },
        ),
    };
    let gyro = gyro_errors(&f.gyro, &ctx)?;
    let a = &f.accel;
    let ac = Some("accel");
    ctx.finite(&a.bias_ug, ac, "bias_ug")?;
    ctx.finite(&a.scale_factor_ppm, ac, "scale_factor_ppm")?;
    ctx.finite(&a.misalignment_arcsec, ac, "misalignment_arcsec")?;
    for (k, v) in [
        ("vrw_ug_per_sqrt_hz", a.vrw_ug_per_sqrt_hz),
        ("bias_instability_ug", a.bias_instability_ug),
    ] {
        ctx.check(
            v.iter().all(|x| x.is_finite() && *x >= 0.0),
            ac,
            k,
            "must be finite and ≥ 0",
        )?;
    }
    let gm = a.bias_instability_ug.iter().any(|x| *x > 0.0);
    ctx.check(
        !gm || (a.bias_correlation_s.is_finite() && a.bias_correlation_s > 0.0),
        ac,
        "bias_correlation_s",
        "must be > 0 when bias_instability_ug is set",
    )?;
    let q = a.quantisation_m_per_s;
    ctx.check(
        q.is_finite() && q >= 0.0,
        ac,
        "quantisation_m_per_s",
        "must be finite and ≥ 0",
    )?;
    ctx.finite(&a.lever_arm_m, ac, "lever_arm_m")?;
    ctx.check(
        a.lever_arm_m.iter().map(|x| x * x).sum::<f64>() <= 100.0,
        ac,
        "lever_arm_m",
        "must be within 10 m",
    )?;
    let accel = TriadErrors {
        bias: Vector3::from(a.bias_ug) * UG,
        matrix: triad_matrix(a.scale_factor_ppm, a.misalignment_arcsec),
        random_walk: Vector3::from(a.vrw_ug_per_sqrt_hz) * UG,
        gm_sigma: Vector3::from(a.bias_instability_ug) * UG,
        gm_tau_s: a.bias_correlation_s,
        bias_walk: Vector3::zeros(),
        lsb: q,
    };
    ctx.finite(
        &f.imu.installation_arcsec,
        Some("imu"),
        "installation_arcsec",
    )?;
    let (schedule, dual) = if f.table.scheme.is_dual() {
        let d = super::dual::dual_schedule(&f, &ctx)?;
        // The single-axis schedule of a two-axis table: at rest about the outer axis.
        let still =
            Schedule::none(d.outer_axis_b().into()).map_err(|e| schedule_error(e, &f, &ctx))?;
        (still, Some(d))
    } else {
        (build_schedule(&f, &ctx)?, None)
    };
    let t = &f.table;
    let tb = Some("table");
    // Default: half the IMU rate, as on the firmware (200 Hz IMU, 100 Hz control task).
    let control = t.control_rate_hz.unwrap_or(r / 2.0);
    let ratio = r / control;
    ctx.check(
        control.is_finite()
            && control > 0.0
            && ratio >= 1.0
            && (ratio - ratio.round()).abs() < 1e-9,
        tb,
        "control_rate_hz",
        "must divide imu_rate_hz",
    )?;
    let bw = t.servo_bandwidth_hz;
    ctx.check(
        bw.is_finite() && bw > 0.0 && bw <= control / 10.0,
        tb,
        "servo_bandwidth_hz",
        "must be in (0, control_rate_hz/10]",
    )?;
    ctx.check(t.encoder_bits <= 31, tb, "encoder_bits", "must be 0 … 31")?;
    ctx.finite(&[t.encoder_error_arcsec], tb, "encoder_error_arcsec")?;
    ctx.finite(&[t.start_angle_deg], tb, "start_angle_deg")?;
    ctx.check(
        dual.is_some() || t.outer_faults.is_empty(),
        tb,
        "outer_faults",
        "is for a two-axis table (`scheme = \"dual-16-position\"`)",
    )?;
    let all_faults = t.faults.iter().map(|f| ("faults", f));
    let all_faults = all_faults.chain(t.outer_faults.iter().map(|f| ("outer_faults", f)));
    for (i, (key, fault)) in all_faults.enumerate() {
        let i = if key == "faults" {
            i
        } else {
            i - t.faults.len()
        };
        use crate::table::ScriptedFault as S;
        let (at, extra) = match *fault {
            S::Stall { at_s } | S::DriverFault { at_s } | S::DeadEncoder { at_s } => (at_s, None),
            S::EncoderJump { at_s, by_deg } => (at_s, Some(("by_deg", by_deg, 360.0))),
            S::Runaway {
                at_s,
                rate_deg_per_s,
            } => (at_s, Some(("rate_deg_per_s", rate_deg_per_s, 1000.0))),
        };
        ctx.check_entry(
            at.is_finite() && at >= 0.0,
            "table",
            key,
            i,
            &format!("fault {}: at_s must be finite and ≥ 0", i + 1),
        )?;
        if let Some((name, v, max)) = extra {
            ctx.check_entry(
                v.is_finite() && v.abs() <= max,
                "table",
                key,
                i,
                &format!("fault {}: {name} must be finite and within ±{max}", i + 1),
            )?;
        }
    }
    let nav = &f.nav;
    ctx.check(
        nav.max_gap_fill.is_none_or(|n| n <= 100),
        Some("nav"),
        "max_gap_fill",
        "must be 0 … 100",
    )?;
    for (i, fault) in f.imu.faults.iter().enumerate() {
        ctx.check_entry(
            fault.at_s.is_finite() && fault.at_s >= 0.0 && fault.samples >= 1,
            "imu",
            "faults",
            i,
            &format!("fault {}: at_s must be ≥ 0 and samples ≥ 1", i + 1),
        )?;
        ctx.check_entry(
            fault.bit <= 31,
            "imu",
            "faults",
            i,
            &format!("fault {}: bit must be 0 … 31", i + 1),
        )?;
    }
    let tau = nav.damping_time_constant_s;
    let vertical = match nav.vertical {
        VerticalName::Hold => Vertical::Hold,
        VerticalName::Free => Vertical::Free,
        VerticalName::Damped => {
            ctx.check(
                tau.is_finite() && tau > 0.0,
                Some("nav"),
                "damping_time_constant_s",
                "must be > 0",
            )?;
            Vertical::Damped {
                time_constant_s: tau,
            }
        }
    };
    let align = align_setup(&ctx, &f)?;
    // A two-axis table's moves reach its rate (its `schedule` is at rest).
    let max_rate = match &dual {
        Some(_) => f.table.rate_deg_per_s.abs() * DEG,
        None => schedule.max_rate_rad_per_s(),
    };
    let warnings = plausibility(&ctx, &f, max_rate)?;
    let table = TableSetup {
        // A two-axis table's own `schedule` is at rest: its moves' rate is `max_rate`.
        max_rate_rad_per_s: (2.0 * max_rate).max(10.0 * DEG),
        max_accel_rad_per_s2: (4.0 * t.accel_deg_per_s2 * DEG).max(10.0 * DEG),
        schedule,
        control_rate_hz: control,
        samples_per_tick: ratio.round() as u32,
        bandwidth_hz: bw,
        encoder_bits: t.encoder_bits,
        encoder_error_rad: t.encoder_error_arcsec * ARCSEC,
        start_angle_rad: t.start_angle_deg * DEG,
        faults: t.faults.clone(),
        dual_servo: dual.is_some() && t.control_rate_hz.is_some(),
        outer_faults: t.outer_faults.clone(),
        dual,
    };
    Ok(Scenario {
        source: file.to_string(),
        duration_s: d * 3600.0,
        lat_rad,
        lon_rad,
        trajectory,
        errors: ImuErrors {
            gyro,
            accel,
            installation_rad: Vector3::from(f.imu.installation_arcsec) * ARCSEC,
        },
        lever_arm_s_m: a.lever_arm_m,
        table,
        vertical,
        align,
        warnings,
        file: f,
    })
}

/// `[align]` and `[nav] aiding`, checked.
fn align_setup(ctx: &Ctx<'_>, f: &ScenarioFile) -> Result<Option<AlignSetup>, ScenarioError> {
    use super::file::{AidingName, BaseName};
    let nav = &f.nav;
    let Some(a) = &f.align else {
        ctx.check(
            nav.aiding == AidingName::None,
            Some("nav"),
            "aiding",
            "position aiding needs an [align] section (the filter)",
        )?;
        return Ok(None);
    };
    let t = Some("align");
    let total_s = f.duration_h * 3600.0;
    ctx.check(
        a.coarse_s.is_finite() && (10.0..=3600.0).contains(&a.coarse_s),
        t,
        "coarse_s",
        "must be 10 … 3600 s",
    )?;
    ctx.check(
        a.fine_s.is_finite() && a.fine_s > 0.0 && a.fine_s <= 86_400.0,
        t,
        "fine_s",
        "must be in (0, 86400] s",
    )?;
    ctx.check(
        a.coarse_s + a.fine_s <= total_s,
        t,
        "fine_s",
        "coarse_s + fine_s must fit in duration_h (the whole run, alignment included)",
    )?;
    let positive =
        |v: f64, key: &str| ctx.check(v.is_finite() && v > 0.0, t, key, "must be finite and > 0");
    positive(a.zero_velocity_sigma_m_per_s, "zero_velocity_sigma_m_per_s")?;
    positive(a.position_sigma_m, "position_sigma_m")?;
    positive(a.drift_sigma_deg_per_h, "drift_sigma_deg_per_h")?;
    positive(a.bias_sigma_ug, "bias_sigma_ug")?;
    ctx.check(
        a.filter_rate_hz.is_finite() && (1.0..=10.0).contains(&a.filter_rate_hz),
        t,
        "filter_rate_hz",
        "must be 1 … 10 Hz",
    )?;
    ctx.check(
        a.position_error_m
            .iter()
            .all(|x| x.is_finite() && x.abs() <= 1e5),
        t,
        "position_error_m",
        "must be finite and within ±100 km",
    )?;
    if let Some(h) = a.heading_sigma_done_arcmin {
        positive(h, "heading_sigma_done_arcmin")?;
    }
    ctx.check(
        a.yaw_guess_deg.is_finite() && a.yaw_guess_deg.abs() <= 360.0,
        t,
        "yaw_guess_deg",
        "must be finite, within ±360°",
    )?;
    let fixes = match nav.aiding {
        AidingName::None => None,
        AidingName::Position => {
            ctx.check(
                nav.fix_interval_s.is_finite() && nav.fix_interval_s >= 0.1,
                Some("nav"),
                "fix_interval_s",
                "must be ≥ 0.1 s",
            )?;
            ctx.check(
                nav.fix_sigma_m.is_finite() && nav.fix_sigma_m > 0.0,
                Some("nav"),
                "fix_sigma_m",
                "must be finite and > 0",
            )?;
            Some((nav.fix_interval_s, nav.fix_sigma_m))
        }
    };
    Ok(Some(AlignSetup {
        moored: a.base == BaseName::Moored,
        coarse_s: a.coarse_s,
        fine_s: a.fine_s,
        zero_velocity_sigma_m_per_s: a.zero_velocity_sigma_m_per_s,
        position_sigma_m: a.position_sigma_m,
        position_error_m: a.position_error_m,
        filter_period_s: 1.0 / a.filter_rate_hz,
        heading_sigma_done_rad: a.heading_sigma_done_arcmin.map(|m| m * DEG / 60.0),
        drift_sigma_rad_per_s: a.drift_sigma_deg_per_h * DEG / 3600.0,
        bias_sigma_m_per_s2: a.bias_sigma_ug * UG,
        yaw_guess_rad: a.yaw_guess_deg * DEG,
        fixes,
    }))
}

/// The loop's default gyro range (rad/s) and accelerometer range (m/s²): a constant error or
/// a table rate beyond them makes every sample refused.
const GYRO_RANGE_RAD_PER_S: f64 = 7.0;
const ACCEL_RANGE_M_PER_S2: f64 = 160.0;

/// Physical limits and plausibility. Refused: a drift, bias or table rate beyond the loop's
/// sensor ranges (7 rad/s = 401 °/s, 160 m/s²), where every sample would be refused. Warned:
/// values far beyond a navigation-grade rotary INS, where the first-order analysis of
/// docs/physics.md §6–§7 (small errors) no longer describes the result: drift above
/// 100 °/h (navigation gyros: 0.001–0.1 °/h), bias above 10 mg, scale factor or
/// misalignment above 1 % (1e4 ppm, 2000″), a table faster than 60 °/s (rotary INS tables
/// turn at 1–20 °/s).
pub(crate) fn plausibility(
    ctx: &Ctx,
    f: &ScenarioFile,
    max_table_rate_rad_per_s: f64,
) -> Result<Vec<ScenarioError>, ScenarioError> {
    let amax = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let (g, a) = (&f.gyro, &f.accel);
    let drift = amax(&g.drift_deg_per_h);
    let bias = amax(&a.bias_ug);
    let range_deg_per_h = GYRO_RANGE_RAD_PER_S / DEG * 3600.0;
    ctx.check(
        drift * DEG / 3600.0 < GYRO_RANGE_RAD_PER_S,
        Some("gyro"),
        "drift_deg_per_h",
        &format!("{drift:e} °/h is beyond the loop's gyro range ({range_deg_per_h:.3e} °/h = 7 rad/s): every sample would be refused"),
    )?;
    ctx.check(
        bias * UG < ACCEL_RANGE_M_PER_S2,
        Some("accel"),
        "bias_ug",
        &format!("{bias:e} µg is beyond the loop's accelerometer range (160 m/s²): every sample would be refused"),
    )?;
    let rate_deg_per_s = max_table_rate_rad_per_s / DEG;
    ctx.check(
        max_table_rate_rad_per_s < GYRO_RANGE_RAD_PER_S,
        Some("table"),
        "rate_deg_per_s",
        &format!("{rate_deg_per_s} °/s is beyond the loop's gyro range (401 °/s): every sample would be refused"),
    )?;
    let mut w = Vec::new();
    let mut warn = |ok: bool, table: &str, key: &str, m: String| {
        if !ok {
            w.push(ctx.err(Some(table), key, m));
        }
    };
    warn(drift <= 100.0, "gyro", "drift_deg_per_h", format!("{drift} °/h is far beyond a navigation gyro (0.001–0.1 °/h); the first-order predictions (docs/physics.md §6–§7) assume small errors"));
    warn(
        bias <= 1e4,
        "accel",
        "bias_ug",
        format!("{bias} µg is beyond 10 mg; the first-order predictions assume small errors"),
    );
    for (t, v) in [
        ("gyro", &g.scale_factor_ppm),
        ("accel", &a.scale_factor_ppm),
    ] {
        let x = amax(v);
        warn(
            x <= 1e4,
            t,
            "scale_factor_ppm",
            format!("{x} ppm is beyond 1 %; the first-order predictions assume small errors"),
        );
    }
    for (t, v) in [
        ("gyro", &g.misalignment_arcsec),
        ("accel", &a.misalignment_arcsec),
    ] {
        let x = amax(v);
        warn(
            x <= 2000.0,
            t,
            "misalignment_arcsec",
            format!("{x}″ is beyond 1 % (2000″); the first-order predictions assume small errors"),
        );
    }
    warn(rate_deg_per_s <= 60.0, "table", "rate_deg_per_s", format!("the table reaches {rate_deg_per_s} °/s; rotary INS tables turn at 1–20 °/s, and the servo model is not validated above 60 °/s"));
    Ok(w)
}
