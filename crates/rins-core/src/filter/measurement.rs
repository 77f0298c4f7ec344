//! Measurement updates of docs/physics.md §10, each a selection of states (H picks a
//! contiguous block of x), with a diagonal R, a χ² gate and the Joseph form:
//!
//! - zero velocity: `z = v̂^n` (the true velocity is 0), H selects δv;
//! - velocity: `z = v̂^n − v_ref`, H selects δv;
//! - position: `z = [L̂ − L_fix, λ̂ − λ_fix, ĥ − h_fix]` (rad, rad, m; λ wrapped to ±π),
//!   H selects δp, `σ_L = σ/(R_M+h)`, `σ_λ = σ/((R_N+h)cosL)` from a σ in metres.
//!
//! With a held vertical channel (or no height σ) only E/N (lat/lon) are used.
//!
//! Update with innovation `y = z − Hx`, `S = HPHᵀ + R`, `NIS = yᵀS⁻¹y`: when NIS exceeds
//! the gate for its dimension ([`super::FilterConfig::chi2_gate`]) the result is
//! [`Update::Rejected`] and nothing changes. Otherwise `K = PHᵀS⁻¹`, `x ← x + Ky` and
//! `P ← (I − KH)P(I − KH)ᵀ + KRKᵀ`, evaluated for a selection H as
//! `X = P − K·P[sel, :]`, `P ← X − X[:, sel]·Kᵀ + K R Kᵀ = X − W Kᵀ` with
//! `W = X[:, sel] − K R` (the same Joseph form, for any K; ≈ 4M multiply-adds per entry of
//! the upper triangle, 480 for two dimensions), mirrored and clamped as after a propagation.

use super::error::{FilterError, FilterField};
use super::eskf::{Eskf, POS, VEL};
use super::model::Vec15;
use crate::earth::radii_m;
use crate::strapdown::update::MAX_ABS_LAT_RAD;
use crate::Vec3;
use nalgebra::{SMatrix, SVector};

/// The outcome of a measurement that was well formed.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Update {
    /// Applied.
    Accepted {
        /// Normalised innovation squared.
        nis: f64,
    },
    /// Refused by the χ² gate; x and P unchanged.
    Rejected {
        /// Normalised innovation squared.
        nis: f64,
        /// The gate it exceeded.
        threshold: f64,
    },
}

impl Update {
    /// True when the measurement was applied.
    pub fn is_accepted(&self) -> bool {
        matches!(self, Self::Accepted { .. })
    }
}

/// A geodetic position: latitude, longitude (rad), height (m).
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct GeoPosition {
    /// Latitude (rad).
    pub lat_rad: f64,
    /// Longitude (rad).
    pub lon_rad: f64,
    /// Ellipsoidal height (m).
    pub height_m: f64,
}

impl GeoPosition {
    fn check(&self) -> Result<(), FilterError> {
        let nf = |field| Err(FilterError::NonFinite { field });
        if !self.lat_rad.is_finite() {
            return nf(FilterField::Latitude);
        }
        if !self.lon_rad.is_finite() {
            return nf(FilterField::Longitude);
        }
        if !self.height_m.is_finite() {
            return nf(FilterField::Height);
        }
        if libm::fabs(self.lat_rad) > MAX_ABS_LAT_RAD {
            return Err(FilterError::OutOfRange {
                field: FilterField::Latitude,
            });
        }
        Ok(())
    }
}

fn check_vec(v: &Vec3, field: FilterField) -> Result<(), FilterError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(FilterError::NonFinite { field })
    }
}

fn check_sigma(sigma: f64) -> Result<(), FilterError> {
    if !sigma.is_finite() {
        return Err(FilterError::NonFinite {
            field: FilterField::Sigma,
        });
    }
    if sigma <= 0.0 {
        return Err(FilterError::OutOfRange {
            field: FilterField::Sigma,
        });
    }
    Ok(())
}

impl Eskf {
    /// Zero-velocity update: the true velocity is zero, `z = v̂^n` (m/s), σ per axis.
    pub fn zero_velocity(
        &mut self,
        v_n_m_per_s: &Vec3,
        sigma_m_per_s: f64,
    ) -> Result<Update, FilterError> {
        self.velocity(v_n_m_per_s, &Vec3::zeros(), sigma_m_per_s)
    }

