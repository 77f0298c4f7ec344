//! The scenario file as written (TOML, serde): every key, its unit and its default.
//! Unknown keys are refused. `README.md` lists them all.

use serde::Deserialize;

use crate::table::ScriptedFault;

fn zero3() -> [f64; 3] {
    [0.0; 3]
}
fn sixty() -> f64 {
    60.0
}

/// The whole file.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Name (also the output's).
    pub name: String,
    /// One line on what it shows.
    #[serde(default)]
    pub description: String,
    /// Simulated duration (h).
    pub duration_h: f64,
    /// IMU sample rate (Hz).
    pub imu_rate_hz: f64,
    /// Sub-samples per navigation update N (1–5).
    pub samples_per_update: u8,
    /// Seed of every random number.
    pub seed: u64,
    /// Interval of the rows of errors.csv (s).
    #[serde(default = "sixty")]
    pub csv_interval_s: f64,
    /// Initial true position.
    pub site: Site,
    /// Initial true body attitude (docs/physics.md §1); for a ship, its mean attitude and heading.
    pub attitude: Attitude,
    /// Body motion; static when absent.
    #[serde(default)]
    pub trajectory: TrajectoryFile,
    /// Gyro errors.
    pub gyro: Gyro,
    /// Accelerometer errors.
    pub accel: Accel,
    /// Mounting of the IMU on the table.
    #[serde(default)]
    pub imu: Mount,
    /// Turntable.
    pub table: Table,
    /// Navigation loop.
    pub nav: Nav,
    /// Initial alignment: when present the INS is never told the true attitude.
    pub align: Option<AlignFile>,
}

/// Alignment bases.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum BaseName {
    /// Static base: static coarse alignment, zero-velocity updates.
    Static,
    /// Moored (swaying) base: inertial-frame coarse alignment, known-position updates.
    Moored,
}

/// `[align]`: coarse then fine alignment at the start of the run (docs/physics.md §9–§10).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AlignFile {
    /// `static` or `moored`.
    pub base: BaseName,
    /// Coarse alignment time (s).
    pub coarse_s: f64,
    /// Fine alignment time (s).
    pub fine_s: f64,
    /// σ of each zero-velocity measurement component (m/s), static base.
    #[serde(default = "default_zupt_sigma")]
    pub zero_velocity_sigma_m_per_s: f64,
    /// σ of the known-position measurement (m), moored base.
    #[serde(default = "default_position_sigma")]
    pub position_sigma_m: f64,
    /// Error of the position the INS is given at power-on, [east, north] (m).
    #[serde(default)]
    pub position_error_m: [f64; 2],
    /// Filter rate (Hz), 1 … 10.
    #[serde(default = "default_filter_rate")]
    pub filter_rate_hz: f64,
    /// Leave fine alignment early when the heading σ falls below this (arcmin).
    pub heading_sigma_done_arcmin: Option<f64>,
    /// Prior σ of each gyro drift component (°/h).
    #[serde(default = "default_drift_sigma")]
    pub drift_sigma_deg_per_h: f64,
    /// Prior σ of each accelerometer bias component (µg).
    #[serde(default = "default_bias_sigma")]
    pub bias_sigma_ug: f64,
    /// Heading the INS assumes before its coarse solution (deg); any value works.
    #[serde(default)]
    pub yaw_guess_deg: f64,
}

fn default_zupt_sigma() -> f64 {
    1e-3
}
fn default_position_sigma() -> f64 {
    1.0
}
fn default_filter_rate() -> f64 {
    2.0
}
fn default_drift_sigma() -> f64 {
    0.01
}
fn default_bias_sigma() -> f64 {
    100.0
}

/// `[nav] aiding`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum AidingName {
    /// Pure inertial after alignment.
    #[default]
    None,
    /// Position fixes every `fix_interval_s`, σ `fix_sigma_m`.
    Position,
}

/// `[site]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Site {
    /// Latitude (deg), |L| ≤ 89.9.
    pub lat_deg: f64,
    /// Longitude (deg).
    pub lon_deg: f64,
    /// Height (m).
    pub height_m: f64,
}

/// `[attitude]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Attitude {
    /// Pitch (deg).
    pub pitch_deg: f64,
    /// Roll (deg).
    pub roll_deg: f64,
    /// Yaw (deg), counter-clockwise from north.
    pub yaw_deg: f64,
}

/// A sinusoid: `[amplitude, period_s]`.
pub type Sine = [f64; 2];

