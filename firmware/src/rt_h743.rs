//! The RTIC application on the hypothetical STM32H743 board: the same tasks as on QEMU, with
//! the real drivers on the board's buses. It boots from `app::config` (the site, the rates,
//! the schedule) and aligns itself; the QEMU plant, scenario and self-check are not even
//! compiled for it (they are under the `qemu` feature).
//!
//! | task | bound to | priority | rate |
//! |---|---|---|---|
//! | `imu_ready` | EXTI0 (IMU data-ready) | 3 | IMU rate |
//! | `control_tick` | TIM6 | 2 | 100 Hz |
//! | `filter` | software (UART5 dispatcher) | 2 | 2 Hz |
//! | `telemetry` | software (UART4 dispatcher) | 1 | 1 Hz |

// RTIC's generated `spawn` hands the task's arguments back in `Err` (a copy of the frame).
#![allow(clippy::result_large_err)]

use cortex_m_rt as _;
use defmt_rtt as _;
use panic_probe as _;

/// Which tasks ran since the watchdog's last feed (`app::liveness`).
static LIVENESS: rins_firmware::app::liveness::Liveness =
    rins_firmware::app::liveness::Liveness::new();

#[rtic::app(device = rins_firmware::pac, peripherals = false, dispatchers = [UART4, UART5])]
mod app {
    use super::LIVENESS;
    use rins_firmware::app::liveness::Task;
    use rins_firmware::app::{config, control as table, downlink, nav::NavLoop};
    use rins_firmware::board::stm32h743::{
        Board, DataReady, Iwdg, Pin, SpiDev, Tim2Step, Tim6, Usart3,
    };
    use rins_firmware::drivers::encoder::Encoder;
    use rins_firmware::drivers::imu::Imu;
    use rins_firmware::drivers::motor::{Servo, ServoConfig, StepDir, StepDirConfig};
    use rins_firmware::rins_core::ins::Solution;
    use rins_firmware::rins_core::navigator::{FilterJob, FilterOutcome, FilterStage};
    use rins_firmware::rins_core::turntable::{TableController, TableMode};
    use rins_firmware::rins_telemetry::{AlignmentReport, StatusReport};

    type Drive = StepDir<Pin, Pin, Pin, Tim2Step>;

    /// The IWDG's timeout (ms): four feed intervals at the nominal LSI, 3.8 at its fastest
    /// (34 kHz), so a late or dropped telemetry frame, and the first feed about a second
    /// after start, stay well inside it.
    const WATCHDOG_MS: u32 = 4_000;

    #[shared]
    struct Shared {
        encoder: Encoder<SpiDev>,
        health: StatusReport,
        outcome: Option<FilterOutcome>,
    }

    #[local]
    struct Local {
        imu: Imu<SpiDev>,
        nav: NavLoop,
        stage: FilterStage,
        drdy: DataReady,
        tick: Tim6,
        ctl: TableController,
        servo: Servo<Drive>,
        uart: Usart3,
        watchdog: Iwdg,
    }

    #[init]
    fn init(_cx: init::Context) -> (Shared, Local) {
        // The navigator is told the position (the configuration), never the attitude.
        let (Some(b), Ok((nav, stage)), Some(ctl)) = (
            Board::take(921_600),
            NavLoop::new(config::navigator_config()),
            config::controller(),
        ) else {
            halt("board or configuration refused");
        };
        let imu = match Imu::new(b.imu_spi).init(config::imu_config()) {
            Ok(imu) => imu,
            Err((e, _)) => {
                defmt::error!("IMU init: {}", e);
                halt("IMU init failed")
            }
        };
        let drive = StepDir::new(b.dir, b.en, b.fault, b.step, StepDirConfig::default());
        let mut tick = b.tick;
        // Checked at compile time: a rate the timer cannot make does not build.
        const TICK: rins_firmware::drivers::tick::TickRate =
            match rins_firmware::drivers::tick::TickRate::new(
                rins_firmware::board::stm32h743::Tim6::COUNT_HZ,
                config::CONTROL_RATE_HZ,
            ) {
                Ok(r) => r,
                Err(_) => panic!("CONTROL_RATE_HZ: the 16-bit TIM6 at 1 MHz cannot tick at it"),
            };
        tick.start(TICK);
        // The watchdog last, once every task can run: 4 s, against a feed about once a
        // second (the telemetry task's rate, `app::liveness`).
        let mut watchdog = b.watchdog;
        if let Err(e) = watchdog.start(WATCHDOG_MS) {
            defmt::error!("watchdog: {}", e);
            halt("watchdog did not start");
        }
        defmt::info!(
            "rins-firmware on STM32H743: IMU {=u32} Hz",
            config::IMU_RATE_HZ
        );
        (
            Shared {
                encoder: Encoder::new(b.encoder_spi, config::encoder_config()),
                health: StatusReport {
                    table_mode: Some(TableMode::Running),
                    ..StatusReport::default()
                },
                outcome: None,
            },
            Local {
                imu,
                nav,
                stage,
                drdy: b.drdy,
                tick,
                ctl,
                servo: Servo::new(drive, ServoConfig::default()),
                uart: b.uart,
                watchdog,
            },
        )
    }

