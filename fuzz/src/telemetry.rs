//! Fuzz body of the telemetry decoder: `rins_telemetry::decode` and `FrameSplitter::push`
//! over arbitrary bytes, plus the same bytes as a postcard payload behind a valid CRC and
//! COBS (so the fuzzer reaches the payload decoder without having to forge a CRC-32).
//!
//! Shared by the cargo-fuzz target `telemetry` and the stable smoke test
//! `crates/rins-telemetry/tests/fuzz_smoke.rs` (included there with `#[path]`).

use rins_telemetry::{cobs, decode, encode, DecodeError, Frame, FrameSplitter};
use rins_telemetry::{MAX_PAYLOAD_LEN, MAX_WIRE_LEN};

const CRC32: crc::Crc<u32> = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC);

/// What one input decoded to (canonical wire bytes of each frame), for the smoke test.
#[derive(Clone, Debug, Default)]
pub struct Outcome {
    /// The input decoded as one frame.
    pub wire: Option<Vec<u8>>,
    /// The input decoded as a postcard payload.
    pub payload: Option<Vec<u8>>,
}

/// The canonical wire form of `f`, delimiter included.
pub fn wire_of(f: &Frame) -> Vec<u8> {
    let mut buf = [0u8; MAX_WIRE_LEN];
    encode(f, &mut buf)
        .expect("a frame that decoded encodes")
        .to_vec()
}

/// Equality of decode results, frames compared by their bytes (NaN fields are legal).
fn same(a: &Result<Frame, DecodeError>, b: &Result<Frame, DecodeError>) -> bool {
    match (a, b) {
        (Ok(x), Ok(y)) => wire_of(x) == wire_of(y),
        (Err(x), Err(y)) => x == y,
        _ => false,
    }
}

/// A decoded frame: its encoding has no zero but the delimiter, decodes back to the same
/// bytes with or without the delimiter, and goes through a splitter whole.
fn check_frame(f: &Frame) -> Vec<u8> {
    let w = wire_of(f);
    let (last, body) = w.split_last().expect("never empty");
    assert_eq!(*last, 0);
    assert!(!body.contains(&0), "COBS body holds a zero: {w:02x?}");
    let again = decode(&w).expect("a re-encoded frame decodes");
    assert_eq!(wire_of(&again), w, "re-encoding is not a fixed point");
    assert!(same(&decode(body), &Ok(again)));
    let mut s = FrameSplitter::default();
    let got: Vec<_> = w.iter().filter_map(|b| s.push(*b)).collect();
    assert_eq!(got.len(), 1);
    assert!(same(&got[0], &Ok(again)));
    w
}

/// The splitter against a model: one result per non-empty run between zeros, `TooLong` for
/// a run longer than a frame, otherwise `decode` of the run; nothing for a trailing run.
fn check_splitter(data: &[u8]) {
    let mut s = FrameSplitter::default();
    let mut got = Vec::new();
    for (i, b) in data.iter().enumerate() {
        if let Some(r) = s.push(*b) {
            assert_eq!(*b, 0, "a result at a non-delimiter byte {i}");
            got.push(r);
        }
    }
    let mut runs: Vec<&[u8]> = data.split(|b| *b == 0).collect();
    runs.pop(); // the bytes after the last delimiter are still being collected
    let want: Vec<_> = runs
        .into_iter()
        .filter(|r| !r.is_empty())
        .map(|r| {
            if r.len() > MAX_WIRE_LEN {
                Err(DecodeError::TooLong)
            } else {
                decode(r)
            }
        })
        .collect();
    assert_eq!(got.len(), want.len(), "results per frame");
    for (g, w) in got.iter().zip(&want) {
        assert!(same(g, w), "splitter {g:?}, decode {w:?}");
    }
}

/// Runs every check on one input; panics on a broken invariant.
pub fn check(data: &[u8]) -> Outcome {
    let mut out = Outcome::default();
    let r = decode(data);
    let body = data.strip_suffix(&[0]).unwrap_or(data);
    if body.len() == data.len() {
        let delimited = [data, &[0]].concat();
        assert!(
            same(&r, &decode(&delimited)),
            "the delimiter changed the result"
        );
    }
    match &r {
        Ok(f) => {
            let w = check_frame(f);
            assert!(data.len() <= MAX_WIRE_LEN);
            // The input is the canonical encoding unless its postcard payload is not
            // canonical (postcard accepts overlong varints); the canonical one is never longer.
            let mut raw = [0u8; MAX_WIRE_LEN];
            let n = cobs::decode(body, &mut raw).expect("it decoded once");
            let payload = &raw[..n - 4];
            let mut canon = [0u8; MAX_PAYLOAD_LEN];
            let c = postcard::to_slice(f, &mut canon).expect("fits");
            assert!(c.len() <= payload.len());
            if c == payload {
                assert_eq!(&w[..w.len() - 1], body, "same payload, different wire");
            }
            out.wire = Some(w);
        }
        Err(DecodeError::Crc { received, computed }) => {
            let mut raw = [0u8; MAX_WIRE_LEN];
            let n = cobs::decode(body, &mut raw).expect("the CRC was reached");
            let (payload, crc) = raw[..n].split_at(n - 4);
            assert_eq!(*computed, CRC32.checksum(payload));
            assert_eq!(received.to_le_bytes(), crc);
            assert_ne!(received, computed);
        }
        Err(_) if body.contains(&0) => {
            assert!(
                matches!(r, Err(DecodeError::Cobs | DecodeError::TooLong)),
                "{r:?}"
            );
        }
        Err(_) => {}
    }
    check_splitter(data);
    // The same bytes as a payload behind a valid CRC: only the payload can be wrong.
    if data.len() <= MAX_PAYLOAD_LEN {
        let mut raw = data.to_vec();
        raw.extend_from_slice(&CRC32.checksum(data).to_le_bytes());
        let mut wire = [0u8; MAX_WIRE_LEN];
        let n = cobs::encode(&raw, &mut wire).expect("a payload of MAX_PAYLOAD_LEN fits");
        let r = decode(&wire[..n]);
        assert!(
            matches!(
                r,
                Ok(_) | Err(DecodeError::Payload | DecodeError::TrailingBytes)
            ),
            "{r:?}"
        );
        if let Ok(f) = &r {
            let mut canon = [0u8; MAX_PAYLOAD_LEN];
            let c = postcard::to_slice(f, &mut canon).expect("fits");
            assert!(
                c.len() <= data.len(),
                "canonical payload longer than the one accepted"
            );
            out.payload = Some(check_frame(f));
        }
        check_splitter(&wire[..=n]);
    }
    out
}
