//! Coarse alignment, docs/physics.md §9: the body attitude `C_b^n` from a short span of IMU
//! data at a known position, before the fine alignment of §10 ([`crate::filter`]).
//!
//! - [`StaticAlign`] (static base): double vector on the averaged specific force and body
//!   rate in b, `f^n = [0, 0, g]`, `ω_ie^n = [0, ω cosL, ω sinL]`.
//! - [`InertialAlign`] (moored, swaying base): the inertial-frame method; the body rates may
//!   swamp ω_ie.
//!
//! **Encoder handling (both).** Each sample comes with the encoder angle at its start and
//! its end. The static aligner turns Δθ_s, Δv_s into b with `C_s^b = R(U, θ_mid)` (θ_mid the
//! mean of the two angles), rescales the components perpendicular to U by
//! `1/sinc(Δθ_table/2)` (the mean of `R(U, θ(t))` over a sample at constant table rate, so
//! the turn is exact for a static body) and removes the table's own rotation
//! `(θ_end − θ_start)·U` from Δθ. The table may therefore turn, continuously or indexing,
//! during the coarse alignment. The inertial aligner integrates the s frame itself and takes
//! the table out with the encoder angles at the start and at the end,
//! `C_b^{ib0}(t) = C_s^b(θ_0)·C_s^{is0}(t)·C_b^s(θ(t))` (see [`inertial_frame`]).
//!
//! **Two gimbals** (`with_outer_axis`, docs/physics.md (6.14), §9.6). On a two-axis table
//! `C_s^b = R(U_o, α)·R(U_i, β)` and each sample comes with both encoder angles at its start
//! and its end (`add_dual`). The static aligner uses (9.11): with both gimbals at constant
//! rates over the sample, `Δθ_s = T·M·ω_ib^b + ∫ω_bs^s dt` and `Δv_s = T·M·f^b`, M the mean
//! of `C_b^s` over the sample and `ω_bs^s = U_i·β̇ + R(U_i, β)ᵀU_o·α̇` the gimbals' own
//! rate; it solves for ω_ib^b and f^b with both means by Gauss–Legendre quadrature. It is
//! exact (to 1e-18) for a static body whether one gimbal turns or both at once, and for one
//! axis it is the rule above. The inertial aligner takes both angles at the end.
//!
//! Accuracy with drift ε and bias ∇ (static, table at rest; §9): level `φ_E = −∇_N/g`,
//! `φ_N = ∇_E/g`, heading `φ_U = φ_N tanL − ε_E/(ω_ie cosL)`, where ∇, ε are the errors
//! averaged in b over the span and then expressed in n; misalignment φ with
//! `C̃ = (I − [φ×])C` (docs/physics.md §1, computed − true).

mod error;
pub mod inertial_frame;
pub mod static_base;

pub use error::{AlignError, AlignField};
pub use inertial_frame::InertialAlign;
pub use static_base::StaticAlign;

use crate::strapdown::update::MAX_ABS_LAT_RAD;
use crate::{Mat3, Vec3};
use serde::{Deserialize, Serialize};

/// Thresholds of the coarse aligners. [`Default`] gives the documented values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct AlignLimits {
    /// Static only: largest RMS of the per-sample body rate about its mean (rad/s).
    /// Default `20·ω_ie` ≈ 1.46e-3 rad/s: far above the per-sample noise of a navigation
    /// gyro at 100 Hz (ARW 0.01 °/√h gives 3e-5 rad/s), far below a ship's sway.
    pub max_rate_rms_rad_per_s: f64,
    /// Static only: largest relative misfit `| |f̄| − g | / g` of the mean specific force.
    /// Default 0.01.
    pub max_gravity_misfit: f64,
    /// Shortest span (s). Default 10 s.
    pub min_time_s: f64,
    /// Fewest samples. Default 100.
    pub min_samples: u32,
}

impl Default for AlignLimits {
    fn default() -> Self {
        Self {
            max_rate_rms_rad_per_s: 20.0 * crate::earth::WGS84_OMEGA_IE_RAD_PER_S,
            max_gravity_misfit: 0.01,
            min_time_s: 10.0,
            min_samples: 100,
        }
    }
}

