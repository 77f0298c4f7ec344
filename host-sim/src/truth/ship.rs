//! Trajectories: static, or a ship with sinusoidal motion, optionally under way at constant
//! speed and heading.
//!
//! Position is defined through the displacement `d(t)` in the level heading frame (surge
//! forward, sway to the right, heave up) plus `speed·t` forward:
//! `L = L0 + d_N/(R_M0 + h0)`, `λ = λ0 + d_E/((R_N0 + h0)·cos L0)`, `h = h0 + heave`.
//! From these the truth follows exactly (docs/physics.md §2–§3):
//! `v_N = L̇(R_M(L) + h)`, `v_E = λ̇(R_N(L) + h)cos L`, `v_U = ḣ`, their derivatives with
//! `dR_M/dL`, `dR_N/dL`; `f^n = v̇ + (2ω_ie + ω_en)×v − g^n` with the core's own gravity;
//! `ω_ib^b = C_n^b(ω_ie + ω_en) + ω_nb^b` with `ω_nb^b` from the Euler rates of
//! `C_b^n = Rz(ψ)Rx(θ)Ry(γ)`.

use core::f64::consts::TAU;

use nalgebra::{Matrix3, Vector3};
use rins_core::attitude::{dcm_from_sines, Euler};
use rins_core::earth::{
    gravity_with_inv_w, omega_ie_n, radii_m, FREE_AIR_GRADIENT_PER_S2, WGS84_A_M, WGS84_E2,
    WGS84_OMEGA_IE_RAD_PER_S,
};

use super::BodyTruth;

type Vec3 = Vector3<f64>;

/// `(sin(a + p), cos(a + p))` from `(sin a, cos a)`: by angle addition with p's Taylor series
/// while |p| ≤ 0.1 rad (the first dropped terms, p¹³/13! and p¹⁴/14!, are below 2e-23),
/// otherwise from libm. A ship's angles and latitude stay near their means, and this costs a
/// fifth of libm's sin_cos. Within 1e-3 rad (a latitude within 6 km of its mean) three terms
/// each do: the first dropped, p⁷/7! and p⁸/8!, are below 2e-25.
#[inline]
fn sin_cos_near((sa, ca): (f64, f64), a: f64, p: f64) -> (f64, f64) {
    if p.abs() > 0.1 {
        return (a + p).sin_cos();
    }
    if p.abs() <= 1e-3 {
        let p2 = p * p;
        let sp = p * (1.0 - p2 * (1.0 / 6.0) * (1.0 - p2 * (1.0 / 20.0)));
        let cp = 1.0 - p2 * 0.5 * (1.0 - p2 * (1.0 / 12.0) * (1.0 - p2 * (1.0 / 30.0)));
        return (sa * cp + ca * sp, ca * cp - sa * sp);
    }
    // Reciprocals of the denominators: a product each, not a division (within an ulp).
    const S: [f64; 5] = [1.0 / 6.0, 1.0 / 20.0, 1.0 / 42.0, 1.0 / 72.0, 1.0 / 110.0];
    const C: [f64; 6] = [
        0.5,
        1.0 / 12.0,
        1.0 / 30.0,
        1.0 / 56.0,
        1.0 / 90.0,
        1.0 / 132.0,
    ];
    let p2 = p * p;
    let sp = p
        * (1.0
            - p2 * S[0]
                * (1.0 - p2 * S[1] * (1.0 - p2 * S[2] * (1.0 - p2 * S[3] * (1.0 - p2 * S[4])))));
    let cp = 1.0
        - p2 * C[0]
            * (1.0
                - p2 * C[1]
                    * (1.0
                        - p2 * C[2] * (1.0 - p2 * C[3] * (1.0 - p2 * C[4] * (1.0 - p2 * C[5])))));
    (sa * cp + ca * sp, ca * cp - sa * sp)
}

/// One sinusoid `A·sin(2πt/T)`: value, first and second derivative.
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Motion {
    /// Amplitude (deg for angles, m for displacements).
    pub amplitude: f64,
    /// Period (s); ignored when the amplitude is 0.
    pub period_s: f64,
}

