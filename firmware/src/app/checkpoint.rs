//! The warm-restart checkpoint store: plain data that lives in RAM the startup code does not
//! initialise ([`crate::board::noinit`] on the target), so it outlives a watchdog or system
//! reset.
//!
//! [`Slots`] holds two copies of an opaque payload (the controller's encoded navigation
//! state). Each copy ([`Slot`]) carries a magic word, the format version, a sequence number,
//! the fingerprint of the configuration that wrote it, the payload length, the payload and a
//! CRC-32 over all of these. [`Slots::write`] always writes the slot that does *not* hold the
//! newest valid copy, and the CRC is its last store, so a reset in the middle of a write
//! leaves the previous copy intact. [`Slots::latest`] returns the newest valid copy or a typed
//! [`Refusal`].
//!
//! The memory is arbitrary bytes after a power-on (and after anything else that scribbled on
//! it), so every field is an integer or a byte array (any bit pattern is a value) and every
//! reader checks lengths before slicing: no content of the RAM can make this module panic.
//!
//! [`PlantRecord`] is the same idea for the QEMU board's simulated plant (its sample clock
//! and the IMU quantisation remainders), a single copy with its own magic and CRC, so the
//! simulated world carries on when the controller resets.

use core::sync::atomic::{compiler_fence, Ordering};

/// Payload capacity of each checkpoint slot on the target, in bytes.
pub const CHECKPOINT_PAYLOAD_BYTES: usize = 6144;

/// The magic word of a written checkpoint slot ("RINC").
pub const SLOT_MAGIC: u32 = 0x5249_4E43;

/// The slot layout version; a slot with another version is refused ([`Refusal::Version`]).
/// Bumped with every change to what a payload encodes (2: the core's two-axis loop and the
/// navigator's first-sample flag, 2026-12-22), since postcard need not consume every byte
/// of an old one.
pub const FORMAT_VERSION: u32 = 2;

/// The magic word of a written plant record ("RINP").
pub const PLANT_MAGIC: u32 = 0x5249_4E50;

/// The plant record layout version.
pub const PLANT_VERSION: u32 = 1;

/// CRC-32 (ISO-HDLC, the zlib/Ethernet one) used for both records.
const CRC32: crc::Crc<u32> = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC);

/// Zeros fed to the CRC for the unused tail of a payload being written.
const ZEROS: [u8; 64] = [0; 64];

/// A 32-bit fingerprint of a configuration's bytes (CRC-32), for [`Slots::write`] and
/// [`Slots::latest`]: a checkpoint written under another configuration is refused.
pub fn fingerprint_of(bytes: &[u8]) -> u32 {
    CRC32.checksum(bytes)
}

/// Why no checkpoint (or why one slot) was accepted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub enum Refusal {
    /// No magic word: nothing was ever written (a cold power-on), or it was invalidated.
    Empty,
    /// The magic word is there but the length is beyond the capacity or the CRC is wrong:
    /// a torn write, or RAM that happens to start with the magic word.
    Corrupt,
    /// Written by another layout version.
    Version {
        /// The version found.
        found: u32,
    },
    /// A sound copy written by another configuration.
    Foreign {
        /// The fingerprint found.
        fingerprint: u32,
    },
}

impl Refusal {
    /// How much a refusal says about the memory, for the verdict over both slots: a sound copy
    /// of another configuration says most, a missing magic word least.
    fn rank(self) -> u8 {
        match self {
            Refusal::Empty => 0,
            Refusal::Corrupt => 1,
            Refusal::Version { .. } => 2,
            Refusal::Foreign { .. } => 3,
        }
    }
}

/// A write that cannot be done.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub enum CheckpointError {
    /// The payload is longer than a slot holds.
    TooLarge {
        /// Payload length (bytes).
        len: usize,
        /// Slot capacity (bytes).
        capacity: usize,
    },
}

/// The newest valid checkpoint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub struct Latest<'a> {
    /// Its sequence number.
    pub seq: u32,
    /// The payload as written.
    pub payload: &'a [u8],
    /// The slot it is in (0 or 1).
    pub slot: u8,
    /// Why the other slot was not used, if it holds something other than an older valid copy
    /// or nothing at all (`None` when it is valid and older, or empty).
    pub skipped: Option<Refusal>,
}

