//! Typed errors of the loop's input.

use crate::sensors::ImuStatus;
use crate::strapdown::Diverged;
use serde::{Deserialize, Serialize};

/// Which input field a problem is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[allow(missing_docs)]
pub enum SampleField {
    DthetaX,
    DthetaY,
    DthetaZ,
    DvelX,
    DvelY,
    DvelZ,
    Period,
    TableAngle,
    /// The outer gimbal's encoder angle of a two-axis table.
    OuterAngle,
    HeightReference,
    /// The sensor compensation (ε̂, ∇̂) given to the loop.
    Compensation,
}

/// Why a sample (or an update) was refused. The navigation state is untouched.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum InsError {
    /// A NaN or an infinity.
    NonFinite {
        /// Where.
        field: SampleField,
    },
    /// An increment beyond the configured sensor range.
    OutOfRange {
        /// Where.
        field: SampleField,
        /// The value (rad or m/s over the sample).
        value: f64,
        /// The largest accepted magnitude.
        limit: f64,
    },
    /// A zero or negative period.
    BadPeriod {
        /// The period given (s).
        dt_s: f64,
    },
    /// A period off nominal by more than the tolerance.
    IrregularPeriod {
        /// The period given (s).
        dt_s: f64,
        /// The nominal period (s).
        nominal_s: f64,
    },
    /// The same sequence number as the last accepted sample.
    RepeatedSequence {
        /// The number.
        seq: u32,
    },
    /// A sequence number behind the last accepted one.
    OutOfOrder {
        /// The number expected.
        expected: u32,
        /// The number received.
        got: u32,
    },
    /// A gap longer than `max_gap_fill`; the counter resynchronised.
    SequenceGap {
        /// The number expected.
        expected: u32,
        /// The number received.
        got: u32,
        /// Samples lost, this one included.
        lost: u32,
    },
    /// The IMU flagged the sample.
    SensorFault {
        /// Its status word.
        status: ImuStatus,
    },
    /// The sample repeats the last accepted one bit for bit while the encoder shows the
    /// table turned: the sensor output is frozen (a real turning IMU never repeats itself).
    FrozenData {
        /// Table angle turned since the last accepted sample (rad): on two axes, the turn of
        /// the gimbal that turned more.
        table_turn_rad: f64,
    },
    /// The update would have produced an invalid state.
    Diverged(Diverged),
    /// One table angle fed to a loop configured for two axes, or two to a single-axis loop
    /// (`Ins::feed` and `Ins::feed_dual` against `InsConfig::outer_axis_b`).
    TableAxes {
        /// The axes the loop is configured for.
        configured: u8,
        /// The angles fed.
        fed: u8,
    },
}

impl InsError {
    /// The variant's name (`"NonFinite"`, `"SequenceGap"`, …): what a tally of refusals is
    /// keyed by.
    pub const fn kind(&self) -> &'static str {
        match self {
            Self::NonFinite { .. } => "NonFinite",
            Self::OutOfRange { .. } => "OutOfRange",
            Self::BadPeriod { .. } => "BadPeriod",
            Self::IrregularPeriod { .. } => "IrregularPeriod",
            Self::RepeatedSequence { .. } => "RepeatedSequence",
            Self::OutOfOrder { .. } => "OutOfOrder",
            Self::SequenceGap { .. } => "SequenceGap",
            Self::SensorFault { .. } => "SensorFault",
            Self::FrozenData { .. } => "FrozenData",
            Self::Diverged(_) => "Diverged",
            Self::TableAxes { .. } => "TableAxes",
        }
    }
}
