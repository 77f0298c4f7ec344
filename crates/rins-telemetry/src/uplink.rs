//! What the ground sends the firmware on the UART's receive side, in the same framing as the
//! telemetry (`COBS(postcard(UplinkFrame) ‖ CRC-32) ‖ 0x00`, [`crate::encode`]):
//!
//! - [`Uplink::SetPosition`]: the boot position, taken before the alignment starts (it
//!   replaces the configured one);
//! - [`Uplink::PositionFix`]: a position fix for the navigator's filter (gated there).
//!
//! The decoder ([`decode_uplink`], [`UplinkSplitter`]) refuses every corruption with the
//! same [`DecodeError`] variants as the telemetry's; [`Uplink::validate`] then refuses a
//! well-formed frame whose numbers are not a position ([`UplinkError`]), so nothing
//! non-finite or out of range reaches the navigator.

use serde::{Deserialize, Serialize};

use crate::cobs::max_encoded_len;
use crate::codec::{decode_any, encode_any, DecodeError, EncodeError};

/// Largest postcard payload of an [`UplinkFrame`] (bytes): seq (≤ 5) + tag (1) + 4 f64.
pub const MAX_UPLINK_PAYLOAD_LEN: usize = 48;
/// Largest uplink frame on the wire, delimiter included.
pub const MAX_UPLINK_WIRE_LEN: usize = max_encoded_len(MAX_UPLINK_PAYLOAD_LEN + 4) + 1;

/// One uplink frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct UplinkFrame {
    /// Frame counter of the sender (+1 per frame): a gap is a frame lost on the link.
    pub seq: u32,
    /// The command.
    pub msg: Uplink,
}

/// An uplink command.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Uplink {
    /// The boot position (WGS-84 geodetic): used if it arrives before the alignment starts.
    SetPosition {
        /// Latitude (rad), |L| ≤ 89.9°.
        lat_rad: f64,
        /// Longitude (rad), |λ| ≤ π.
        lon_rad: f64,
        /// Height (m), |h| < 1e5.
        height_m: f64,
    },
    /// A position fix for the filter.
    PositionFix {
        /// Latitude (rad).
        lat_rad: f64,
        /// Longitude (rad).
        lon_rad: f64,
        /// Height (m).
        height_m: f64,
        /// Horizontal σ (m), > 0 and < 1e6.
        sigma_m: f64,
    },
}

/// Why a well-formed uplink command is refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum UplinkError {
    /// A field is NaN or infinite.
    NonFinite,
    /// Latitude beyond ±89.9° (the navigator's limit).
    Latitude,
    /// Longitude beyond ±π.
    Longitude,
    /// |height| ≥ 1e5 m.
    Height,
    /// σ not in (0, 1e6) m.
    Sigma,
}

/// The navigator's latitude limit (rad): 89.9°.
const MAX_ABS_LAT_RAD: f64 = 89.9 * core::f64::consts::PI / 180.0;

impl Uplink {
    /// Checks the numbers (the framing was checked by the decoder).
    pub fn validate(&self) -> Result<(), UplinkError> {
        let (lat, lon, h, sigma) = match *self {
            Self::SetPosition {
                lat_rad,
                lon_rad,
                height_m,
            } => (lat_rad, lon_rad, height_m, None),
            Self::PositionFix {
                lat_rad,
                lon_rad,
                height_m,
                sigma_m,
            } => (lat_rad, lon_rad, height_m, Some(sigma_m)),
        };
        if ![lat, lon, h, sigma.unwrap_or(1.0)]
            .iter()
            .all(|x| x.is_finite())
        {
            return Err(UplinkError::NonFinite);
        }
        if lat.abs() > MAX_ABS_LAT_RAD {
            return Err(UplinkError::Latitude);
        }
        if lon.abs() > core::f64::consts::PI {
            return Err(UplinkError::Longitude);
        }
        if h.abs() >= 1e5 {
            return Err(UplinkError::Height);
        }
        if let Some(s) = sigma {
            if !(s > 0.0 && s < 1e6) {
                return Err(UplinkError::Sigma);
            }
        }
        Ok(())
    }
}

/// Encodes `frame` into `out`, delimiter included (the ground side, and the tests).
pub fn encode_uplink<'a>(
    frame: &UplinkFrame,
    out: &'a mut [u8; MAX_UPLINK_WIRE_LEN],
) -> Result<&'a [u8], EncodeError> {
    encode_any(frame, out, MAX_UPLINK_PAYLOAD_LEN)
}

/// Decodes one uplink frame from its COBS body; a trailing 0x00 delimiter is accepted.
pub fn decode_uplink(wire: &[u8]) -> Result<UplinkFrame, DecodeError> {
    decode_any(wire, MAX_UPLINK_PAYLOAD_LEN)
}

/// Collects received bytes until a delimiter and decodes them (as [`crate::FrameSplitter`]:
/// an over-long body is [`DecodeError::TooLong`] at its delimiter, empty bodies are skipped).
#[derive(Clone, Debug, Default)]
pub struct UplinkSplitter {
    body: crate::splitter::Delimited<MAX_UPLINK_WIRE_LEN>,
}

impl UplinkSplitter {
    /// Takes one received byte; at a delimiter, returns the frame (or why it is not one).
    pub fn push(&mut self, byte: u8) -> Option<Result<UplinkFrame, DecodeError>> {
        self.body
            .push(byte)
            .map(|body| body.and_then(decode_uplink))
    }
}
