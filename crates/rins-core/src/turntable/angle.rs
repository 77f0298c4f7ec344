//! Angle wrapping: the one definition of each convention the code uses.
//!
//! - [`wrap_two_pi`]: [0, 2π), table and encoder angles;
//! - [`wrap_pi`]: [−π, π), signed differences of angles (turns, errors, innovations);
//! - [`wrap_lon_rad`]: (−π, π], longitude (180° E is +π, not −π).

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

/// Longitude wrapped to (−π, π] (one turn at most: a longitude is never more than 2π out).
#[inline]
pub fn wrap_lon_rad(lon_rad: f64) -> f64 {
    if lon_rad > PI {
        lon_rad - TAU
    } else if lon_rad <= -PI {
        lon_rad + TAU
    } else {
        lon_rad
    }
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
        assert_eq!(wrap_pi(-PI), -PI);
        assert_eq!(wrap_lon_rad(PI), PI);
        assert_eq!(wrap_lon_rad(-PI), PI);
        assert!((wrap_lon_rad(PI + 0.25) - (-PI + 0.25)).abs() < 1e-15);
        assert_eq!(wrap_lon_rad(1.0), 1.0);
        assert!(wrap_two_pi(-1e-300) < TAU);
    }
}
