//! A telemetry capture built frame by frame, with the values the monitor must show for it
//! known from the construction (never from the monitor's own decoder), and helpers to run the
//! `rins-sim monitor` binary.
#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use rins_core::attitude::Euler;
use rins_core::ins::{GapReport, Solution, SolutionStatus};
use rins_core::strapdown::NavState;
use rins_core::turntable::{TableFault, TableMode};
use rins_telemetry::{
    decode, encode, AlignMode, AlignmentCounters, AlignmentReport, DecodeError, Frame, Message,
    StatusReport, MAX_WIRE_LEN,
};

/// The firmware's IMU rate: one telemetry slot (solution, status, alignment) a second.
pub const RATE_HZ: u32 = 200;

/// The frame of slot `k` (1-based second), kind `j` (0 solution, 1 status, 2 alignment).
pub fn slot_frame(seq: u32, k: u32, j: u32, fault_at: u32) -> Frame {
    let t = f64::from(k);
    // 10°/s until the fault, then held.
    let held = k.min(fault_at);
    let angle = (10.0 * f64::from(held)).to_radians();
    let msg = match j {
        0 => Message::Solution(Solution {
            time_s: t,
            updates: u64::from(k) * 100,
            nav: NavState {
                q_sn: [1.0, 0.0, 0.0, 0.0],
                v_n_m_per_s: [0.0; 3],
                lat_rad: 0.7,
                lon_rad: 2.4,
                height_m: 10.0,
            },
            table_angle_rad: angle,
            table_axis_b: [0.0, 0.0, 1.0],
            outer_angle_rad: 0.0,
            outer_axis_b: None,
            status: SolutionStatus::default(),
            gap: GapReport::default(),
        }),
        1 => Message::Status(StatusReport {
            imu_samples: k * RATE_HZ,
            imu_overruns: u32::from(k >= 40),
            control_ticks: k * 100,
            table_mode: Some(if k >= fault_at {
                TableMode::Safe(TableFault::Stall)
            } else {
                TableMode::Running
            }),
            table_faults: u32::from(k >= fault_at),
            ..StatusReport::default()
        }),
        _ => Message::Alignment(AlignmentReport {
            mode: if k < 30 {
                AlignMode::CoarseAlign
            } else if k < 90 {
                AlignMode::FineAlign
            } else {
                AlignMode::Navigate
            },
            time_s: t,
            attitude_b: Euler::default(),
            sigma_level_rad: (k >= 30).then_some([1e-5, 1e-5]),
            sigma_heading_rad: (k >= 30).then_some(1e-3 / f64::from(k)),
            drift_s_rad_per_s: [0.0; 3],
            bias_s_m_per_s2: [0.0; 3],
            sigma_drift_s_rad_per_s: None,
            sigma_bias_s_m_per_s2: None,
            counters: AlignmentCounters::default(),
        }),
    };
    Frame {
        seq,
        sample: k * RATE_HZ,
        msg,
    }
}

/// Wire bytes of a frame.
pub fn wire(f: &Frame) -> Vec<u8> {
    let mut buf = [0u8; MAX_WIRE_LEN];
    encode(f, &mut buf).expect("encodes").to_vec()
}

/// `frame`'s wire bytes with one bit flipped so that it fails its CRC (not its COBS).
pub fn crc_broken(f: &Frame) -> Vec<u8> {
    let good = wire(f);
    for i in (1..good.len() - 1).rev() {
        let mut w = good.clone();
        w[i] ^= 0x10;
        if w[i] != 0 && matches!(decode(&w), Err(DecodeError::Crc { .. })) {
            return w;
        }
    }
    panic!("no single-bit flip gives a CRC error");
}

/// What the monitor must show for a [`Capture`].
#[derive(Clone, Debug, serde::Serialize)]
pub struct Expected {
    pub frames: u64,
    pub lost: u64,
    pub out_of_order: u64,
    pub crc_errors: u64,
    pub junk: u64,
    pub truncated: u64,
    pub table_angle_deg: f64,
    pub table_rate_deg_per_s: f64,
    pub table_mode: String,
    pub table_fault: String,
    pub table_fault_sample: u32,
    pub nav_mode: String,
    pub sigma_heading_arcmin: f64,
    pub imu_overruns: u32,
    pub last_seq: u32,
    pub last_sample: u32,
}

/// A capture of `slots` seconds: one frame lost on the link (seq 50's slot frame never
/// sent), junk bytes, a frame with a flipped bit, the table stalled at `fault_at` s, and a
/// frame cut off at the very end.
pub struct Capture {
    pub bytes: Vec<u8>,
    pub expected: Expected,
}

