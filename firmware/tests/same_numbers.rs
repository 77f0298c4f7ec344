//! The QEMU scenario's navigation run on the host, through the same drivers, simulated
//! parts and loop code as the IMU task on the target. It prints the same `RINS-FINAL` line
//! as the target; `check.sh` requires the two to be identical (every f64 bit for bit).

use rins_firmware::app::report::{write_errors, write_final, Line};
use rins_firmware::app::{replay, selfcheck};

#[test]
fn host_run_of_the_qemu_scenario() {
    let (sol, counters) = replay::run(|_, _| {}).unwrap();
    let errors = selfcheck::nav_errors(&sol);
    let mut line = Line::<512>::default();
    write_final(&mut line, &sol).unwrap();
    println!("{}", line.as_str());
    let mut line = Line::<256>::default();
    write_errors(&mut line, &errors).unwrap();
    println!("{}", line.as_str());
    assert_eq!(counters.imu_crc_errors, 1);
    assert_eq!(counters.imu_faults, 1);
    assert!(errors.position_m < selfcheck::MAX_POSITION_ERROR_M);
    assert!(errors.velocity_m_per_s < selfcheck::MAX_VELOCITY_ERROR_M_PER_S);
    assert!(errors.attitude_arcsec < selfcheck::MAX_ATTITUDE_ERROR_ARCSEC);
}