impl Motion {
    /// ω (rad/s); 0 for no motion.
    fn omega(&self) -> f64 {
        if self.amplitude == 0.0 || self.period_s <= 0.0 {
            0.0
        } else {
            TAU / self.period_s
        }
    }

    /// The factors of value, rate, acceleration and jerk: `(a, aω, −aω², −aω³)` with `a` the
    /// amplitude times `scale` (all 0 for no motion).
    fn factors(&self, scale: f64) -> [f64; 4] {
        let w = self.omega();
        if w == 0.0 {
            return [0.0; 4];
        }
        let a = self.amplitude * scale;
        [a, a * w, -a * w * w, -a * w * w * w]
    }
}

/// Value, rate and acceleration of a motion with [`Motion::factors`] `k`, given
/// `(sin ωt, cos ωt)`.
#[inline]
fn eval_sc(k: &[f64; 4], (s, c): (f64, f64)) -> (f64, f64, f64) {
    (k[0] * s, k[1] * c, k[2] * s)
}

/// The body's rate and specific force (in b) at one instant, with their time derivatives:
/// what the IMU synthesis interpolates between the ends of a sample (docs/physics.md §5).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rates {
    /// ω_ib^b (rad/s).
    pub omega_ib_b: Vec3,
    /// f^b (m/s²).
    pub f_b: Vec3,
    /// dω_ib^b/dt (rad/s²).
    pub omega_dot_ib_b: Vec3,
    /// df^b/dt (m/s³).
    pub f_dot_b: Vec3,
}

/// `(sin ωt, cos ωt)` of each motion at one time, in the order roll, pitch, yaw, heave,
/// sway, surge (what [`Trajectory::at_phases`] takes, so that a caller evaluating many
/// nearby times can carry them by angle addition instead of asking libm each time).
pub type Phases = [(f64, f64); 6];

/// A ship's motion about its mean attitude and track.
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct ShipMotion {
    /// Roll γ (deg).
    pub roll: Motion,
    /// Pitch θ (deg).
    pub pitch: Motion,
    /// Yaw ψ about the mean heading (deg).
    pub yaw: Motion,
    /// Heave, up (m).
    pub heave: Motion,
    /// Sway, to the right of the mean heading (m).
    pub sway: Motion,
    /// Surge, along the mean heading (m).
    pub surge: Motion,
    /// Mean speed along the mean heading (m/s); 0 is moored.
    pub speed_m_per_s: f64,
}

/// Where the body is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Place {
    /// Latitude (rad).
    pub lat_rad: f64,
    /// Longitude (rad).
    pub lon_rad: f64,
    /// Height (m).
    pub height_m: f64,
    /// sin and cos of the latitude.
    pub sin_cos_lat: (f64, f64),
}

/// A truth trajectory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trajectory {
    lat0_rad: f64,
    lon0_rad: f64,
    h0_m: f64,
    attitude0: Euler,
    ship: Option<ShipMotion>,
    /// `1/(R_M0 + h0)` and `1/((R_N0 + h0)·cos L0)` (m⁻¹): displacement to latitude and longitude.
    inv_rm0_m: f64,
    inv_rn0_cos_m: f64,
    /// sin and cos of the mean heading (the track's direction).
    sin_psi0: f64,
    cos_psi0: f64,
    /// sin and cos of the mean roll, pitch and latitude.
    sc_roll0: (f64, f64),
    sc_pitch0: (f64, f64),
    sc_lat0: (f64, f64),
    /// [`Motion::factors`] of roll, pitch, yaw (rad) and heave, sway, surge (m).
    factors: [[f64; 4]; 6],
    /// Each motion's ω (rad/s), in the order of [`Phases`].
    omegas: [f64; 6],
    /// Somigliana's `γ_e` and `γ_e·k` (m/s²), read off the core's gravity: its rate with
    /// latitude.
    gamma_e: f64,
    gamma_e_k: f64,
    fixed: BodyTruth,
}

