//! The plain-text lines the QEMU run prints (semihosting) and the host test prints, so a
//! script can compare them: every f64 as the hex of its bits, then in decimal for people.
//!
//! The decimal numbers are written by [`Fixed`] and [`Sci`] with integer arithmetic only:
//! core's float formatting (`{:e}`, `{:.3}` on an f64) is 18 KB of flash and links bounds
//! panics, so the image has none of it (`scripts/panic-check.py`).

use core::fmt::{self, Write};
use rins_core::ins::Solution;

use rins_core::navigator::NavigatorReport;

use super::selfcheck::{AlignErrors, NavErrors};

/// Prefix of the final-solution line.
pub const FINAL_PREFIX: &str = "RINS-FINAL";

/// Writes the final solution: `RINS-FINAL updates=… time_s=… lat_rad=… …`.
pub fn write_final(w: &mut impl Write, sol: &Solution) -> fmt::Result {
    let s = &sol.nav;
    write!(w, "{FINAL_PREFIX} updates={}", sol.updates)?;
    let [q0, q1, q2, q3] = s.q_sn;
    let [ve, vn, vu] = s.v_n_m_per_s;
    let fields = [
        ("time_s", sol.time_s),
        ("lat_rad", s.lat_rad),
        ("lon_rad", s.lon_rad),
        ("height_m", s.height_m),
        ("ve", ve),
        ("vn", vn),
        ("vu", vu),
        ("q0", q0),
        ("q1", q1),
        ("q2", q2),
        ("q3", q3),
        ("table_rad", sol.table_angle_rad),
    ];
    for (name, v) in fields {
        write!(w, " {name}={:016x}", v.to_bits())?;
    }
    Ok(())
}

/// Writes the final solution for people: `RINS-RESULT t=… s lat=…° lon=…° v_enu=(…) m/s
/// yaw=…° pitch=…° roll=…°` (body attitude, docs/physics.md §1).
pub fn write_result(w: &mut impl Write, sol: &Solution) -> fmt::Result {
    let s = &sol.nav;
    let att = sol.attitude_b();
    let deg = 180.0 / core::f64::consts::PI;
    let [ve, vn, vu] = s.v_n_m_per_s;
    write!(
        w,
        "RINS-RESULT t={} s lat={}° lon={}° h={} m v_enu=({}, {}, {}) m/s \
         yaw={}° pitch={}° roll={}°",
        Fixed(sol.time_s, 3),
        Fixed(s.lat_rad * deg, 9),
        Fixed(s.lon_rad * deg, 9),
        Fixed(s.height_m, 3),
        Sci(ve, 3),
        Sci(vn, 3),
        Sci(vu, 3),
        Fixed(att.yaw_rad * deg, 6),
        Fixed(att.pitch_rad * deg, 6),
        Fixed(att.roll_rad * deg, 6)
    )
}

/// Prefix of the end-of-fine-alignment line.
pub const ALIGN_PREFIX: &str = "RINS-ALIGN";

/// Writes the navigator's snapshot at the end of fine alignment, every f64 as its bits:
/// `RINS-ALIGN time_s=… yaw=… pitch=… roll=… sigma_heading=… drift_x=… … bias_z=…`.
pub fn write_align(w: &mut impl Write, r: &NavigatorReport) -> fmt::Result {
    write!(w, "{ALIGN_PREFIX}")?;
    let [dx, dy, dz] = r.drift_s_rad_per_s;
    let [bx, by, bz] = r.bias_s_m_per_s2;
    let fields = [
        ("time_s", r.time_s),
        ("yaw", r.attitude_b.yaw_rad),
        ("pitch", r.attitude_b.pitch_rad),
        ("roll", r.attitude_b.roll_rad),
        ("sigma_heading", r.sigma_heading_rad.unwrap_or(f64::NAN)),
        ("drift_x", dx),
        ("drift_y", dy),
        ("drift_z", dz),
        ("bias_x", bx),
        ("bias_y", by),
        ("bias_z", bz),
    ];
    for (name, v) in fields {
        write!(w, " {name}={:016x}", v.to_bits())?;
    }
    Ok(())
}

/// Writes the alignment errors: `RINS-ALIGN-ERRORS heading_arcsec=… pitch_arcsec=… …`.
pub fn write_align_errors(w: &mut impl Write, a: &AlignErrors) -> fmt::Result {
    write!(
        w,
        "RINS-ALIGN-ERRORS t_s={} heading_arcsec={} pitch_arcsec={} roll_arcsec={} \
         sigma_heading_arcsec={}",
        Fixed(a.time_s, 3),
        Sci(a.heading_arcsec, SIG),
        Sci(a.pitch_arcsec, SIG),
        Sci(a.roll_arcsec, SIG),
        Sci(a.sigma_heading_arcsec, SIG)
    )
}

/// Writes the errors: `RINS-ERRORS position_m=… velocity_m_per_s=… attitude_arcsec=…`.
pub fn write_errors(w: &mut impl Write, e: &NavErrors) -> fmt::Result {
    write!(
        w,
        "RINS-ERRORS position_m={} velocity_m_per_s={} attitude_arcsec={}",
        Sci(e.position_m, SIG),
        Sci(e.velocity_m_per_s, SIG),
        Sci(e.attitude_arcsec, SIG)
    )
}

/// Significant digits of the error figures (the checks' bounds are far coarser).
pub const SIG: u8 = 6;

/// Largest magnitude [`Fixed`] writes with its digits (beyond it, [`Sci`]): 2⁵³, where an
/// f64 stops holding every integer, divided by nothing.
const FIXED_MAX: f64 = 9_007_199_254_740_992.0;

