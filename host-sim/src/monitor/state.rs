//! What the monitor knows: the link's counters and the latest decoded values, built from the
//! raw bytes as they arrive (the same [`FrameSplitter`] as `rins-sim telemetry`).
//!
//! Time enters as seconds since the monitor started (`now_s`), never read from a clock here,
//! so the tests drive it.

use std::collections::VecDeque;

use rins_core::turntable::angle::wrap_pi;
use rins_core::turntable::TableMode;
use rins_telemetry::StatusReport;
use rins_telemetry::{AlignMode, AlignmentReport, DecodeError, Frame, FrameSplitter, Message};
use serde::Serialize;

/// Points kept for the page's plots (one per solution frame: an hour at the firmware's 1 Hz).
pub const HISTORY_LEN: usize = 3600;
/// Window of the link's data rate (s).
const RATE_WINDOW_S: f64 = 2.0;
/// A stream is stale when no frame has come for its frame interval plus this (s).
pub const STALE_AFTER_S: f64 = 1.0;
/// Arrivals closer than this belong to one burst (the firmware sends its three frames of a
/// slot back to back), not to the frame interval (s).
const BURST_S: f64 = 0.05;
/// A counter this far behind the last one is a restart (a reset controller counts from 0
/// again), not a frame delivered late.
const RESTART_BEHIND: u32 = 64;

const ARCSEC_PER_RAD: f64 = 180.0 / std::f64::consts::PI * 3600.0;
const DEG_PER_H_PER_RAD_PER_S: f64 = ARCSEC_PER_RAD;
const UG_PER_M_PER_S2: f64 = 1e6 / 9.80665;

/// Counts of the link: what arrived, what was refused and why, what is missing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct LinkCounters {
    /// Bytes received (all of them, frames or not).
    pub bytes: u64,
    /// Frames decoded.
    pub frames: u64,
    /// Frames missing by the frame counter: forward gaps (a frame refused for its CRC or cut
    /// off leaves one too), less the late frames that filled them.
    pub lost: u64,
    /// Frames whose counter went back (by less than 64) or repeated: delivered late or
    /// twice. They do not move the counter the gaps are counted from.
    pub out_of_order: u64,
    /// Times the counter went back by 64 or more: the controller restarted and counts from
    /// 0 again (its warm restart included). Counting goes on from the new value.
    pub restarts: u64,
    /// Bodies refused for a CRC mismatch (a flipped bit, or two frames run together).
    pub crc_errors: u64,
    /// Bodies refused as not a frame at all: malformed COBS, too short, too long, a payload
    /// of another format, trailing bytes (junk on the line).
    pub junk: u64,
    /// Frames cut off by a disconnect or the end of the source.
    pub truncated: u64,
    /// Times the source connected (the first time included).
    pub connects: u64,
    /// Times the source went away (a closed socket, an unplugged port, a file replaced).
    pub disconnects: u64,
}

/// The table as the last frames showed it.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct TableView {
    /// Encoder angle at the last solution (deg, 0–360).
    pub angle_deg: Option<f64>,
    /// Rate between the last two solutions (deg/s; aliased above 180° per frame interval).
    pub rate_deg_per_s: Option<f64>,
    /// `Running` or `Safe`.
    pub mode: Option<String>,
    /// The latched fault (`Stall`, `Overspeed`, …).
    pub fault: Option<String>,
    /// IMU sample count of the first status frame that showed the fault.
    pub fault_sample: Option<u32>,
    /// Navigation time of that frame (s), from the last solution before it.
    pub fault_time_s: Option<f64>,
}