impl Trajectory {
    /// A static body at a site with a fixed attitude.
    pub fn fixed(lat_rad: f64, lon_rad: f64, height_m: f64, attitude: Euler) -> Self {
        Self::new(lat_rad, lon_rad, height_m, attitude, None)
    }

    /// A ship at a site, mean attitude `attitude` (its yaw is the heading), moving as `ship`.
    pub fn ship(
        lat_rad: f64,
        lon_rad: f64,
        height_m: f64,
        attitude: Euler,
        ship: ShipMotion,
    ) -> Self {
        Self::new(lat_rad, lon_rad, height_m, attitude, Some(ship))
    }

    fn new(
        lat_rad: f64,
        lon_rad: f64,
        h0_m: f64,
        attitude0: Euler,
        ship: Option<ShipMotion>,
    ) -> Self {
        let r = radii_m(lat_rad.sin());
        let mut t = Self {
            lat0_rad: lat_rad,
            lon0_rad: lon_rad,
            h0_m,
            attitude0,
            ship,
            inv_rm0_m: 1.0 / (r.meridian_m + h0_m),
            inv_rn0_cos_m: 1.0 / ((r.prime_vertical_m + h0_m) * lat_rad.cos()),
            sin_psi0: attitude0.yaw_rad.sin(),
            cos_psi0: attitude0.yaw_rad.cos(),
            sc_roll0: attitude0.roll_rad.sin_cos(),
            sc_pitch0: attitude0.pitch_rad.sin_cos(),
            sc_lat0: lat_rad.sin_cos(),
            omegas: {
                let m = ship.unwrap_or_default();
                [m.roll, m.pitch, m.yaw, m.heave, m.sway, m.surge].map(|x| x.omega())
            },
            factors: {
                let m = ship.unwrap_or_default();
                let deg = core::f64::consts::PI / 180.0;
                [
                    m.roll.factors(deg),
                    m.pitch.factors(deg),
                    m.yaw.factors(deg),
                    m.heave.factors(1.0),
                    m.sway.factors(1.0),
                    m.surge.factors(1.0),
                ]
            },
            gamma_e: gravity_with_inv_w(0.0, 1.0, 0.0),
            gamma_e_k: gravity_with_inv_w(1.0, 1.0, 0.0) - gravity_with_inv_w(0.0, 1.0, 0.0),
            fixed: BodyTruth {
                lat_rad,
                lon_rad,
                height_m: h0_m,
                v_enu_m_per_s: Vec3::zeros(),
                attitude: attitude0,
                c_bn: Matrix3::identity(),
                omega_ib_b: Vec3::zeros(),
                f_b: Vec3::zeros(),
            },
        };
        t.fixed = t.eval::<false>(0.0, &t.phases(0.0)).0;
        t
    }

    /// The body never moves.
    pub fn is_static(&self) -> bool {
        self.ship.is_none()
    }

    /// The truth at `t_s`.
    pub fn at(&self, t_s: f64) -> BodyTruth {
        if self.ship.is_none() {
            return self.fixed;
        }
        self.eval::<false>(t_s, &self.phases(t_s)).0
    }

    /// Each motion's ω (rad/s, 0 where there is none), in the order of [`Phases`].
    pub fn omegas(&self) -> [f64; 6] {
        self.omegas
    }

    /// The motions' phases at `t_s`, from libm.
    pub fn phases(&self, t_s: f64) -> Phases {
        self.omegas().map(|w| (w * t_s).sin_cos())
    }

    /// The truth at `t_s` with the motions' phases `ph` at that time (as [`Self::phases`]
    /// gives them, or carried to within rounding).
    pub fn at_phases(&self, t_s: f64, ph: &Phases) -> BodyTruth {
        if self.ship.is_none() {
            return self.fixed;
        }
        self.eval::<false>(t_s, ph).0
    }

