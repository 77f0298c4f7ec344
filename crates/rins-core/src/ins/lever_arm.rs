//! Size-effect (lever-arm) compensation of the accelerometers (docs/physics.md §5).
//!
//! Accelerometers at r (in s) from the table axis sense, besides the body's specific force,
//! `θ̈·U×r + θ̇²·U×(U×r)`. Over a sample of length t_s that is
//! `Δv_lever = Δθ̇·(U×r) + θ̇²·t_s·U×(U×r)`, removed from Δv before integration. The rate is
//! the encoder's: `θ̇ = wrap(θ_k − θ_{k−1})/t_s`, the mean over the sample; `Δθ̇` is the
//! difference of two such means, so the θ̈ term lags by half a sample. Both terms are exact
//! at constant rate, and the θ̈ term telescopes, so its velocity error is bounded by
//! `|θ̇·U×r|` and vanishes when the table is at rest.

use crate::turntable::angle::wrap_pi;
use crate::Vec3;

/// The velocity increment (m/s) to remove from each of `copies` identical samples of length
/// `dt_s` over which the table turned from `angle0_rad` to `angle1_rad`; `prev_rate` is the
/// mean rate of the sample before and is updated.
pub(crate) fn size_effect_dv(
    axis: &Vec3,
    r_s: &Vec3,
    angle0_rad: f64,
    angle1_rad: f64,
    dt_s: f64,
    copies: u32,
    prev_rate: &mut f64,
) -> Vec3 {
    let n = f64::from(copies.max(1));
    let rate = wrap_pi(angle1_rad - angle0_rad) / (dt_s * n);
    let u_x_r = axis.cross(r_s);
    let dv = u_x_r * ((rate - *prev_rate) / n) + axis.cross(&u_x_r) * (rate * rate * dt_s);
    *prev_rate = rate;
    dv
}