/// The navigation solution, in display units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct NavView {
    /// Time since start (s).
    pub time_s: f64,
    /// Updates run.
    pub updates: u64,
    /// Latitude, longitude (deg).
    pub lat_deg: f64,
    /// Longitude (deg).
    pub lon_deg: f64,
    /// Height (m).
    pub height_m: f64,
    /// Velocity east, north, up (m/s).
    pub v_enu_m_per_s: [f64; 3],
    /// Body attitude: pitch, roll, yaw (deg; yaw counter-clockwise from north, seen from
    /// above, docs/physics.md §1).
    pub pitch_roll_yaw_deg: [f64; 3],
    /// IMU samples the core refused so far (its own count).
    pub rejected_samples: u32,
}

/// The navigator's alignment report, in display units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AlignView {
    /// `CoarseAlign`, `FineAlign` or `Navigate`.
    pub mode: &'static str,
    /// Navigator time (s).
    pub time_s: f64,
    /// σ of φ_E, φ_N (arcsec), when the filter runs.
    pub sigma_level_arcsec: Option<[f64; 2]>,
    /// σ of the heading (arcmin), when the filter runs.
    pub sigma_heading_arcmin: Option<f64>,
    /// Drift estimate in s (°/h).
    pub drift_deg_per_h: [f64; 3],
    /// Bias estimate in s (µg).
    pub bias_ug: [f64; 3],
    /// Zero-velocity updates accepted, rejected.
    pub zero_velocity: [u32; 2],
    /// Navigator steps the firmware saw refused.
    pub navigator_refused: u32,
}

/// The source as the reader last reported it.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct SourceView {
    /// What it is (`tcp:127.0.0.1:4444`, `file:…`, `serial:/dev/ttyACM0@115200`, `stdin`,
    /// `replay:…`).
    pub name: String,
    /// `waiting`, `connected` or `ended`.
    pub state: &'static str,
    /// Why it last went away, if it did.
    pub last_error: Option<String>,
}

/// One page update: everything the page shows, and the plot points it has not had yet.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Snapshot {
    /// Seconds since the monitor started.
    pub now_s: f64,
    /// Seconds since the last frame decoded (`None` before the first).
    pub age_s: Option<f64>,
    /// The interval between frame bursts as received lately (s; the median of the last 8):
    /// 1 s from the firmware, 1/speed s in a replay.
    pub frame_interval_s: Option<f64>,
    /// No frame yet, or none for the frame interval plus 1 s: the stream is frozen.
    pub stale: bool,
    /// Changes when the monitor starts over (a replay restarted): a page drops its plots.
    pub generation: u64,
    /// This snapshot starts a new generation for its reader: its points replace the page's.
    pub reset: bool,
    /// The source.
    pub source: SourceView,
    /// The link's counters.
    pub link: LinkCounters,
    /// Link data rate over the last 2 s (bytes/s).
    pub data_rate_bytes_per_s: f64,
    /// Counter and IMU sample of the last frame.
    pub last_seq: Option<u32>,
    /// IMU sample count of the last frame.
    pub last_sample: Option<u32>,
    /// The table.
    pub table: TableView,
    /// The navigation solution.
    pub nav: Option<NavView>,
    /// The real-time loop's health (the firmware's counters, as sent).
    pub status: Option<StatusReport>,
    /// The navigator.
    pub align: Option<AlignView>,
    /// Solution points `[t_s, table_angle_deg, table_rate_deg_per_s, yaw_deg]` after the
    /// cursor.
    pub points: Vec<[f64; 4]>,
    /// Alignment points `[t_s, sigma_heading_arcmin, sigma_level_e_arcsec,
    /// sigma_level_n_arcsec]` (0 before the filter) after the cursor.
    pub align_points: Vec<[f64; 4]>,
    /// Replay controls, when the source is a replay.
    pub replay: Option<ReplayView>,
    /// The recording, when one is made.
    pub recording: Option<RecordingView>,
}

/// `--record`: where, how much, and the first write that failed.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RecordingView {
    /// The file.
    pub path: String,
    /// Bytes written.
    pub bytes: u64,
    /// The first failed write (the stream goes on being decoded; the page shows this).
    pub error: Option<String>,
}

