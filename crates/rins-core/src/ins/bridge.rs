//! Bridging a short sequence gap (documented recovery of [`super::Ins::feed`]).
//!
//! The `n` missing samples are rebuilt from the last integrated one, turned by the table's
//! rotation since it: missing sample j (1 … n) is `R(U, −δ_j)·x_prev` for both Δθ and Δv, with
//! `δ_j = j/(n+1)·wrap(θ_next − θ_prev)` from the encoder (constant table rate over the gap).
//! For a static body on a table at constant rate this is exact: the s-frame increments of
//! constant b-frame rates and forces only rotate about U (docs/physics.md §5), and the table-rate
//! term θ̇·U·t_s is invariant under that rotation. Plain repetition of the next sample would
//! leave the rotating gravity's change: measured 5 cm of Schuler error per bridged sample at
//! 5 °/s on a tilted axis, and 65 m for 50 samples. On a moving body the b-frame change over
//! the gap is held at zero (a zeroth-order hold in b).

use crate::attitude::rodrigues;
use crate::turntable::angle::wrap_pi;
use crate::Vec3;

/// The `j`-th of `n` missing samples (1-based) between `prev` (ending at table angle
/// `angle_prev_rad`) and a sample ending at `angle_next_rad`.
pub(crate) fn bridged(
    axis: &Vec3,
    prev: &(Vec3, Vec3),
    angle_prev_rad: f64,
    angle_next_rad: f64,
    j: u32,
    n: u32,
) -> (Vec3, Vec3) {
    let frac = f64::from(j) / f64::from(n.saturating_add(1));
    let delta = wrap_pi(angle_next_rad - angle_prev_rad) * frac;
    let c = rodrigues(axis, -delta);
    (c * prev.0, c * prev.1)
}
