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