    /// Velocity update against a reference: `z = v̂^n − v_ref` (m/s), σ per axis.
    pub fn velocity(
        &mut self,
        v_n_m_per_s: &Vec3,
        v_ref_n_m_per_s: &Vec3,
        sigma_m_per_s: f64,
    ) -> Result<Update, FilterError> {
        check_vec(v_n_m_per_s, FilterField::Velocity)?;
        check_vec(v_ref_n_m_per_s, FilterField::Measurement)?;
        check_sigma(sigma_m_per_s)?;
        let z = v_n_m_per_s - v_ref_n_m_per_s;
        let r = sigma_m_per_s * sigma_m_per_s;
        if self.cfg.vertical_hold {
            self.update_block::<2>(
                VEL,
                SVector::<f64, 2>::new(z.x, z.y),
                SVector::<f64, 2>::new(r, r),
            )
        } else {
            self.update_block::<3>(VEL, z, Vec3::new(r, r, r))
        }
    }

    /// Position update: `z = p̂ − p_fix`, horizontal σ in metres; height used when
    /// `sigma_height_m` is given and the vertical channel is not held.
    pub fn position(
        &mut self,
        estimate: &GeoPosition,
        fix: &GeoPosition,
        sigma_horizontal_m: f64,
        sigma_height_m: Option<f64>,
    ) -> Result<Update, FilterError> {
        estimate.check()?;
        fix.check().map_err(|e| match e {
            FilterError::NonFinite { .. } => FilterError::NonFinite {
                field: FilterField::Measurement,
            },
            _ => FilterError::OutOfRange {
                field: FilterField::Measurement,
            },
        })?;
        check_sigma(sigma_horizontal_m)?;
        if let Some(s) = sigma_height_m {
            check_sigma(s)?;
        }
        let (s, c) = (libm::sin(estimate.lat_rad), libm::cos(estimate.lat_rad));
        let r = radii_m(s);
        let sl = sigma_horizontal_m / (r.meridian_m + estimate.height_m);
        let sn = sigma_horizontal_m / ((r.prime_vertical_m + estimate.height_m) * c);
        let dl = estimate.lat_rad - fix.lat_rad;
        let dn = crate::turntable::angle::wrap_pi(estimate.lon_rad - fix.lon_rad);
        match sigma_height_m {
            Some(sh) if !self.cfg.vertical_hold => self.update_block::<3>(
                POS,
                Vec3::new(dl, dn, estimate.height_m - fix.height_m),
                Vec3::new(sl * sl, sn * sn, sh * sh),
            ),
            _ => self.update_block::<2>(
                POS,
                SVector::<f64, 2>::new(dl, dn),
                SVector::<f64, 2>::new(sl * sl, sn * sn),
            ),
        }
    }

    /// The generic update for `H` selecting states `start..start + M`, `R = diag(r)`
    /// (module doc). On `Err` or `Rejected` nothing changed.
    pub fn update_block<const M: usize>(
        &mut self,
        start: usize,
        z: SVector<f64, M>,
        r: SVector<f64, M>,
    ) -> Result<Update, FilterError> {
        if !z.iter().all(|v| v.is_finite()) {
            return Err(FilterError::NonFinite {
                field: FilterField::Measurement,
            });
        }
        if !r.iter().all(|v| v.is_finite()) {
            return Err(FilterError::NonFinite {
                field: FilterField::Sigma,
            });
        }
        // `start + M` is checked, not wrapped: a huge `start` is refused, not a panic.
        if M == 0 || start.checked_add(M).is_none_or(|end| end > 15) || !r.iter().all(|v| *v > 0.0)
        {
            return Err(FilterError::OutOfRange {
                field: FilterField::Sigma,
            });
        }
        // x[sel] and P[sel, sel] + R read element by element with `get` (in range by the
        // check above): nalgebra's views would link their own bounds panics.
        let y = SVector::<f64, M>::from_fn(|m, _| {
            z.get(m).copied().unwrap_or(0.0) - self.x.get(start + m).copied().unwrap_or(0.0)
        });
        let s = SMatrix::<f64, M, M>::from_fn(|m, l| {
            let p = self.p.get((start + m, start + l)).copied().unwrap_or(0.0);
            if m == l {
                p + r.get(m).copied().unwrap_or(0.0)
            } else {
                p
            }
        });
        let s_inv = s.try_inverse().ok_or(FilterError::SingularInnovation)?;
        let nis = (y.transpose() * s_inv * y).x;
        if !nis.is_finite() || nis < 0.0 {
            return Err(FilterError::SingularInnovation);
        }
        let threshold = self
            .cfg
            .chi2_gate
            .get(M - 1)
            .copied()
            .unwrap_or(f64::INFINITY);
        if nis > threshold {
            return Ok(Update::Rejected { nis, threshold });
        }
        self.joseph::<M>(start, &s_inv, &y, &r)?;
        Ok(Update::Accepted { nis })
    }

