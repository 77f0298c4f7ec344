//! The plain-text lines the QEMU run prints (semihosting) and the host test prints, so a
//! script can compare them: every f64 as the hex of its bits, then in decimal for people.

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
        "RINS-RESULT t={:.3} s lat={:.9}° lon={:.9}° h={:.3} m v_enu=({:.2e}, {:.2e}, {:.2e}) m/s \
         yaw={:.6}° pitch={:.6}° roll={:.6}°",
        sol.time_s,
        s.lat_rad * deg,
        s.lon_rad * deg,
        s.height_m,
        ve,
        vn,
        vu,
        att.yaw_rad * deg,
        att.pitch_rad * deg,
        att.roll_rad * deg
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
        "RINS-ALIGN-ERRORS t_s={} heading_arcsec={:e} pitch_arcsec={:e} roll_arcsec={:e} \
         sigma_heading_arcsec={:e}",
        a.time_s, a.heading_arcsec, a.pitch_arcsec, a.roll_arcsec, a.sigma_heading_arcsec
    )
}

/// Writes the errors: `RINS-ERRORS position_m=… velocity_m_per_s=… attitude_arcsec=…`.
pub fn write_errors(w: &mut impl Write, e: &NavErrors) -> fmt::Result {
    write!(
        w,
        "RINS-ERRORS position_m={:e} velocity_m_per_s={:e} attitude_arcsec={:e}",
        e.position_m, e.velocity_m_per_s, e.attitude_arcsec
    )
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