    /// ω_ib^b, f^b and their derivatives at `t_s`, given the motions' phases there (a static
    /// body's derivatives are 0). ω and f are [`Self::at_phases`]'s, to the bit.
    pub fn rates_at_phases(&self, t_s: f64, ph: &Phases) -> Rates {
        if self.ship.is_none() {
            return Rates {
                omega_ib_b: self.fixed.omega_ib_b,
                f_b: self.fixed.f_b,
                ..Rates::default()
            };
        }
        self.eval::<true>(t_s, ph).1
    }

    /// Where the body is at `t_s`, given the motions' phases there: the part of
    /// [`Self::at_phases`] that a position error needs, with the same bits.
    pub fn place_at_phases(&self, t_s: f64, ph: &Phases) -> Place {
        if self.ship.is_none() {
            let b = &self.fixed;
            return Place {
                lat_rad: b.lat_rad,
                lon_rad: b.lon_rad,
                height_m: b.height_m,
                sin_cos_lat: self.sc_lat0,
            };
        }
        let speed = self.ship.map_or(0.0, |m| m.speed_m_per_s);
        let k = &self.factors;
        let (sp, cp) = (self.sin_psi0, self.cos_psi0);
        let (fwd, sw) = (speed * t_s + k[5][0] * ph[5].0, k[4][0] * ph[4].0);
        let (de, dn) = (-sp * fwd + cp * sw, cp * fwd + sp * sw);
        let dlat = dn * self.inv_rm0_m;
        Place {
            lat_rad: self.lat0_rad + dlat,
            lon_rad: self.lon0_rad + de * self.inv_rn0_cos_m,
            height_m: self.h0_m + k[3][0] * ph[3].0,
            sin_cos_lat: sin_cos_near(self.sc_lat0, self.lat0_rad, dlat),
        }
    }

