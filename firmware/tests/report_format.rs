//! The report lines' decimal numbers, written with integer arithmetic so that the image links
//! no core float formatting (issue 17, items 3 and 6), against std's own formatting.

use rins_firmware::app::report::{Fixed, Sci};

/// A deterministic spread of magnitudes and mantissas (an LCG: no dependency).
fn values() -> impl Iterator<Item = f64> {
    let mut s: u64 = 0x2545_f491_4f6c_dd1d;
    (0..20_000).map(move |_| {
        s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        let mantissa = (s >> 11) as f64 / (1u64 << 53) as f64 + 0.05;
        let exp = ((s >> 3) % 61) as i32 - 30;
        let sign = if s & 1 == 0 { 1.0 } else { -1.0 };
        sign * mantissa * 10f64.powi(exp)
    })
}

#[test]
fn sci_is_within_half_a_unit_of_its_last_digit() {
    for sig in [1u8, 3, 6, 9, 12] {
        for v in values() {
            let got = Sci(v, sig).to_string();
            let back: f64 = got.parse().unwrap_or_else(|e| panic!("{got}: {e}"));
            // One unit of the last digit kept, from std's exact exponent.
            let exp: i32 = format!("{v:e}").split('e').nth(1).unwrap().parse().unwrap();
            let unit = 10f64.powi(exp - i32::from(sig) + 1);
            // Half a unit from the rounding, plus the product a·10^k's own rounding in f64
            // (a few ulp of v, far below 1e-3 of a unit for sig ≤ 12).
            assert!(
                (back - v).abs() <= 0.5 * unit * (1.0 + 1e-3) + 4.0 * f64::EPSILON * v.abs(),
                "Sci({v:e}, {sig}) = {got}"
            );
            let mantissa = got.trim_start_matches('-').split('e').next().unwrap();
            let digits = mantissa.chars().filter(char::is_ascii_digit).count();
            assert!(
                digits <= usize::from(sig),
                "Sci({v:e}, {sig}) = {got}: too many digits"
            );
            assert!(
                !mantissa.starts_with('0'),
                "Sci({v:e}, {sig}) = {got}: not normalised"
            );
        }
    }
}

#[test]
fn sci_matches_std_where_the_decimal_is_exact() {
    let cases: [(f64, u8, &str); 16] = [
        // Where 10^(sig−1−exp) alone overflows: tiny values and the subnormals.
        (1e-305, 6, "1e-305"),
        (1.5e-304, 6, "1.5e-304"),
        (5e-324, 3, "4.94e-324"),
        (f64::MAX, 6, "1.79769e308"),
        (0.0, 6, "0e0"),
        (-0.0, 6, "-0e0"),
        (1.0, 6, "1e0"),
        (-4.0, 3, "-4e0"),
        (1234.5, 6, "1.2345e3"),
        (0.00125, 6, "1.25e-3"),
        (9.9999996, 6, "1e1"),
        (999_999.5, 6, "1e6"),
        (6.02214076e23, 9, "6.02214076e23"),
        (f64::NAN, 6, "NaN"),
        (f64::INFINITY, 6, "inf"),
        (f64::NEG_INFINITY, 6, "-inf"),
    ];
    for (v, sig, want) in cases {
        assert_eq!(Sci(v, sig).to_string(), want, "Sci({v}, {sig})");
        if v.is_finite() && v != 0.0 {
            // The text read back and written again is the same text (a fixed point).
            let back: f64 = want.parse().unwrap();
            assert_eq!(Sci(back, sig).to_string(), want, "Sci of {want} read back");
        }
    }
}

#[test]
fn fixed_matches_std_and_falls_back_to_sci() {
    for digits in [0u8, 1, 3, 6, 9] {
        for v in values().filter(|v| v.abs() < 1e6) {
            let got = Fixed(v, digits).to_string();
            let want = format!("{v:.*}", usize::from(digits));
            // Rounded, not truncated: within half a unit of the last digit of v itself (plus
            // the few ulp of v·10^digits in f64 and of reading the text back).
            let back: f64 = got.parse().unwrap();
            let unit = 10f64.powi(-i32::from(digits));
            assert!(
                (back - v).abs() <= 0.5 * unit + 8.0 * f64::EPSILON * v.abs(),
                "Fixed({v}, {digits}) = {got}, std {want}"
            );
            // And the same digits as std but where the two break a near-tie differently
            // (std rounds the exact binary value): one unit at most.
            let std_back: f64 = want.parse().unwrap();
            assert!(
                (back - std_back).abs() <= unit + 8.0 * f64::EPSILON * v.abs(),
                "Fixed({v}, {digits}) = {got}, std {want}"
            );
        }
    }
    assert_eq!(Fixed(-0.0004, 3).to_string(), "0.000");
    assert_eq!(Fixed(-1.5, 0).to_string(), "-2");
    assert_eq!(Fixed(259_200.0, 3).to_string(), "259200.000");
    assert_eq!(Fixed(39.95, 9).to_string(), "39.950000000");
    // Beyond 2⁵³ after scaling, and non-finite: scientific.
    assert_eq!(Fixed(1e20, 3).to_string(), "1e20");
    assert_eq!(Fixed(f64::NAN, 3).to_string(), "NaN");
    assert_eq!(Fixed(f64::NEG_INFINITY, 3).to_string(), "-inf");
}
