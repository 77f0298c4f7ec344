//! Frame ⇄ bytes: postcard, CRC-32, COBS, delimiter.

use crc::{Crc, CRC_32_ISO_HDLC};
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::cobs::{self, CobsError};
use crate::frame::{Frame, MAX_PAYLOAD_LEN, MAX_WIRE_LEN};

/// CRC-32/ISO-HDLC (the Ethernet/zlib CRC): check value 0xCBF43926.
const CRC32: Crc<u32> = Crc::<u32>::new(&CRC_32_ISO_HDLC);
const CRC_LEN: usize = 4;

/// Why a frame could not be encoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EncodeError {
    /// The postcard payload does not fit [`MAX_PAYLOAD_LEN`] (cannot happen for the
    /// messages defined here; kept typed for future ones).
    PayloadTooLong,
}

/// Why received bytes are not a frame. Each corruption has its own variant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DecodeError {
    /// The COBS body is malformed (a stray zero or a code past the end).
    Cobs,
    /// The body decodes to more than a frame can hold.
    TooLong,
    /// Fewer bytes than a CRC.
    TooShort,
    /// The CRC does not match: `received` on the wire, `computed` over the payload.
    Crc {
        /// CRC carried by the frame.
        received: u32,
        /// CRC of the payload as received.
        computed: u32,
    },
    /// The CRC matched but the payload is not a frame (a format mismatch).
    Payload,
    /// Bytes left over after the frame.
    TrailingBytes,
}

/// A frame that could not be written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WriteError<E> {
    /// Encoding failed.
    Encode(EncodeError),
    /// The writer failed.
    Io(E),
}

/// Encodes `frame` into `out`, delimiter included; returns the bytes to send.
pub fn encode<'a>(frame: &Frame, out: &'a mut [u8; MAX_WIRE_LEN]) -> Result<&'a [u8], EncodeError> {
    encode_any(frame, out, MAX_PAYLOAD_LEN)
}

/// The framing of any message (telemetry or uplink): postcard into at most `max_payload`
/// bytes, CRC-32, COBS into `out`, delimiter.
pub(crate) fn encode_any<'a, T: Serialize>(
    msg: &T,
    out: &'a mut [u8],
    max_payload: usize,
) -> Result<&'a [u8], EncodeError> {
    let mut raw = [0u8; MAX_PAYLOAD_LEN + CRC_LEN];
    let (payload, _) = raw.split_at_mut(max_payload.min(MAX_PAYLOAD_LEN));
    let n = postcard::to_slice(msg, payload)
        .map_err(|_| EncodeError::PayloadTooLong)?
        .len();
    let crc = CRC32.checksum(raw.get(..n).ok_or(EncodeError::PayloadTooLong)?);
    raw.get_mut(n..n + CRC_LEN)
        .ok_or(EncodeError::PayloadTooLong)?
        .copy_from_slice(&crc.to_le_bytes());
    let body = raw.get(..n + CRC_LEN).ok_or(EncodeError::PayloadTooLong)?;
    let len = cobs::encode(body, out).ok_or(EncodeError::PayloadTooLong)?;
    *out.get_mut(len).ok_or(EncodeError::PayloadTooLong)? = 0;
    out.get(..=len).ok_or(EncodeError::PayloadTooLong)
}

/// Encodes `frame` and writes it whole through `w`; returns the bytes written.
pub fn write_frame<W: embedded_io::Write>(
    w: &mut W,
    frame: &Frame,
) -> Result<usize, WriteError<W::Error>> {
    let mut buf = [0u8; MAX_WIRE_LEN];
    let bytes = encode(frame, &mut buf).map_err(WriteError::Encode)?;
    w.write_all(bytes).map_err(WriteError::Io)?;
    Ok(bytes.len())
}

/// Decodes one frame from its COBS body; a trailing 0x00 delimiter is accepted.
pub fn decode(wire: &[u8]) -> Result<Frame, DecodeError> {
    decode_any(wire, MAX_PAYLOAD_LEN)
}

/// The inverse of [`encode_any`]: a body decoding to more than `max_payload` bytes and a
/// CRC is [`DecodeError::TooLong`].
pub(crate) fn decode_any<T: DeserializeOwned>(
    wire: &[u8],
    max_payload: usize,
) -> Result<T, DecodeError> {
    let body = match wire.split_last() {
        Some((0, rest)) => rest,
        _ => wire,
    };
    let mut raw = [0u8; MAX_PAYLOAD_LEN + CRC_LEN];
    let room = raw
        .get_mut(..max_payload.min(MAX_PAYLOAD_LEN) + CRC_LEN)
        .ok_or(DecodeError::TooLong)?;
    let n = cobs::decode(body, room).map_err(|e| match e {
        CobsError::Malformed => DecodeError::Cobs,
        CobsError::Overflow => DecodeError::TooLong,
    })?;
    let data = raw.get(..n).ok_or(DecodeError::TooLong)?;
    if n < CRC_LEN {
        return Err(DecodeError::TooShort);
    }
    let (payload, crc_bytes) = data.split_at(n - CRC_LEN);
    let mut le = [0u8; CRC_LEN];
    le.copy_from_slice(crc_bytes);
    let received = u32::from_le_bytes(le);
    let computed = CRC32.checksum(payload);
    if received != computed {
        return Err(DecodeError::Crc { received, computed });
    }
    let (frame, rest) =
        postcard::take_from_bytes::<T>(payload).map_err(|_| DecodeError::Payload)?;
    if !rest.is_empty() {
        return Err(DecodeError::TrailingBytes);
    }
    Ok(frame)
}
