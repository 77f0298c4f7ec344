//! The warm-restart checkpoint store (`app::checkpoint`) on the host: round trip,
//! alternation, torn writes, single-bit damage, arbitrary RAM, version and configuration
//! mismatches, sequence wrap, and the plant record.
#![allow(missing_docs)]

use rins_firmware::app::checkpoint::{
    fingerprint_of, seq_newer, CheckpointError, PlantRecord, PlantState, Refusal, Slot, SlotState,
    Slots, CHECKPOINT_PAYLOAD_BYTES, FORMAT_VERSION, SLOT_MAGIC,
};

/// A small capacity keeps the exhaustive bit-flip test quick; one test uses the target's.
const N: usize = 64;
const FP: u32 = 0xC0F1_6001;

fn payload(tag: u8, len: usize) -> Vec<u8> {
    (0..len)
        .map(|i| tag.wrapping_mul(31).wrapping_add(i as u8))
        .collect()
}

/// Deterministic xorshift64* filler.
struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
}

fn random_slot<const M: usize>(rng: &mut XorShift) -> Slot<M> {
    let mut s = Slot::<M>::zeroed();
    s.magic = rng.next() as u32;
    s.version = rng.next() as u32;
    s.seq = rng.next() as u32;
    s.fingerprint = rng.next() as u32;
    s.len = rng.next() as u32;
    s.crc = rng.next() as u32;
    for b in s.payload.iter_mut() {
        *b = rng.next() as u8;
    }
    s
}

/// Every bit of a slot that the CRC covers, as (field, bit) flips applied in place.
fn flip(s: &mut Slot<N>, bit: usize) {
    let header = 6 * 32;
    if bit < header {
        let (w, b) = (bit / 32, bit % 32);
        let f = match w {
            0 => &mut s.magic,
            1 => &mut s.version,
            2 => &mut s.seq,
            3 => &mut s.fingerprint,
            4 => &mut s.len,
            _ => &mut s.crc,
        };
        *f ^= 1 << b;
    } else {
        let p = bit - header;
        s.payload[p / 8] ^= 1 << (p % 8);
    }
}
const SLOT_BITS: usize = 6 * 32 + N * 8;

#[test]
fn zeroed_is_empty_and_sizes() {
    let s = Slots::<N>::zeroed();
    assert_eq!(s.latest(FP), Err(Refusal::Empty));
    assert_eq!(s.inspect(FP), [SlotState::Refused(Refusal::Empty); 2]);
    assert_eq!(std::mem::size_of::<Slot<N>>(), 24 + N);
    assert_eq!(
        std::mem::size_of::<Slots<CHECKPOINT_PAYLOAD_BYTES>>(),
        2 * (24 + CHECKPOINT_PAYLOAD_BYTES)
    );
    assert_eq!(std::mem::align_of::<Slots<CHECKPOINT_PAYLOAD_BYTES>>(), 4);
    assert_eq!(std::mem::size_of::<PlantRecord>(), 72);
    assert_eq!(PlantRecord::zeroed().load(), Err(Refusal::Empty));
}

#[test]
fn round_trip_at_target_capacity() {
    let mut s = Box::new(Slots::<CHECKPOINT_PAYLOAD_BYTES>::zeroed());
    for len in [0, 1, 17, 4096, CHECKPOINT_PAYLOAD_BYTES] {
        let p = payload(len as u8, len);
        let seq = s.write(FP, &p).unwrap();
        let l = s.latest(FP).unwrap();
        assert_eq!(l.seq, seq);
        assert_eq!(l.payload, &p[..]);
        assert_eq!(l.skipped, None);
    }
    let big = vec![0u8; CHECKPOINT_PAYLOAD_BYTES + 1];
    assert_eq!(
        s.write(FP, &big),
        Err(CheckpointError::TooLarge {
            len: CHECKPOINT_PAYLOAD_BYTES + 1,
            capacity: CHECKPOINT_PAYLOAD_BYTES
        })
    );
    // A refused write leaves the store as it was.
    assert_eq!(
        s.latest(FP).unwrap().payload.len(),
        CHECKPOINT_PAYLOAD_BYTES
    );
}

