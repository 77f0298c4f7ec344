//! Bounded, deterministic "smoke fuzz" of the uplink decoder for CI: the body of the
//! cargo-fuzz target `uplink` (fuzz/src/uplink.rs) over valid frames and a few thousand
//! mutants of them. The long runs are `cargo +nightly fuzz run uplink` (fuzz/README.md).
#![allow(missing_docs)]

#[path = "../../../fuzz/src/mutate.rs"]
mod mutate;
#[path = "../../../fuzz/src/uplink.rs"]
mod uplink;

use rins_telemetry::{
    decode_uplink, Uplink, UplinkError, UplinkFrame, UplinkSplitter, MAX_UPLINK_PAYLOAD_LEN,
};

/// Frames of both commands, valid and each refusal, short and long varints.
fn frames() -> Vec<UplinkFrame> {
    let (lat, lon) = (39.9461f64.to_radians(), 140f64.to_radians());
    let msgs = [
        Uplink::SetPosition {
            lat_rad: lat,
            lon_rad: lon,
            height_m: 12.5,
        },
        Uplink::PositionFix {
            lat_rad: lat,
            lon_rad: lon,
            height_m: 0.0,
            sigma_m: 5.0,
        },
        Uplink::PositionFix {
            lat_rad: lat,
            lon_rad: lon,
            height_m: 0.0,
            sigma_m: 0.0,
        },
        Uplink::SetPosition {
            lat_rad: 1.6,
            lon_rad: lon,
            height_m: 0.0,
        },
        Uplink::SetPosition {
            lat_rad: f64::NAN,
            lon_rad: lon,
            height_m: 0.0,
        },
    ];
    [0u32, 1, 128, u32::MAX]
        .into_iter()
        .zip(msgs.iter().cycle())
        .chain(msgs.iter().enumerate().map(|(i, m)| (i as u32 + 5, m)))
        .map(|(seq, msg)| UplinkFrame { seq, msg: *msg })
        .collect()
}

#[test]
fn uplink_decoder_survives_mutants_and_never_accepts_a_corrupted_frame() {
    let frames = frames();
    let wires: Vec<Vec<u8>> = frames.iter().map(uplink::wire_of).collect();
    let payloads: Vec<Vec<u8>> = frames
        .iter()
        .map(|f| {
            let mut buf = [0u8; MAX_UPLINK_PAYLOAD_LEN];
            postcard::to_slice(f, &mut buf).expect("fits").to_vec()
        })
        .collect();
    for (w, p) in wires.iter().zip(&payloads) {
        assert_eq!(uplink::check(w).wire.map(|x| x.0).as_ref(), Some(w));
        assert_eq!(uplink::check(p).payload.map(|x| x.0).as_ref(), Some(w));
    }
    let (mut wire_ok, mut payload_ok, mut valid, mut n) = (0, 0, 0, 0);
    for (pool, seed) in [(&wires, 0x0B1E_0001), (&payloads, 0x0B1E_0002)] {
        for m in mutate::mutants(pool, 10_000, seed) {
            let out = uplink::check(&m);
            if let Some((w, v)) = &out.wire {
                // A different frame would need a CRC-32 collision (none with these seeds).
                assert!(
                    wires.contains(w),
                    "a mutant decoded to a new frame: {m:02x?}"
                );
                wire_ok += 1;
                valid += usize::from(v.is_ok());
            }
            if let Some((_, v)) = &out.payload {
                payload_ok += 1;
                valid += usize::from(v.is_ok());
            }
            n += 1;
        }
    }
    assert!(
        wire_ok >= wires.len() && payload_ok > payloads.len() && valid > 0,
        "{wire_ok} {payload_ok} {valid}"
    );
    eprintln!("{n} inputs, {wire_ok} decoded as frames, {payload_ok} as payloads, {valid} valid");
}

#[test]
fn single_bit_flips_are_always_caught() {
    for w in frames().iter().map(uplink::wire_of) {
        for bit in 0..8 * (w.len() - 1) {
            let mut m = w.clone();
            m[bit / 8] ^= 1 << (bit % 8);
            assert!(uplink::check(&m).wire.is_none(), "bit {bit} of {w:02x?}");
        }
    }
}

#[test]
fn each_refusal_has_its_own_error_and_a_stream_splits() {
    let f = frames();
    let v: Vec<_> = f.iter().take(5).map(|f| f.msg.validate()).collect();
    assert_eq!(
        v,
        [
            Ok(()),
            Ok(()),
            Err(UplinkError::Sigma),
            Err(UplinkError::Latitude),
            Ok(()), // the second list starts again with the first command
        ]
    );
    assert_eq!(f[6].msg.validate(), Err(UplinkError::Sigma));
    assert_eq!(f[7].msg.validate(), Err(UplinkError::Latitude));
    assert_eq!(f[8].msg.validate(), Err(UplinkError::NonFinite));
    let stream: Vec<u8> = f.iter().flat_map(uplink::wire_of).collect();
    let mut s = UplinkSplitter::default();
    let got: Vec<_> = stream.iter().filter_map(|b| s.push(*b)).collect();
    assert_eq!(got.len(), f.len());
    for (g, want) in got.iter().zip(&f) {
        assert_eq!(
            uplink::wire_of(g.as_ref().expect("decodes")),
            uplink::wire_of(want)
        );
    }
    assert!(decode_uplink(&[]).is_err());
}
