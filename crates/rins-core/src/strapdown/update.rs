//! One navigation update, docs/physics.md §4 (n = ENU):
//!
//! - Earth and transport rates, gravity and Coriolis at the mid-interval, from the
//!   extrapolated position and velocity;
//! - `q_k = q(−ω_in^n T) ⊗ q_{k−1} ⊗ q(φ)`, normalised;
//! - `Δv_sf^n = [I − ½(ω_in^n T)×]·C_s^n(k−1)·Δv_sf^s`, plus the second-order terms of
//!   [`super::frame_rotation`],
//!   `v_k = v_{k−1} + Δv_sf^n + (g^n − (2ω_ie^n + ω_en^n) × v_{k−½})·T`;
//! - position by the trapezoid `(v_k + v_{k−1})/2`; `L̇ = v_N/(R_M+h)`,
//!   `λ̇ = v_E/((R_N+h)cosL)`, `ḣ = v_U` (§3).

use super::coning::coning_with_total;
use super::frame_rotation::{slope_term_s, to_nav_frame};
use super::sculling::velocity_with_totals;
use super::subsamples::Interval;
use super::vertical::{damping_gains, Vertical};
use crate::attitude::{dcm_from_quat, quat_from_rotvec, quat_from_small_rotvec};
use crate::earth::{radii_m, rotate_sin_cos, Earth, SinCos};
use crate::turntable::angle::wrap_lon_rad;
use crate::{Quat, Vec3};
use serde::{Deserialize, Serialize};

/// Highest |latitude| (rad) the ENU mechanisation accepts: at the pole tanL and 1/cosL
/// are singular. 89.9° keeps 1/cosL below 600.
pub const MAX_ABS_LAT_RAD: f64 = 89.9 * core::f64::consts::PI / 180.0;

/// Attitude, velocity and position of the IMU (sensor) frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct NavState {
    /// `q_s^n` as `[w, x, y, z]`, unit length.
    pub q_sn: [f64; 4],
    /// Velocity in n (ENU), m/s.
    pub v_n_m_per_s: [f64; 3],
    /// Geodetic latitude L (rad).
    pub lat_rad: f64,
    /// Longitude λ (rad).
    pub lon_rad: f64,
    /// Ellipsoidal height h (m).
    pub height_m: f64,
}

impl NavState {
    /// `q_s^n` as a quaternion.
    #[inline]
    pub fn quat(&self) -> Quat {
        let [w, x, y, z] = self.q_sn;
        Quat::new(w, x, y, z)
    }

    /// Velocity as a vector.
    #[inline]
    pub fn v_n(&self) -> Vec3 {
        Vec3::from(self.v_n_m_per_s)
    }

    fn is_finite(&self) -> bool {
        self.q_sn.iter().all(|x| x.is_finite())
            && self.v_n_m_per_s.iter().all(|x| x.is_finite())
            && self.lat_rad.is_finite()
            && self.lon_rad.is_finite()
            && self.height_m.is_finite()
    }
}

/// Why an update was refused; the state is left as it was.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Diverged {
    /// The new state would hold a NaN or an infinity.
    NonFinite,
    /// The new latitude would leave ±[`MAX_ABS_LAT_RAD`] (ENU is singular at the pole).
    PolarRegion,
    /// The update interval was empty or not positive.
    EmptyInterval,
}

/// The mechanisation: state plus the memory the next update needs.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Mechanisation {
    /// The navigation state at the last update.
    pub state: NavState,
    /// Velocity change of the last update (extrapolates v to the mid-interval).
    dv_prev_n: Vec3,
    /// Length of the last update (s).
    dt_prev_s: f64,
    /// Totals of the last interval (for N = 1 coning and sculling).
    dtheta_prev_rad: Vec3,
    dvel_prev_m_per_s: Vec3,
    /// `1/(R_M + h)` of the last update, to extrapolate latitude to the mid-interval.
    inv_rm_h_prev_per_m: f64,
    /// sin and cos of the state's latitude, carried by angle addition.
    lat_sc: SinCos,
    /// Vertical mode, reference height and the damped loop's acceleration state.
    vertical: Vertical,
    height_ref_m: f64,
    vertical_accel_m_per_s2: f64,
}

