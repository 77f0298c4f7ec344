//! The header of a rins log (docs/physics.md §12.1): a TOML table, in `#` comments of the
//! text log and length-prefixed in the binary one.

use rins_core::attitude::Euler;
use rins_core::ins::{InitialState, InsConfig};
use serde::{Deserialize, Serialize};

use super::error::{LogError, Place};

/// The `format` value.
pub const FORMAT_NAME: &str = "rins-imu-log";
/// The `version` this reader reads.
pub const FORMAT_VERSION: u32 = 1;

fn rfu() -> String {
    "RFU".into()
}
fn enu() -> String {
    "ENU".into()
}
fn name() -> String {
    FORMAT_NAME.into()
}
fn version() -> u32 {
    FORMAT_VERSION
}

/// What a log says about itself.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LogHeader {
    /// `rins-imu-log`.
    #[serde(default = "name")]
    pub format: String,
    /// 1.
    #[serde(default = "version")]
    pub version: u32,
    /// Free text: what recorded it.
    #[serde(default)]
    pub source: String,
    /// Nominal sample rate (Hz).
    pub imu_rate_hz: f64,
    /// Time before the first sample (s): the first sample spans `(t0_s, t0_s + dt]`.
    #[serde(default)]
    pub t0_s: f64,
    /// Latitude of the start (deg).
    pub lat_deg: f64,
    /// Longitude of the start (deg).
    pub lon_deg: f64,
    /// Height of the start (m).
    #[serde(default)]
    pub height_m: f64,
    /// Body attitude at the start, pitch, roll, yaw (deg, docs/physics.md §1), maybe
    /// inaccurate: alignment never reads it.
    #[serde(default)]
    pub attitude_deg: [f64; 3],
    /// Velocity at the start, ENU (m/s).
    #[serde(default)]
    pub v_enu_m_per_s: [f64; 3],
    /// The body frame's axes: `RFU` (x right, y forward, z up), the only one.
    #[serde(default = "rfu")]
    pub body_frame: String,
    /// The navigation frame: `ENU`, the only one.
    #[serde(default = "enu")]
    pub nav_frame: String,
    /// The table axis U in b (unit); absent for a fixed IMU (s = b, angle 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table_axis_b: Option<[f64; 3]>,
    /// The encoder's angle before the first sample (rad).
    #[serde(default)]
    pub table_angle_rad: f64,
    /// The loop configuration the log was recorded with (the simulator writes it; a replay
    /// takes its noise, encoder and gap settings from it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ins: Option<InsConfig>,
}

impl LogHeader {
    /// A header for a fixed IMU at a position, everything else default.
    pub fn fixed(imu_rate_hz: f64, lat_deg: f64, lon_deg: f64, height_m: f64) -> Self {
        Self {
            format: name(),
            version: FORMAT_VERSION,
            source: String::new(),
            imu_rate_hz,
            t0_s: 0.0,
            lat_deg,
            lon_deg,
            height_m,
            attitude_deg: [0.0; 3],
            v_enu_m_per_s: [0.0; 3],
            body_frame: rfu(),
            nav_frame: enu(),
            table_axis_b: None,
            table_angle_rad: 0.0,
            ins: None,
        }
    }

    /// Checks every field; `at` is where the header is.
    pub fn validate(&self, at: Place) -> Result<(), LogError> {
        let bad = |key: &str, m: &str| Err(LogError::header(at, key, m));
        if self.format != FORMAT_NAME {
            return bad("format", "must be \"rins-imu-log\"");
        }
        if self.version != FORMAT_VERSION {
            return bad("version", "this reader reads version 1");
        }
        if !(self.imu_rate_hz.is_finite() && self.imu_rate_hz > 0.0) {
            return bad("imu_rate_hz", "must be finite and > 0");
        }
        if !self.t0_s.is_finite() {
            return bad("t0_s", "must be finite");
        }
        if !(self.lat_deg.is_finite() && self.lat_deg.abs() <= 90.0) {
            return bad("lat_deg", "must be within ±90");
        }
        if !self.lon_deg.is_finite() {
            return bad("lon_deg", "must be finite");
        }
        if !self.height_m.is_finite() {
            return bad("height_m", "must be finite");
        }
        if !self.attitude_deg.iter().all(|v| v.is_finite()) {
            return bad("attitude_deg", "must be finite");
        }
        if !self.v_enu_m_per_s.iter().all(|v| v.is_finite()) {
            return bad("v_enu_m_per_s", "must be finite");
        }
        if self.body_frame != "RFU" {
            return bad("body_frame", "must be \"RFU\" (x right, y forward, z up)");
        }
        if self.nav_frame != "ENU" {
            return bad("nav_frame", "must be \"ENU\"");
        }
        if !self.table_angle_rad.is_finite() {
            return bad("table_angle_rad", "must be finite");
        }
        if let Some(u) = self.table_axis_b {
            let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
            if !(n - 1.0).abs().le(&1e-6) {
                return bad("table_axis_b", "must be a unit vector (within 1e-6)");
            }
        }
        Ok(())
    }

