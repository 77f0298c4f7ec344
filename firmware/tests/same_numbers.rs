//! The QEMU scenario's navigation run on the host, through the same drivers, simulated
//! parts and navigator code as the IMU task on the target. It prints the same `RINS-ALIGN`
//! (the navigator at the end of fine alignment) and `RINS-FINAL` lines as the target;
//! `check.sh` requires the two to be identical (every f64 bit for bit).

use rins_firmware::app::report::{
    write_align, write_align_errors, write_errors, write_final, Line,
};
use rins_firmware::app::{replay, selfcheck};
use rins_firmware::rins_telemetry::AlignMode;

#[test]
fn host_run_of_the_qemu_scenario() {
    let run = replay::run(|_, _| {}).unwrap();
    let fine_end = run.fine_end.expect("the fine alignment ended");
    let align = selfcheck::align_errors(&fine_end);
    let mut line = Line::<512>::default();
    write_align(&mut line, &fine_end).unwrap();
    println!("{}", line.as_str());
    let mut line = Line::<256>::default();
    write_align_errors(&mut line, &align).unwrap();
    println!("{}", line.as_str());
    let errors = selfcheck::nav_errors(&run.solution);
    let mut line = Line::<512>::default();
    write_final(&mut line, &run.solution).unwrap();
    println!("{}", line.as_str());
    let mut line = Line::<256>::default();
    write_errors(&mut line, &errors).unwrap();
    println!("{}", line.as_str());
    // One CRC error, one status fault, and the 10-sample gap of frames failing their CRC
    // (bridged from both sides, docs/physics.md §4.10).
    assert_eq!(
        run.counters.imu_crc_errors,
        1 + rins_firmware::app::scenario::GAP_SAMPLES
    );
    assert_eq!(run.counters.imu_faults, 1);
    println!("{:?}", run.alignment.counters);
    assert_eq!(run.alignment.mode, AlignMode::Navigate);
    assert_eq!(
        selfcheck::check_alignment(&run.alignment, Some(&align)),
        Ok(())
    );
    assert!(errors.position_m < selfcheck::MAX_POSITION_ERROR_M);
    assert!(errors.velocity_m_per_s < selfcheck::MAX_VELOCITY_ERROR_M_PER_S);
    assert!(errors.attitude_arcsec < selfcheck::MAX_ATTITUDE_ERROR_ARCSEC);
}