/// A replay's position and speed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ReplayView {
    /// Speed (× real time); `None` is as fast as the page can take it.
    pub speed: Option<f64>,
    /// Paused.
    pub paused: bool,
    /// Bytes replayed of the capture's total.
    pub done_bytes: u64,
    /// The capture's size (bytes).
    pub total_bytes: u64,
}

/// Where a page's event stream stands in the two histories.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Cursor {
    generation: Option<u64>,
    points: u64,
    align_points: u64,
}

/// A bounded history with a running index, so that a reader can ask for what is new.
#[derive(Clone, Debug, Default)]
struct History {
    items: VecDeque<[f64; 4]>,
    /// Index of the first item kept.
    base: u64,
}

impl History {
    fn push(&mut self, p: [f64; 4]) {
        if self.items.len() == HISTORY_LEN {
            self.items.pop_front();
            self.base += 1;
        }
        self.items.push_back(p);
    }
    fn end(&self) -> u64 {
        self.base + self.items.len() as u64
    }
    fn since(&self, from: u64) -> Vec<[f64; 4]> {
        let skip = from.saturating_sub(self.base) as usize;
        self.items.iter().skip(skip).copied().collect()
    }
}

/// The monitor's state: feed it bytes and source events, take snapshots.
#[derive(Debug, Default)]
pub struct MonitorState {
    split: FrameSplitter,
    /// Bytes since the last delimiter (a frame under way).
    pending: usize,
    link: LinkCounters,
    last_seq: Option<u32>,
    /// Bit i: frame `last_seq − i` arrived.
    recent: u64,
    last_sample: Option<u32>,
    last_frame_s: Option<f64>,
    gaps: VecDeque<f64>,
    generation: u64,
    table: TableView,
    last_table: Option<(f64, f64)>,
    nav: Option<NavView>,
    status: Option<StatusReport>,
    align: Option<AlignView>,
    points: History,
    align_points: History,
    rate: VecDeque<(f64, u64)>,
    source: SourceView,
    replay: Option<ReplayView>,
    recording: Option<RecordingView>,
}

impl MonitorState {
    /// A monitor of the source called `name`, not yet connected.
    pub fn new(name: &str) -> Self {
        Self {
            source: SourceView {
                name: name.to_string(),
                state: "waiting",
                last_error: None,
            },
            ..Self::default()
        }
    }

    /// The source is connected (or opened).
    pub fn connected(&mut self) {
        self.link.connects += 1;
        self.source.state = "connected";
    }

    /// The source went away (`why`), or ended for good: a frame under way is cut off and
    /// counted, and the next byte starts a new frame.
    pub fn disconnected(&mut self, why: &str, ended: bool) {
        if self.pending > 0 {
            self.link.truncated += 1;
        }
        self.pending = 0;
        self.split = FrameSplitter::default();
        if self.source.state == "connected" {
            self.link.disconnects += 1;
        }
        self.source.state = if ended { "ended" } else { "waiting" };
        self.source.last_error = Some(why.to_string());
    }

    /// The recording's state.
    pub fn set_recording(&mut self, r: RecordingView) {
        self.recording = Some(r);
    }

    /// The replay's position and speed.
    pub fn set_replay(&mut self, r: ReplayView) {
        self.replay = Some(r);
    }

    /// Takes the bytes read at `now_s`.
    pub fn ingest(&mut self, bytes: &[u8], now_s: f64) {
        self.link.bytes += bytes.len() as u64;
        self.rate.push_back((now_s, bytes.len() as u64));
        while self
            .rate
            .front()
            .is_some_and(|(t, _)| *t < now_s - RATE_WINDOW_S)
        {
            self.rate.pop_front();
        }
        for &b in bytes {
            if b == 0 {
                self.pending = 0;
            } else {
                self.pending += 1;
            }
            match self.split.push(b) {
                None => {}
                Some(Ok(f)) => self.frame(&f, now_s),
                Some(Err(DecodeError::Crc { .. })) => self.link.crc_errors += 1,
                Some(Err(_)) => self.link.junk += 1,
            }
        }
    }

