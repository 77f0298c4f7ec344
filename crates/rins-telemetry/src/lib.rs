//! # rins-telemetry — the firmware's telemetry frames
//!
//! One frame on the wire is
//!
//! ```text
//! COBS( postcard(Frame) ‖ CRC-32/ISO-HDLC(postcard bytes), little-endian ) ‖ 0x00
//! ```
//!
//! - [`Frame`] carries a frame counter and a [`Message`]: a navigation [`Solution`]
//!   (rins-core's own type, so the host decodes exactly what the target computed) or a
//!   [`StatusReport`] of the real-time loop (overruns, driver errors, table mode), or an
//!   [`AlignmentReport`] of the navigator (mode, σ's from the filter, drift and bias
//!   estimates, measurement counters).
//! - The receive side ([`uplink`]) uses the same framing for [`UplinkFrame`]s: the boot
//!   position ([`Uplink::SetPosition`]) and position fixes ([`Uplink::PositionFix`]).
//! - COBS removes every zero byte from the body, so `0x00` delimits frames and a receiver
//!   that joins mid-stream resynchronises at the next zero.
//! - The CRC is over the postcard bytes; a flipped bit gives [`DecodeError::Crc`], not a
//!   wrong number.
//!
//! `#![no_std]`, no allocation: [`encode`] writes into a caller's buffer of
//! [`MAX_WIRE_LEN`] bytes, [`write_frame`] sends it through any `embedded_io::Write`, and
//! [`decode`] / [`FrameSplitter`] take a captured stream apart on the host.
//!
//! [`Solution`]: rins_core::ins::Solution
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing
    )
)]

pub mod cobs;
mod codec;
mod frame;
pub mod imu_log;
mod splitter;
pub mod uplink;

pub use codec::{decode, encode, write_frame, DecodeError, EncodeError, WriteError};
pub use frame::{
    AlignMode, AlignmentCounters, AlignmentReport, Frame, Message, StatusReport, MAX_PAYLOAD_LEN,
    MAX_WIRE_LEN,
};
pub use splitter::FrameSplitter;
pub use uplink::{
    decode_uplink, encode_uplink, Uplink, UplinkError, UplinkFrame, UplinkSplitter,
    MAX_UPLINK_PAYLOAD_LEN, MAX_UPLINK_WIRE_LEN,
};
