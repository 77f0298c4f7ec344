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
use rins_core::earth::{normal_gravity_m_per_s2, omega_ie_n, radii_m, WGS84_A_M, WGS84_E2};

use super::BodyTruth;

type Vec3 = Vector3<f64>;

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

    /// Value, rate and acceleration, given `(sin ωt, cos ωt)`.
    fn eval_sc(&self, (s, c): (f64, f64), scale: f64) -> (f64, f64, f64) {
        let w = self.omega();
        if w == 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let a = self.amplitude * scale;
        (a * s, a * w * c, -a * w * w * s)
    }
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

/// A truth trajectory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trajectory {
    lat0_rad: f64,
    lon0_rad: f64,
    h0_m: f64,
    attitude0: Euler,
    ship: Option<ShipMotion>,
    rm0_m: f64,
    rn0_cos_m: f64,
    /// sin and cos of the mean heading (the track's direction).
    sin_psi0: f64,
    cos_psi0: f64,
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
            rm0_m: r.meridian_m + h0_m,
            rn0_cos_m: (r.prime_vertical_m + h0_m) * lat_rad.cos(),
            sin_psi0: attitude0.yaw_rad.sin(),
            cos_psi0: attitude0.yaw_rad.cos(),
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
        t.fixed = t.eval(0.0, &t.phases(0.0));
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
        self.eval(t_s, &self.phases(t_s))
    }

    /// Each motion's ω (rad/s, 0 where there is none), in the order of [`Phases`].
    pub fn omegas(&self) -> [f64; 6] {
        let m = self.ship.unwrap_or_default();
        [m.roll, m.pitch, m.yaw, m.heave, m.sway, m.surge].map(|x| x.omega())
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
        self.eval(t_s, ph)
    }

    fn eval(&self, t: f64, ph: &Phases) -> BodyTruth {
        let m = self.ship.unwrap_or_default();
        let deg = core::f64::consts::PI / 180.0;
        // Attitude and its rates.
        let (r, rd, _) = m.roll.eval_sc(ph[0], deg);
        let (p, pd, _) = m.pitch.eval_sc(ph[1], deg);
        let (y, yd, _) = m.yaw.eval_sc(ph[2], deg);
        let att = Euler {
            pitch_rad: self.attitude0.pitch_rad + p,
            roll_rad: self.attitude0.roll_rad + r,
            yaw_rad: self.attitude0.yaw_rad + y,
        };
        // Displacement in the level heading frame, then E/N.
        let (sp, cp) = (self.sin_psi0, self.cos_psi0);
        let (hv, hvd, hvdd) = m.heave.eval_sc(ph[3], 1.0);
        let (sw, swd, swdd) = m.sway.eval_sc(ph[4], 1.0);
        let (su, sud, sudd) = m.surge.eval_sc(ph[5], 1.0);
        let (fwd, fwdd, fwddd) = (m.speed_m_per_s * t + su, m.speed_m_per_s + sud, sudd);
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
        let lat = self.lat0_rad + dn[0] / self.rm0_m;
        let (lat_d, lat_dd) = (dn[1] / self.rm0_m, dn[2] / self.rm0_m);
        let lon = self.lon0_rad + de[0] / self.rn0_cos_m;
        let (lon_d, lon_dd) = (de[1] / self.rn0_cos_m, de[2] / self.rn0_cos_m);
        let h = self.h0_m + hv;
        let (h_d, h_dd) = (hvd, hvdd);
        // Radii and their latitude derivatives.
        let (sl, cl) = lat.sin_cos();
        let w2 = 1.0 - WGS84_E2 * sl * sl;
        let w = w2.sqrt();
        let rn = WGS84_A_M / w;
        let rm = WGS84_A_M * (1.0 - WGS84_E2) / (w2 * w);
        let drn = WGS84_A_M * WGS84_E2 * sl * cl / (w2 * w);
        let drm = 3.0 * WGS84_A_M * (1.0 - WGS84_E2) * WGS84_E2 * sl * cl / (w2 * w2 * w);
        let v = Vec3::new(lon_d * (rn + h) * cl, lat_d * (rm + h), h_d);
        let v_dot = Vec3::new(
            lon_dd * (rn + h) * cl + lon_d * ((drn * lat_d + h_d) * cl - (rn + h) * sl * lat_d),
            lat_dd * (rm + h) + lat_d * (drm * lat_d + h_d),
            h_dd,
        );
        let w_ie = omega_ie_n(sl, cl);
        let w_en = Vec3::new(-v.y / (rm + h), v.x / (rn + h), v.x * sl / (cl * (rn + h)));
        let g = normal_gravity_m_per_s2(sl, h);
        let f_n = v_dot + (2.0 * w_ie + w_en).cross(&v) + Vec3::new(0.0, 0.0, g);
        // ω_nb^b from the Euler rates, C_b^n = Rz(ψ)·Rx(θ)·Ry(γ).
        let (sg, cg) = att.roll_rad.sin_cos();
        let (st, ct) = att.pitch_rad.sin_cos();
        // Ry(γ)ᵀ·x and Rx(θ)ᵀ·x.
        let ry_t = |x: Vec3| Vec3::new(cg * x.x - sg * x.z, x.y, sg * x.x + cg * x.z);
        let rx_t = |x: Vec3| Vec3::new(x.x, ct * x.y + st * x.z, -st * x.y + ct * x.z);
        let omega_nb_b = ry_t(rx_t(Vec3::new(0.0, 0.0, yd)))
            + ry_t(Vec3::new(pd, 0.0, 0.0))
            + Vec3::new(0.0, rd, 0.0);
        // C_b^n of `dcm_from_euler`, from the sines and cosines above (one more for yaw).
        let (sy, cy) = att.yaw_rad.sin_cos();
        let c_bn = dcm_from_sines([st, ct], [sg, cg], [sy, cy]);
        let c_nb = c_bn.transpose();
        BodyTruth {
            lat_rad: lat,
            lon_rad: lon,
            height_m: h,
            v_enu_m_per_s: v,
            attitude: att,
            c_bn,
            omega_ib_b: c_nb * (w_ie + w_en) + omega_nb_b,
            f_b: c_nb * f_n,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ship() -> Trajectory {
        let m = |amplitude, period_s| Motion {
            amplitude,
            period_s,
        };
        Trajectory::ship(
            0.7,
            2.4,
            5.0,
            Euler {
                pitch_rad: 0.01,
                roll_rad: -0.02,
                yaw_rad: 0.6,
            },
            ShipMotion {
                roll: m(5.0, 9.0),
                pitch: m(2.0, 7.0),
                yaw: m(1.5, 13.0),
                heave: m(0.8, 8.0),
                sway: m(0.6, 11.0),
                surge: m(0.4, 15.0),
                speed_m_per_s: 6.0,
            },
        )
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
        let g = normal_gravity_m_per_s2(0.7f64.sin(), 0.0);
        assert!((b.f_b - Vec3::new(0.0, 0.0, g)).norm() < 1e-15);
        assert!((b.omega_ib_b - omega_ie_n(0.7f64.sin(), 0.7f64.cos())).norm() < 1e-20);
    }
}
