//! Consistent Overhead Byte Stuffing: a body with no zero byte, so `0x00` ends a frame.
//!
//! Each block is a code byte `n` (1…255) followed by `n − 1` non-zero bytes; a code below
//! 255 stands for those bytes and one zero, the implicit zero after the last block is
//! dropped. Overhead: one byte per 254 bytes of input, plus one.

/// Worst-case encoded length of `n` input bytes (without the 0x00 delimiter).
pub const fn max_encoded_len(n: usize) -> usize {
    n + n / 254 + 1
}

/// Why a COBS body does not decode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum CobsError {
    /// A zero byte inside the body, or a code that runs past its end.
    Malformed,
    /// The output buffer is too small.
    Overflow,
}

/// Encodes `input` into `out`; returns the encoded length, or `None` if `out` is too small.
pub fn encode(input: &[u8], out: &mut [u8]) -> Option<usize> {
    let mut code_at = 0usize;
    let mut w = 1usize;
    let mut code = 1u8;
    for &b in input {
        if b == 0 {
            *out.get_mut(code_at)? = code;
            code_at = w;
            w += 1;
            code = 1;
        } else {
            *out.get_mut(w)? = b;
            w += 1;
            code += 1;
            if code == 0xFF {
                *out.get_mut(code_at)? = code;
                code_at = w;
                w += 1;
                code = 1;
            }
        }
    }
    *out.get_mut(code_at)? = code;
    Some(w)
}

/// Decodes a body (without its 0x00 delimiter) into `out`; returns the decoded length.
pub fn decode(input: &[u8], out: &mut [u8]) -> Result<usize, CobsError> {
    let mut r = 0usize;
    let mut w = 0usize;
    while r < input.len() {
        let code = input.get(r).copied().ok_or(CobsError::Malformed)?;
        if code == 0 {
            return Err(CobsError::Malformed);
        }
        r += 1;
        let run = usize::from(code) - 1;
        let block = input.get(r..r + run).ok_or(CobsError::Malformed)?;
        if block.contains(&0) {
            return Err(CobsError::Malformed);
        }
        out.get_mut(w..w + run)
            .ok_or(CobsError::Overflow)?
            .copy_from_slice(block);
        w += run;
        r += run;
        if code != 0xFF && r < input.len() {
            *out.get_mut(w).ok_or(CobsError::Overflow)? = 0;
            w += 1;
        }
    }
    Ok(w)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round_trip(input: &[u8]) {
        let mut enc = [0u8; 1024];
        let n = encode(input, &mut enc).unwrap();
        assert!(n <= max_encoded_len(input.len()));
        assert!(!enc[..n].contains(&0), "{input:?} -> {:?}", &enc[..n]);
        let mut dec = [0u8; 1024];
        let m = decode(&enc[..n], &mut dec).unwrap();
        assert_eq!(&dec[..m], input);
    }

    #[test]
    fn known_vectors() {
        // The classic examples of Cheshire & Baker's paper.
        let mut enc = [0u8; 16];
        let n = encode(&[0x11, 0x22, 0x00, 0x33], &mut enc).unwrap();
        assert_eq!(&enc[..n], &[0x03, 0x11, 0x22, 0x02, 0x33]);
        let n = encode(&[0x00], &mut enc).unwrap();
        assert_eq!(&enc[..n], &[0x01, 0x01]);
        let n = encode(&[], &mut enc).unwrap();
        assert_eq!(&enc[..n], &[0x01]);
    }

    #[test]
    fn round_trips_every_length_and_zero_pattern() {
        let mut buf = [0u8; 600];
        for len in [0, 1, 2, 253, 254, 255, 256, 508, 509, 600] {
            for pattern in 0..4u8 {
                for (i, b) in buf[..len].iter_mut().enumerate() {
                    *b = match pattern {
                        0 => 0,
                        1 => (i % 255) as u8 + 1,
                        2 => (i % 7) as u8,
                        _ => (i * 37 % 256) as u8,
                    };
                }
                round_trip(&buf[..len]);
            }
        }
    }

    #[test]
    fn refuses_malformed_and_small_output() {
        let mut out = [0u8; 8];
        assert_eq!(decode(&[0x05, 0x11], &mut out), Err(CobsError::Malformed));
        assert_eq!(decode(&[0x02, 0x00], &mut out), Err(CobsError::Malformed));
        assert_eq!(decode(&[0x00], &mut out), Err(CobsError::Malformed));
        let mut tiny = [0u8; 1];
        assert_eq!(decode(&[0x03, 1, 2], &mut tiny), Err(CobsError::Overflow));
        assert_eq!(encode(&[1, 2, 3], &mut tiny), None);
    }
}