/// An f64 with `digits` (≤ 15) after the point, rounded half away from zero: `-12.500`. A
/// value that rounds to zero is written without its sign (`0.000` for −0.0004), unlike
/// std's `-0.000`.
/// Non-finite values are `NaN`, `inf` and `-inf`; a magnitude whose scaled value passes 2⁵³
/// falls back to [`Sci`]. Integer arithmetic only (see the module doc).
#[derive(Clone, Copy, Debug)]
pub struct Fixed(pub f64, pub u8);

impl fmt::Display for Fixed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Self(v, digits) = *self;
        let digits = digits.min(15);
        let scale = pow10(digits);
        let scaled = libm::round(libm::fabs(v) * scale as f64);
        if !v.is_finite() || scaled >= FIXED_MAX {
            return Sci(v, digits.saturating_add(1)).fmt(f);
        }
        let n = scaled as u64;
        let sign = if v.is_sign_negative() && n != 0 {
            "-"
        } else {
            ""
        };
        if digits == 0 {
            return write!(f, "{sign}{n}");
        }
        // `checked_*`: `scale` is never 0, but the compiler cannot see it.
        write!(
            f,
            "{sign}{}.{:0width$}",
            n.checked_div(scale).unwrap_or(0),
            n.checked_rem(scale).unwrap_or(0),
            width = usize::from(digits)
        )
    }
}

/// An f64 in scientific notation with `sig` (1 … 16) significant digits: `1.23457e-3`,
/// `-4e0`, `0e0`, `NaN`, `inf`, `-inf`. Integer arithmetic on the mantissa (see the module
/// doc); the decimal exponent comes from `log10` and is corrected by one where it is off.
#[derive(Clone, Copy, Debug)]
pub struct Sci(pub f64, pub u8);

impl fmt::Display for Sci {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Self(v, sig) = *self;
        if v.is_nan() {
            return f.write_str("NaN");
        }
        let sign = if v.is_sign_negative() { "-" } else { "" };
        if v.is_infinite() {
            return write!(f, "{sign}inf");
        }
        let a = libm::fabs(v);
        if a == 0.0 {
            return write!(f, "{sign}0e0");
        }
        // Not `clamp`: its bounds assert stays linked (scripts/panic-check.py caught it).
        let sig = match sig {
            0 => 1,
            17.. => 16,
            s => s,
        };
        let top = pow10(sig);
        let mut exp = libm::floor(libm::log10(a)) as i32;
        // Mantissa digits m with 10^(sig−1) ≤ m < 10^sig: m = round(a·10^(sig−1−exp)).
        // a·10^p in two steps where 10^p alone would overflow (|v| below ~1e-292, and the
        // subnormals) or underflow.
        let mantissa = |exp: i32| {
            let p = i32::from(sig) - 1 - exp;
            let scaled = if p > 300 {
                a * 1e300 * libm::pow(10.0, f64::from(p - 300))
            } else if p < -300 {
                a * 1e-300 * libm::pow(10.0, f64::from(p + 300))
            } else {
                a * libm::pow(10.0, f64::from(p))
            };
            libm::round(scaled)
        };
        let mut m = mantissa(exp);
        if m >= top as f64 {
            exp += 1;
            m = mantissa(exp);
        } else if m < (top / 10) as f64 {
            exp -= 1;
            m = mantissa(exp);
        }
        // Rounding up to 10^sig (9.9999… → 10.000…) moves the point once more.
        let mut m = (m as u64).min(top);
        if m == top {
            m = top / 10;
            exp += 1;
        }
        let unit = top / 10;
        let lead = m.checked_div(unit).unwrap_or(0);
        let rest = m.checked_rem(unit).unwrap_or(0);
        // Trailing zeros of the fraction dropped, like Rust's shortest `{:e}`.
        let (mut rest, mut width) = (rest, usize::from(sig.saturating_sub(1)));
        while width > 0 && rest % 10 == 0 {
            rest /= 10;
            width -= 1;
        }
        if width == 0 {
            write!(f, "{sign}{lead}e{exp}")
        } else {
            write!(f, "{sign}{lead}.{rest:0width$}e{exp}")
        }
    }
}

/// 10^n for n ≤ 19 (u64), saturating beyond.
fn pow10(n: u8) -> u64 {
    10u64.saturating_pow(u32::from(n))
}

/// A fixed-capacity line buffer for `core::fmt` (no heap); output past its size is cut.
#[derive(Clone, Debug)]
pub struct Line<const N: usize> {
    buf: [u8; N],
    len: usize,
}

impl<const N: usize> Default for Line<N> {
    fn default() -> Self {
        Self {
            buf: [0; N],
            len: 0,
        }
    }
}

impl<const N: usize> Line<N> {
    /// The text written so far.
    pub fn as_str(&self) -> &str {
        let bytes = self.buf.get(..self.len).unwrap_or(&[]);
        core::str::from_utf8(bytes).unwrap_or("")
    }
}

impl<const N: usize> Write for Line<N> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let room = N - self.len;
        let n = s.len().min(room);
        // Cut on a character boundary so the buffer stays UTF-8.
        let n = (0..=n).rev().find(|&i| s.is_char_boundary(i)).unwrap_or(0);
        if let (Some(dst), Some(src)) = (self.buf.get_mut(self.len..self.len + n), s.get(..n)) {
            dst.copy_from_slice(src.as_bytes());
        }
        self.len += n;
        if n < s.len() {
            Err(fmt::Error)
        } else {
            Ok(())
        }
    }
}
