//! A host file read through ARM semihosting (QEMU `-semihosting-config enable=on`): the
//! recorded IMU log of a log-fed run (`crate::sim::log`). Reads are positioned (SYS_SEEK,
//! then SYS_READ), so a warm restart resumes at any sample.

use cortex_m_semihosting::{nr, syscall};

use crate::sim::log::LogBytes;

/// An open host file.
#[derive(Debug)]
pub struct HostFile {
    handle: usize,
}

impl HostFile {
    /// Opens `path` (at most 255 bytes) read-only, binary; `None` if the host refuses.
    pub fn open(path: &str) -> Option<Self> {
        let mut name = [0u8; 256];
        let bytes = path.as_bytes();
        let dst = name.get_mut(..bytes.len())?;
        dst.copy_from_slice(bytes);
        // SAFETY: SYS_OPEN reads `bytes.len()` bytes of the NUL-terminated name at the
        // pointer, which lives until the call returns; it writes nothing of ours.
        let handle = unsafe { syscall!(OPEN, name.as_ptr(), nr::open::R_BINARY, bytes.len()) };
        (handle != usize::MAX).then_some(Self { handle })
    }
}

impl LogBytes for HostFile {
    fn read_at(&mut self, offset: u64, buf: &mut [u8]) -> bool {
        let Ok(pos) = usize::try_from(offset) else {
            return false;
        };
        // SAFETY: SYS_SEEK takes the handle and a position and touches no memory of ours.
        if unsafe { syscall!(SEEK, self.handle, pos) } != 0 {
            return false;
        }
        // SAFETY: SYS_READ writes at most `buf.len()` bytes at the pointer, which is valid
        // and exclusively borrowed for the call; it returns the count *not* read.
        let left = unsafe { syscall!(READ, self.handle, buf.as_mut_ptr(), buf.len()) };
        left == 0
    }
}