impl AlignLimits {
    fn validate(&self) -> Result<(), AlignError> {
        let ok = [
            self.max_rate_rms_rad_per_s,
            self.max_gravity_misfit,
            self.min_time_s,
        ]
        .iter()
        .all(|x| x.is_finite() && *x > 0.0);
        if ok {
            Ok(())
        } else {
            Err(AlignError::OutOfRange {
                field: AlignField::Limits,
            })
        }
    }
}

/// Checks the latitude and height common to both aligners.
fn check_position(lat_rad: f64, height_m: f64) -> Result<(), AlignError> {
    if !lat_rad.is_finite() {
        return Err(AlignError::NonFinite {
            field: AlignField::Latitude,
        });
    }
    if libm::fabs(lat_rad) > MAX_ABS_LAT_RAD {
        return Err(AlignError::Latitude { lat_rad });
    }
    if !height_m.is_finite() {
        return Err(AlignError::NonFinite {
            field: AlignField::Height,
        });
    }
    if libm::fabs(height_m) >= 1e5 {
        return Err(AlignError::OutOfRange {
            field: AlignField::Height,
        });
    }
    Ok(())
}

/// The table axis as a unit vector (within 1e-6 of unit length; normalised).
fn check_axis(axis_b: &Vec3) -> Result<Vec3, AlignError> {
    if !axis_b.iter().all(|x| x.is_finite()) {
        return Err(AlignError::NonFinite {
            field: AlignField::TableAxis,
        });
    }
    let n = axis_b.norm();
    if libm::fabs(n - 1.0) > 1e-6 {
        return Err(AlignError::OutOfRange {
            field: AlignField::TableAxis,
        });
    }
    Ok(axis_b / n)
}

/// The outer axis of a two-axis table: a unit vector within 1e-6 (normalised), at least
/// 1e-3 rad from the inner one (the loop's limit, [`crate::ins::InsConfig::validate_outer`]),
/// given to an aligner that holds no sample yet (`samples`).
fn check_outer_axis(inner_b: &Vec3, outer_b: &Vec3, samples: u32) -> Result<Vec3, AlignError> {
    if samples != 0 {
        return Err(AlignError::OutOfRange {
            field: AlignField::OuterAxis,
        });
    }
    let outer = check_axis(outer_b).map_err(|e| match e {
        AlignError::NonFinite { .. } => AlignError::NonFinite {
            field: AlignField::OuterAxis,
        },
        _ => AlignError::OutOfRange {
            field: AlignField::OuterAxis,
        },
    })?;
    if inner_b.cross(&outer).norm() < 1e-3 {
        return Err(AlignError::OutOfRange {
            field: AlignField::OuterAxis,
        });
    }
    Ok(outer)
}

/// One angle fed: refused by an aligner built for two gimbals.
fn check_one_axis(outer_b: &Option<Vec3>) -> Result<(), AlignError> {
    match outer_b {
        None => Ok(()),
        Some(_) => Err(AlignError::TableAxes {
            configured: 2,
            fed: 1,
        }),
    }
}

/// Two angles fed: the outer axis, or refused by an aligner built for one gimbal.
fn two_axes(outer_b: &Option<Vec3>) -> Result<Vec3, AlignError> {
    outer_b.ok_or(AlignError::TableAxes {
        configured: 1,
        fed: 2,
    })
}

/// Checks one two-axis sample: [`check_sample`] on the inner angles, then the outer ones.
fn check_sample_dual(
    dtheta_s_rad: &Vec3,
    dvel_s_m_per_s: &Vec3,
    dt_s: f64,
    start_rad: [f64; 2],
    end_rad: [f64; 2],
) -> Result<(), AlignError> {
    check_sample(dtheta_s_rad, dvel_s_m_per_s, dt_s, start_rad[0], end_rad[0])?;
    if !(start_rad[1].is_finite() && end_rad[1].is_finite()) {
        return Err(AlignError::NonFinite {
            field: AlignField::OuterAngle,
        });
    }
    Ok(())
}

