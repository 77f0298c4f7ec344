//! The warm restart on the host (`app::warm`, `app::replay`): the QEMU scenario reset at
//! 500.5 s and resumed from the checkpoint of 500.25 s, against the same run without the
//! reset; a stale checkpoint sends the navigation side back to alignment; a checkpoint is
//! never written with a filter job in flight.

mod common;

use rins_firmware::app::checkpoint::{Slots, CHECKPOINT_PAYLOAD_BYTES};
use rins_firmware::app::nav::{NavLoop, SampleOutcome, MAX_RESUME_GAP_SAMPLES};
use rins_firmware::app::replay::{run_with, Reset};
use rins_firmware::app::{scenario, selfcheck, warm};
use rins_firmware::rins_core::navigator::Mode;

#[test]
fn a_reset_in_navigation_resumes_and_costs_what_the_encoder_cannot_tell() {
    let clean = run_with(Reset::Never, |_, _| {}).unwrap();
    let reset = run_with(Reset::At(scenario::RESET_AT_SAMPLE), |_, _| {}).unwrap();
    let (ec, er) = (
        selfcheck::nav_errors(&clean.solution),
        selfcheck::nav_errors(&reset.solution),
    );
    println!("without the reset: {ec:?}\nwith the reset:    {er:?}");
    // Checkpoints once a second from 0.25 s: the one at 500.25 s is the 501st.
    assert_eq!(reset.resumed_seq, Some(501));
    let st = reset.solution.status;
    // The reset leaves 60 periods unseen (50 since the checkpoint, 10 of reboot): within the
    // 0.5 s bridge, so they are rebuilt from both sides (docs/physics.md §4.10) and none is
    // lost.
    assert_eq!(selfcheck::reset_gap_samples(), 50 + 10);
    assert_eq!(st.lost_samples, selfcheck::expected_lost_samples());
    assert_eq!(selfcheck::expected_lost_samples(), 0);
    assert!(st.filled_samples >= 60, "{st:?}");
    // Every period is on the clock: the solution (of the last update) is at the plant's
    // clock or one period behind it, to round-off.
    let dt = 1.0 / f64::from(scenario::IMU_RATE_HZ);
    let truth_s = f64::from(reset.plant_samples) * dt;
    let behind = truth_s - reset.solution.time_s;
    assert!(
        behind.abs() < 1e-6 || (behind - dt).abs() < 1e-6,
        "{}",
        reset.solution.time_s
    );
    // The bridge's rotation about U comes from the gyro fitted through both sides, the
    // encoder only confirming it, so not even the encoder's LSB (2π/2²⁴ = 3.7e-7 rad, which
    // as a tilt would grow into ½gφt² ≤ 9 mm over the 99.5 s to the end) is paid: measured
    // 8.0e-6 m added to the run without the reset (held as a lost span, the reset cost
    // 3.07 mm). Bound 1 cm, the LSB's.
    assert!(
        (er.position_m - ec.position_m).abs() < 0.01,
        "{er:?} vs {ec:?}"
    );
    assert!(
        (er.velocity_m_per_s - ec.velocity_m_per_s).abs() < 9.81 * 1.9e-7 * 100.0,
        "{er:?}"
    );
    assert!(
        (er.attitude_arcsec - ec.attitude_arcsec).abs() < 0.1,
        "{er:?}"
    );
    // Both runs carry the scenario's 10-sample gap at 480 s, bridged from both sides: 1.3e-5 m
    // at the end (7.0 µm without the gap). Bound 1e-4 m (the clean run's was).
    assert!(ec.position_m < 1e-4, "{ec:?}");
}

#[test]
fn a_stale_checkpoint_restarts_the_alignment() {
    let (clock, mut imu, mut encoder) = common::scenario_parts();
    let cfg = scenario::navigator_config();
    let fp = warm::fingerprint(&cfg);
    let (mut nav, mut stage) = NavLoop::new(cfg).unwrap();
    let mut slots = Slots::<CHECKPOINT_PAYLOAD_BYTES>::zeroed();
    let mut buf = [0u8; CHECKPOINT_PAYLOAD_BYTES];
    let end = (scenario::COARSE_S as u32 + 10) * scenario::IMU_RATE_HZ;
    let mut refused_in_flight = 0;
    while clock.samples() < end {
        let job = nav.on_sample(&mut imu, || encoder.read_angle_rad()).job();
        if job.is_some() {
            // A job in flight: the two halves are not of one instant.
            let r = warm::save(&mut slots, &mut buf, fp, &nav, &stage, &Default::default());
            assert_eq!(r, Err(warm::SaveError::Inconsistent));
            refused_in_flight += 1;
        }
        rins_firmware::app::nav::settle(&mut nav, &mut stage, job);
        if warm::due(clock.samples()) {
            warm::save(&mut slots, &mut buf, fp, &nav, &stage, &Default::default()).unwrap();
        }
    }
    assert!(refused_in_flight > 0);
    assert_eq!(nav.front().mode(), Mode::FineAlign);
    // Resumed after a silence longer than the longest resumable gap: stale.
    let (snap, _) = warm::resume(&slots, fp).unwrap();
    assert_eq!(snap.nav.front().mode(), Mode::FineAlign);
    let mut nav = snap.nav;
    clock.set(clock.samples() + MAX_RESUME_GAP_SAMPLES + 1);
    imu.resume_sequence(nav.last_imu_seq().unwrap());
    let r = nav.on_sample(&mut imu, || encoder.read_angle_rad());
    assert!(
        matches!(r, SampleOutcome::StaleCheckpoint { gap } if gap > MAX_RESUME_GAP_SAMPLES),
        "{r:?}"
    );
    assert_eq!(nav.front().mode(), Mode::CoarseAlign);
    // A checkpoint of another configuration is foreign, never resumed from.
    let other = warm::fingerprint(&rins_firmware::rins_core::navigator::NavigatorConfig {
        lat_rad: cfg.lat_rad + 1e-3,
        ..cfg
    });
    assert!(matches!(
        warm::resume(&slots, other),
        Err(warm::ResumeRefusal::Store(_))
    ));
}
