//! The RTIC application on QEMU mps2-an500.
//!
//! | task | bound to | priority | rate | does |
//! |---|---|---|---|---|
//! | `imu_ready` | TIMER0 (the simulated data-ready) | 3 | IMU rate (200 Hz) | the filter's last outcome applied, burst read, encoder read, the navigation side (`Front::feed`: loop, alignment, mode machine), a filter job every 100 samples, overrun check |
//! | `control` | TIMER1 | 2 | 100 Hz | `TableController::tick` on the servoed drive |
//! | `uplink_rx` | UART0RX | 2 | per byte | the uplink (COBS + postcard: `SetPosition`, `PositionFix`) to the navigation side; a fix's filter job |
//! | `filter` | software (UART4TX dispatcher) | 2 | 2 Hz | `FilterStage::run`: propagation, measurement, the correction (docs/physics.md §10.6) |
//! | `telemetry` | software (UART4RX dispatcher) | 1 | 1 Hz | solution, status and alignment frames on UART0 |
//! | `finish` | software | 1 | once | self-check, report, semihosting exit |
//!
//! Before the timers start, `init` listens to the uplink for up to 5 s (the boot window, closed
//! by the first `SetPosition`, which replaces the configured position before the coarse
//! alignment starts). Later commands arrive through `uplink_rx`.
//!
//! An overrun is the next timer event arriving before the task has finished: the timer's
//! interrupt flag is set again at the task's end. It is counted (and reported in the status
//! frames), and the pending interrupt runs the next sample at once, late but not lost. The
//! telemetry task is spawned at fixed sample counts: if the previous frame is still being
//! sent the new one is dropped and counted, never queued behind it, so the next frame is on
//! time.

// RTIC's generated `spawn` hands the task's arguments back in `Err` (a copy of the frame).
#![allow(clippy::result_large_err)]

use cortex_m_rt as _;
use cortex_m_semihosting::{debug, heprintln};
use defmt_semihosting as _;
use rins_firmware::app::report;
use rins_firmware::sim::SimClock;

/// The simulation's sample clock, shared by the simulated IMU and encoder.
static CLOCK: SimClock = SimClock::new();
/// Which tasks ran since the watchdog's last feed (`app::liveness`).
static LIVENESS: rins_firmware::app::liveness::Liveness =
    rins_firmware::app::liveness::Liveness::new();
/// A log-fed plant's encoder angle (the last sample served), shared the same way.
static LOG_ANGLE: rins_firmware::sim::log::LogAngle = rins_firmware::sim::log::LogAngle::new();

#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    heprintln!("RINS-PANIC {}", info);
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::wfi();
    }
}

fn print_line<const N: usize>(f: impl FnOnce(&mut report::Line<N>) -> core::fmt::Result) {
    let mut line = report::Line::<N>::default();
    let _ = f(&mut line);
    heprintln!("{}", line.as_str());
}

#[rtic::app(device = rins_firmware::pac, peripherals = false, dispatchers = [UART4RX, UART4TX])]
mod app {
    use super::{print_line, CLOCK, LIVENESS, LOG_ANGLE};
    use cortex_m_semihosting::{debug, heprintln};
    use rins_firmware::app::checkpoint::Refusal;
    use rins_firmware::app::checkpoint::{PlantState, CHECKPOINT_PAYLOAD_BYTES};
    use rins_firmware::app::liveness::Task;
    use rins_firmware::app::{
        control as table, downlink,
        nav::{NavLoop, SampleOutcome},
        report, scenario, selfcheck,
        uplink::{self, UplinkRx},
        warm::{self, BootReport, Health, SaveCounters},
    };
    use rins_firmware::board::mps2::ApbWatchdog;
    use rins_firmware::board::mps2::{ApbTimer, Peripherals, Uart, UartRx, SYSCLK_HZ};
    use rins_firmware::board::noinit::{self, CheckpointSlots};
    use rins_firmware::board::semihost::HostFile;
    use rins_firmware::drivers::encoder::Encoder;
    use rins_firmware::drivers::imu::Imu;
    use rins_firmware::drivers::motor::{Servo, ServoConfig};
    use rins_firmware::rins_core::ins::Solution;
    use rins_firmware::rins_core::navigator::{
        FilterJob, FilterOutcome, FilterStage, NavigatorReport,
    };
    use rins_firmware::rins_core::navigator::{Mode, NavigatorConfig};
    use rins_firmware::rins_core::turntable::{TableController, TableMode};
    use rins_firmware::rins_telemetry::{AlignmentReport, StatusReport, Uplink};
    use rins_firmware::sim::log::{LogFeed, LogFeedError, LogFile};
    use rins_firmware::sim::{drive::SimDrive, encoder::SimEncoder, imu::SimImu};