impl Mechanisation {
    /// Starts from `state` with the given vertical mode; the reference height is the
    /// initial height until [`Self::set_height_reference`] says otherwise.
    pub fn new(state: NavState, vertical: Vertical) -> Self {
        let lat_sc = SinCos::of(state.lat_rad);
        Self {
            lat_sc,
            state,
            dv_prev_n: Vec3::zeros(),
            dt_prev_s: 0.0,
            dtheta_prev_rad: Vec3::zeros(),
            dvel_prev_m_per_s: Vec3::zeros(),
            inv_rm_h_prev_per_m: 1.0 / (radii_m(lat_sc.sin).meridian_m + state.height_m),
            vertical,
            height_ref_m: state.height_m,
            vertical_accel_m_per_s2: 0.0,
        }
    }

    /// Replaces the state (an alignment result or a filter correction): the latitude's
    /// carried sine and cosine and its radius are re-derived, the extrapolation memory is kept.
    /// Refused, with nothing changed, when the state is not finite or beyond ±89.9°.
    pub fn reset_state(&mut self, state: NavState) -> Result<(), Diverged> {
        if !state.is_finite() {
            return Err(Diverged::NonFinite);
        }
        if libm::fabs(state.lat_rad) > MAX_ABS_LAT_RAD {
            return Err(Diverged::PolarRegion);
        }
        self.lat_sc = SinCos::of(state.lat_rad);
        self.inv_rm_h_prev_per_m = 1.0 / (radii_m(self.lat_sc.sin).meridian_m + state.height_m);
        self.state = NavState {
            lon_rad: wrap_lon_rad(state.lon_rad),
            ..state
        };
        if self.vertical == Vertical::Hold {
            self.state.v_n_m_per_s[2] = 0.0;
            self.height_ref_m = state.height_m;
        }
        Ok(())
    }

    /// External height (m) for the held and damped vertical modes.
    pub fn set_height_reference(&mut self, height_m: f64) {
        self.height_ref_m = height_m;
    }

    /// The vertical mode.
    pub fn vertical(&self) -> Vertical {
        self.vertical
    }

