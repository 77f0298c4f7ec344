//! A static navigation run with perfect sensors: the algorithm's error floor.

use crate::errors::{NavError, StaticTruth};
use crate::imu::StaticSpinImu;
use rins_core::attitude::Euler;
use rins_core::ins::{InitialState, Ins, InsConfig, InsError, Step};
use rins_core::sensors::ImuSensor;

/// What to run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticRun {
    /// Latitude (deg).
    pub lat_deg: f64,
    /// Longitude (deg).
    pub lon_deg: f64,
    /// Body attitude.
    pub attitude_b: Euler,
    /// Duration (h).
    pub duration_h: f64,
    /// Loop configuration (rate, N, table axis, vertical channel).
    pub ins: InsConfig,
    /// Table rate (deg/s); 0 is no rotation.
    pub table_rate_deg_per_s: f64,
}

impl Default for StaticRun {
    /// The paper's site (39.9461° N, 140° E), 72 h at 100 Hz, N = 2, no rotation.
    fn default() -> Self {
        Self {
            lat_deg: 39.9461,
            lon_deg: 140.0,
            attitude_b: Euler::default(),
            duration_h: 72.0,
            ins: InsConfig::default(),
            table_rate_deg_per_s: 0.0,
        }
    }
}

/// Outcome of a run: final errors and the largest over every update.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StaticOutcome {
    /// Errors at the end.
    pub last: NavError,
    /// Largest horizontal position error over every update (m).
    pub max_dpos_m: f64,
    /// Largest body attitude error over every update (arcsec).
    pub max_attitude_arcsec: f64,
    /// Largest horizontal velocity error over every update (m/s).
    pub max_dv_horizontal_m_per_s: f64,
    /// Updates run.
    pub updates: u64,
}

impl StaticOutcome {
    /// Nothing recorded yet: `first` is the error at the start.
    pub fn starting_at(first: NavError) -> Self {
        Self {
            last: first,
            max_dpos_m: 0.0,
            max_attitude_arcsec: 0.0,
            max_dv_horizontal_m_per_s: 0.0,
            updates: 0,
        }
    }

    /// Takes the error `e` of update number `updates`.
    pub fn record(&mut self, e: NavError, updates: u64) {
        self.max_dpos_m = self.max_dpos_m.max(e.dpos_m);
        self.max_attitude_arcsec = self.max_attitude_arcsec.max(e.attitude_arcsec);
        let [ve, vn, _] = e.dv_enu_m_per_s;
        self.max_dv_horizontal_m_per_s = self.max_dv_horizontal_m_per_s.max(ve.hypot(vn));
        self.last = e;
        self.updates = updates;
    }
}

/// Runs `run` with exact increments; errors only if the configuration is refused or a
/// sample is (neither happens with a valid configuration).
pub fn run_static(run: &StaticRun) -> Result<StaticOutcome, RunError> {
    let lat = run.lat_deg.to_radians();
    let lon = run.lon_deg.to_radians();
    let dt = 1.0 / run.ins.imu_rate_hz;
    let init = InitialState {
        lat_rad: lat,
        lon_rad: lon,
        height_m: 0.0,
        attitude_b: run.attitude_b,
        ..InitialState::default()
    };
    let mut ins = Ins::new(run.ins, init).map_err(RunError::Config)?;
    let axis = ins.config().table_axis_b;
    let rate = run.table_rate_deg_per_s.to_radians();
    let mut imu = StaticSpinImu::new(lat, 0.0, run.attitude_b, axis, rate, 0.0, dt);
    let samples = (run.duration_h * 3600.0 * run.ins.imu_rate_hz).round() as u64;
    let truth = StaticTruth::new(lat, lon, &run.attitude_b);
    let mut out = StaticOutcome::starting_at(truth.error(&ins.solution()));
    for _ in 0..samples {
        let sample = imu.read_sample().unwrap_or_else(|e| match e {});
        if let Step::Updated(sol) = ins
            .feed(&sample, imu.table_angle_rad())
            .map_err(RunError::Ins)?
        {
            out.record(truth.error(&sol), sol.updates);
        }
    }
    Ok(out)
}

/// Why a run stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunError {
    /// The loop refused the configuration.
    Config(rins_core::ins::ConfigError),
    /// The loop refused a sample.
    Ins(InsError),
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use rins_core::ins::{ConfigField as F, ConfigProblem as P};
        match self {
            Self::Config(e) => {
                let flag = match e.field {
                    F::TableAxis => "--axis",
                    F::ImuRateHz => "--rate-hz",
                    F::SamplesPerUpdate => "--samples-per-update",
                    F::Latitude => "--lat-deg",
                    F::TableRate => "--table-rate-deg-per-s",
                    _ => "the configuration",
                };
                let why = match (e.field, e.problem) {
                    (_, P::NonFinite) => "must be finite",
                    (_, P::NotUnit) => "must be a unit vector (length 1 within 1e-6)",
                    (F::SamplesPerUpdate, P::OutOfRange) => "must be 1 to 5",
                    (F::Latitude, P::OutOfRange) => "must be within ±89.9°",
                    (_, P::OutOfRange) => "is out of range",
                    (_, P::Parallel) => "must not be parallel to the inner axis",
                    (_, P::NotForTwoAxes) => "is not modelled for a two-axis table",
                };
                write!(f, "{flag} {why} ({:?})", e.field)
            }
            Self::Ins(e) => write!(f, "the loop refused a sample: {e:?}"),
        }
    }
}
