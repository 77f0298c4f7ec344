//! Cutting a byte stream into frames at the 0x00 delimiters.

use crate::codec::{decode, DecodeError};
use crate::frame::{Frame, MAX_WIRE_LEN};

/// Collects bytes until a delimiter and decodes them. A body longer than a frame is
/// dropped and reported as [`DecodeError::TooLong`] at its delimiter; empty bodies (two
/// delimiters in a row, or a receiver starting on one) are skipped.
#[derive(Clone, Debug)]
pub struct FrameSplitter {
    buf: [u8; MAX_WIRE_LEN],
    len: usize,
    overflowed: bool,
}

impl Default for FrameSplitter {
    fn default() -> Self {
        Self {
            buf: [0; MAX_WIRE_LEN],
            len: 0,
            overflowed: false,
        }
    }
}

impl FrameSplitter {
    /// Takes one byte; at a delimiter, returns the frame (or why it is not one).
    pub fn push(&mut self, byte: u8) -> Option<Result<Frame, DecodeError>> {
        if byte != 0 {
            match self.buf.get_mut(self.len) {
                Some(slot) => {
                    *slot = byte;
                    self.len += 1;
                }
                None => self.overflowed = true,
            }
            return None;
        }
        let (len, overflowed) = (self.len, self.overflowed);
        self.len = 0;
        self.overflowed = false;
        if overflowed {
            return Some(Err(DecodeError::TooLong));
        }
        if len == 0 {
            return None;
        }
        Some(decode(self.buf.get(..len).unwrap_or(&[])))
    }
}