    /// The Joseph update of [`Self::update_block`] once accepted: `K = P Hᵀ S⁻¹`,
    /// `x ← x + K y`, and with `X = (I − KH)P = P − K P[sel, :]`,
    /// `P ← X(I − KH)ᵀ + K R Kᵀ = X − W Kᵀ`, `W = X[:, sel] − K R`, the upper triangle
    /// evaluated and mirrored (P stays exactly symmetric), negative diagonals clamped to 0;
    /// nothing is written unless everything new is finite.
    fn joseph<const M: usize>(
        &mut self,
        start: usize,
        s_inv: &SMatrix<f64, M, M>,
        y: &SVector<f64, M>,
        r: &SVector<f64, M>,
    ) -> Result<(), FilterError> {
        let cols = &self.p.data.0;
        // P[sel, :] (= P[:, sel]ᵀ, P symmetric): row m is column start + m.
        let p_sel: [[f64; 15]; M] =
            core::array::from_fn(|m| cols.get(start + m).copied().unwrap_or([0.0; 15]));
        // P[sel, sel].
        let p_ss: [[f64; M]; M] = core::array::from_fn(|m| {
            core::array::from_fn(|l| {
                p_sel
                    .get(m)
                    .and_then(|row| row.get(start + l))
                    .copied()
                    .unwrap_or(0.0)
            })
        });
        let s_inv: [[f64; M]; M] = core::array::from_fn(|m| {
            core::array::from_fn(|l| s_inv.get((m, l)).copied().unwrap_or(0.0))
        });
        let mut k = [[0.0; M]; 15];
        let mut w = [[0.0; M]; 15];
        for (i, (ki, wi)) in k.iter_mut().zip(w.iter_mut()).enumerate() {
            let p_is: [f64; M] = core::array::from_fn(|m| {
                p_sel
                    .get(m)
                    .and_then(|row| row.get(i))
                    .copied()
                    .unwrap_or(0.0)
            });
            for (m, kim) in ki.iter_mut().enumerate() {
                *kim = p_is.iter().zip(&s_inv).fold(0.0, |s, (pl, sl)| {
                    s + pl * sl.get(m).copied().unwrap_or(0.0)
                });
            }
            for (m, wim) in wi.iter_mut().enumerate() {
                let x_im = p_is.get(m).copied().unwrap_or(0.0)
                    - ki.iter().zip(&p_ss).fold(0.0, |s, (kl, pl)| {
                        s + kl * pl.get(m).copied().unwrap_or(0.0)
                    });
                *wim = x_im - ki.get(m).copied().unwrap_or(0.0) * r.get(m).copied().unwrap_or(0.0);
            }
        }
        let mut finite = 0.0;
        let mut x = [0.0; 15];
        for ((e, xi), ki) in x.iter_mut().zip(self.x.iter()).zip(&k) {
            *e = xi
                + ki.iter()
                    .zip(y.iter())
                    .fold(0.0, |s, (kim, ym)| s + kim * ym);
            finite += *e * 0.0;
        }
        // Upper triangle, column by column: new[j][i] = P(i, j) for i ≤ j.
        let mut new = [[0.0; 15]; 15];
        for (j, (nj, (pj, kj))) in new.iter_mut().zip(cols.iter().zip(&k)).enumerate() {
            let c: [f64; M] = core::array::from_fn(|m| {
                p_sel
                    .get(m)
                    .and_then(|row| row.get(j))
                    .copied()
                    .unwrap_or(0.0)
            });
            for (i, (e, ((pij, ki), wi))) in nj
                .iter_mut()
                .zip(pj.iter().zip(&k).zip(&w))
                .enumerate()
                .take(j + 1)
            {
                let kp = ki.iter().zip(&c).fold(0.0, |s, (a, b)| s + a * b);
                let wk = wi.iter().zip(kj).fold(0.0, |s, (a, b)| s + a * b);
                let mut v = pij - kp - wk;
                if i == j && v < 0.0 {
                    v = 0.0;
                }
                finite += v * 0.0;
                *e = v;
            }
        }
        if finite != 0.0 {
            return Err(FilterError::Diverged);
        }
        for (j, nj) in new.iter().enumerate() {
            for (i, v) in nj.iter().enumerate().take(j + 1) {
                if let Some(e) = self.p.get_mut((i, j)) {
                    *e = *v;
                }
                if let Some(e) = self.p.get_mut((j, i)) {
                    *e = *v;
                }
            }
        }
        if self.cfg.vertical_hold {
            x[VEL + 2] = 0.0;
            x[POS + 2] = 0.0;
        }
        self.x = Vec15::from(x);
        Ok(())
    }
}