/// What one slot holds, as [`Slots::inspect`] reports it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub enum SlotState {
    /// A valid copy of this configuration.
    Valid {
        /// Sequence number.
        seq: u32,
        /// Payload length (bytes).
        len: u32,
    },
    /// Not usable, and why.
    Refused(Refusal),
}

/// One checkpoint copy. Plain data: every bit pattern is a value, so it may be viewed over
/// uninitialised RAM. The fields are public so that tests (and diagnostics) can see and damage
/// them; [`Slots::write`] is the way to fill one.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Slot<const N: usize> {
    /// [`SLOT_MAGIC`] once written.
    pub magic: u32,
    /// [`FORMAT_VERSION`] of the writer.
    pub version: u32,
    /// Sequence number (wraps; compared by wrapping difference).
    pub seq: u32,
    /// Fingerprint of the writer's configuration.
    pub fingerprint: u32,
    /// Payload length in bytes (at most `N`).
    pub len: u32,
    /// CRC-32 of the fields above (little-endian) and the whole payload array.
    pub crc: u32,
    /// Payload bytes; those beyond `len` are zero when written by [`Slots::write`].
    pub payload: [u8; N],
}

impl<const N: usize> Slot<N> {
    /// An all-zero slot (what QEMU's RAM holds at power-on): [`Refusal::Empty`].
    pub const fn zeroed() -> Self {
        Self {
            magic: 0,
            version: 0,
            seq: 0,
            fingerprint: 0,
            len: 0,
            crc: 0,
            payload: [0; N],
        }
    }

    fn header_digest(&self) -> crc::Digest<'static, u32> {
        let mut d = CRC32.digest();
        for w in [
            self.magic,
            self.version,
            self.seq,
            self.fingerprint,
            self.len,
        ] {
            d.update(&w.to_le_bytes());
        }
        d
    }

    /// The CRC the slot's current content should carry.
    pub fn compute_crc(&self) -> u32 {
        let mut d = self.header_digest();
        d.update(&self.payload);
        d.finalize()
    }

    /// Stores [`Self::compute_crc`] in `crc`: makes a hand-built slot valid (tests, tools).
    pub fn seal(&mut self) {
        self.crc = self.compute_crc();
    }

    /// The slot's verdict under `fingerprint`: `Ok((seq, payload))` or why not.
    fn check(&self, fingerprint: u32) -> Result<(u32, &[u8]), Refusal> {
        if self.magic != SLOT_MAGIC {
            return Err(Refusal::Empty);
        }
        // The version comes before the CRC: another layout may checksum differently.
        if self.version != FORMAT_VERSION {
            return Err(Refusal::Version {
                found: self.version,
            });
        }
        let payload = usize::try_from(self.len)
            .ok()
            .and_then(|len| self.payload.get(..len))
            .ok_or(Refusal::Corrupt)?;
        if self.crc != self.compute_crc() {
            return Err(Refusal::Corrupt);
        }
        if self.fingerprint != fingerprint {
            return Err(Refusal::Foreign {
                fingerprint: self.fingerprint,
            });
        }
        Ok((self.seq, payload))
    }
}

/// Whether sequence number `a` is newer than `b`, across the u32 wrap (`a - b` taken as a
/// signed 32-bit difference: up to 2^31 − 1 writes ahead counts as newer).
pub fn seq_newer(a: u32, b: u32) -> bool {
    (a.wrapping_sub(b) as i32) > 0
}

/// The two-slot checkpoint store. Plain data (two [`Slot`]s), `repr(C)`, every bit pattern a
/// value: it is meant to be viewed over RAM that startup leaves alone.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Slots<const N: usize> {
    /// The two copies.
    pub slots: [Slot<N>; 2],
}

impl<const N: usize> Default for Slots<N> {
    fn default() -> Self {
        Self::zeroed()
    }
}

impl<const N: usize> Slots<N> {
    /// Payload capacity of each slot (bytes).
    pub const CAPACITY: usize = N;

    /// Both slots zero (empty).
    pub const fn zeroed() -> Self {
        Self {
            slots: [Slot::zeroed(), Slot::zeroed()],
        }
    }

