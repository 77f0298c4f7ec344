//! Decodes the telemetry the QEMU run wrote to its UART (`RINS_TELEMETRY_CAPTURE=FILE`, set by
//! check.sh) and checks it against the host run: every frame intact and on time, the
//! injected overrun reported, every solution and alignment report equal bit for bit to the
//! host's, and the navigator's modes in order (coarse, fine from 120 s, navigate from 420 s).
//! The run is reset once (the warm restart, `app::warm`): the frame counter starts again at
//! 0 with the first slot after the reset, and no slot is missing.
//!
//! The capture exists only after the QEMU run, so the test is `#[ignore]`d: a plain
//! `cargo test --tests` (check.sh's host-test step, before QEMU has run) lists it as ignored,
//! never as passed. check.sh runs it after QEMU with `--ignored` and the variable set; run
//! that way, a missing variable or an unreadable capture fails the test.

use rins_firmware::app::{downlink::FRAMES_PER_SLOT, replay, scenario};
use rins_firmware::rins_telemetry::{AlignMode, FrameSplitter, Message};

#[test]
#[ignore = "needs the QEMU capture: RINS_TELEMETRY_CAPTURE=FILE cargo test ... -- --ignored (check.sh)"]
fn qemu_telemetry_decodes_and_matches_the_host_run() {
    let Some(path) = std::env::var_os("RINS_TELEMETRY_CAPTURE") else {
        panic!(
            "RINS_TELEMETRY_CAPTURE is not set: there is no capture to decode. Run check.sh \
             (it sets it to target/check/telemetry.bin after the QEMU run), or set it to a \
             capture written by the QEMU self-check"
        );
    };
    let bytes = std::fs::read(&path)
        .unwrap_or_else(|e| panic!("cannot read the capture {}: {e}", path.to_string_lossy()));
    assert!(
        !bytes.is_empty(),
        "the capture {} is empty",
        path.to_string_lossy()
    );
    let mut splitter = FrameSplitter::default();
    let frames: Vec<_> = bytes
        .iter()
        .filter_map(|&b| splitter.push(b))
        .map(|r| r.expect("every frame decodes"))
        .collect();
    let every = scenario::TELEMETRY_EVERY_SAMPLES;
    let n = (scenario::TOTAL_SAMPLES / every) as usize;
    let per = FRAMES_PER_SLOT as usize;
    assert_eq!(
        frames.len(),
        per * n,
        "one solution, one status and one alignment frame per second"
    );
    let mut host = Vec::new();
    replay::run(|k, nav| {
        if (k + 1) % every == 0 {
            host.push((nav.solution(), nav.alignment_report()));
        }
    })
    .unwrap();
    let mut overrun_seen_at = None;
    let mut modes: Vec<(u32, AlignMode)> = Vec::new();
    // The first slot after the reset: its frame counter starts at 0 (a new boot).
    let reboot_slot = (scenario::RESET_AT_SAMPLE / every) as usize;
    for (i, slot) in frames.chunks(per).enumerate() {
        let due = (i as u32 + 1) * every;
        let first = if i >= reboot_slot { reboot_slot } else { 0 };
        for (j, f) in slot.iter().enumerate() {
            assert_eq!(f.seq, (per * (i - first) + j) as u32, "no frame lost");
            assert_eq!(f.sample, due, "frame {} on time", f.seq);
        }
        match (&slot[0].msg, &slot[1].msg, &slot[2].msg) {
            (Message::Solution(s), Message::Status(st), Message::Alignment(a)) => {
                assert_eq!(*s, host[i].0, "solution at sample {due} equals the host's");
                assert_eq!(*a, host[i].1, "alignment at sample {due} equals the host's");
                if modes.last().map(|m| m.1) != Some(a.mode) {
                    modes.push((due, a.mode));
                }
                if st.imu_overruns > 0 && overrun_seen_at.is_none() {
                    overrun_seen_at = Some(due);
                }
                assert!(st.telemetry_dropped == 0 && st.control_overruns == 0);
            }
            other => panic!("frame slot {i}: {other:?}"),
        }
    }
    // The transitions fall on telemetry samples (120 s and 420 s are whole seconds). The
    // coarse solution is the IMU task's own, so the frame at 120 s reports FineAlign; the
    // end of fine alignment is decided by the filter task's outcome, applied at the next
    // sample (after that second's frame went out), so Navigate shows one frame later.
    let rate = scenario::IMU_RATE_HZ;
    let coarse_end = (scenario::COARSE_S as u32) * rate;
    let fine_end = ((scenario::COARSE_S + scenario::FINE_S) as u32) * rate;
    assert_eq!(
        modes,
        vec![
            (every, AlignMode::CoarseAlign),
            (coarse_end, AlignMode::FineAlign),
            (fine_end + every, AlignMode::Navigate)
        ]
    );
    // The overrun is in the first status frame after it, and that frame is on time.
    let first = overrun_seen_at.expect("the injected overrun is reported");
    assert!(first > scenario::OVERRUN_AT_SAMPLE && first - scenario::OVERRUN_AT_SAMPLE <= every);
    println!(
        "{} frames decoded; overrun reported at sample {first}",
        frames.len()
    );
}