    /// Counts `seq` against the highest counter seen: a forward gap is lost until a late
    /// frame fills it (`recent` remembers which of the last 64 arrived); far behind is a
    /// restart.
    fn count_seq(&mut self, seq: u32) {
        let Some(p) = self.last_seq else {
            self.last_seq = Some(seq);
            self.recent = 1;
            return;
        };
        let ahead = seq.wrapping_sub(p);
        let behind = p.wrapping_sub(seq);
        if ahead != 0 && ahead <= u32::MAX / 2 {
            self.link.lost += u64::from(ahead - 1);
            self.recent = self.recent.checked_shl(ahead).unwrap_or(0) | 1;
            self.last_seq = Some(seq);
        } else if behind >= RESTART_BEHIND {
            self.link.restarts += 1;
            self.recent = 1;
            self.last_seq = Some(seq);
        } else {
            self.link.out_of_order += 1;
            let bit = 1u64 << behind;
            if self.recent & bit == 0 {
                // Late, not lost after all.
                self.recent |= bit;
                self.link.lost = self.link.lost.saturating_sub(1);
            }
        }
    }

    fn frame(&mut self, f: &Frame, now_s: f64) {
        self.link.frames += 1;
        if let Some(t) = self.last_frame_s {
            let gap = now_s - t;
            if gap > BURST_S {
                if self.gaps.len() == 8 {
                    self.gaps.pop_front();
                }
                self.gaps.push_back(gap);
            }
        }
        self.last_frame_s = Some(now_s);
        self.count_seq(f.seq);
        self.last_sample = Some(f.sample);
        match &f.msg {
            Message::Solution(s) => {
                let angle = rins_core::turntable::angle::wrap_two_pi(s.table_angle_rad);
                if let Some((t0, a0)) = self.last_table {
                    let dt = s.time_s - t0;
                    if dt > 0.0 {
                        self.table.rate_deg_per_s = Some((wrap_pi(angle - a0) / dt).to_degrees());
                    }
                }
                self.last_table = Some((s.time_s, angle));
                self.table.angle_deg = Some(angle.to_degrees());
                let att = s.attitude_b();
                let nav = NavView {
                    time_s: s.time_s,
                    updates: s.updates,
                    lat_deg: s.nav.lat_rad.to_degrees(),
                    lon_deg: s.nav.lon_rad.to_degrees(),
                    height_m: s.nav.height_m,
                    v_enu_m_per_s: s.nav.v_n_m_per_s,
                    pitch_roll_yaw_deg: [
                        att.pitch_rad.to_degrees(),
                        att.roll_rad.to_degrees(),
                        att.yaw_rad.to_degrees(),
                    ],
                    rejected_samples: s.status.rejected_samples,
                };
                self.points.push([
                    s.time_s,
                    angle.to_degrees(),
                    self.table.rate_deg_per_s.unwrap_or(0.0),
                    nav.pitch_roll_yaw_deg[2],
                ]);
                self.nav = Some(nav);
            }
            Message::Status(st) => {
                match st.table_mode {
                    Some(TableMode::Running) => {
                        // Running again (a restarted controller): no fault is latched.
                        self.table.mode = Some("Running".into());
                        self.table.fault = None;
                        self.table.fault_sample = None;
                        self.table.fault_time_s = None;
                    }
                    Some(TableMode::Safe(fault)) => {
                        self.table.mode = Some("Safe".into());
                        if self.table.fault.is_none() {
                            self.table.fault = Some(format!("{fault:?}"));
                            self.table.fault_sample = Some(f.sample);
                            self.table.fault_time_s = self.nav.map(|n| n.time_s);
                        }
                    }
                    None => {}
                }
                self.status = Some(*st);
            }
            Message::Alignment(a) => {
                let v = align_view(a);
                self.align_points.push([
                    v.time_s,
                    v.sigma_heading_arcmin.unwrap_or(0.0),
                    v.sigma_level_arcsec.map_or(0.0, |s| s[0]),
                    v.sigma_level_arcsec.map_or(0.0, |s| s[1]),
                ]);
                self.align = Some(v);
            }
        }
    }