    /// Each slot's state under `fingerprint`.
    pub fn inspect(&self, fingerprint: u32) -> [SlotState; 2] {
        let [a, b] = &self.slots;
        [a, b].map(|s| match s.check(fingerprint) {
            Ok((seq, _)) => SlotState::Valid { seq, len: s.len },
            Err(r) => SlotState::Refused(r),
        })
    }

    /// The newest valid copy of this configuration's checkpoint; if one slot is valid and the
    /// other damaged, the valid one (and [`Latest::skipped`] says why the other was not
    /// used). Without a valid copy: the most telling refusal of the two slots (a sound foreign
    /// copy, then another version, then corruption; [`Refusal::Empty`] only if neither slot
    /// has the magic word).
    pub fn latest(&self, fingerprint: u32) -> Result<Latest<'_>, Refusal> {
        let [a, b] = &self.slots;
        match (a.check(fingerprint), b.check(fingerprint)) {
            (Ok((sa, pa)), Ok((sb, pb))) => Ok(if seq_newer(sb, sa) {
                Latest {
                    seq: sb,
                    payload: pb,
                    slot: 1,
                    skipped: None,
                }
            } else {
                Latest {
                    seq: sa,
                    payload: pa,
                    slot: 0,
                    skipped: None,
                }
            }),
            (Ok((seq, payload)), Err(r)) => Ok(Latest {
                seq,
                payload,
                slot: 0,
                skipped: (r != Refusal::Empty).then_some(r),
            }),
            (Err(r), Ok((seq, payload))) => Ok(Latest {
                seq,
                payload,
                slot: 1,
                skipped: (r != Refusal::Empty).then_some(r),
            }),
            (Err(ra), Err(rb)) => Err(if rb.rank() > ra.rank() { rb } else { ra }),
        }
    }

    /// Writes `payload` as the next checkpoint of configuration `fingerprint` and returns its
    /// sequence number (one past the newest valid copy's, or 1 if there is none).
    ///
    /// The target is the slot that does not hold the newest valid copy (slot 0 if neither
    /// is valid), so that copy survives whatever happens during the write. Order of the
    /// stores: the target's CRC is first set to the complement of the final CRC (so the slot
    /// is invalid from the first store on, whatever it held), then the header and the payload
    /// (zero-padded to the capacity), and last the CRC. Compiler fences keep that order in the
    /// generated code. A reset in between leaves a slot whose CRC does not match (it is
    /// [`Refusal::Corrupt`] and [`Slots::latest`] skips it).
    pub fn write(&mut self, fingerprint: u32, payload: &[u8]) -> Result<u32, CheckpointError> {
        let too_large = CheckpointError::TooLarge {
            len: payload.len(),
            capacity: N,
        };
        let len = u32::try_from(payload.len()).map_err(|_| too_large)?;
        if payload.len() > N {
            return Err(too_large);
        }
        let (seq, target) = match self.latest(fingerprint) {
            Ok(l) => (l.seq.wrapping_add(1), if l.slot == 0 { 1 } else { 0 }),
            Err(_) => (1, 0),
        };
        let [a, b] = &mut self.slots;
        let slot = if target == 0 { a } else { b };

        // The final CRC, computed from the inputs before the slot is touched.
        let mut d = CRC32.digest();
        for w in [SLOT_MAGIC, FORMAT_VERSION, seq, fingerprint, len] {
            d.update(&w.to_le_bytes());
        }
        d.update(payload);
        let mut tail = N - payload.len();
        while tail > 0 {
            let n = tail.min(ZEROS.len());
            d.update(ZEROS.get(..n).unwrap_or(&[]));
            tail -= n;
        }
        let crc = d.finalize();

        slot.crc = !crc;
        compiler_fence(Ordering::SeqCst);
        slot.magic = SLOT_MAGIC;
        slot.version = FORMAT_VERSION;
        slot.seq = seq;
        slot.fingerprint = fingerprint;
        slot.len = len;
        let (head, rest) = slot.payload.split_at_mut(payload.len());
        head.copy_from_slice(payload);
        rest.fill(0);
        compiler_fence(Ordering::SeqCst);
        slot.crc = crc;
        compiler_fence(Ordering::SeqCst);
        Ok(seq)
    }

    /// Forgets both copies (clears the magic words and CRCs): [`Slots::latest`] then says
    /// [`Refusal::Empty`].
    pub fn invalidate(&mut self) {
        for s in &mut self.slots {
            s.magic = 0;
            s.crc = 0;
        }
        compiler_fence(Ordering::SeqCst);
    }
}