    const IMU_PERIOD_TICKS: u32 = SYSCLK_HZ / scenario::IMU_RATE_HZ;
    const CONTROL_PERIOD_TICKS: u32 = SYSCLK_HZ / scenario::CONTROL_RATE_HZ;
    /// The run's last sample: the scenario's end, or 10 s after the reset for the fallback
    /// test.
    const END_SAMPLE: u32 = if scenario::RESET_CORRUPTS_CHECKPOINT {
        scenario::RESET_AT_SAMPLE + scenario::REBOOT_SAMPLES + 10 * scenario::IMU_RATE_HZ
    } else {
        scenario::TOTAL_SAMPLES
    };
    /// The boot window: at most this many TIMER1 periods of 100 µs (5 s) listening to the
    /// uplink; it closes at once when a `SetPosition` arrives.
    const BOOT_UPLINK_WAKES: u32 = 25_000;
    /// The watchdog's half-period (25 MHz ticks, 2.5 s). Its first expiry is the deadline:
    /// it raises NMI, whose handler (cortex-m-rt's default) spins, so no feed can come after
    /// it and the reset follows at the second expiry, 5 s after the last feed. Fed about once
    /// a second (the telemetry task's rate, `app::liveness`), it tolerates one late or
    /// dropped telemetry frame.
    const WATCHDOG_LOAD_TICKS: u32 = SYSCLK_HZ / 2 * 5;

    #[shared]
    struct Shared {
        encoder: Encoder<SimEncoder<'static>>,
        health: StatusReport,
        /// The filter's answer, waiting for the next IMU sample.
        outcome: Option<FilterOutcome>,
        /// The navigation side (the IMU task's; the uplink task hands it commands).
        nav: NavLoop,
        /// The uplink receiver (its counters are reported at the end).
        uplink: UplinkRx,
        /// The filter (its task's; the checkpoint task encodes it).
        stage: FilterStage,
        /// What the checkpoint task did.
        saves: SaveCounters,
        /// Fed by the control tick when every task ran (`app::liveness`).
        watchdog: ApbWatchdog,
    }

    #[local]
    struct Local {
        imu: Imu<SimImu<'static>>,
        rx: UartRx,
        slots: &'static mut CheckpointSlots,
        fp: u32,
        boot: BootReport,
        warm_boot: bool,
        worst: [u32; 3],
        timer0: ApbTimer,
        timer1: ApbTimer,
        ctl: TableController,
        servo: Servo<SimDrive>,
        uart: Uart,
    }

