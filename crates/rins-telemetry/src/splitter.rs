//! Cutting a byte stream into frames at the 0x00 delimiters.

use crate::codec::{decode, DecodeError};
use crate::frame::{Frame, MAX_WIRE_LEN};

/// Collects the bytes between 0x00 delimiters in a buffer of `N` (the framing of both
/// directions). A body longer than `N` is dropped and reported as [`DecodeError::TooLong`] at
/// its delimiter; empty bodies (two delimiters in a row, or a receiver starting on one) are
/// skipped.
#[derive(Clone, Debug)]
pub(crate) struct Delimited<const N: usize> {
    buf: [u8; N],
    len: usize,
    overflowed: bool,
}

impl<const N: usize> Default for Delimited<N> {
    fn default() -> Self {
        Self {
            buf: [0; N],
            len: 0,
            overflowed: false,
        }
    }
}

impl<const N: usize> Delimited<N> {
    /// Takes one byte; at a delimiter, returns the body collected (or why it is not one).
    pub(crate) fn push(&mut self, byte: u8) -> Option<Result<&[u8], DecodeError>> {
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
        Some(Ok(self.buf.get(..len).unwrap_or(&[])))
    }
}

/// Collects bytes until a delimiter and decodes them (see [`Delimited`] for over-long and
/// empty bodies).
#[derive(Clone, Debug, Default)]
pub struct FrameSplitter {
    body: Delimited<MAX_WIRE_LEN>,
}

impl FrameSplitter {
    /// Takes one byte; at a delimiter, returns the frame (or why it is not one).
    pub fn push(&mut self, byte: u8) -> Option<Result<Frame, DecodeError>> {
        self.body.push(byte).map(|body| body.and_then(decode))
    }
}