    /// The truth at `t` with phases `ph`, and with `D` also the derivatives of ω_ib^b and f^b
    /// (otherwise [`Rates`] holds ω and f alone).
    ///
    /// The derivatives differentiate the expressions below term by term, with
    /// `Ċ_n^b x = −ω_nb^b × C_n^b x`. Left out are the second derivatives of the radii: their
    /// terms (`R'' L̇³`, 1e-14 m/s³ at 6 m/s, beside `R L⃛`) are below 1e-12 of those kept. An
    /// error δ in the derivatives at a sample's ends changes its increment by h²(δ₀ − δ₁)/12
    /// (the Hermite rule), ≈ h³δ̇/12: below 1e-22 of the increment for these.
    #[inline]
    fn eval<const D: bool>(&self, t: f64, ph: &Phases) -> (BodyTruth, Rates) {
        let speed = self.ship.map_or(0.0, |m| m.speed_m_per_s);
        // Attitude and its rates.
        let k = &self.factors;
        let (r, rd, rdd) = eval_sc(&k[0], ph[0]);
        let (p, pd, pdd) = eval_sc(&k[1], ph[1]);
        let (y, yd, ydd) = eval_sc(&k[2], ph[2]);
        let att = Euler {
            pitch_rad: self.attitude0.pitch_rad + p,
            roll_rad: self.attitude0.roll_rad + r,
            yaw_rad: self.attitude0.yaw_rad + y,
        };
        // Displacement in the level heading frame, then E/N.
        let (sp, cp) = (self.sin_psi0, self.cos_psi0);
        let (hv, hvd, hvdd) = eval_sc(&k[3], ph[3]);
        let (sw, swd, swdd) = eval_sc(&k[4], ph[4]);
        let (su, sud, sudd) = eval_sc(&k[5], ph[5]);
        let (fwd, fwdd, fwddd) = (speed * t + su, speed + sud, sudd);
        // forward = (−sinψ0, cosψ0), right = (cosψ0, sinψ0) in (E, N).
        let de = [
            -sp * fwd + cp * sw,
            -sp * fwdd + cp * swd,
            -sp * fwddd + cp * swdd,
        ];
        let dn = [
            cp * fwd + sp * sw,
            cp * fwdd + sp * swd,
            cp * fwddd + sp * swdd,
        ];
        let (inv_rm0, inv_rn0_cos) = (self.inv_rm0_m, self.inv_rn0_cos_m);
        let dlat = dn[0] * inv_rm0;
        let lat = self.lat0_rad + dlat;
        let (lat_d, lat_dd) = (dn[1] * inv_rm0, dn[2] * inv_rm0);
        let lon = self.lon0_rad + de[0] * inv_rn0_cos;
        let (lon_d, lon_dd) = (de[1] * inv_rn0_cos, de[2] * inv_rn0_cos);
        let h = self.h0_m + hv;
        let (h_d, h_dd) = (hvd, hvdd);
        // Radii and their latitude derivatives.
        let (sl, cl) = sin_cos_near(self.sc_lat0, self.lat0_rad, dlat);
        // One square root and one division for the radii, their derivatives and gravity.
        let w2 = 1.0 - WGS84_E2 * sl * sl;
        let inv_w = 1.0 / w2.sqrt();
        let inv_w2 = inv_w * inv_w;
        let inv_w3 = inv_w2 * inv_w;
        let rn = WGS84_A_M * inv_w;
        let rm = WGS84_A_M * (1.0 - WGS84_E2) * inv_w3;
        let drn = WGS84_A_M * WGS84_E2 * sl * cl * inv_w3;
        let drm = 3.0 * WGS84_A_M * (1.0 - WGS84_E2) * WGS84_E2 * sl * cl * (inv_w3 * inv_w2);
        let v = Vec3::new(lon_d * (rn + h) * cl, lat_d * (rm + h), h_d);
        let v_dot = Vec3::new(
            lon_dd * (rn + h) * cl + lon_d * ((drn * lat_d + h_d) * cl - (rn + h) * sl * lat_d),
            lat_dd * (rm + h) + lat_d * (drm * lat_d + h_d),
            h_dd,
        );
        let w_ie = omega_ie_n(sl, cl);
        // ω_en = (−v_N/(R_M + h), v_E/(R_N + h), v_E tanL/(R_N + h)) with v as above.
        let w_en = Vec3::new(-lat_d, lon_d * cl, lon_d * sl);
        let g = gravity_with_inv_w(sl, inv_w, h);
        let f_n = v_dot + (2.0 * w_ie + w_en).cross(&v) + Vec3::new(0.0, 0.0, g);
        // ω_nb^b from the Euler rates, C_b^n = Rz(ψ)·Rx(θ)·Ry(γ).
        let (sg, cg) = sin_cos_near(self.sc_roll0, self.attitude0.roll_rad, r);
        let (st, ct) = sin_cos_near(self.sc_pitch0, self.attitude0.pitch_rad, p);
        // ω_nb^b = Ry(γ)ᵀ·(Rx(θ)ᵀ·(0, 0, ψ̇) + (θ̇, 0, 0)) + (0, γ̇, 0); with q = cosθ·ψ̇ that
        // is (cosγ·θ̇ − sinγ·q, sinθ·ψ̇ + γ̇, sinγ·θ̇ + cosγ·q).
        let q = ct * yd;
        let omega_nb_b = Vec3::new(cg * pd - sg * q, st * yd + rd, sg * pd + cg * q);
        // C_b^n of `dcm_from_euler`, from the sines and cosines above (one more for yaw).
        let (sy, cy) = sin_cos_near((self.sin_psi0, self.cos_psi0), self.attitude0.yaw_rad, y);
        let c_bn = dcm_from_sines([st, ct], [sg, cg], [sy, cy]);
        let c_nb = c_bn.transpose();
        let w_in_b = c_nb * (w_ie + w_en);
        let f_b = c_nb * f_n;
        let mut rates = Rates {
            omega_ib_b: w_in_b + omega_nb_b,
            f_b,
            ..Rates::default()
        };
        if D {
            // dω_nb^b/dt, from the form above.
            let q_d = -st * pd * yd + ct * ydd;
            let w = &omega_nb_b;
            let omega_nb_dot = Vec3::new(
                cg * pdd - sg * q_d - rd * w.z,
                ct * pd * yd + st * ydd + rdd,
                sg * pdd + cg * q_d + rd * w.x,
            );
            // The jerks: of the displacement, then of L, λ, h.
            let jerk = |kk: &[f64; 4], (_, c): (f64, f64)| kk[3] * c;
            let (hv3, sw3, su3) = (jerk(&k[3], ph[3]), jerk(&k[4], ph[4]), jerk(&k[5], ph[5]));
            let (lat_3, lon_3) = (
                (cp * su3 + sp * sw3) * inv_rm0,
                (-sp * su3 + cp * sw3) * inv_rn0_cos,
            );
            // dω_ie^n/dt and dω_en^n/dt.
            let w_ie_dot = Vec3::new(0.0, -sl, cl) * (WGS84_OMEGA_IE_RAD_PER_S * lat_d);
            let w_en_dot = Vec3::new(
                -lat_dd,
                lon_dd * cl - lon_d * sl * lat_d,
                lon_dd * sl + lon_d * cl * lat_d,
            );
            // v̈ (drn, drm's own rates left out: module doc of this function).
            let e1 = (drn * lat_d + h_d) * cl - (rn + h) * sl * lat_d;
            let e1_d = (drn * lat_dd + h_dd) * cl
                - 2.0 * (drn * lat_d + h_d) * sl * lat_d
                - (rn + h) * (cl * lat_d * lat_d + sl * lat_dd);
            let v_ddot = Vec3::new(
                lon_3 * (rn + h) * cl + 2.0 * lon_dd * e1 + lon_d * e1_d,
                lat_3 * (rm + h)
                    + 2.0 * lat_dd * (drm * lat_d + h_d)
                    + lat_d * (drm * lat_dd + h_dd),
                hv3,
            );
            // ġ of g = γ_e(1 + k sin²L)/w + (free-air gradient)·h, 1/w = (1 − e² sin²L)^(−1/2).
            let g_dot = lat_d
                * sl
                * cl
                * (2.0 * self.gamma_e_k * inv_w
                    + (self.gamma_e + self.gamma_e_k * sl * sl) * WGS84_E2 * inv_w3)
                + FREE_AIR_GRADIENT_PER_S2 * h_d;
            let f_n_dot = v_ddot
                + (2.0 * w_ie_dot + w_en_dot).cross(&v)
                + (2.0 * w_ie + w_en).cross(&v_dot)
                + Vec3::new(0.0, 0.0, g_dot);
            rates.omega_dot_ib_b =
                c_nb * (w_ie_dot + w_en_dot) - omega_nb_b.cross(&w_in_b) + omega_nb_dot;
            rates.f_dot_b = c_nb * f_n_dot - omega_nb_b.cross(&f_b);
        }
        (
            BodyTruth {
                lat_rad: lat,
                lon_rad: lon,
                height_m: h,
                v_enu_m_per_s: v,
                attitude: att,
                c_bn,
                omega_ib_b: rates.omega_ib_b,
                f_b,
            },
            rates,
        )
    }
}

