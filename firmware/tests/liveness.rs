//! The watchdog is fed only when every task ran since the last feed (issue 17, item 2).

use rins_firmware::app::liveness::{Liveness, Task};

#[test]
fn the_watchdog_is_fed_only_when_every_task_ran() {
    let l = Liveness::new();
    assert!(!l.take_all(), "nothing ran yet");
    assert_eq!(l.missing(), 0b111);
    l.mark(Task::Imu);
    l.mark(Task::Control);
    assert!(!l.take_all(), "telemetry has not run");
    assert_eq!(l.missing(), Task::Telemetry as u8);
    l.mark(Task::Telemetry);
    assert!(l.take_all());
    // The marks are cleared by the feed: the next needs every task again.
    assert!(!l.take_all());
    for t in [Task::Telemetry, Task::Imu, Task::Imu, Task::Control] {
        l.mark(t);
    }
    assert!(l.take_all());
    // A starved task (here the control tick, under a hung IMU task) blocks every feed.
    for _ in 0..1000 {
        l.mark(Task::Imu);
        l.mark(Task::Telemetry);
        assert!(!l.take_all());
    }
    assert_eq!(l.missing(), Task::Control as u8);
}

#[test]
fn a_bounded_wait_times_out_with_its_flag() {
    use rins_firmware::drivers::wait::{until, Timeout};
    let mut polls = 0;
    assert_eq!(
        until(5, "TXP", || {
            polls += 1;
            false
        }),
        Err(Timeout { flag: "TXP" })
    );
    assert_eq!(polls, 5, "exactly the bound");
    let mut polls = 0;
    assert_eq!(
        until(5, "RXP", || {
            polls += 1;
            polls == 3
        }),
        Ok(())
    );
    assert_eq!(polls, 3, "stops at the first ready");
    assert_eq!(until(0, "never", || true), Err(Timeout { flag: "never" }));
}