    /// Everything the page shows at `now_s`, with the plot points after `cursor`; the cursor
    /// moves past them.
    pub fn snapshot(&self, now_s: f64, cursor: &mut Cursor) -> Snapshot {
        let reset = cursor.generation != Some(self.generation);
        if reset {
            *cursor = Cursor {
                generation: Some(self.generation),
                ..Cursor::default()
            };
        }
        let points = self.points.since(cursor.points);
        let align_points = self.align_points.since(cursor.align_points);
        cursor.points = self.points.end();
        cursor.align_points = self.align_points.end();
        let bytes: u64 = self
            .rate
            .iter()
            .filter(|(t, _)| *t >= now_s - RATE_WINDOW_S)
            .map(|(_, n)| n)
            .sum();
        let age_s = self.last_frame_s.map(|t| (now_s - t).max(0.0));
        let frame_interval_s = median(&self.gaps);
        Snapshot {
            now_s,
            age_s,
            frame_interval_s,
            stale: age_s.is_none_or(|a| a > frame_interval_s.unwrap_or(0.0) + STALE_AFTER_S),
            generation: self.generation,
            reset,
            source: self.source.clone(),
            link: self.link,
            data_rate_bytes_per_s: bytes as f64 / RATE_WINDOW_S,
            last_seq: self.last_seq,
            last_sample: self.last_sample,
            table: self.table.clone(),
            nav: self.nav,
            status: self.status,
            align: self.align,
            points,
            align_points,
            replay: self.replay,
            recording: self.recording.clone(),
        }
    }

    /// The link's counters.
    pub fn link(&self) -> LinkCounters {
        self.link
    }

    /// The state after a restart of the source (a replay played again): nothing seen yet,
    /// the same recording, a new generation.
    pub fn restarted(&self) -> Self {
        let mut s = Self::new(&self.source.name);
        s.recording = self.recording.clone();
        s.generation = self.generation + 1;
        s
    }

    /// `waiting`, `connected` or `ended`.
    pub fn source_state(&self) -> &'static str {
        self.source.state
    }

    /// The recording's state.
    pub fn recording(&self) -> Option<&RecordingView> {
        self.recording.as_ref()
    }
}

fn median(xs: &VecDeque<f64>) -> Option<f64> {
    let mut v: Vec<f64> = xs.iter().copied().collect();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => v.get(n / 2).copied(),
        _ => Some(0.5 * (v.get(n / 2 - 1)? + v.get(n / 2)?)),
    }
}

