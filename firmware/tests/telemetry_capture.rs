//! Decodes the telemetry the QEMU run wrote to its UART (`RINS_TELEMETRY_CAPTURE=FILE`, set by
//! check.sh) and checks it against the host run: every frame intact and on time, the
//! injected overrun reported, and the last solution equal bit for bit to the host's.
//! Without the variable there is nothing to decode and the test says so.

use rins_firmware::app::{replay, scenario};
use rins_firmware::rins_telemetry::{FrameSplitter, Message};

#[test]
fn qemu_telemetry_decodes_and_matches_the_host_run() {
    let Some(path) = std::env::var_os("RINS_TELEMETRY_CAPTURE") else {
        eprintln!("RINS_TELEMETRY_CAPTURE not set: no capture to decode (check.sh sets it)");
        return;
    };
    let bytes = std::fs::read(path).unwrap();
    let mut splitter = FrameSplitter::default();
    let frames: Vec<_> = bytes
        .iter()
        .filter_map(|&b| splitter.push(b))
        .map(|r| r.expect("every frame decodes"))
        .collect();
    let every = scenario::TELEMETRY_EVERY_SAMPLES;
    let n = (scenario::TOTAL_SAMPLES / every) as usize;
    assert_eq!(
        frames.len(),
        2 * n,
        "one solution and one status frame per second"
    );
    let mut host = Vec::new();
    replay::run(|k, sol| {
        if (k + 1) % every == 0 {
            host.push(*sol);
        }
    })
    .unwrap();
    let mut overrun_seen_at = None;
    for (i, pair) in frames.chunks(2).enumerate() {
        let due = (i as u32 + 1) * every;
        for (j, f) in pair.iter().enumerate() {
            assert_eq!(f.seq, (2 * i + j) as u32, "no frame lost");
            assert_eq!(f.sample, due, "frame {} on time", f.seq);
        }
        match (&pair[0].msg, &pair[1].msg) {
            (Message::Solution(s), Message::Status(st)) => {
                assert_eq!(*s, host[i], "solution at sample {due} equals the host's");
                if st.imu_overruns > 0 && overrun_seen_at.is_none() {
                    overrun_seen_at = Some(due);
                }
                assert!(st.telemetry_dropped == 0 && st.control_overruns == 0);
            }
            other => panic!("frame pair {i}: {other:?}"),
        }
    }
    // The overrun is in the first status frame after it, and that frame is on time.
    let first = overrun_seen_at.expect("the injected overrun is reported");
    assert!(first > scenario::OVERRUN_AT_SAMPLE && first - scenario::OVERRUN_AT_SAMPLE <= every);
    println!(
        "{} frames decoded; overrun reported at sample {first}",
        frames.len()
    );
}