#[test]
fn writes_alternate_and_keep_the_previous_copy() {
    let mut s = Slots::<N>::zeroed();
    let mut expect_slot = 0u8;
    for i in 0..10u32 {
        let p = payload(i as u8, (i as usize * 7) % (N + 1));
        let seq = s.write(FP, &p).unwrap();
        assert_eq!(seq, i + 1);
        let l = s.latest(FP).unwrap();
        assert_eq!((l.seq, l.slot, l.payload), (seq, expect_slot, &p[..]));
        if i > 0 {
            // The other slot holds the previous copy, valid and one older.
            let other = s.inspect(FP)[usize::from(1 - expect_slot)];
            assert_eq!(
                other,
                SlotState::Valid {
                    seq: seq - 1,
                    len: ((i as usize - 1) * 7 % (N + 1)) as u32
                }
            );
        }
        expect_slot = 1 - expect_slot;
    }
}

#[test]
fn torn_write_leaves_the_previous_copy() {
    let mut s = Slots::<N>::zeroed();
    let old = payload(1, 40);
    s.write(FP, &old).unwrap();
    s.write(FP, &payload(2, 50)).unwrap();
    let before = s; // newest = seq 2 in slot 1; slot 0 holds seq 1, the next target
    let new = payload(3, 30);
    let mut after = s;
    assert_eq!(after.write(FP, &new).unwrap(), 3);
    assert_eq!(after.latest(FP).unwrap().slot, 0);

    // The write's store order: CRC poisoned (!final), header, payload, final CRC. Stop it
    // after every prefix of the header and payload stores.
    let (b, a) = (before.slots[0], after.slots[0]);
    let poisoned = !a.crc;
    // stop = 0..=5: that many header fields stored; 5 + k: and k payload bytes.
    for stop in 0..=(5 + N) {
        let mut t = before;
        let w = &mut t.slots[0];
        w.crc = poisoned;
        let fields = stop.min(5);
        if fields > 0 {
            w.magic = a.magic;
        }
        if fields > 1 {
            w.version = a.version;
        }
        if fields > 2 {
            w.seq = a.seq;
        }
        if fields > 3 {
            w.fingerprint = a.fingerprint;
        }
        if fields > 4 {
            w.len = a.len;
        }
        let bytes = stop.saturating_sub(5);
        w.payload[..bytes].copy_from_slice(&a.payload[..bytes]);
        w.payload[bytes..].copy_from_slice(&b.payload[bytes..]);
        let l = t.latest(FP).unwrap();
        assert_eq!((l.seq, l.slot, l.payload), (2, 1, &payload(2, 50)[..]));
        assert_eq!(l.skipped, Some(Refusal::Corrupt), "stop {stop}");
        // The next write goes to the torn slot again and recovers.
        let mut r = t;
        assert_eq!(r.write(FP, &new).unwrap(), 3);
        assert_eq!(r, after);
    }
    // Torn at the very end (everything but the final CRC): still the old copy.
    let mut t = after;
    t.slots[0].crc = poisoned;
    assert_eq!(t.latest(FP).unwrap().seq, 2);
}

#[test]
fn every_single_bit_flip_is_detected_and_the_other_slot_used() {
    let mut s = Slots::<N>::zeroed();
    s.write(FP, &payload(7, 33)).unwrap(); // seq 1, slot 0
    s.write(FP, &payload(8, N)).unwrap(); // seq 2, slot 1
    for victim in 0..2usize {
        for bit in 0..SLOT_BITS {
            let mut t = s;
            flip(&mut t.slots[victim], bit);
            let l = t.latest(FP).unwrap();
            let survivor = 1 - victim;
            assert_eq!(usize::from(l.slot), survivor, "slot {victim} bit {bit}");
            assert_eq!(l.seq, survivor as u32 + 1);
            // A damaged magic word reads as an empty slot (not reported), a damaged version
            // as another version, anything else as corruption.
            let expect = match bit {
                0..32 => None,
                32..64 => Some(Refusal::Version {
                    found: FORMAT_VERSION ^ (1 << (bit - 32)),
                }),
                _ => Some(Refusal::Corrupt),
            };
            assert_eq!(l.skipped, expect, "slot {victim} bit {bit}");
        }
    }
}

#[test]
fn flips_by_field_give_the_expected_refusal() {
    let mut s = Slots::<N>::zeroed();
    s.write(FP, &payload(9, 20)).unwrap();
    let base = s.slots[0];
    let check = |t: Slot<N>| {
        Slots {
            slots: [t, Slot::zeroed()],
        }
        .latest(FP)
        .map(|l| l.seq)
    };
    let mut t = base;
    t.magic ^= 1;
    assert_eq!(check(t), Err(Refusal::Empty));
    let mut t = base;
    t.version ^= 4;
    assert_eq!(
        check(t),
        Err(Refusal::Version {
            found: FORMAT_VERSION ^ 4
        })
    );
    let mut t = base;
    t.len = N as u32 + 1;
    assert_eq!(check(t), Err(Refusal::Corrupt));
    t.len = u32::MAX;
    assert_eq!(check(t), Err(Refusal::Corrupt));
    let mut t = base;
    t.payload[N - 1] ^= 0x80; // beyond len, still covered by the CRC
    assert_eq!(check(t), Err(Refusal::Corrupt));
    let mut t = base;
    t.crc ^= 1 << 31;
    assert_eq!(check(t), Err(Refusal::Corrupt));
}

