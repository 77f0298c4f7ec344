//! The RAM that startup leaves alone: the warm-restart checkpoint ([`Slots`]) and, on the QEMU
//! board, the simulated plant's record ([`PlantRecord`]), plus [`system_reset`].
//!
//! Both live in cortex-m-rt's `.uninit` output section (`*(.uninit .uninit.*)`, `NOLOAD`,
//! placed in RAM after `.bss` and below `_stack_end`): the reset handler neither zeroes it
//! (that is `.bss`), copies into it (`.data`) nor paints it (`paint-stack` paints
//! `_stack_end.._stack_start` only). Under QEMU 7.2 `mps2-an500` its content survives an
//! AIRCR SYSRESETREQ and a watchdog reset: the `.bss`/`.uninit` program header has no file
//! bytes (FileSiz 0), and QEMU's reset re-copies only the segments that have some (the
//! vector table, `.text`, `.rodata`, the `.data` image). At power-on QEMU's RAM is zero,
//! which the store reads as empty.
//!
//! Access is exclusive: either one `take_*` for the whole run (an RTIC local resource, no
//! interrupt masking) or short `with_*` borrows inside `cortex_m::interrupt::free`; a flag
//! per record refuses any second, overlapping borrow.

use core::mem::MaybeUninit;
use core::sync::atomic::{AtomicU8, Ordering};

#[cfg(feature = "qemu")]
use crate::app::checkpoint::{PlantRecord, PlantState, Refusal};
use crate::app::checkpoint::{Slots, CHECKPOINT_PAYLOAD_BYTES};

/// The checkpoint store's type on the target.
pub type CheckpointSlots = Slots<CHECKPOINT_PAYLOAD_BYTES>;

/// Bytes the checkpoint store occupies in `.uninit`.
pub const CHECKPOINT_BYTES: usize = core::mem::size_of::<CheckpointSlots>();

#[link_section = ".uninit.rins_checkpoint"]
static mut CHECKPOINT: MaybeUninit<CheckpointSlots> = MaybeUninit::uninit();

#[cfg(feature = "qemu")]
#[link_section = ".uninit.rins_plant"]
static mut PLANT: MaybeUninit<PlantRecord> = MaybeUninit::uninit();

/// Borrow state of a record: free, borrowed by a `with_*` call, or taken for good.
const FREE: u8 = 0;
const BORROWED: u8 = 1;
const TAKEN: u8 = 2;

// Ordinary `.bss` (zeroed by the reset handler: every boot starts with both records free).
static CHECKPOINT_STATE: AtomicU8 = AtomicU8::new(FREE);
#[cfg(feature = "qemu")]
static PLANT_STATE: AtomicU8 = AtomicU8::new(FREE);

/// Makes the compiler treat the memory behind `p` as written by something it cannot see (it
/// was: by the previous boot, or by power-on). An `.uninit` static is `undef` to LLVM until
/// Rust writes it; without this, a read before the first write could be folded to anything.
fn launder<T>(p: *mut T) -> *mut T {
    // SAFETY: an empty assembly block; it takes the pointer as an input and, without
    // `nomem`/`readonly`, may (as far as the compiler knows) read and write the memory it
    // points to, so afterwards that memory holds initialised bytes of unknown value. It
    // touches no register or flag the compiler does not know about and uses no stack.
    unsafe { core::arch::asm!("/* {0} */", in(reg) p, options(nostack, preserves_flags)) };
    p
}

fn checkpoint_ptr() -> *mut CheckpointSlots {
    launder(core::ptr::addr_of_mut!(CHECKPOINT).cast::<CheckpointSlots>())
}

#[cfg(feature = "qemu")]
fn plant_ptr() -> *mut PlantRecord {
    launder(core::ptr::addr_of_mut!(PLANT).cast::<PlantRecord>())
}