/// `[trajectory]`.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryFile {
    /// `static` or `ship`.
    #[serde(default)]
    pub kind: TrajectoryKind,
    /// Roll `[deg, s]`.
    #[serde(default)]
    pub roll: Sine,
    /// Pitch `[deg, s]`.
    #[serde(default)]
    pub pitch: Sine,
    /// Yaw about the heading `[deg, s]`.
    #[serde(default)]
    pub yaw: Sine,
    /// Heave `[m, s]`.
    #[serde(default)]
    pub heave: Sine,
    /// Sway `[m, s]`.
    #[serde(default)]
    pub sway: Sine,
    /// Surge `[m, s]`.
    #[serde(default)]
    pub surge: Sine,
    /// Mean speed along the heading (m/s).
    #[serde(default)]
    pub speed_m_per_s: f64,
}

/// Trajectory kinds.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum TrajectoryKind {
    /// Fixed to the Earth.
    #[default]
    Static,
    /// A ship (moored when the speed is 0).
    Ship,
}

/// `[gyro]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Gyro {
    /// Constant drift ε (deg/h).
    pub drift_deg_per_h: [f64; 3],
    /// Scale-factor error δK (ppm).
    pub scale_factor_ppm: [f64; 3],
    /// Misalignment / non-orthogonality, `[xy, xz, yx, yz, zx, zy]` (arcsec): element (i, j)
    /// of M couples input axis j into output axis i.
    #[serde(default)]
    pub misalignment_arcsec: [f64; 6],
    /// Angle random walk (deg/√h).
    #[serde(default = "zero3")]
    pub arw_deg_per_sqrt_h: [f64; 3],
    /// Gauss–Markov bias instability σ (deg/h).
    #[serde(default = "zero3")]
    pub bias_instability_deg_per_h: [f64; 3],
    /// Its correlation time (s).
    #[serde(default)]
    pub bias_correlation_s: f64,
    /// Rate random walk (deg/h/√h).
    #[serde(default = "zero3")]
    pub rate_random_walk_deg_per_h_per_sqrt_h: [f64; 3],
    /// Quantisation of Δθ (arcsec per LSB); 0 is none.
    #[serde(default)]
    pub quantisation_arcsec: f64,
}

/// `[accel]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Accel {
    /// Constant bias ∇ (µg, 1 µg = 9.80665e-6 m/s²).
    pub bias_ug: [f64; 3],
    /// Scale-factor error (ppm).
    #[serde(default = "zero3")]
    pub scale_factor_ppm: [f64; 3],
    /// Misalignment / non-orthogonality, `[xy, xz, yx, yz, zx, zy]` (arcsec).
    #[serde(default)]
    pub misalignment_arcsec: [f64; 6],
    /// Velocity random walk (µg/√Hz).
    #[serde(default = "zero3")]
    pub vrw_ug_per_sqrt_hz: [f64; 3],
    /// Gauss–Markov bias instability σ (µg).
    #[serde(default = "zero3")]
    pub bias_instability_ug: [f64; 3],
    /// Its correlation time (s).
    #[serde(default)]
    pub bias_correlation_s: f64,
    /// Quantisation of Δv (m/s per LSB); 0 is none.
    #[serde(default)]
    pub quantisation_m_per_s: f64,
    /// Lever arm of the accelerometers from the table axis, in s (m).
    #[serde(default = "zero3")]
    pub lever_arm_m: [f64; 3],
}

/// `[imu]`.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct Mount {
    /// Installation error of the IMU on the table, a small rotation (arcsec).
    #[serde(default)]
    pub installation_arcsec: [f64; 3],
    /// Scripted IMU delivery faults (`[[imu.faults]]`: kind, at_s, samples).
    #[serde(default)]
    pub faults: Vec<crate::delivery::ImuFault>,
    /// The sensor's sample counter at the first sample (it wraps at 2³²).
    #[serde(default)]
    pub first_sequence: u32,
}

/// Rotation schemes.
#[derive(Clone, Copy, Debug, Deserialize, serde::Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum SchemeName {
    /// No rotation.
    None,
    /// Continuous rotation.
    Continuous,
    /// +360° / −360°.
    Reversing,
    /// Four-position indexing.
    FourPosition,
    /// Eight-position indexing.
    EightPosition,
    /// Four-position indexing in 90° steps round and back: the moves cancel too.
    FourPositionReversing,
    /// Eight-position indexing in 45° steps round and back: the moves cancel too.
    EightPositionReversing,
    /// `[[table.sequence]]`.
    Sequence,
    /// Two axes: the 16-position sequence (docs/physics.md §6.7), `inner_axis` and
    /// `outer_axis` instead of `axis`.
    #[serde(rename = "dual-16-position")]
    Dual16Position,
}