/// The simulated plant's state that must carry on across a controller reset (QEMU board):
/// the simulation's sample clock and the IMU quantisation remainders.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantState {
    /// Samples the simulated IMU has produced.
    pub sample_clock: u32,
    /// Quantisation remainders of the six IMU channels (Δθ x, y, z; Δv x, y, z).
    pub remainders: [f64; 6],
}

/// The no-init record of a [`PlantState`]: one copy with its own magic word, version and
/// CRC. Plain data (the remainders are stored as their bit patterns, `u64`), `repr(C)`, no
/// padding: every bit pattern is a value.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlantRecord {
    /// [`PLANT_MAGIC`] once written.
    pub magic: u32,
    /// [`PLANT_VERSION`] of the writer.
    pub version: u32,
    /// [`PlantState::sample_clock`].
    pub sample_clock: u32,
    /// Always zero (keeps `remainder_bits` 8-byte aligned without padding).
    pub reserved: u32,
    /// [`PlantState::remainders`], as `f64::to_bits`.
    pub remainder_bits: [u64; 6],
    /// CRC-32 of the fields above (little-endian).
    pub crc: u32,
    /// Always zero (the struct's size is a multiple of its alignment without padding).
    pub reserved2: u32,
}

impl Default for PlantRecord {
    fn default() -> Self {
        Self::zeroed()
    }
}

impl PlantRecord {
    /// An all-zero record: [`Refusal::Empty`].
    pub const fn zeroed() -> Self {
        Self {
            magic: 0,
            version: 0,
            sample_clock: 0,
            reserved: 0,
            remainder_bits: [0; 6],
            crc: 0,
            reserved2: 0,
        }
    }

    /// The CRC the record's current content should carry.
    pub fn compute_crc(&self) -> u32 {
        let mut d = CRC32.digest();
        for w in [self.magic, self.version, self.sample_clock, self.reserved] {
            d.update(&w.to_le_bytes());
        }
        for b in self.remainder_bits {
            d.update(&b.to_le_bytes());
        }
        d.update(&self.reserved2.to_le_bytes());
        d.finalize()
    }

    /// Stores `state` (the CRC last; a torn store reads back as [`Refusal::Corrupt`]).
    pub fn save(&mut self, state: &PlantState) {
        let mut next = Self {
            magic: PLANT_MAGIC,
            version: PLANT_VERSION,
            sample_clock: state.sample_clock,
            reserved: 0,
            remainder_bits: state.remainders.map(f64::to_bits),
            crc: 0,
            reserved2: 0,
        };
        next.crc = next.compute_crc();
        // Invalidate first whatever the slot held (a CRC that cannot match the new content),
        // then the body, then the CRC.
        self.crc = !next.crc;
        compiler_fence(Ordering::SeqCst);
        self.magic = next.magic;
        self.version = next.version;
        self.sample_clock = next.sample_clock;
        self.reserved = 0;
        self.remainder_bits = next.remainder_bits;
        self.reserved2 = 0;
        compiler_fence(Ordering::SeqCst);
        self.crc = next.crc;
        compiler_fence(Ordering::SeqCst);
    }

    /// The stored state, or why not ([`Refusal::Foreign`] is never returned).
    pub fn load(&self) -> Result<PlantState, Refusal> {
        if self.magic != PLANT_MAGIC {
            return Err(Refusal::Empty);
        }
        if self.version != PLANT_VERSION {
            return Err(Refusal::Version {
                found: self.version,
            });
        }
        if self.crc != self.compute_crc() {
            return Err(Refusal::Corrupt);
        }
        Ok(PlantState {
            sample_clock: self.sample_clock,
            remainders: self.remainder_bits.map(f64::from_bits),
        })
    }

    /// Forgets the record: [`PlantRecord::load`] then says [`Refusal::Empty`].
    pub fn invalidate(&mut self) {
        self.magic = 0;
        self.crc = 0;
        compiler_fence(Ordering::SeqCst);
    }
}
