//! The plain-text lines the QEMU run prints (semihosting) and the host test prints, so a
//! script can compare them: every f64 as the hex of its bits, then in decimal for people.

use core::fmt::{self, Write};
use rins_core::ins::Solution;

use super::selfcheck::NavErrors;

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