    /// The nominal period (s).
    pub fn dt_s(&self) -> f64 {
        1.0 / self.imu_rate_hz
    }

    /// The loop configuration: the recorded one, else the default with this rate and axis.
    pub fn ins_config(&self) -> InsConfig {
        let mut c = self.ins.unwrap_or_default();
        c.imu_rate_hz = self.imu_rate_hz;
        c.table_axis_b = self.table_axis_b.unwrap_or([0.0, 0.0, 1.0]);
        c
    }

    /// The initial state the header gives (table angle `angle_rad`).
    pub fn initial_state(&self, angle_rad: f64) -> InitialState {
        let [p, r, y] = self.attitude_deg.map(f64::to_radians);
        InitialState {
            lat_rad: self.lat_deg.to_radians(),
            lon_rad: self.lon_deg.to_radians(),
            height_m: self.height_m,
            v_enu_m_per_s: self.v_enu_m_per_s,
            attitude_b: Euler {
                pitch_rad: p,
                roll_rad: r,
                yaw_rad: y,
            },
            table_angle_rad: angle_rad,
            table_rate_rad_per_s: 0.0,
            outer_angle_rad: 0.0,
        }
    }

    /// The header as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Parses the TOML `text`, whose first line is line `first_line` of the file; errors
    /// name the line and key.
    pub fn from_toml(text: &str, first_line: u64) -> Result<Self, LogError> {
        let h: Self = toml::from_str(text).map_err(|e| {
            let se = crate::scenario::toml_error(text, "", &e);
            LogError::header(
                Place::Line(first_line + se.line as u64 - 1),
                &se.key,
                se.message,
            )
        })?;
        Ok(h)
    }
}

/// The checks every reader makes of a record.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RecordCheck {
    previous_t_s: Option<f64>,
}

impl RecordCheck {
    pub(crate) fn new() -> Self {
        Self { previous_t_s: None }
    }

    /// Finite values, a positive period, time not going back.
    pub(crate) fn check(&mut self, r: &super::LogRecord, at: Place) -> Result<(), LogError> {
        use super::error::LogErrorKind as K;
        let s = &r.sample;
        let named: [(&'static str, f64); 9] = [
            ("t_s", r.t_s),
            ("dt_s", s.dt_s),
            ("dtheta_x_rad", s.dtheta_rad[0]),
            ("dtheta_y_rad", s.dtheta_rad[1]),
            ("dtheta_z_rad", s.dtheta_rad[2]),
            ("dvel_x_m_per_s", s.dvel_m_per_s[0]),
            ("dvel_y_m_per_s", s.dvel_m_per_s[1]),
            ("dvel_z_m_per_s", s.dvel_m_per_s[2]),
            ("table_angle_rad", r.table_angle_rad),
        ];
        if let Some((column, _)) = named.iter().find(|(_, v)| !v.is_finite()) {
            return Err(LogError::new(at, K::NotFinite { column }));
        }
        if s.dt_s <= 0.0 {
            return Err(LogError::new(at, K::BadPeriod { dt_s: s.dt_s }));
        }
        if let Some(p) = self.previous_t_s {
            if r.t_s < p {
                return Err(LogError::new(
                    at,
                    K::TimeBackwards {
                        t_s: r.t_s,
                        previous_s: p,
                    },
                ));
            }
        }
        self.previous_t_s = Some(r.t_s);
        Ok(())
    }
}