/// The moored ship's motion of `scenarios/ship-moored.toml` (roll 5° at 9 s, pitch 2° at 7 s,
/// yaw 1.5° at 13 s, heave 0.8 m at 8 s, sway 0.6 m at 11 s, surge 0.4 m at 15 s) under way at
/// `speed_m_per_s`: the tests' ship.
#[cfg(test)]
pub(crate) fn test_ship_motion(speed_m_per_s: f64) -> ShipMotion {
    let m = |amplitude, period_s| Motion {
        amplitude,
        period_s,
    };
    ShipMotion {
        roll: m(5.0, 9.0),
        pitch: m(2.0, 7.0),
        yaw: m(1.5, 13.0),
        heave: m(0.8, 8.0),
        sway: m(0.6, 11.0),
        surge: m(0.4, 15.0),
        speed_m_per_s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ship() -> Trajectory {
        let att = Euler {
            pitch_rad: 0.01,
            roll_rad: -0.02,
            yaw_rad: 0.6,
        };
        Trajectory::ship(0.7, 2.4, 5.0, att, test_ship_motion(6.0))
    }

    #[test]
    fn velocity_is_the_derivative_of_position() {
        // Central differences of L, λ, h against v (h = 1 ms: error ~ h²·v⃛ ≈ 1e-9 m/s).
        let tr = ship();
        let (t, h) = (1234.5, 1e-3);
        let (a, b, c) = (tr.at(t - h), tr.at(t), tr.at(t + h));
        let r = radii_m(b.lat_rad.sin());
        let vn = (c.lat_rad - a.lat_rad) / (2.0 * h) * (r.meridian_m + b.height_m);
        let ve = (c.lon_rad - a.lon_rad) / (2.0 * h)
            * (r.prime_vertical_m + b.height_m)
            * b.lat_rad.cos();
        let vu = (c.height_m - a.height_m) / (2.0 * h);
        assert!((Vec3::new(ve, vn, vu) - b.v_enu_m_per_s).norm() < 1e-6);
    }

    #[test]
    fn body_rate_matches_the_attitude_derivative() {
        // [ω_nb^b×] = C_n^b·Ċ_b^n, by central differences of C_b^n.
        let tr = ship();
        let (t, h) = (77.7, 1e-4);
        let (a, b, c) = (tr.at(t - h), tr.at(t), tr.at(t + h));
        let cdot = (c.c_bn - a.c_bn) / (2.0 * h);
        let w = b.c_bn.transpose() * cdot;
        let omega_nb = Vec3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
        let sl = b.lat_rad.sin();
        let cl = b.lat_rad.cos();
        let r = radii_m(sl);
        let v = b.v_enu_m_per_s;
        let w_in = omega_ie_n(sl, cl)
            + Vec3::new(
                -v.y / (r.meridian_m + b.height_m),
                v.x / (r.prime_vertical_m + b.height_m),
                v.x * sl / (cl * (r.prime_vertical_m + b.height_m)),
            );
        let want = b.c_bn.transpose() * w_in + omega_nb;
        assert!(
            (want - b.omega_ib_b).norm() < 1e-8,
            "{:?}",
            want - b.omega_ib_b
        );
    }

    #[test]
    fn rate_derivatives_are_the_rates_slopes() {
        // dω_ib^b/dt and df^b/dt against Richardson-extrapolated central differences of ω and
        // f (steps 2 and 1 ms: truncation ~h⁴·x⁽⁵⁾, below 1e-12; rounding ~1e-16·|x|/h, 1e-12
        // for f), for the ship under way at 6 m/s. Bounds 1e-11 rad/s² and 1e-9 m/s³ sit
        // below every term kept: the smallest are gravity's change with latitude (L̇·∂g/∂L,
        // 4e-8 m/s³ at 6 m/s), the free-air gradient times ḣ (2e-6 m/s³), 2ω_ie×v̇ (~4e-5
        // m/s³) and ω_nb×(C_n^b ω_ie) (~4e-6 rad/s²), so dropping any one fails. Those left
        // out (the radii's second derivatives) are about 1e-14 m/s³. ω and f themselves are
        // at_phases' bits.
        let tr = ship();
        let rates = |t: f64| tr.rates_at_phases(t, &tr.phases(t));
        for t in [3.3, 77.7, 1234.5] {
            let r = rates(t);
            let b = tr.at(t);
            assert_eq!((r.omega_ib_b, r.f_b), (b.omega_ib_b, b.f_b));
            let slope = |h: f64| {
                let (a, c) = (rates(t - h), rates(t + h));
                (
                    (c.omega_ib_b - a.omega_ib_b) / (2.0 * h),
                    (c.f_b - a.f_b) / (2.0 * h),
                )
            };
            let ((w2, f2), (w1, f1)) = (slope(2e-3), slope(1e-3));
            let w_fd = (w1 * 4.0 - w2) / 3.0;
            let f_fd = (f1 * 4.0 - f2) / 3.0;
            let (ew, ef) = ((r.omega_dot_ib_b - w_fd).norm(), (r.f_dot_b - f_fd).norm());
            assert!(
                ew < 1e-11 && ef < 1e-9,
                "t = {t}: {ew:e} rad/s², {ef:e} m/s³"
            );
        }
        // A static body's are zero.
        let fixed = Trajectory::fixed(0.7, 2.4, 5.0, Euler::default());
        let r = fixed.rates_at_phases(10.0, &fixed.phases(10.0));
        assert_eq!(
            (r.omega_dot_ib_b, r.f_dot_b),
            (Vec3::zeros(), Vec3::zeros())
        );
    }

    #[test]
    fn sines_near_a_mean_are_libms() {
        // Angle addition with the series against libm at a + p: within 4e-16 (two ulps of 1;
        // libm itself is within one) over the series' range and across its edges: where the
        // short series hands over (1e-3, swept at 1e-6) and where libm takes over (0.1). A wrong
        // term (p⁵/120 is 8e-8 at 0.1; in the short series p³/6 is 2e-10 and p⁴/24 4e-14 at
        // 1e-3, its p⁵ term, 8e-18, is below this test's reach) or sign is far outside.
        let mut worst = 0.0f64;
        for a in [-1.2, -0.3, 0.0, 0.6981, 1.5] {
            let sc = f64::sin_cos(a);
            for p in (-1200..=1200).flat_map(|k| [f64::from(k) * 1e-4, f64::from(k) * 1e-6]) {
                let (s, c) = sin_cos_near(sc, a, p);
                let (ws, wc) = (a + p).sin_cos();
                worst = worst.max((s - ws).abs()).max((c - wc).abs());
            }
        }
        assert!(worst < 4e-16, "worst {worst:e}");
    }

    #[test]
    fn the_place_is_the_truths_to_the_bit() {
        // The recorder measures the position error against the place alone: it must be the
        // whole truth's latitude, longitude and height, bit for bit, and the sines of that
        // latitude to two ulps.
        for tr in [ship(), Trajectory::fixed(0.7, 2.4, 5.0, Euler::default())] {
            for t in [0.0, 3.3, 77.7, 1234.5, 2.5e5] {
                let (b, p) = (tr.at(t), tr.place_at_phases(t, &tr.phases(t)));
                assert_eq!(
                    (p.lat_rad, p.lon_rad, p.height_m),
                    (b.lat_rad, b.lon_rad, b.height_m)
                );
                let (s, c) = p.sin_cos_lat;
                assert!((s - b.lat_rad.sin()).abs() < 4e-16 && (c - b.lat_rad.cos()).abs() < 4e-16);
            }
        }
    }

    #[test]
    fn the_attitude_matrix_is_the_cores() {
        // C_b^n built from the sines the body rate needs must be the core's dcm_from_euler of
        // the same angles, to rounding (a swapped sine or sign would be off by ~1e-2).
        let tr = ship();
        for t in [0.0, 3.3, 77.7, 1234.5] {
            let b = tr.at(t);
            let d = rins_core::attitude::dcm_from_euler(&b.attitude) - b.c_bn;
            assert!(d.amax() < 1e-15, "t = {t}: {d:?}");
        }
    }

    #[test]
    fn static_body_feels_gravity_and_earth_rate() {
        let tr = Trajectory::fixed(0.7, 0.0, 0.0, Euler::default());
        let b = tr.at(1e5);
        let g = rins_core::earth::normal_gravity_m_per_s2(0.7f64.sin(), 0.0);
        assert!((b.f_b - Vec3::new(0.0, 0.0, g)).norm() < 1e-15);
        assert!((b.omega_ib_b - omega_ie_n(0.7f64.sin(), 0.7f64.cos())).norm() < 1e-20);
    }
}