/// `C_s^b = R(U_o, α)·R(U_i, β)` (docs/physics.md (6.14)); `angles_rad = [β, α]`.
fn c_sb_dual(inner_b: &Vec3, outer_b: &Vec3, angles_rad: [f64; 2]) -> Mat3 {
    crate::attitude::rodrigues(outer_b, angles_rad[1])
        * crate::attitude::rodrigues(inner_b, angles_rad[0])
}

/// Checks one sample's increments, period and encoder angles.
fn check_sample(
    dtheta_s_rad: &Vec3,
    dvel_s_m_per_s: &Vec3,
    dt_s: f64,
    angle_start_rad: f64,
    angle_end_rad: f64,
) -> Result<(), AlignError> {
    let nf = |field| Err(AlignError::NonFinite { field });
    if !dtheta_s_rad.iter().all(|x| x.is_finite()) {
        return nf(AlignField::Dtheta);
    }
    if !dvel_s_m_per_s.iter().all(|x| x.is_finite()) {
        return nf(AlignField::Dvel);
    }
    if !dt_s.is_finite() {
        return nf(AlignField::Period);
    }
    if !(angle_start_rad.is_finite() && angle_end_rad.is_finite()) {
        return nf(AlignField::TableAngle);
    }
    if dt_s <= 0.0 || dt_s > 1.0 {
        return Err(AlignError::BadPeriod { dt_s });
    }
    Ok(())
}

/// `sin(x)/x` (series below 1e-2, where its first dropped term x⁶/5040 is < 2e-16).
fn sinc(x: f64) -> f64 {
    let x2 = x * x;
    if x2 < 1e-4 {
        1.0 - x2 * (1.0 / 6.0 - x2 * (1.0 / 120.0))
    } else {
        libm::sin(x) / x
    }
}

/// One sample's increments turned from s into b (see the module doc): returns
/// `(Δθ_b − (θ_end − θ_start)·U, Δv_b)`. Exact for a static body and a constant table rate
/// over the sample: `∫R(U,θ(t))ᵀdt = T·[UUᵀ + sinc(Δ/2)·R(U,θ_mid)ᵀ(I − UUᵀ)]`.
fn to_body(
    axis_b: &Vec3,
    dtheta_s_rad: &Vec3,
    dvel_s_m_per_s: &Vec3,
    angle_start_rad: f64,
    angle_end_rad: f64,
) -> (Vec3, Vec3) {
    // The encoder angle may wrap (the simulator's and most encoders' read [0, 2π)): the turn
    // over one sample is the short way round.
    let turn = crate::turntable::angle::wrap_pi(angle_end_rad - angle_start_rad);
    let c_sb = crate::attitude::rodrigues(axis_b, angle_start_rad + 0.5 * turn);
    let inv_k = 1.0 / sinc(0.5 * turn);
    let unsinc = |w: Vec3| {
        let along = axis_b * axis_b.dot(&w);
        along + (w - along) * inv_k
    };
    (
        unsinc(c_sb * dtheta_s_rad) - axis_b * turn,
        unsinc(c_sb * dvel_s_m_per_s),
    )
}

/// The largest |a| + |b| (rad) of both gimbals' turns over one sample that
/// [`to_body_dual`] takes: 0.5 rad is 50 rad/s at 100 Hz, far beyond any table, and keeps the
/// quadrature within 1e-8.
pub const MAX_TURN_PER_SAMPLE_RAD: f64 = 0.5;

