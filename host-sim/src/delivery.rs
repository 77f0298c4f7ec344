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
}

fn one() -> u32 {
    1
}

/// The delivery layer between the IMU and the loop.
#[derive(Clone, Debug, Default)]
pub struct Delivery {
    faults: Vec<(ImuFault, u32)>,
    held: Option<ImuSample>,
    last_good: Option<ImuSample>,
    /// Samples withheld or corrupted so far.
    pub injected: u64,
}

impl Delivery {
    /// A delivery layer with `faults`.
    pub fn new(faults: &[ImuFault]) -> Self {
        Self {
            faults: faults.iter().map(|f| (*f, 0)).collect(),
            ..Self::default()
        }
    }

    /// No fault is scripted: every sample passes untouched (the loop may skip the layer).
    pub fn is_transparent(&self) -> bool {
        self.faults.is_empty()
    }

    /// Passes the sample generated at `t_s` (its start time); appends what the loop receives
    /// to `out` (in order).
    pub fn deliver(&mut self, mut s: ImuSample, t_s: f64, out: &mut Vec<ImuSample>) {
        out.clear();
        if let Some(h) = self.held.take() {
            // A held sample goes out after (swap) or before (late) this one.
            let late = self
                .faults
                .iter()
                .any(|(f, _)| f.kind == ImuFaultKind::Late && f.at_s <= t_s);
            if late {
                out.push(h);
                out.push(s);
            } else {
                out.push(s);
                out.push(h);
            }
            self.last_good = Some(s);
            return;
        }
        let mut act = None;
        for (f, used) in &mut self.faults {
            if t_s + 1e-12 >= f.at_s && *used < f.samples.max(1) {
                *used += 1;
                act = Some(f.kind);
                break;
            }
        }
        let Some(kind) = act else {
            self.last_good = Some(s);
            out.push(s);
            return;
        };
        self.injected += 1;
        match kind {
            ImuFaultKind::Drop => {}
            ImuFaultKind::Duplicate => {
                out.push(s);
                out.push(s);
                self.last_good = Some(s);
            }
            ImuFaultKind::Swap | ImuFaultKind::Late => self.held = Some(s),
            ImuFaultKind::Nan | ImuFaultKind::Inf => {
                s.dtheta_rad[0] = if kind == ImuFaultKind::Nan {
                    f64::NAN
                } else {
                    f64::INFINITY
                };
                out.push(s);
            }
            ImuFaultKind::Saturated => {
                s.status = ImuStatus(s.status.0 | ImuStatus::SATURATED);
                out.push(s);
            }
            ImuFaultKind::Crc => {
                s.status = ImuStatus(s.status.0 | ImuStatus::CRC_ERROR);
                out.push(s);
            }
            ImuFaultKind::Stuck | ImuFaultKind::Frozen => {
                let mut frozen = self.last_good.unwrap_or(s);
                frozen.seq = s.seq;
                if kind == ImuFaultKind::Stuck {
                    frozen.status = ImuStatus(frozen.status.0 | ImuStatus::STALE);
                }
                out.push(frozen);
            }
        }
    }
}