#[test]
fn both_bad_is_corrupt() {
    let mut s = Slots::<N>::zeroed();
    s.write(FP, &payload(1, 10)).unwrap();
    s.write(FP, &payload(2, 10)).unwrap();
    let mut t = s;
    t.slots[0].payload[3] ^= 1;
    t.slots[1].seq ^= 1 << 17;
    assert_eq!(t.latest(FP), Err(Refusal::Corrupt));
    // One corrupt, the other never written: still Corrupt (there was a magic word).
    let mut t = s;
    t.slots[0].crc ^= 1;
    t.slots[1] = Slot::zeroed();
    assert_eq!(t.latest(FP), Err(Refusal::Corrupt));
    // A write after that starts over at seq 1 in slot 0 and is accepted.
    assert_eq!(t.write(FP, &payload(5, 5)).unwrap(), 1);
    assert_eq!(t.latest(FP).unwrap().payload, &payload(5, 5)[..]);
}

#[test]
fn arbitrary_ram_is_never_accepted_and_never_panics() {
    for seed in 1..=4000u64 {
        let mut rng = XorShift(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
        let mut s = Slots::<N> {
            slots: [random_slot(&mut rng), random_slot(&mut rng)],
        };
        // Half the time, plant the magic (and the version) so the length and CRC checks run.
        if seed % 2 == 0 {
            for sl in &mut s.slots {
                sl.magic = SLOT_MAGIC;
                if seed % 4 == 0 {
                    sl.version = FORMAT_VERSION;
                }
                if seed % 8 == 0 {
                    sl.len %= N as u32 + 1;
                }
            }
        }
        let verdict = s.latest(FP);
        match verdict {
            Err(Refusal::Empty) | Err(Refusal::Corrupt) | Err(Refusal::Version { .. }) => {}
            other => panic!("seed {seed}: {other:?}"),
        }
        if seed % 4 == 0 {
            assert_eq!(verdict, Err(Refusal::Corrupt), "seed {seed}");
        }
        // And writing over garbage works.
        let p = payload(seed as u8, (seed as usize) % (N + 1));
        let seq = s.write(FP, &p).unwrap();
        assert_eq!(seq, 1);
        assert_eq!(s.latest(FP).unwrap().payload, &p[..]);
    }
    // The target's capacity, a few seeds (also exercises lengths far beyond N).
    for seed in 1..=20u64 {
        let mut rng = XorShift(seed | 1);
        let mut s = Box::new(Slots::<CHECKPOINT_PAYLOAD_BYTES> {
            slots: [random_slot(&mut rng), random_slot(&mut rng)],
        });
        s.slots[0].magic = SLOT_MAGIC;
        s.slots[0].version = FORMAT_VERSION;
        assert_eq!(s.latest(FP), Err(Refusal::Corrupt));
    }
}

#[test]
fn version_and_fingerprint_mismatch() {
    let mut s = Slots::<N>::zeroed();
    s.write(FP, &payload(1, 12)).unwrap();
    // Another configuration reads it.
    assert_eq!(s.latest(FP + 1), Err(Refusal::Foreign { fingerprint: FP }));
    assert_eq!(
        s.inspect(FP + 1)[0],
        SlotState::Refused(Refusal::Foreign { fingerprint: FP })
    );
    // Another configuration writes: into slot 0 (no valid copy of its own), seq 1.
    assert_eq!(s.write(FP + 1, &payload(2, 12)).unwrap(), 1);
    assert_eq!(s.latest(FP + 1).unwrap().slot, 0);
    // A sound copy in another layout version (sealed, so only the version is wrong).
    let mut t = Slots::<N>::zeroed();
    t.write(FP, &payload(3, 12)).unwrap();
    t.slots[0].version = FORMAT_VERSION + 1;
    t.slots[0].seal();
    assert_eq!(
        t.latest(FP),
        Err(Refusal::Version {
            found: FORMAT_VERSION + 1
        })
    );
    // Foreign outranks Version, which outranks Corrupt, when neither slot is usable.
    t.slots[1] = t.slots[0];
    t.slots[1].version = FORMAT_VERSION;
    t.slots[1].fingerprint = 0xABCD;
    t.slots[1].seal();
    assert_eq!(
        t.latest(FP),
        Err(Refusal::Foreign {
            fingerprint: 0xABCD
        })
    );
    // A valid copy next to a foreign one: the valid one, the foreign one reported.
    t.slots[0] = t.slots[1];
    t.slots[0].fingerprint = FP;
    t.slots[0].seal();
    let l = t.latest(FP).unwrap();
    assert_eq!(
        (l.slot, l.skipped),
        (
            0,
            Some(Refusal::Foreign {
                fingerprint: 0xABCD
            })
        )
    );
    assert_ne!(fingerprint_of(b"scenario A"), fingerprint_of(b"scenario B"));
}

#[test]
fn sequence_wraps_at_u32_max() {
    assert!(seq_newer(0, u32::MAX));
    assert!(seq_newer(5, u32::MAX - 5));
    assert!(!seq_newer(u32::MAX, 0));
    assert!(!seq_newer(7, 7));
    let mut s = Slots::<N>::zeroed();
    s.write(FP, &payload(1, 8)).unwrap();
    s.slots[0].seq = u32::MAX - 2;
    s.slots[0].seal();
    let mut seen = Vec::new();
    for i in 0..6u8 {
        let p = payload(i + 10, 8);
        let seq = s.write(FP, &p).unwrap();
        let l = s.latest(FP).unwrap();
        assert_eq!((l.seq, l.payload), (seq, &p[..]));
        seen.push((seq, l.slot));
    }
    assert_eq!(
        seen,
        vec![
            (u32::MAX - 1, 1),
            (u32::MAX, 0),
            (0, 1),
            (1, 0),
            (2, 1),
            (3, 0)
        ]
    );
}

#[test]
fn invalidate_empties_the_store() {
    let mut s = Slots::<N>::zeroed();
    s.write(FP, &payload(1, 8)).unwrap();
    s.write(FP, &payload(2, 8)).unwrap();
    s.invalidate();
    assert_eq!(s.latest(FP), Err(Refusal::Empty));
    assert_eq!(s.write(FP, &payload(3, 8)).unwrap(), 1);
}

#[test]
fn plant_record_round_trip_and_damage() {
    let st = PlantState {
        sample_clock: 123_456,
        remainders: [
            0.25,
            -1e-300,
            f64::MIN_POSITIVE,
            -0.0,
            3.5e-9,
            f64::from_bits(1),
        ],
    };
    let mut r = PlantRecord::zeroed();
    assert_eq!(r.load(), Err(Refusal::Empty));
    r.save(&st);
    let back = r.load().unwrap();
    assert_eq!(back.sample_clock, st.sample_clock);
    assert_eq!(
        back.remainders.map(f64::to_bits),
        st.remainders.map(f64::to_bits)
    );
    // Every bit after the magic and version words is covered by the CRC.
    for field in 0..10 {
        let width = if (2..8).contains(&field) { 64 } else { 32 };
        for bit in 0..width {
            let mut t = r;
            match field {
                0 => t.sample_clock ^= 1 << bit,
                1 => t.reserved ^= 1 << bit,
                2..=7 => t.remainder_bits[field - 2] ^= 1 << bit,
                8 => t.crc ^= 1 << bit,
                _ => t.reserved2 ^= 1 << bit,
            }
            assert_eq!(t.load(), Err(Refusal::Corrupt), "field {field} bit {bit}");
        }
    }
    let mut t = r;
    t.version = 9;
    assert_eq!(t.load(), Err(Refusal::Version { found: 9 }));
    // Random bytes never load.
    for seed in 1..=2000u64 {
        let mut rng = XorShift(seed | 1);
        let mut t = PlantRecord {
            magic: rng.next() as u32,
            version: rng.next() as u32,
            sample_clock: rng.next() as u32,
            reserved: rng.next() as u32,
            remainder_bits: [0; 6].map(|_: u64| rng.next()),
            crc: rng.next() as u32,
            reserved2: rng.next() as u32,
        };
        if seed % 2 == 0 {
            t.magic = r.magic;
            t.version = r.version;
        }
        assert!(t.load().is_err(), "seed {seed}");
    }
    r.invalidate();
    assert_eq!(r.load(), Err(Refusal::Empty));
}
