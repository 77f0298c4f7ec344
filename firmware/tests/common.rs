//! Test helpers shared by the driver tests (included with `mod common;`).
#![allow(dead_code)]

use embedded_hal::spi::{ErrorKind, ErrorType, Operation, SpiDevice};

/// Wraps an `SpiDevice` and fails the transactions whose (0-based) index is in `fail`, as a
/// bus error would, without passing them to the inner device.
pub struct Flaky<D> {
    pub inner: D,
    pub fail: Vec<usize>,
    pub count: usize,
}

impl<D> Flaky<D> {
    pub fn new(inner: D, fail: &[usize]) -> Self {
        Self {
            inner,
            fail: fail.to_vec(),
            count: 0,
        }
    }
}

impl<D: ErrorType<Error = ErrorKind>> ErrorType for Flaky<D> {
    type Error = ErrorKind;
}

impl<D: SpiDevice<Error = ErrorKind>> SpiDevice for Flaky<D> {
    fn transaction(&mut self, ops: &mut [Operation<'_, u8>]) -> Result<(), ErrorKind> {
        let i = self.count;
        self.count += 1;
        if self.fail.contains(&i) {
            return Err(ErrorKind::ModeFault);
        }
        self.inner.transaction(ops)
    }
}

/// The QEMU scenario's simulated IMU (no injected faults) and encoder on one sample clock,
/// the IMU initialised: what the navigation tests feed `NavLoop` from. The clock is leaked
/// so the parts can borrow it for the whole test.
pub fn scenario_parts() -> (
    &'static rins_firmware::sim::SimClock,
    rins_firmware::drivers::imu::Imu<rins_firmware::sim::imu::SimImu<'static>>,
    rins_firmware::drivers::encoder::Encoder<rins_firmware::sim::encoder::SimEncoder<'static>>,
) {
    use rins_firmware::app::scenario;
    let clock: &'static _ = Box::leak(Box::new(rins_firmware::sim::SimClock::new()));
    let truth = scenario::truth();
    let imu = rins_firmware::drivers::imu::Imu::new(rins_firmware::sim::imu::SimImu::new(
        truth.clone(),
        clock,
        &[],
    ))
    .init(scenario::imu_config())
    .map_err(|(e, _)| e)
    .expect("the simulated IMU initialises");
    let encoder = rins_firmware::drivers::encoder::Encoder::new(
        rins_firmware::sim::encoder::SimEncoder::new(truth, clock),
        scenario::encoder_config(),
    );
    (clock, imu, encoder)
}