    #[init]
    fn init(_cx: init::Context) -> (Shared, Local) {
        let Some(p) = Peripherals::take() else {
            fail("peripherals taken twice")
        };
        // Times init (25 MHz ticks): the warm restart's resume latency, startup code aside.
        let mut init_clock = p.timer0;
        init_clock.start_periodic(u32::MAX);
        let truth = scenario::truth();
        // The simulated plant goes on through a controller reset: its record survives in
        // `.uninit` (saved just before the self-check's reset), and it produced
        // REBOOT_SAMPLES samples meanwhile that nobody read.
        let mut sim = match scenario::REPLAY_LOG {
            None => SimImu::new(truth.clone(), &CLOCK, &scenario::IMU_FAULTS),
            Some(path) => {
                let Some(file) = HostFile::open(path) else {
                    fail("RINS_REPLAY_LOG: the host file does not open")
                };
                match LogFeed::open(LogFile::Host(file), scenario::IMU_RATE_HZ, &LOG_ANGLE) {
                    Ok(feed) => {
                        SimImu::from_log(truth.clone(), feed, &CLOCK, &scenario::IMU_FAULTS)
                    }
                    Err(LogFeedError::NotALog) => fail("RINS_REPLAY_LOG: not a rins binary log"),
                    Err(LogFeedError::WrongRate) => {
                        fail("RINS_REPLAY_LOG: the log's imu_rate_hz is not the board's")
                    }
                }
            }
        };
        let plant = noinit::plant_restore();
        let warm_boot = plant.is_ok();
        if let Ok(pl) = plant {
            CLOCK.set(pl.sample_clock.wrapping_add(scenario::REBOOT_SAMPLES));
            sim.restore_remainders(pl.remainders);
            let _ = noinit::with_plant(|r| r.invalidate());
        }
        let Ok(mut imu) = Imu::new(sim).init(scenario::imu_config()) else {
            fail("IMU init")
        };
        let sim_encoder = match scenario::REPLAY_LOG {
            None => SimEncoder::new(truth, &CLOCK),
            Some(_) => SimEncoder::from_log(truth, &CLOCK, &LOG_ANGLE),
        };
        let mut encoder = Encoder::new(sim_encoder, scenario::encoder_config());
        let Some(ctl) = scenario::controller() else {
            fail("configuration refused")
        };
        defmt::info!(
            "rins-firmware on mps2-an500: IMU {=u32} Hz, control {=u32} Hz, {=u32} s",
            scenario::IMU_RATE_HZ,
            scenario::CONTROL_RATE_HZ,
            scenario::DURATION_S
        );
        let (mut timer1, mut guard) = (p.timer1, p.warp_guard);
        let mut rx = p.uart0_rx;
        let mut up = UplinkRx::default();
        // The warm restart: the newest valid checkpoint, or alignment from the start.
        let cfg = scenario::navigator_config();
        let fp = warm::fingerprint(&cfg);
        let Some(slots) = noinit::take_checkpoint() else {
            fail("checkpoint store taken twice")
        };
        if warm_boot && scenario::RESET_CORRUPTS_CHECKPOINT {
            // The test of the fallback: one bit of each copy flipped by the "reset".
            for s in slots.slots.iter_mut() {
                if let Some(b) = s.payload.get_mut(7) {
                    *b ^= 0x10;
                }
            }
        }
        let mut boot = BootReport {
            warm: warm_boot,
            ..BootReport::default()
        };
        let mut health = Health {
            status: StatusReport {
                table_mode: Some(TableMode::Running),
                ..StatusReport::default()
            },
            ..Health::default()
        };
        let (nav, stage) = match warm::resume(slots, fp) {
            Ok((snap, seq)) => {
                health = snap.health;
                up = UplinkRx::resumed(health.uplink);
                if let Some(s) = snap.nav.last_imu_seq() {
                    imu.resume_sequence(s);
                }
                heprintln!(
                    "RINS-BOOT warm resumed_seq={} checkpoint_sample={} plant_sample={}",
                    seq,
                    snap.nav.last_imu_seq().map_or(0, |s| s.wrapping_add(1)),
                    CLOCK.samples()
                );
                boot.resumed_seq = Some(seq);
                boot.gap_samples = snap
                    .nav
                    .last_imu_seq()
                    .map(|s| CLOCK.samples().wrapping_sub(s.wrapping_add(1)));
                (snap.nav, snap.stage)
            }
            Err(why) => {
                heprintln!(
                    "RINS-BOOT {} refused={:?}",
                    if warm_boot { "warm" } else { "cold" },
                    why
                );
                boot.refused = Some(why);
                // Told the site and the encoder angle now, never the attitude.
                let angle = encoder.read_angle_rad().unwrap_or(cfg.table_angle_rad);
                let cfg = NavigatorConfig {
                    table_angle_rad: angle,
                    ..cfg
                };
                let Ok((mut nav, stage)) = NavLoop::new(cfg) else {
                    fail("configuration refused")
                };
                boot_window(&mut nav, &mut rx, &mut up, &mut timer1);
                (nav, stage)
            }
        };
        rx.enable_interrupt();
        // A byte that arrived before the RX interrupt was enabled raised none, and holds the
        // one-byte buffer (so the UART takes no more): let `uplink_rx` drain it at once.
        rtic::pend(rins_firmware::pac::Interrupt::UART0RX);
        let init_us = init_clock.elapsed_ticks() / (SYSCLK_HZ / 1_000_000);
        heprintln!(
            "RINS-BOOT init_us={} (from init's start to the timers' start)",
            init_us
        );
        let mut timer0 = init_clock;
        let init_stack = rins_firmware::board::stack_high_water_bytes();
        heprintln!("RINS-STACK init_high_water_bytes={}", init_stack);
        let mut watchdog = p.watchdog;
        watchdog.start(WATCHDOG_LOAD_TICKS);
        timer1.start_periodic(CONTROL_PERIOD_TICKS);
        // Due a few ns before every TIMER0 event, so QEMU 7.2 never warps the virtual clock
        // past one (see `WarpGuard`). Started first; same period.
        guard.start_periodic(IMU_PERIOD_TICKS);
        timer0.start_periodic(IMU_PERIOD_TICKS);
        (
            Shared {
                encoder,
                health: health.status,
                outcome: None,
                nav,
                uplink: up,
                stage,
                saves: SaveCounters::default(),
                watchdog,
            },
            Local {
                imu,
                rx,
                slots,
                fp,
                boot,
                warm_boot,
                worst: health.worst_ticks,
                timer0,
                timer1,
                ctl,
                servo: Servo::new(SimDrive::default(), ServoConfig::default()),
                uart: p.uart0,
            },
        )
    }

