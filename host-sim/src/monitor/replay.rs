//! `monitor --replay CAPTURE`: a finished capture played back at a chosen speed, paced by its
//! frames' IMU sample counts (`Frame::sample` at `--imu-rate-hz`), so the page shows it as it
//! came. Bytes that are not a frame go out with the frame before them. The page's controls
//! change the speed, pause, and start again.

use std::time::{Duration, Instant};

use rins_telemetry::decode;

/// The replay's controls (set by the page, read by the player).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReplayControl {
    /// × real time; `None`: as fast as it can.
    pub speed: Option<f64>,
    /// Paused.
    pub paused: bool,
    /// Start again from the first byte (cleared by the player).
    pub restart: bool,
}

impl ReplayControl {
    /// Applies a page command: `speed=X` (X > 0 and ≤ 10⁶, or `max`), `pause`, `resume`,
    /// `restart`.
    pub fn apply(&mut self, cmd: &str) -> Result<(), String> {
        match cmd.trim() {
            "pause" => self.paused = true,
            "resume" => self.paused = false,
            "restart" => self.restart = true,
            "speed=max" => self.speed = None,
            c => {
                let v = c
                    .strip_prefix("speed=")
                    .and_then(|v| v.parse::<f64>().ok())
                    .filter(|v| v.is_finite() && *v > 0.0 && *v <= 1e6)
                    .ok_or_else(|| {
                        format!(
                            "unknown command {c:?}: expected speed=X (0 < X <= 1e6, or max), \
                             pause, resume or restart"
                        )
                    })?;
                self.speed = Some(v);
            }
        }
        Ok(())
    }
}

/// One piece of the capture: the bytes up to and including a delimiter, and when it is due
/// (capture seconds).
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// Byte range in the capture.
    pub range: std::ops::Range<usize>,
    /// Due time (s of the capture).
    pub due_s: f64,
    /// The recording's source went away after this piece (`FILE.events.csv`).
    pub cut_after: bool,
}

/// The byte offsets at which a recording's source went away, from the events file beside it
/// (`record::events_path`); none when there is no such file. Lines that do not parse are
/// skipped: the recording itself is what is replayed.
pub fn recorded_cuts(capture: &std::path::Path) -> Vec<usize> {
    let Ok(text) = std::fs::read_to_string(super::record::events_path(capture)) else {
        return Vec::new();
    };
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let mut f = l.split(',');
            let (_, off, ev) = (f.next()?, f.next()?, f.next()?);
            (ev == "disconnect").then(|| off.parse().ok()).flatten()
        })
        .collect()
}

/// Cuts `capture` at its delimiters and dates each piece by its frame's sample count, from 0
/// at the first frame. A piece that is not a frame is due with the one before (those before
/// the first frame, with it). A count that goes back (the controller restarted) is due at
/// once, and the time after it runs on from there.
pub fn pieces(capture: &[u8], imu_rate_hz: f64, cuts: &[usize]) -> Vec<Piece> {
    let mut out = Vec::new();
    let mut start = 0;
    // (due, sample count in s) of the last frame.
    let mut last_frame: Option<(f64, f64)> = None;
    for (i, &b) in capture.iter().enumerate() {
        let last = i + 1 == capture.len();
        let cut = cuts.contains(&(i + 1));
        if b != 0 && !last && !cut {
            continue;
        }
        let body = capture.get(start..=i).unwrap_or(&[]);
        if let Ok(f) = decode(body) {
            let t = f64::from(f.sample) / imu_rate_hz;
            last_frame = Some(match last_frame {
                None => (0.0, t),
                Some((due, t0)) => (due + (t - t0).max(0.0), t),
            });
        }
        out.push(Piece {
            range: start..i + 1,
            due_s: last_frame.map_or(0.0, |(d, _)| d),
            cut_after: cut,
        });
        start = i + 1;
    }
    out
}

/// Most bytes handed on in one step (so `max` speed still shows progress and never holds
/// the monitor's state for long).
const MAX_STEP_BYTES: usize = 65_536;

/// What the player needs from the monitor.
pub trait Player {
    /// The controls now.
    fn control(&self) -> ReplayControl;
    /// Clears the restart request.
    fn restarted(&self);
    /// Hands bytes on; `done` of `total` replayed.
    fn play(&self, bytes: &[u8], done: u64, total: u64, ctl: ReplayControl);
    /// The replay starts again: the monitor forgets what it saw.
    fn reset(&self);
    /// The capture is done (the page keeps the last state; a restart plays it again).
    fn finished(&self);
    /// The recorded source went away here, and came back.
    fn cut(&self);
    /// The monitor is stopping.
    fn stopping(&self) -> bool;
}

