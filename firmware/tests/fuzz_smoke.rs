//! Bounded, deterministic "smoke fuzz" of the IMU driver's burst-frame decoder for CI
//! (issue 6 §3): the body of the cargo-fuzz target `imu_frame` (fuzz/src/imu.rs, which
//! checks every answer against a model of the frame) over valid streams of frames and a few
//! thousand mutants of them. The long runs are `cargo +nightly fuzz run imu_frame`
//! (fuzz/README.md).
#![allow(missing_docs)]

#[path = "../../fuzz/src/imu.rs"]
mod imu;
#[path = "../../fuzz/src/mutate.rs"]
mod mutate;

use rins_firmware::drivers::imu::{encode_burst, regs};

const DT: [i32; 3] = [1 << 20, -3, 123_456];
const DV: [i32; 3] = [-(1 << 24), 7, 365_000_000];

/// A stream: rate, WHO_AM_I answer, then (control byte, frame) records.
fn stream(rate: u16, id: u8, frames: &[(u8, [u8; regs::BURST_LEN])]) -> Vec<u8> {
    let mut v = rate.to_be_bytes().to_vec();
    v.push(id);
    for (ctl, f) in frames {
        v.push(*ctl);
        v.extend_from_slice(f);
    }
    v
}

/// Valid frames: counter wrap-around and gaps, clean and faulty status words, extremes.
fn frames() -> Vec<[u8; regs::BURST_LEN]> {
    use regs::status::{GYRO_FAULT, SATURATED, STALE};
    vec![
        encode_burst(0xFFFE, 0, DT, DV),
        encode_burst(0xFFFF, 0, DT, DV),
        encode_burst(0x0001, 0, [i32::MAX; 3], [i32::MIN; 3]),
        encode_burst(0x0002, SATURATED, DT, DV),
        encode_burst(0x0003, 1 << 3, [0; 3], [0; 3]),
        encode_burst(0x0004, GYRO_FAULT | STALE, DT, DV),
        encode_burst(0x8004, 0, [-1; 3], [1; 3]),
    ]
}

fn seeds() -> Vec<Vec<u8>> {
    let clean: Vec<_> = frames().into_iter().map(|f| (0u8, f)).collect();
    let mut mixed = clean.clone();
    mixed[1].0 = 2; // a bus error
    mixed[2].1[5] ^= 0x40; // a CRC error
    vec![
        stream(200, regs::WHO_AM_I_VALUE, &clean),
        stream(2000, regs::WHO_AM_I_VALUE, &mixed),
        stream(8, regs::WHO_AM_I_VALUE, &clean[..3]),
        stream(300, regs::WHO_AM_I_VALUE, &clean[..2]),
        stream(1000, 0x3C, &clean[2..]),
        stream(0, 0, &clean[..1]),
    ]
}

#[test]
fn driver_matches_the_model_on_mutants() {
    let t0 = std::time::Instant::now();
    let s = seeds();
    let first = imu::check(&s[0]);
    assert_eq!((first.ok, first.fault, first.crc), (5, 2, 0));
    assert!(first.init_ok);
    let mut total = imu::Counts::default();
    let mut n = 0;
    for m in mutate::mutants(&s, 20_000, 0x1A0_0001) {
        let c = imu::check(&m);
        total.ok += c.ok;
        total.crc += c.crc;
        total.fault += c.fault;
        total.bus += c.bus;
        total.init_ok |= c.init_ok;
        n += 1;
    }
    // Every outcome is exercised.
    assert!(
        total.ok > 0 && total.crc > 0 && total.fault > 0 && total.bus > 0,
        "{total:?}"
    );
    eprintln!("{n} inputs: {total:?} in {:?}", t0.elapsed());
}

#[test]
fn one_to_three_bit_errors_never_decode() {
    // CRC-16/IBM-3740 has Hamming distance 4 at 240 bits: every 1…3 bit error is detected,
    // whatever the bits. Exhaustive for one and two bits, random for three.
    let mut rng = mutate::Rng::new(0x1A0_0002);
    for f in frames() {
        let bits = 8 * regs::BURST_LEN;
        let mut flips: Vec<Vec<usize>> = (0..bits).map(|a| vec![a]).collect();
        for a in 0..bits {
            for b in a + 1..bits {
                flips.push(vec![a, b]);
            }
        }
        for _ in 0..2000 {
            let (a, b, c) = (rng.below(bits), rng.below(bits), rng.below(bits));
            if a != b && b != c && a != c {
                flips.push(vec![a, b, c]);
            }
        }
        for flip in flips {
            let mut m = f;
            for bit in &flip {
                m[bit / 8] ^= 1 << (bit % 8);
            }
            let c = imu::check(&stream(200, regs::WHO_AM_I_VALUE, &[(0, m)]));
            assert_eq!(
                (c.ok, c.fault, c.crc),
                (0, 0, 1),
                "bits {flip:?} of {f:02x?}"
            );
        }
    }
}