    /// The boot window (cold boot): a position from the uplink before the alignment starts.
    /// The core sleeps between polls (WFI wakes on TIMER1, whose NVIC line RTIC has enabled;
    /// with interrupts still masked nothing runs), which is also when QEMU delivers input.
    fn boot_window(nav: &mut NavLoop, rx: &mut UartRx, up: &mut UplinkRx, timer1: &mut ApbTimer) {
        timer1.start_periodic(SYSCLK_HZ / 10_000);
        let mut positioned = false;
        for _ in 0..BOOT_UPLINK_WAKES {
            while let Some(b) = rx.read_byte() {
                if let Some(msg) = up.push(b) {
                    // During coarse alignment a fix has no filter to go to: refused, counted.
                    let _ = uplink::apply(nav, &msg);
                    positioned |= matches!(msg, Uplink::SetPosition { .. });
                }
            }
            if positioned {
                break;
            }
            cortex_m::asm::wfi();
            // Both the timer's flag and the NVIC's latched pending bit: with the latter left
            // set, WFI would return at once from then on.
            timer1.clear_interrupt();
            cortex_m::peripheral::NVIC::unpend(rins_firmware::pac::Interrupt::TIMER1);
        }
        timer1.stop();
        cortex_m::peripheral::NVIC::unpend(rins_firmware::pac::Interrupt::TIMER1);
    }

    fn fail(why: &str) -> ! {
        heprintln!("RINS-CHECK fail: {}", why);
        debug::exit(debug::EXIT_FAILURE);
        loop {
            cortex_m::asm::wfi();
        }
    }

    #[idle]
    fn idle(_cx: idle::Context) -> ! {
        // From here on the stack high-water is the tasks' (init's large frame is gone).
        cortex_m::interrupt::free(|_| rins_firmware::board::repaint_stack());
        loop {
            // Under `-icount shift=0,sleep=off` QEMU jumps to the next timer event here.
            cortex_m::asm::wfi();
        }
    }

