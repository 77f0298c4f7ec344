//! The control tick's rate is checked when it is configured (issue 17: `1_000_000 / hz - 1`
//! divided by zero at 0 Hz and underflowed above 1 MHz).

use rins_firmware::drivers::tick::{TickRate, TickRateError};

#[test]
fn a_tick_rate_is_checked_when_configured() {
    const MHZ: u32 = 1_000_000;
    assert_eq!(TickRate::new(MHZ, 0), Err(TickRateError::Zero));
    assert_eq!(TickRate::new(MHZ, MHZ + 1), Err(TickRateError::TooFast));
    // 16-bit reload: 1 MHz / 15 Hz = 66,666 counts does not fit, 16 Hz (62,500) does.
    assert_eq!(TickRate::new(MHZ, 15), Err(TickRateError::TooSlow));
    assert_eq!(TickRate::new(MHZ, 16).map(|r| r.reload()), Ok(62_499));
    let r = TickRate::new(MHZ, 100).unwrap();
    assert_eq!((r.hz(), r.reload()), (100, 9_999));
    assert_eq!(TickRate::new(MHZ, MHZ).map(|r| r.reload()), Ok(0));
    assert_eq!(TickRate::new(MHZ, u32::MAX), Err(TickRateError::TooFast));
}
