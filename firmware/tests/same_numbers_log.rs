//! The log-fed QEMU run's host reference (`RINS_REPLAY_LOG`, `sim::log`): the same log, the
//! same drivers, tasks' calls and navigator on the host, printing the `RINS-ALIGN` and
//! `RINS-FINAL` lines that `check.sh` requires to be identical to the target's (every f64
//! bit for bit), and checked against the same bounds as the self-check.
//!
//! Ignored by default: it needs the log, which `check.sh` exports with `rins-sim export
//! scripts/qemu-truth.toml --format rins-bin` and names in `RINS_LOG_REPLAY_FILE`.

use rins_firmware::app::report::{write_align, write_final, Line};
use rins_firmware::app::{replay, scenario, selfcheck};
use rins_firmware::rins_telemetry::AlignMode;

#[test]
#[ignore = "needs RINS_LOG_REPLAY_FILE (check.sh sets it)"]
fn host_run_of_the_log_fed_qemu_scenario() {
    let path = std::env::var("RINS_LOG_REPLAY_FILE").expect("RINS_LOG_REPLAY_FILE");
    let bytes: &'static [u8] = std::fs::read(&path).expect("the log").leak();
    let run = replay::run_log(bytes, |_, _| {}).expect("the log is accepted");
    let fine_end = run.fine_end.expect("the fine alignment ended");
    let mut line = Line::<512>::default();
    write_align(&mut line, &fine_end).unwrap();
    println!("{}", line.as_str());
    let mut line = Line::<512>::default();
    write_final(&mut line, &run.solution).unwrap();
    println!("{}", line.as_str());
    // The plant's faults are injected into the log-fed frames too.
    assert_eq!(run.counters.imu_crc_errors, 1 + scenario::GAP_SAMPLES);
    assert_eq!(run.counters.imu_faults, 1);
    assert_eq!(run.alignment.mode, AlignMode::Navigate);
    let align = selfcheck::align_errors(&fine_end);
    assert_eq!(
        selfcheck::check_alignment(&run.alignment, Some(&align)),
        Ok(())
    );
    let errors = selfcheck::nav_errors(&run.solution);
    println!("log-fed host run: {align:?}, {errors:?}");
    assert!(errors.position_m < selfcheck::MAX_POSITION_ERROR_M);
    assert!(errors.velocity_m_per_s < selfcheck::MAX_VELOCITY_ERROR_M_PER_S);
    assert!(errors.attitude_arcsec < selfcheck::MAX_ATTITUDE_ERROR_ARCSEC);
}