    #[task(binds = TIMER0, priority = 3,
           local = [imu, timer0, warm_boot, worst],
           shared = [encoder, health, outcome, nav, watchdog])]
    fn imu_ready(cx: imu_ready::Context) {
        let imu_ready::LocalResources {
            imu,
            timer0,
            warm_boot,
            worst,
            ..
        } = cx.local;
        let imu_ready::SharedResources {
            encoder,
            health,
            outcome,
            mut nav,
            watchdog,
            ..
        } = cx.shared;
        LIVENESS.mark(Task::Imu);
        // The highest priority that uses `nav`: this lock costs nothing.
        nav.lock(|nav| {
            on_imu_sample(
                imu, timer0, *warm_boot, worst, nav, encoder, health, outcome, watchdog,
            )
        });
    }

    /// The IMU task's body, with the navigation side locked.
    #[allow(clippy::too_many_arguments)]
    fn on_imu_sample(
        imu: &mut Imu<SimImu<'static>>,
        timer0: &mut ApbTimer,
        warm_boot: bool,
        worst: &mut [u32; 3],
        nav: &mut NavLoop,
        mut encoder: impl rtic::Mutex<T = Encoder<SimEncoder<'static>>>,
        mut health: impl rtic::Mutex<T = StatusReport>,
        mut outcome: impl rtic::Mutex<T = Option<FilterOutcome>>,
        mut watchdog: impl rtic::Mutex<T = ApbWatchdog>,
    ) {
        timer0.clear_interrupt();
        // The plant's sample count: the truth's clock, which a controller reset does not
        // restart (the read below advances it).
        let k = CLOCK.samples();
        // The filter's answer to the last job first (it ran in the 5 ms since), so the loop
        // is where the inline navigator would have it; then a fix that waited for it.
        let answered = match outcome.lock(Option::take) {
            Some(o) => {
                let _ = nav.on_outcome(&o);
                true
            }
            None => false,
        };
        if let Some(job) = nav.next_fix_job() {
            send_job(job);
        }
        let fed = nav.on_sample(imu, || encoder.lock(|e| e.read_angle_rad()));
        let n = CLOCK.samples();
        if let SampleOutcome::StaleCheckpoint { gap } = fed {
            heprintln!("RINS-BOOT stale gap_samples={}: aligning again", gap);
        }
        if let Some(job) = fed.job() {
            send_job(job);
        }
        // The task's time so far (25 MHz ticks since the sample event), by what it ran: a
        // plain sample, a filter outcome applied, a mode change (the coarse solution). Not
        // after an overrun, whose successor starts late.
        if !timer0.interrupt_pending() && k != scenario::OVERRUN_AT_SAMPLE + 1 {
            let kind = match fed {
                SampleOutcome::Fed { step, .. } if step.transition => 2,
                _ if answered => 1,
                _ => 0,
            };
            if let Some(w) = worst.get_mut(kind) {
                *w = (*w).max(timer0.elapsed_ticks());
            }
        }
        if k == scenario::OVERRUN_AT_SAMPLE {
            // Injected overrun: 1.5 periods of work (2 instructions per loop, 1 ns each).
            cortex_m::asm::delay(IMU_PERIOD_TICKS / 2 * 3 * (1_000_000_000 / SYSCLK_HZ) / 2);
        }
        // A checkpoint between filter epochs (none in flight), in the lowest-priority task.
        if warm::due(n) && !nav.front().awaiting_outcome() {
            let status = health.lock(|h| *h);
            let snap = Health {
                status: nav.counters().into_report(status),
                uplink: Default::default(),
                worst_ticks: *worst,
            };
            if checkpoint::spawn(nav.clone(), snap).is_err() {
                // The previous one is still being written: this one is skipped.
                defmt::warn!("checkpoint skipped: the last is still being written");
            }
        }
        // The self-check's reset, on the first boot only: the plant's record first (the
        // simulated world does not reset), then AIRCR SYSRESETREQ.
        if n == scenario::RESET_AT_SAMPLE && !warm_boot {
            // The watchdog test hangs here instead: the plant goes on sampling until the
            // watchdog's reset, whose time the watchdog's counter tells exactly.
            let hang_samples = if scenario::RESET_TEST == scenario::ResetTest::Watchdog {
                watchdog.lock(|w| w.ticks_to_reset()) / IMU_PERIOD_TICKS + 1
            } else {
                0
            };
            let plant = PlantState {
                sample_clock: n.wrapping_add(hang_samples),
                remainders: imu.device().remainders(),
            };
            if !noinit::plant_save(&plant) {
                fail("plant record busy");
            }
            if scenario::RESET_TEST == scenario::ResetTest::Watchdog {
                heprintln!(
                    "RINS-HANG sample={} the IMU task stops; watchdog reset due in {} samples",
                    n,
                    hang_samples
                );
                // A stuck task: it never returns, so nothing below it runs and nobody
                // feeds the watchdog.
                loop {
                    cortex_m::asm::nop();
                }
            }
            noinit::system_reset();
        }
        let done = n >= END_SAMPLE;
        if done {
            timer0.stop();
        }
        let report = health.lock(|h| {
            if timer0.interrupt_pending() {
                h.imu_overruns = h.imu_overruns.saturating_add(1);
            } else {
                let load = timer0.elapsed_ticks().saturating_mul(1000) / IMU_PERIOD_TICKS;
                h.imu_max_load_permille = h.imu_max_load_permille.max(load.min(1000) as u16);
            }
            nav.counters().into_report(*h)
        });
        let alignment = nav.alignment_report();
        let sent = n % scenario::TELEMETRY_EVERY_SAMPLES == 0
            && match telemetry::spawn(n, nav.solution(), report, alignment, nav.fine_end(), *worst)
            {
                Ok(()) => true,
                Err(_) => {
                    health.lock(|h| h.telemetry_dropped = h.telemetry_dropped.saturating_add(1));
                    false
                }
            };
        // The last telemetry frame hands over to `finish` once it is out; if it was dropped,
        // finish now.
        if done
            && !sent
            && finish::spawn(nav.solution(), report, alignment, nav.fine_end(), *worst).is_err()
        {
            fail("finish spawned twice");
        }
    }

    /// Writes a checkpoint of the navigation side (a copy taken by the IMU task between filter
    /// epochs) and the filter (locked meanwhile) into the no-init store (`app::warm`).
    #[task(priority = 1, local = [slots, fp, buf: [u8; CHECKPOINT_PAYLOAD_BYTES] = [0; CHECKPOINT_PAYLOAD_BYTES]],
           shared = [stage, saves, uplink])]
    async fn checkpoint(cx: checkpoint::Context, nav: NavLoop, health: Health) {
        let checkpoint::LocalResources { slots, fp, buf, .. } = cx.local;
        let checkpoint::SharedResources {
            mut stage,
            mut saves,
            mut uplink,
            ..
        } = cx.shared;
        let health = Health {
            uplink: uplink.lock(|u| u.counters()),
            ..health
        };
        let r = stage.lock(|s| warm::save(slots, buf, *fp, &nav, s, &health));
        saves.lock(|c| match r {
            Ok(seq) => {
                c.written = c.written.saturating_add(1);
                c.last_seq = Some(seq);
            }
            Err(_) => c.skipped = c.skipped.saturating_add(1),
        });
    }

    /// Hands a job to the filter task. The navigation side keeps one job outstanding and
    /// the task's queue holds one: a refusal would be a broken invariant.
    fn send_job(job: FilterJob) {
        if filter::spawn(job).is_err() {
            fail("filter job spawned while one is queued");
        }
    }

    #[task(priority = 2, shared = [stage, outcome])]
    async fn filter(mut cx: filter::Context, job: FilterJob) {
        let done = cx.shared.stage.lock(|s| s.run(&job));
        cx.shared.outcome.lock(|o| *o = Some(done));
    }

    /// Every uplink byte; a complete command goes to the navigation side.
    #[task(binds = UART0RX, priority = 2, local = [rx], shared = [nav, uplink])]
    fn uplink_rx(cx: uplink_rx::Context) {
        let uplink_rx::SharedResources {
            mut nav,
            mut uplink,
            ..
        } = cx.shared;
        let rx = cx.local.rx;
        rx.clear_interrupt();
        uplink.lock(|up| {
            if rx.take_overrun() {
                up.overrun();
            }
            while let Some(b) = rx.read_byte() {
                if let Some(msg) = up.push(b) {
                    if let Some(job) = nav.lock(|nav| uplink::apply(nav, &msg)) {
                        send_job(job);
                    }
                }
            }
        });
    }

    #[task(binds = TIMER1, priority = 2, local = [timer1, ctl, servo],
           shared = [encoder, health, watchdog])]
    fn control_tick(cx: control_tick::Context) {
        let control_tick::LocalResources {
            timer1, ctl, servo, ..
        } = cx.local;
        let control_tick::SharedResources {
            mut encoder,
            mut health,
            mut watchdog,
            ..
        } = cx.shared;
        timer1.clear_interrupt();
        LIVENESS.mark(Task::Control);
        if LIVENESS.take_all() {
            watchdog.lock(ApbWatchdog::feed);
        }
        let tick = encoder.lock(|e| table::tick(ctl, servo, e));
        if let Some(f) = tick.new_fault {
            defmt::warn!("table fault {}", f);
        }
        let overrun = timer1.interrupt_pending();
        let faults = ctl.faults();
        health.lock(|h| table::record(h, &tick, faults, overrun));
    }

    #[task(priority = 1, local = [uart, seq: u32 = 0])]
    async fn telemetry(
        cx: telemetry::Context,
        sample: u32,
        sol: Solution,
        status: StatusReport,
        alignment: AlignmentReport,
        fine_end: Option<NavigatorReport>,
        worst: [u32; 3],
    ) {
        let telemetry::LocalResources { uart, seq, .. } = cx.local;
        LIVENESS.mark(Task::Telemetry);
        if !downlink::send_slot(uart, seq, sample, sol, status, alignment) {
            defmt::error!("telemetry frame too long");
        }
        if sample == scenario::TOTAL_SAMPLES
            && finish::spawn(sol, status, alignment, fine_end, worst).is_err()
        {
            fail("finish spawned twice");
        }
    }

    #[task(priority = 1, local = [boot], shared = [uplink, nav, saves])]
    async fn finish(
        mut cx: finish::Context,
        sol: Solution,
        status: StatusReport,
        alignment: AlignmentReport,
        fine_end: Option<NavigatorReport>,
        worst: [u32; 3],
    ) {
        let align = fine_end.as_ref().map(selfcheck::align_errors);
        if let Some(r) = &fine_end {
            print_line::<512>(|l| report::write_align(l, r));
        }
        if let Some(a) = &align {
            print_line::<256>(|l| report::write_align_errors(l, a));
        }
        let c = alignment.counters;
        heprintln!(
            "RINS-NAVIGATOR mode={:?} zero_velocity_accepted={} zero_velocity_rejected={} \
             filter_steps={} coarse_refused={} navigator_refused={} filter_lagged={}",
            alignment.mode,
            c.zero_velocity_accepted,
            c.zero_velocity_rejected,
            c.filter_steps,
            c.coarse_refused,
            c.navigator_refused,
            c.filter_lagged
        );
        // 25 MHz ticks; under -icount shift=0 one instruction is 1 ns, so 40 per tick.
        let [plain, answered, transition] =
            worst.map(|t| t.saturating_mul(1_000_000_000 / SYSCLK_HZ));
        heprintln!(
            "RINS-LOAD imu_task_max_instructions plain={} filter_outcome={} transition={} period={}",
            plain,
            answered,
            transition,
            IMU_PERIOD_TICKS.saturating_mul(1_000_000_000 / SYSCLK_HZ)
        );
        let rx = cx.shared.uplink.lock(|u| u.counters());
        let nc = cx.shared.nav.lock(|n| n.counters());
        heprintln!(
            "RINS-UPLINK applied={} refused={} frames={} decode_errors={} overruns={}",
            nc.uplink_applied,
            nc.uplink_refused,
            rx.frames,
            rx.decode_errors,
            rx.overruns
        );
        let boot = *cx.local.boot;
        let saves = cx.shared.saves.lock(|s| *s);
        let (lost, clock_error_s, mode) = cx.shared.nav.lock(|n| {
            let ins = n.front().ins();
            let truth_s = f64::from(CLOCK.samples()) / f64::from(scenario::IMU_RATE_HZ);
            (
                ins.status().lost_samples,
                ins.time_s() - truth_s,
                n.front().mode(),
            )
        });
        heprintln!(
            "RINS-WARM warm_boot={} resumed_seq={:?} refused={:?} checkpoints_written={} \
             checkpoints_skipped={} last_seq={:?} lost_samples={} clock_error_s={} mode={:?}",
            boot.warm,
            boot.resumed_seq,
            boot.refused,
            saves.written,
            saves.skipped,
            saves.last_seq,
            lost,
            report::Sci(clock_error_s, report::SIG),
            mode
        );
        if scenario::RESET_CORRUPTS_CHECKPOINT {
            // The fallback test: both copies refused as corrupt, aligning again.
            let ok = boot.warm
                && boot.refused == Some(warm::ResumeRefusal::Store(Refusal::Corrupt))
                && mode == Mode::CoarseAlign;
            heprintln!(
                "RINS-CHECK {}",
                if ok { "pass" } else { "fail: no fallback" }
            );
            debug::exit(if ok {
                debug::EXIT_SUCCESS
            } else {
                debug::EXIT_FAILURE
            });
            return;
        }
        // The reset resumed, cost exactly the periods since the checkpoint and the reboot,
        // and they are on the clock (to round-off: 1e-6 s is 2e-4 of a period).
        // The watchdog test's gap is the hang's, known at the warm boot.
        let expected_lost = match (scenario::RESET_TEST, boot.gap_samples) {
            (scenario::ResetTest::Watchdog, Some(gap)) => selfcheck::lost_samples_for_gap(gap),
            _ => selfcheck::expected_lost_samples(),
        };
        if boot.resumed_seq.is_none() || lost != expected_lost || clock_error_s.abs() > 1e-6 {
            heprintln!("RINS-CHECK fail: the reset was not resumed from the checkpoint");
            debug::exit(debug::EXIT_FAILURE);
            return;
        }
        let errors = selfcheck::nav_errors(&sol);
        print_line::<512>(|l| report::write_final(l, &sol));
        print_line::<256>(|l| report::write_result(l, &sol));
        print_line::<256>(|l| report::write_errors(l, &errors));
        heprintln!(
            "RINS-STATUS imu_samples={} crc_errors={} imu_faults={} spi_errors={} ins_rejected={} \
             imu_overruns={} control_overruns={} telemetry_dropped={} imu_max_load_permille={} \
             control_ticks={} table_faults={}",
            status.imu_samples,
            status.imu_crc_errors,
            status.imu_faults,
            status.imu_spi_errors,
            status.ins_rejected,
            status.imu_overruns,
            status.control_overruns,
            status.telemetry_dropped,
            status.imu_max_load_permille,
            status.control_ticks,
            status.table_faults
        );
        heprintln!(
            "RINS-STACK tasks_high_water_bytes={}",
            rins_firmware::board::stack_high_water_bytes()
        );
        let verdict = selfcheck::check_alignment(&alignment, align.as_ref())
            .and_then(|()| selfcheck::check(&sol, &errors, &status, lost));
        match verdict {
            Ok(()) => {
                heprintln!("RINS-CHECK pass");
                defmt::info!("self-check passed");
                debug::exit(debug::EXIT_SUCCESS);
            }
            Err(f) => {
                heprintln!("RINS-CHECK fail: {:?}", f);
                debug::exit(debug::EXIT_FAILURE);
            }
        }
    }
}