/// Plays `capture` until it is done and no restart is asked for (or, with `exit_at_end`,
/// until it is done).
pub fn play(capture: &[u8], cuts: &[usize], imu_rate_hz: f64, p: &dyn Player, exit_at_end: bool) {
    let pieces = pieces(capture, imu_rate_hz, cuts);
    let total = capture.len() as u64;
    'again: loop {
        // Capture time reached so far, advanced by wall time × speed.
        let mut clock_s = 0.0;
        let mut last = Instant::now();
        let mut i = 0;
        while i < pieces.len() {
            if p.stopping() {
                return;
            }
            let ctl = p.control();
            if ctl.restart {
                p.restarted();
                p.reset();
                continue 'again;
            }
            let now = Instant::now();
            let wall = now.duration_since(last).as_secs_f64();
            last = now;
            if !ctl.paused {
                clock_s += ctl.speed.map_or(f64::INFINITY, |s| wall * s);
            }
            let mut j = i;
            let from = pieces.get(i).map_or(0, |x| x.range.start);
            while let Some(piece) = pieces.get(j) {
                if piece.due_s > clock_s
                    || ctl.paused
                    || (j > i && piece.range.end - from > MAX_STEP_BYTES)
                {
                    break;
                }
                j += 1;
                if piece.cut_after {
                    break;
                }
            }
            if j > i {
                let (a, b) = (
                    pieces.get(i).map_or(0, |x| x.range.start),
                    pieces.get(j - 1).map_or(0, |x| x.range.end),
                );
                p.play(capture.get(a..b).unwrap_or(&[]), b as u64, total, ctl);
                // A disconnect at the very end is the end (`finished` below counts it).
                if j < pieces.len() && pieces.get(j - 1).is_some_and(|x| x.cut_after) {
                    p.cut();
                }
                i = j;
            } else {
                std::thread::sleep(Duration::from_millis(10));
            }
        }
        p.finished();
        if exit_at_end {
            return;
        }
        while !p.control().restart {
            if p.stopping() {
                return;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        p.restarted();
        p.reset();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rins_telemetry::{encode, Frame, Message, StatusReport, MAX_WIRE_LEN};

    fn frame(seq: u32, sample: u32) -> Vec<u8> {
        let f = Frame {
            seq,
            sample,
            msg: Message::Status(StatusReport::default()),
        };
        let mut buf = [0u8; MAX_WIRE_LEN];
        encode(&f, &mut buf).unwrap().to_vec()
    }

    #[test]
    fn pieces_are_dated_by_sample_count_and_junk_goes_with_the_frame_before() {
        let mut cap = frame(0, 200);
        cap.extend([0x09, 0x11, 0x00]); // not a frame
        cap.extend(frame(1, 600));
        cap.extend(frame(2, 400)); // a count that goes back (a restart): due at once
        cap.extend(frame(3, 500)); // and on from there
        cap.extend([0x07, 0x07]); // cut off, no delimiter
        let p = pieces(&cap, 200.0, &[]);
        let due: Vec<f64> = p.iter().map(|x| x.due_s).collect();
        assert_eq!(due, [0.0, 0.0, 2.0, 2.0, 2.5, 2.5]);
        // Junk before the first frame (a recording started mid-frame) is due with it.
        let mut late = vec![0x33, 0x44, 0x00];
        late.extend(frame(0, 100_000));
        late.extend(frame(1, 100_200));
        let due: Vec<f64> = pieces(&late, 200.0, &[]).iter().map(|x| x.due_s).collect();
        assert_eq!(due, [0.0, 0.0, 1.0]);
        assert_eq!(
            p.last().unwrap().range.end,
            cap.len(),
            "every byte is in a piece"
        );
        assert!(p.windows(2).all(|w| w[0].range.end == w[1].range.start));
        assert!(pieces(&[], 200.0, &[]).is_empty());
        // A recorded disconnect cuts a piece where it happened, mid-frame or not.
        let cut = pieces(&cap, 200.0, &[5]);
        assert_eq!(cut[0].range, 0..5);
        assert!(cut[0].cut_after && !cut[1].cut_after);
        assert_eq!(cut[1].range.start, 5);
    }

    #[test]
    fn commands_are_checked() {
        let mut c = ReplayControl {
            speed: Some(1.0),
            paused: false,
            restart: false,
        };
        c.apply("speed=2.5").unwrap();
        assert_eq!(c.speed, Some(2.5));
        c.apply(" pause\n").unwrap();
        assert!(c.paused);
        c.apply("resume").unwrap();
        c.apply("restart").unwrap();
        c.apply("speed=max").unwrap();
        assert_eq!((c.speed, c.paused, c.restart), (None, false, true));
        for bad in [
            "speed=0",
            "speed=1e7",
            "speed=NaN",
            "speed=-3",
            "stop",
            "speed=",
        ] {
            assert!(c.apply(bad).is_err(), "{bad}");
        }
        assert_eq!(c.speed, None, "a refused command changes nothing");
    }
}
