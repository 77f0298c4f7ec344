//! Angle wrapping.

use core::f64::consts::{PI, TAU};

/// `x` wrapped to [0, 2π).
#[inline]
pub fn wrap_two_pi(x: f64) -> f64 {
    if (0.0..TAU).contains(&x) {
        return x;
    }
    let w = x - TAU * libm::floor(x / TAU);
    // floor can leave exactly 2π after rounding.
    if w >= TAU {
        0.0
    } else {
        w
    }
}

/// `x` wrapped to [−π, π): the signed shortest angle.
#[inline]
pub fn wrap_pi(x: f64) -> f64 {
    if (-PI..PI).contains(&x) {
        return x;
    }
    wrap_two_pi(x + PI) - PI
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps() {
        assert_eq!(wrap_two_pi(1.0), 1.0);
        assert!((wrap_two_pi(-0.5) - (TAU - 0.5)).abs() < 1e-15);
        assert!((wrap_two_pi(7.0 * TAU + 0.25) - 0.25).abs() < 1e-13);
        assert!((wrap_pi(PI + 0.1) - (-PI + 0.1)).abs() < 1e-15);
        assert!((wrap_pi(-PI - 0.1) - (PI - 0.1)).abs() < 1e-15);
        assert_eq!(wrap_pi(0.3), 0.3);
        assert!(wrap_two_pi(-1e-300) < TAU);
    }
}
