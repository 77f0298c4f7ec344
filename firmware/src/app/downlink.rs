//! One telemetry slot: the solution frame, the status frame and the navigator's alignment
//! frame, each with the next frame counter (what both boards' telemetry task sends).

use rins_core::ins::Solution;
use rins_telemetry::{write_frame, AlignmentReport, Frame, Message, StatusReport};

/// Frames per telemetry slot.
pub const FRAMES_PER_SLOT: u32 = 3;

/// Sends the three frames through `uart`, counting frames in `seq`; false if a frame could
/// not be written (it is skipped; the counter still advances, so the receiver sees the loss).
pub fn send_slot<W: embedded_io::Write>(
    uart: &mut W,
    seq: &mut u32,
    sample: u32,
    sol: Solution,
    status: StatusReport,
    alignment: AlignmentReport,
) -> bool {
    let mut all = true;
    for msg in [
        Message::Solution(sol),
        Message::Status(status),
        Message::Alignment(alignment),
    ] {
        let frame = Frame {
            seq: *seq,
            sample,
            msg,
        };
        *seq = seq.wrapping_add(1);
        all &= write_frame(uart, &frame).is_ok();
    }
    all
}