/// The checkpoint store for the rest of the run (to hand to one RTIC task as a local
/// resource). `None` if it was taken before or is borrowed by [`with_checkpoint`] right now.
pub fn take_checkpoint() -> Option<&'static mut CheckpointSlots> {
    CHECKPOINT_STATE
        .compare_exchange(FREE, TAKEN, Ordering::AcqRel, Ordering::Acquire)
        .ok()?;
    // SAFETY: `CHECKPOINT` is a `MaybeUninit<Slots<_>>`, so the pointer is valid and aligned
    // for `Slots<_>`, and the memory holds initialised bytes (`launder`). `Slots` is `repr(C)`
    // plain data of `u32`s and `u8` arrays, so any bytes are a valid value (no bool, enum,
    // reference or niche); `Slots::latest` validates the content before using it. The state
    // flag went FREE -> TAKEN exactly once and never returns to FREE, and `with_checkpoint`
    // only borrows from FREE, so this is the only reference ever made from now on: no alias.
    Some(unsafe { &mut *checkpoint_ptr() })
}

/// Runs `f` on the checkpoint store with interrupts disabled. `None` (and `f` not run) if
/// the store was taken ([`take_checkpoint`]) or this is a nested call from inside `f`.
///
/// A [`Slots::write`] or [`Slots::latest`] runs a CRC over each slot (6 KiB each at the
/// default capacity), so this masks interrupts for tens of microseconds.
pub fn with_checkpoint<R>(f: impl FnOnce(&mut CheckpointSlots) -> R) -> Option<R> {
    cortex_m::interrupt::free(|_| {
        CHECKPOINT_STATE
            .compare_exchange(FREE, BORROWED, Ordering::AcqRel, Ordering::Acquire)
            .ok()?;
        // SAFETY: as in `take_checkpoint` for validity and alignment. Exclusive: the flag went
        // FREE -> BORROWED here, so the store is neither taken nor borrowed by an enclosing
        // call, interrupts are disabled (no handler can run `with_checkpoint` meanwhile), and
        // the reference does not outlive `f` (its lifetime is the closure's).
        let r = f(unsafe { &mut *checkpoint_ptr() });
        CHECKPOINT_STATE.store(FREE, Ordering::Release);
        Some(r)
    })
}

/// The simulated plant's record for the rest of the run (QEMU board). `None` if taken
/// before or borrowed right now.
#[cfg(feature = "qemu")]
pub fn take_plant() -> Option<&'static mut PlantRecord> {
    PLANT_STATE
        .compare_exchange(FREE, TAKEN, Ordering::AcqRel, Ordering::Acquire)
        .ok()?;
    // SAFETY: as in `take_checkpoint`: `PlantRecord` is `repr(C)` plain data without padding
    // (`u32`s and `u64`s; the `f64` remainders are stored as bit patterns), valid for any
    // bytes; the pointer is valid and aligned; the flag makes this the only reference.
    Some(unsafe { &mut *plant_ptr() })
}

/// Runs `f` on the plant record with interrupts disabled (QEMU board). `None` if it was
/// taken or this is a nested call.
#[cfg(feature = "qemu")]
pub fn with_plant<R>(f: impl FnOnce(&mut PlantRecord) -> R) -> Option<R> {
    cortex_m::interrupt::free(|_| {
        PLANT_STATE
            .compare_exchange(FREE, BORROWED, Ordering::AcqRel, Ordering::Acquire)
            .ok()?;
        // SAFETY: as in `take_plant` for validity and alignment, and exclusive as in
        // `with_checkpoint`.
        let r = f(unsafe { &mut *plant_ptr() });
        PLANT_STATE.store(FREE, Ordering::Release);
        Some(r)
    })
}

/// The plant state saved by the previous boot, or why there is none (QEMU board). `Err` with
/// [`Refusal::Empty`] also if the record is taken or borrowed.
#[cfg(feature = "qemu")]
pub fn plant_restore() -> Result<PlantState, Refusal> {
    with_plant(|r| r.load()).unwrap_or(Err(Refusal::Empty))
}

/// Saves the plant state for the next boot (QEMU board). `false` if the record is taken or
/// borrowed.
#[cfg(feature = "qemu")]
pub fn plant_save(state: &PlantState) -> bool {
    with_plant(|r| r.save(state)).is_some()
}

/// Requests a system reset (AIRCR SYSRESETREQ) and waits for it. Under QEMU the machine
/// resets (unless it was started with `-no-reboot`, which turns this into an exit): RAM
/// outside the ELF's loaded segments keeps its content, `.uninit` included; the peripherals
/// and the CPU go back to their reset state; the virtual clock carries on.
pub fn system_reset() -> ! {
    cortex_m::peripheral::SCB::sys_reset()
}
