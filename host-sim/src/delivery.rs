//! Scripted IMU delivery faults (issue 6 §2): what arrives at the navigation loop when the
//! IMU or its bus misbehaves. Each fault acts on the samples generated from `at_s` on.
//!
//! | kind | what the loop receives |
//! |---|---|
//! | `drop` | nothing for `samples` samples (a sequence gap) |
//! | `duplicate` | one sample twice (same sequence number) |
//! | `swap` | two consecutive samples in the wrong order |
//! | `late` | nothing, then that sample together with the next one |
//! | `nan` / `inf` | a sample with a non-finite Δθ_x |
//! | `saturated` | `samples` samples flagged SATURATED by the sensor |
//! | `crc` | a sample flagged CRC_ERROR by the driver |
//! | `stuck` | `samples` samples frozen at the last good values, flagged STALE by the sensor |
//! | `frozen` | the same, but silently: status OK (the loop's frozen-data check must see it) |
//! | `sequence-flip` | one sample whose sequence number has bit `bit` (0 … 31) flipped |
//! | `counter-reset` | the sensor's counter restarts at 0 (every later number shifted) |
//!
//! Every sample goes out with the encoder angle read at its own end, also when it is held
//! back (`swap`, `late`): a held sample is released by the fault that held it.

use rins_core::sensors::{ImuSample, ImuStatus};

/// Kinds of IMU delivery fault.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ImuFaultKind {
    /// Samples lost.
    Drop,
    /// A sample delivered twice.
    Duplicate,
    /// Two samples swapped.
    Swap,
    /// A sample delivered one period late.
    Late,
    /// Δθ_x is NaN.
    Nan,
    /// Δθ_x is +∞.
    Inf,
    /// The sensor flags saturation.
    Saturated,
    /// The driver flags a CRC error.
    Crc,
    /// The sensor output freezes (flagged STALE).
    Stuck,
    /// The sensor output freezes silently (status OK).
    Frozen,
    /// One sample's sequence number has one bit flipped.
    SequenceFlip,
    /// The sensor's sample counter restarts at 0.
    CounterReset,
}

/// One scripted IMU fault.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImuFault {
    /// Kind.
    pub kind: ImuFaultKind,
    /// Time of the first affected sample (s).
    pub at_s: f64,
    /// Samples affected (drop, saturated, stuck); default 1.
    #[serde(default = "one")]
    pub samples: u32,
    /// The bit flipped by `sequence-flip`, 0 … 31; default 0.
    #[serde(default)]
    pub bit: u8,
}

fn one() -> u32 {
    1
}

/// A sample on its way to the loop, with the encoder angle read at its end (rad).
pub type Delivered = (ImuSample, f64);

/// The delivery layer between the IMU and the loop.
#[derive(Clone, Debug, Default)]
pub struct Delivery {
    faults: Vec<(ImuFault, u32)>,
    /// A sample held back, and the kind of fault that holds it.
    held: Option<(Delivered, ImuFaultKind)>,
    last_good: Option<ImuSample>,
    /// Subtracted from every sequence number after a counter reset.
    seq_offset: u32,
    /// Samples withheld or corrupted so far.
    pub injected: u64,
}

impl Delivery {
    /// A delivery layer with `faults`, from a sensor whose counter starts at
    /// `first_sequence`.
    pub fn new(faults: &[ImuFault], first_sequence: u32) -> Self {
        Self {
            faults: faults.iter().map(|f| (*f, 0)).collect(),
            seq_offset: 0u32.wrapping_sub(first_sequence),
            ..Self::default()
        }
    }

    /// No fault is scripted and the counter starts at 0: every sample passes untouched (the
    /// loop may skip the layer).
    pub fn is_transparent(&self) -> bool {
        self.faults.is_empty() && self.seq_offset == 0
    }

    /// Passes the sample generated at `t_s` (its start time), whose encoder angle at its end
    /// is `angle_rad`; appends what the loop receives to `out` (in order).
    pub fn deliver(
        &mut self,
        mut s: ImuSample,
        angle_rad: f64,
        t_s: f64,
        out: &mut Vec<Delivered>,
    ) {
        out.clear();
        s.seq = s.seq.wrapping_sub(self.seq_offset);
        if let Some((h, kind)) = self.held.take() {
            // A held sample goes out after this one (swap) or before it (late).
            if kind == ImuFaultKind::Late {
                out.push(h);
                out.push((s, angle_rad));
            } else {
                out.push((s, angle_rad));
                out.push(h);
            }
            self.last_good = Some(s);
            return;
        }
        let mut act = None;
        for (f, used) in &mut self.faults {
            if t_s + 1e-12 >= f.at_s && *used < f.samples.max(1) {
                *used += 1;
                act = Some(*f);
                break;
            }
        }
        let Some(fault) = act else {
            self.last_good = Some(s);
            out.push((s, angle_rad));
            return;
        };
        self.injected += 1;
        let kind = fault.kind;
        match kind {
            ImuFaultKind::Drop => {}
            ImuFaultKind::Duplicate => {
                out.push((s, angle_rad));
                out.push((s, angle_rad));
                self.last_good = Some(s);
            }
            ImuFaultKind::Swap | ImuFaultKind::Late => self.held = Some(((s, angle_rad), kind)),
            ImuFaultKind::Nan | ImuFaultKind::Inf => {
                s.dtheta_rad[0] = if kind == ImuFaultKind::Nan {
                    f64::NAN
                } else {
                    f64::INFINITY
                };
                out.push((s, angle_rad));
            }
            ImuFaultKind::Saturated => {
                s.status = ImuStatus(s.status.0 | ImuStatus::SATURATED);
                out.push((s, angle_rad));
            }
            ImuFaultKind::Crc => {
                s.status = ImuStatus(s.status.0 | ImuStatus::CRC_ERROR);
                out.push((s, angle_rad));
            }
            ImuFaultKind::Stuck | ImuFaultKind::Frozen => {
                let mut frozen = self.last_good.unwrap_or(s);
                frozen.seq = s.seq;
                if kind == ImuFaultKind::Stuck {
                    frozen.status = ImuStatus(frozen.status.0 | ImuStatus::STALE);
                }
                out.push((frozen, angle_rad));
            }
            ImuFaultKind::SequenceFlip => {
                self.last_good = Some(s);
                s.seq ^= 1u32 << (fault.bit & 31);
                out.push((s, angle_rad));
            }
            ImuFaultKind::CounterReset => {
                // This sample is number 0 of the restarted counter.
                self.seq_offset = self.seq_offset.wrapping_add(s.seq);
                s.seq = 0;
                self.last_good = Some(s);
                out.push((s, angle_rad));
            }
        }
    }
}