pub fn capture(slots: u32, fault_at: u32) -> Capture {
    assert!(slots > 90 && fault_at > 2 && fault_at < slots);
    let mut bytes = Vec::new();
    let mut frames = 0;
    let mut seq = 0;
    for k in 1..=slots {
        for j in 0..3 {
            let f = slot_frame(seq, k, j, fault_at);
            seq += 1;
            match f.seq {
                50 => continue, // lost on the link
                20 => bytes.extend(crc_broken(&f)),
                _ => {
                    bytes.extend(wire(&f));
                    frames += 1;
                }
            }
            if f.seq == 30 {
                // Line noise between frames: one body that is not a frame.
                bytes.extend_from_slice(&[0x09, 0x11, 0x22, 0x00]);
            }
        }
    }
    // The start of one more frame, cut off.
    let tail = wire(&slot_frame(seq, slots + 1, 0, fault_at));
    bytes.extend_from_slice(&tail[..tail.len() / 2]);
    let last = slots;
    let held = last.min(fault_at);
    Capture {
        bytes,
        expected: Expected {
            frames,
            // Seq 20 was refused for its CRC: a gap in the counter, as seq 50's loss is.
            lost: 2,
            out_of_order: 0,
            crc_errors: 1,
            junk: 1,
            truncated: 1,
            table_angle_deg: (10.0 * f64::from(held)) % 360.0,
            table_rate_deg_per_s: 0.0,
            table_mode: "Safe".into(),
            table_fault: "Stall".into(),
            table_fault_sample: fault_at * RATE_HZ,
            nav_mode: "Navigate".into(),
            sigma_heading_arcmin: 1e-3 / f64::from(last) * (180.0 / std::f64::consts::PI) * 60.0,
            imu_overruns: 1,
            last_seq: seq - 1,
            last_sample: last * RATE_HZ,
        },
    }
}

/// A running `rins-sim monitor`, killed when dropped.
pub struct Monitor {
    pub child: Child,
    pub addr: String,
}

impl Drop for Monitor {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Starts `rins-sim monitor ARGS --listen 127.0.0.1:0` and reads the address it serves.
pub fn start(args: &[&str], stdin: Stdio) -> Monitor {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rins-sim"))
        .arg("monitor")
        .args(args)
        .args(["--listen", "127.0.0.1:0"])
        .stdin(stdin)
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("rins-sim starts");
    let out = child.stdout.take().expect("stdout");
    let mut line = String::new();
    BufReader::new(out)
        .read_line(&mut line)
        .expect("a first line");
    let addr = line
        .split("http://")
        .nth(1)
        .and_then(|r| r.split('/').next())
        .unwrap_or_else(|| panic!("no address in {line:?}"))
        .to_string();
    assert!(
        line.contains("loopback only"),
        "says it is loopback only: {line}"
    );
    Monitor { child, addr }
}

/// One HTTP request; returns status and body.
pub fn http(addr: &str, method: &str, path: &str, host: &str, body: &str) -> (u16, String) {
    let mut s = TcpStream::connect(addr).expect("connects");
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    // The page's commands carry the monitor's header (see `raw` for requests without it).
    let extra = if method == "POST" {
        "X-Rins-Monitor: 1\r\n"
    } else {
        ""
    };
    write!(
        s,
        "{method} {path} HTTP/1.1\r\nHost: {host}\r\n{extra}Content-Length: {}\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    let mut resp = String::new();
    let _ = s.read_to_string(&mut resp);
    let code = resp
        .split(' ')
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or(0);
    let body = resp
        .split_once("\r\n\r\n")
        .map(|x| x.1)
        .unwrap_or("")
        .to_string();
    (code, body)
}

/// `/state` as JSON.
pub fn state(addr: &str) -> serde_json::Value {
    let (code, body) = http(addr, "GET", "/state", addr, "");
    assert_eq!(code, 200, "/state: {body}");
    serde_json::from_str(&body).expect("/state is JSON")
}

/// Polls `/state` until `done` holds (or fails after `secs`).
pub fn wait_for(
    addr: &str,
    secs: u64,
    what: &str,
    done: impl Fn(&serde_json::Value) -> bool,
) -> serde_json::Value {
    let t0 = Instant::now();
    loop {
        let s = state(addr);
        if done(&s) {
            return s;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(secs),
            "{what}: not within {secs} s; last state {s}"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// A request written as given; returns the status.
pub fn raw(addr: &str, request: &str) -> u16 {
    let mut s = TcpStream::connect(addr).expect("connects");
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    s.write_all(request.as_bytes()).unwrap();
    let mut resp = String::new();
    let _ = s.read_to_string(&mut resp);
    resp.split(' ')
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or(0)
}