/// One two-axis sample's increments turned from s into b (module doc, (9.11)). With the
/// gimbals at constant rates over the sample, β = β_A + b·τ and α = α_A + a·τ (τ ∈ [0, 1],
/// `b`, `a` each turn the short way round), a static body senses
/// `Δθ_s = T·M·ω_ib^b + g` and `Δv_s = T·M·f^b`, with `M` the mean of `C_b^s(τ)` and
/// `g = ∫ω_bs^s dt = U_i·b + a·mean(R(U_i, β(τ))ᵀ)·U_o` the gimbals' own turn. Both means
/// are taken by 3-point Gauss–Legendre: the integrands are trigonometric in τ with
/// frequency at most |a| + |b|, and the rule's error on [0, 1] is `f⁽⁶⁾/2016000`, so at most
/// `(|a| + |b|)⁶/2016000` relative: 1e-21 at 10 °/s per gimbal and 100 Hz, 1e-8 at the
/// [`MAX_TURN_PER_SAMPLE_RAD`] refused beyond. Returns `(M⁻¹(Δθ_s − g), M⁻¹Δv_s)`; `None`
/// beyond that turn (or if M were singular, which it is not there: M is within
/// (|a| + |b|)²/24 of a rotation).
fn to_body_dual(
    inner_b: &Vec3,
    outer_b: &Vec3,
    start_rad: [f64; 2],
    end_rad: [f64; 2],
    dtheta_s_rad: &Vec3,
    dvel_s_m_per_s: &Vec3,
) -> Option<(Vec3, Vec3)> {
    use crate::attitude::rodrigues;
    use crate::turntable::angle::wrap_pi;
    // The 3-point rule on [0, 1]: nodes 1/2 ∓ √15/10 and 1/2, weights 5/18, 8/18, 5/18.
    const NODES: [f64; 3] = [0.112_701_665_379_258_31, 0.5, 0.887_298_334_620_741_7];
    const WEIGHTS: [f64; 3] = [5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0];
    let b = wrap_pi(end_rad[0] - start_rad[0]);
    let a = wrap_pi(end_rad[1] - start_rad[1]);
    if libm::fabs(a) + libm::fabs(b) > MAX_TURN_PER_SAMPLE_RAD {
        return None;
    }
    let mut m_bs = Mat3::zeros();
    let mut r_i_mean = Mat3::zeros();
    for (tau, w) in NODES.iter().zip(WEIGHTS) {
        let r_i = rodrigues(inner_b, start_rad[0] + b * tau);
        let r_o = rodrigues(outer_b, start_rad[1] + a * tau);
        m_bs += (r_o * r_i).transpose() * w;
        r_i_mean += r_i.transpose() * w;
    }
    let g = inner_b * b + r_i_mean * outer_b * a;
    let m_inv = m_bs.try_inverse()?;
    Some((m_inv * (dtheta_s_rad - g), m_inv * dvel_s_m_per_s))
}

/// Double vector (TRIAD): the rotation `C` with `C·b1 ∥ a1` exactly and `C·b2` in the plane
/// of a1 and a2, built from the orthonormal triads (v1, v1×v2, (v1×v2)×v1) of both pairs,
/// `C = [triad(a)]·[triad(b)]ᵀ`, then orthonormalised. `Degenerate` when either pair is
/// parallel within 1e-12 rad.
fn double_vector(a1: &Vec3, a2: &Vec3, b1: &Vec3, b2: &Vec3) -> Result<Mat3, AlignError> {
    let triad = |v1: &Vec3, v2: &Vec3| -> Result<Mat3, AlignError> {
        let n1 = v1.norm();
        let x = v1.cross(v2);
        let nx = x.norm();
        let n2 = v2.norm();
        if !(n1 > 0.0 && n2 > 0.0 && nx > 1e-12 * n1 * n2 && nx.is_finite()) {
            return Err(AlignError::Degenerate);
        }
        let e1 = v1 / n1;
        let e2 = x / nx;
        let e3 = e2.cross(&e1);
        Ok(Mat3::from_columns(&[e1, e2, e3]))
    };
    let c = triad(a1, a2)? * triad(b1, b2)?.transpose();
    Ok(orthonormalise(&c))
}

/// Two steps of `C ← 1.5·C − 0.5·C·Cᵀ·C` (quadratic convergence to the nearest rotation).
pub(crate) fn orthonormalise(c: &Mat3) -> Mat3 {
    let mut m = *c;
    for _ in 0..2 {
        m = m * 1.5 - m * m.transpose() * m * 0.5;
    }
    m
}
