//! Attitude increment with coning compensation, docs/physics.md §4.
//!
//! One update consumes N gyro increments Δθ_1 … Δθ_N. The rotation vector of the interval is
//! `φ = Δθ + (Σ_{i<N} k_i Δθ_i) × Δθ_N` (the "cross with the last sample" form of the
//! polynomial-fit algorithms of Lee/Jiang, optimal for classical coning). For N = 2 it is
//! `φ = Δθ + (2/3)·Δθ1 × Δθ2`. N = 1 uses the previous interval:
//! `φ = Δθ_k + (1/12)·Δθ_{k−1} × Δθ_k`.
//!
//! Under classical coning of half-angle α at Ω, with x = Ωh and h = T/N, the residual per
//! interval is α²·(x⁵/30, 3x⁷/280, x⁹/315, 5x¹¹/5544) for N = 2 … 5 (series checked
//! symbolically); for N = 2 that is the drift rate `α²Ω(ΩT)⁴/960` (`tests/coning.rs`).

use crate::Vec3;

/// Most sub-samples one update can take.
pub const MAX_SUBSAMPLES: usize = 5;

/// Weights k_i of the cross-with-last form for N = 2 … 5 (k_1 … k_{N−1}), zero-padded.
/// Each set nulls the series of the classical-coning error up to order x^{2N}.
const WEIGHTS: [[f64; MAX_SUBSAMPLES - 1]; MAX_SUBSAMPLES - 1] = [
    [2.0 / 3.0, 0.0, 0.0, 0.0],
    [9.0 / 20.0, 27.0 / 20.0, 0.0, 0.0],
    [54.0 / 105.0, 92.0 / 105.0, 214.0 / 105.0, 0.0],
    [250.0 / 504.0, 525.0 / 504.0, 650.0 / 504.0, 1375.0 / 504.0],
];

/// Weight of the previous interval in the one-sample form.
const ONE_SAMPLE_WEIGHT: f64 = 1.0 / 12.0;

/// The weighted sum `Σ_{i<N} k_i x_i` that is crossed with the last sample, and the last
/// sample itself. With one sample, the previous interval's total plays the first sample.
///
/// Empty input gives zeros; more than [`MAX_SUBSAMPLES`] samples are not possible through
/// [`super::Subsamples`] and would use only the first five.
#[inline]
pub(crate) fn weighted_and_last(samples: &[Vec3], previous: &Vec3) -> (Vec3, Vec3) {
    match samples.split_last() {
        None => (Vec3::zeros(), Vec3::zeros()),
        Some((last, [])) => (previous * ONE_SAMPLE_WEIGHT, *last),
        Some((last, head)) => {
            let weights = WEIGHTS.get(head.len().wrapping_sub(1)).unwrap_or(&[0.0; 4]);
            let sum = head
                .iter()
                .zip(weights.iter())
                .fold(Vec3::zeros(), |acc, (x, k)| acc + x * *k);
            (sum, *last)
        }
    }
}

/// Rotation vector φ of one update interval (docs/physics.md §4, coning compensation).
///
/// `dtheta_rad` holds the N gyro increments of this interval, `previous_rad` the total Δθ of
/// the previous interval (used only when N = 1).
#[inline]
pub fn coning_rotation_vector(dtheta_rad: &[Vec3], previous_rad: &Vec3) -> Vec3 {
    let total = dtheta_rad.iter().fold(Vec3::zeros(), |a, x| a + x);
    coning_with_total(&total, dtheta_rad, previous_rad)
}

/// [`coning_rotation_vector`] with the total Δθ already summed.
#[inline]
pub(crate) fn coning_with_total(total: &Vec3, dtheta_rad: &[Vec3], previous_rad: &Vec3) -> Vec3 {
    let (weighted, last) = weighted_and_last(dtheta_rad, previous_rad);
    total + weighted.cross(&last)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_sample_form_of_physics_md() {
        let (a, b) = (Vec3::new(1e-3, 2e-3, -1e-3), Vec3::new(-2e-3, 1e-3, 3e-3));
        let phi = coning_rotation_vector(&[a, b], &Vec3::zeros());
        assert!((phi - (a + b + a.cross(&b) * (2.0 / 3.0))).norm() < 1e-19);
    }

    #[test]
    fn one_sample_form_uses_the_previous_interval() {
        let (prev, a) = (Vec3::new(1e-3, 0.0, 0.0), Vec3::new(0.0, 1e-3, 0.0));
        let phi = coning_rotation_vector(&[a], &prev);
        assert!((phi - (a + prev.cross(&a) / 12.0)).norm() < 1e-20);
    }

    #[test]
    fn constant_rate_has_no_coning_term() {
        // Parallel increments commute: φ is their plain sum for every N.
        let w = Vec3::new(0.1, -0.2, 0.3) * 1e-3;
        for n in 1..=MAX_SUBSAMPLES {
            let samples = [w; MAX_SUBSAMPLES];
            let s = samples.get(..n).unwrap_or(&[]);
            let phi = coning_rotation_vector(s, &w);
            assert!((phi - w * n as f64).norm() < 1e-18, "N = {n}");
        }
    }
}