fn align_view(a: &AlignmentReport) -> AlignView {
    AlignView {
        mode: match a.mode {
            AlignMode::CoarseAlign => "CoarseAlign",
            AlignMode::FineAlign => "FineAlign",
            AlignMode::Navigate => "Navigate",
        },
        time_s: a.time_s,
        sigma_level_arcsec: a.sigma_level_rad.map(|s| s.map(|x| x * ARCSEC_PER_RAD)),
        sigma_heading_arcmin: a.sigma_heading_rad.map(|x| x * ARCSEC_PER_RAD / 60.0),
        drift_deg_per_h: a.drift_s_rad_per_s.map(|x| x * DEG_PER_H_PER_RAD_PER_S),
        bias_ug: a.bias_s_m_per_s2.map(|x| x * UG_PER_M_PER_S2),
        zero_velocity: [
            a.counters.zero_velocity_accepted,
            a.counters.zero_velocity_rejected,
        ],
        navigator_refused: a.counters.navigator_refused,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rins_telemetry::{encode, StatusReport, MAX_WIRE_LEN};

    fn feed(m: &mut MonitorState, seqs: &[u32], t0: f64) {
        for (i, &seq) in seqs.iter().enumerate() {
            let f = Frame {
                seq,
                sample: seq,
                msg: Message::Status(StatusReport::default()),
            };
            let mut buf = [0u8; MAX_WIRE_LEN];
            m.ingest(encode(&f, &mut buf).unwrap(), t0 + i as f64);
        }
    }

    #[test]
    fn late_frames_are_out_of_order_not_lost_and_a_restart_is_neither() {
        let mut m = MonitorState::new("t");
        feed(&mut m, &[1, 2, 5, 3, 4, 6], 0.0);
        let l = m.link();
        assert_eq!((l.frames, l.lost, l.out_of_order, l.restarts), (6, 0, 2, 0));
        // A duplicate is out of order and fills nothing; a real gap stays lost.
        feed(&mut m, &[6, 9], 10.0);
        let l = m.link();
        assert_eq!((l.lost, l.out_of_order), (2, 3));
        // Far ahead (190 lost), then the controller restarts: its counter from 0 again, more
        // than 64 behind, and counted on from there (one more lost).
        feed(&mut m, &[200, 201, 0, 1, 3], 20.0);
        let l = m.link();
        assert_eq!((l.lost, l.out_of_order, l.restarts), (193, 3, 1));
        // Across the u32 wrap: forward by 2.
        let mut w = MonitorState::new("w");
        feed(&mut w, &[u32::MAX, 1], 0.0);
        assert_eq!((w.link().lost, w.link().restarts), (1, 0));
        // Late by more than 64 is a restart (the window of what is remembered).
        let mut r = MonitorState::new("r");
        feed(&mut r, &[100, 36], 0.0);
        assert_eq!((r.link().out_of_order, r.link().restarts), (0, 1));
    }

    #[test]
    fn stale_is_one_frame_interval_plus_a_second_without_a_frame() {
        let mut c = Cursor::default();
        assert!(
            MonitorState::new("t").snapshot(0.0, &mut c).stale,
            "no frame yet"
        );
        // Bursts of three frames 1 ms apart, a second apart: one arrival a second.
        let mut b = MonitorState::new("b");
        for k in 0..10u32 {
            for j in 0..3 {
                let f = Frame {
                    seq: 3 * k + j,
                    sample: k,
                    msg: Message::Status(StatusReport::default()),
                };
                let mut buf = [0u8; MAX_WIRE_LEN];
                b.ingest(
                    encode(&f, &mut buf).unwrap(),
                    f64::from(k) + 0.001 * f64::from(j),
                );
            }
        }
        let last = 9.002;
        let s = b.snapshot(last + 1.9, &mut c);
        assert_eq!(
            s.frame_interval_s.map(|x| (x * 1e6).round() / 1e6),
            Some(0.998)
        );
        assert!(!s.stale, "1.9 s: the next frame is only 0.9 s late");
        assert!(
            b.snapshot(last + 2.1, &mut c).stale,
            "2.1 s: over a second late"
        );
        // The data rate forgets a frozen stream.
        assert_eq!(b.snapshot(last + 2.1, &mut c).data_rate_bytes_per_s, 0.0);
    }

    #[test]
    fn a_restart_starts_a_new_generation_for_every_reader() {
        let mut m = MonitorState::new("t");
        feed(&mut m, &[0, 1], 0.0);
        let mut c = Cursor::default();
        let s = m.snapshot(5.0, &mut c);
        assert!(s.reset, "a new reader starts from nothing");
        assert!(!m.snapshot(5.2, &mut c).reset);
        let m2 = m.restarted();
        let s = m2.snapshot(5.4, &mut c);
        assert!(s.reset && s.generation == 1 && s.link.frames == 0);
    }
}