impl SchemeName {
    /// Whether the scheme turns two axes.
    pub fn is_dual(self) -> bool {
        matches!(self, Self::Dual16Position)
    }
}

/// One `[[table.sequence]]` entry: `rotate_deg` (with optional rate and acceleration),
/// `continuous = true`, or `dwell_s`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SequenceStep {
    /// Rotate by this angle (deg).
    pub rotate_deg: Option<f64>,
    /// Turn continuously (last step only).
    #[serde(default)]
    pub continuous: bool,
    /// Dwell this long (s).
    pub dwell_s: Option<f64>,
    /// Rate of this step (deg/s; signed for `continuous`); default the table's.
    pub rate_deg_per_s: Option<f64>,
    /// Acceleration limit of this step (deg/s²); default the table's.
    pub accel_deg_per_s2: Option<f64>,
}

/// `[table]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Table {
    /// Table axis U in b, a unit vector (within 1e-6; normalised): every single-axis scheme.
    pub axis: Option<[f64; 3]>,
    /// A two-axis table's inner axis, unit, in the outer gimbal frame (equal to b at outer
    /// angle 0).
    pub inner_axis: Option<[f64; 3]>,
    /// A two-axis table's outer axis, unit, in b.
    pub outer_axis: Option<[f64; 3]>,
    /// The rotation scheme.
    pub scheme: SchemeName,
    /// Rate (deg/s; continuous: signed).
    pub rate_deg_per_s: f64,
    /// Acceleration limit (deg/s²).
    #[serde(default = "default_accel")]
    pub accel_deg_per_s2: f64,
    /// Dwell at each indexed position (s).
    #[serde(default = "default_dwell")]
    pub dwell_s: f64,
    /// Steps of `scheme = "sequence"`.
    #[serde(default)]
    pub sequence: Vec<SequenceStep>,
    /// Control (servo tick) rate (Hz); must divide the IMU rate. Default: half the IMU rate.
    pub control_rate_hz: Option<f64>,
    /// Servo bandwidth (Hz).
    #[serde(default = "default_bandwidth")]
    pub servo_bandwidth_hz: f64,
    /// Encoder resolution (bits per turn); 0 is ideal.
    #[serde(default)]
    pub encoder_bits: u8,
    /// Once-per-turn encoder error amplitude (arcsec).
    #[serde(default)]
    pub encoder_error_arcsec: f64,
    /// Table angle at power-on (deg).
    #[serde(default)]
    pub start_angle_deg: f64,
    /// Scripted faults (on a two-axis table: of the inner gimbal).
    #[serde(default)]
    pub faults: Vec<ScriptedFault>,
    /// A two-axis table's scripted faults of the outer gimbal (`[[table.outer_faults]]`,
    /// the same keys as `faults`).
    #[serde(default)]
    pub outer_faults: Vec<ScriptedFault>,
}

fn default_accel() -> f64 {
    5.0
}
fn default_dwell() -> f64 {
    60.0
}
fn default_bandwidth() -> f64 {
    5.0
}

/// Vertical channel names.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum VerticalName {
    /// Height held at the reference.
    Hold,
    /// Free (diverges).
    Free,
    /// Third-order damped loop.
    Damped,
}

/// `[nav]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Nav {
    /// Vertical channel.
    pub vertical: VerticalName,
    /// Time constant of the damped loop (s).
    #[serde(default = "default_tau")]
    pub damping_time_constant_s: f64,
    /// Compensate the lever arm (`accel.lever_arm_m`) in the loop.
    #[serde(default = "yes")]
    pub compensate_lever_arm: bool,
    /// Longest IMU sequence gap bridged (0 … 100 samples): the missing samples rebuilt from
    /// both sides of the gap (docs/physics.md §4.10). Absent: 0.5 s of samples (50 at
    /// 100 Hz), at most 100.
    #[serde(default)]
    pub max_gap_fill: Option<u8>,
    /// Aiding after alignment (needs `[align]`).
    #[serde(default)]
    pub aiding: AidingName,
    /// Interval of the position fixes (s).
    #[serde(default = "sixty")]
    pub fix_interval_s: f64,
    /// σ of each horizontal component of a fix (m); the fixes carry that noise.
    #[serde(default = "default_fix_sigma")]
    pub fix_sigma_m: f64,
}

fn default_fix_sigma() -> f64 {
    5.0
}

fn default_tau() -> f64 {
    100.0
}
fn yes() -> bool {
    true
}