    #[idle]
    fn idle(_cx: idle::Context) -> ! {
        loop {
            cortex_m::asm::wfi();
        }
    }

    #[task(binds = EXTI0, priority = 3, local = [imu, nav, drdy, sample: u32 = 0],
           shared = [encoder, health, outcome])]
    fn imu_ready(cx: imu_ready::Context) {
        LIVENESS.mark(Task::Imu);
        let imu_ready::LocalResources {
            imu,
            nav,
            drdy,
            sample,
            ..
        } = cx.local;
        let imu_ready::SharedResources {
            mut encoder,
            mut health,
            mut outcome,
            ..
        } = cx.shared;
        drdy.clear_interrupt();
        *sample = sample.wrapping_add(1);
        if let Some(o) = outcome.lock(Option::take) {
            let _ = nav.on_outcome(&o);
        }
        if let Some(job) = nav.next_fix_job() {
            send_job(job);
        }
        if let Some(job) = nav
            .on_sample(imu, || encoder.lock(|e| e.read_angle_rad()))
            .job()
        {
            send_job(job);
        }
        let report = health.lock(|h| {
            if drdy.interrupt_pending() {
                h.imu_overruns = h.imu_overruns.saturating_add(1);
            }
            nav.counters().into_report(*h)
        });
        if *sample % config::TELEMETRY_EVERY_SAMPLES == 0
            && telemetry::spawn(*sample, nav.solution(), report, nav.alignment_report()).is_err()
        {
            health.lock(|h| h.telemetry_dropped = h.telemetry_dropped.saturating_add(1));
        }
    }

    /// Hands a job to the filter task (one outstanding, a queue of one: never refused, as the
    /// navigator issues no job while one is out). Were it refused, the job is dropped and
    /// logged: the filter then stays outstanding and the navigator coasts unaided, counting
    /// `filter_lagged`; no panic.
    fn send_job(job: FilterJob) {
        if filter::spawn(job).is_err() {
            defmt::error!("filter job dropped: one already queued");
        }
    }

    /// Stops at start-up without a panic (the image links none, see `check.sh`): logs why,
    /// leaves the drive stage in its reset state (disabled: it is not built yet) and sleeps.
    /// The watchdog, once one runs, turns this into a reset.
    fn halt(why: &str) -> ! {
        defmt::error!("halted: {=str}", why);
        loop {
            cortex_m::asm::wfi();
        }
    }

    #[task(priority = 2, local = [stage], shared = [outcome])]
    async fn filter(mut cx: filter::Context, job: FilterJob) {
        let done = cx.local.stage.run(&job);
        cx.shared.outcome.lock(|o| *o = Some(done));
    }

    #[task(binds = TIM6_DAC, priority = 2, local = [tick, ctl, servo, watchdog],
           shared = [encoder, health])]
    fn control_tick(cx: control_tick::Context) {
        let control_tick::LocalResources {
            tick,
            ctl,
            servo,
            watchdog,
            ..
        } = cx.local;
        let control_tick::SharedResources {
            mut encoder,
            mut health,
            ..
        } = cx.shared;
        tick.clear_interrupt();
        LIVENESS.mark(Task::Control);
        if LIVENESS.take_all() {
            watchdog.feed();
        }
        let report = encoder.lock(|e| table::tick(ctl, servo, e));
        if let Some(f) = report.new_fault {
            defmt::warn!("table fault {}", f);
        }
        let overrun = tick.interrupt_pending();
        let faults = ctl.faults();
        health.lock(|h| table::record(h, &report, faults, overrun));
    }

    #[task(priority = 1, local = [uart, seq: u32 = 0])]
    async fn telemetry(
        cx: telemetry::Context,
        sample: u32,
        sol: Solution,
        status: StatusReport,
        alignment: AlignmentReport,
    ) {
        let telemetry::LocalResources { uart, seq, .. } = cx.local;
        LIVENESS.mark(Task::Telemetry);
        let _ = downlink::send_slot(uart, seq, sample, sol, status, alignment);
    }
}
