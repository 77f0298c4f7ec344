//! Sine and cosine of the latitude, carried from update to update by angle addition.
//!
//! The update needs sin L and cos L at the mid-interval and at its end. The latitude moves by
//! δ ≤ 1e-6 rad per update for any vehicle, so `sin(L+δ) = sinL·cosδ + cosL·sinδ` with
//! three-term series of sinδ (δ − δ³/6 + δ⁵/120) and cosδ (1 − δ²/2 + δ⁴/24) is exact to
//! rounding (first dropped term δ⁶/720: 1.4e-39 at the 1e-6 rad of an update, 1.4e-21 at the
//! series' 1e-3 rad limit), and the update takes no libm trigonometry.

/// sin and cos of one angle.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SinCos {
    /// sin.
    pub sin: f64,
    /// cos.
    pub cos: f64,
}

impl SinCos {
    /// Both, from libm.
    pub fn of(angle_rad: f64) -> Self {
        Self {
            sin: libm::sin(angle_rad),
            cos: libm::cos(angle_rad),
        }
    }
}

/// Beyond this step the series is not used (it would still be good to 1e-17 at 1e-3).
const SERIES_MAX_STEP_RAD: f64 = 1e-3;

/// sin and cos of `angle + delta_rad`, given those of `angle`.
#[inline]
pub fn rotate_sin_cos(sc: &SinCos, delta_rad: f64) -> SinCos {
    let (sd, cd) = if libm::fabs(delta_rad) < SERIES_MAX_STEP_RAD {
        let d2 = delta_rad * delta_rad;
        (
            delta_rad * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0))),
            1.0 - d2 * 0.5 * (1.0 - d2 * (1.0 / 12.0)),
        )
    } else {
        (libm::sin(delta_rad), libm::cos(delta_rad))
    };
    let (sin, cos) = (sc.sin * cd + sc.cos * sd, sc.cos * cd - sc.sin * sd);
    // cos δ rounds with the same bias every step (it sits next to 1): one Newton step of
    // 1/|(s, c)| keeps the pair on the unit circle (else 4e-17 per step accumulates).
    let k = 1.5 - 0.5 * (sin * sin + cos * cos);
    SinCos {
        sin: sin * k,
        cos: cos * k,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ten_million_small_steps_stay_on_libm() {
        // 1e7 updates (55 h at 50 Hz) of a 300 m/s flight north, δ = 9.4e-7 rad each, then
        // 1e7 back: the exact end is the start. Rounding random-walks as 1e-16·sqrt(n) ≈
        // 5e-13; allow 1e-12. (A latitude summed the same way drifts by ~1e-10: the carried
        // sine and cosine are the more accurate of the two.)
        let mut sc = SinCos::of(0.3);
        for k in 0..20_000_000u32 {
            let d = if k < 10_000_000 { 9.4e-7 } else { -9.4e-7 };
            sc = rotate_sin_cos(&sc, d);
        }
        let exact = SinCos::of(0.3);
        let (es, ec) = ((sc.sin - exact.sin).abs(), (sc.cos - exact.cos).abs());
        assert!(
            es < 1e-12 && ec < 1e-12,
            "{es:e} {ec:e} norm {:e}",
            sc.sin.hypot(sc.cos) - 1.0
        );
    }

    #[test]
    fn large_steps_fall_back_to_libm() {
        let r = rotate_sin_cos(&SinCos::of(0.5), 0.25);
        let exact = SinCos::of(0.75);
        assert!((r.sin - exact.sin).abs() < 1e-15 && (r.cos - exact.cos).abs() < 1e-15);
    }
}