    /// Runs one update over `interval`. On `Err` nothing changed: every new value is
    /// computed into locals, checked, and only then committed.
    #[inline]
    pub fn step(&mut self, interval: &Interval<'_>) -> Result<(), Diverged> {
        let t = interval.dt_s;
        if interval.dtheta_rad.is_empty() || !t.is_finite() || t <= 0.0 {
            return Err(Diverged::EmptyInterval);
        }
        let s = &self.state;
        let v0 = s.v_n();

        // Mid-interval extrapolation (docs/physics.md §4): v_{k−½} = v_{k−1} + ½·a_{k−1}·T.
        // Equal intervals (the rule) give exactly 0.5 without the division.
        let a_prev_scale = if t == self.dt_prev_s {
            0.5
        } else if self.dt_prev_s > 0.0 {
            0.5 * t / self.dt_prev_s
        } else {
            0.0
        };
        let mut v_mid = v0 + self.dv_prev_n * a_prev_scale;
        if self.vertical == Vertical::Hold {
            v_mid.z = 0.0;
        }
        // δ ≤ 1e-6 rad: the second-order angle addition is exact to δ³/6 < 1e-18.
        let d = 0.5 * t * v_mid.y * self.inv_rm_h_prev_per_m;
        let (sd, cd) = (d, 1.0 - 0.5 * d * d);
        let sin_mid = self.lat_sc.sin * cd + self.lat_sc.cos * sd;
        let cos_mid = self.lat_sc.cos * cd - self.lat_sc.sin * sd;
        let h_mid = s.height_m + 0.5 * t * v_mid.z;
        let earth = Earth::at(sin_mid, cos_mid, h_mid, &v_mid);
        let omega_in_t = earth.omega_in_n() * t;

        // Attitude: q_k = q(−ω_in T) ⊗ q_{k−1} ⊗ q(φ).
        let q0 = s.quat();
        let (dtheta_total, dvel_total) = interval.totals();
        let phi = coning_with_total(&dtheta_total, interval.dtheta_rad, &self.dtheta_prev_rad);
        let q1 = quat_from_small_rotvec(&(-omega_in_t)) * q0 * quat_from_rotvec(&phi);
        // One Newton step of 1/|q| (first order in |q|² − 1 ≈ 1e-16) instead of a sqrt.
        let q1 = q1 * (1.5 - 0.5 * q1.norm_squared());

        // Velocity.
        let dv_sf_s = velocity_with_totals(
            &dtheta_total,
            &dvel_total,
            interval.dtheta_rad,
            interval.dvel_m_per_s,
            &self.dtheta_prev_rad,
            &self.dvel_prev_m_per_s,
        );
        let slope_s = slope_term_s(
            interval.dtheta_rad,
            interval.dvel_m_per_s,
            &dtheta_total,
            &self.dtheta_prev_rad,
            &self.dvel_prev_m_per_s,
        );
        let dv_sf_n = to_nav_frame(&dcm_from_quat(&q0), &dv_sf_s, &slope_s, &omega_in_t);
        let coriolis = (earth.omega_ie_n * 2.0 + earth.omega_en_n).cross(&v_mid);
        let mut v1 = v0 + dv_sf_n + (earth.g_n - coriolis) * t;

        // Vertical channel and position.
        let mut accel_state = self.vertical_accel_m_per_s2;
        let h1 = match self.vertical {
            Vertical::Hold => {
                v1.z = 0.0;
                self.height_ref_m
            }
            Vertical::Free => s.height_m + 0.5 * t * (v0.z + v1.z),
            Vertical::Damped { time_constant_s } => {
                let schuler2 = -earth.g_n.z / earth.rn_h_m;
                let (k1, k2, k3) = damping_gains(time_constant_s, schuler2);
                let e = s.height_m - self.height_ref_m;
                accel_state += k3 * e * t;
                v1.z -= (k2 * e + accel_state) * t;
                s.height_m + 0.5 * t * (v0.z + v1.z) - k1 * e * t
            }
        };
        let v_avg = (v0 + v1) * 0.5;
        let dlat = t * v_avg.y * earth.inv_rm_h_per_m;
        let lat1 = s.lat_rad + dlat;
        let lon1 = s.lon_rad + t * v_avg.x * earth.inv_rn_h_cos_per_m;

        let next = NavState {
            q_sn: [q1.w, q1.i, q1.j, q1.k],
            v_n_m_per_s: [v1.x, v1.y, v1.z],
            lat_rad: lat1,
            lon_rad: wrap_lon_rad(lon1),
            height_m: h1,
        };
        if !next.is_finite() || !accel_state.is_finite() {
            return Err(Diverged::NonFinite);
        }
        if libm::fabs(lat1) > MAX_ABS_LAT_RAD {
            return Err(Diverged::PolarRegion);
        }
        // Commit.
        self.state = next;
        self.dv_prev_n = v1 - v0;
        self.dt_prev_s = t;
        self.dtheta_prev_rad = dtheta_total;
        self.dvel_prev_m_per_s = dvel_total;
        self.inv_rm_h_prev_per_m = earth.inv_rm_h_per_m;
        self.lat_sc = rotate_sin_cos(&self.lat_sc, dlat);
        self.vertical_accel_m_per_s2 = accel_state;
        Ok(())
    }
}
