//! On-target timing of the hot paths (target only; on the host an empty program).
//!
//! Under QEMU (`-icount shift=0`: one instruction per virtual nanosecond) it times with
//! SysTick, calibrated against `cortex_m::asm::delay` (a loop of exactly two instructions
//! per count), and reports instructions. On the real board it reads DWT CYCCNT and reports
//! cycles. Each figure is the mean over `REPS` calls with the state evolving between them,
//! loop overhead included (a few instructions).
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(not(target_os = "none"))]
fn main() {}

#[cfg(target_os = "none")]
mod bench {
    use core::hint::black_box;
    use cortex_m_rt::entry;
    use rins_core::filter::{Correction, Eskf, FilterConfig, FilterError, Propagation, Update};
    use rins_core::motor::{MotorDriver, MotorStatus, TableCommand};
    use rins_core::sensors::{ImuSample, ImuSensor};
    use rins_core::strapdown::{Mechanisation, Subsamples};
    use rins_core::Vec3;
    use rins_firmware::app::scenario;
    use rins_firmware::drivers::imu::Imu;
    use rins_firmware::rins_core;
    use rins_firmware::sim::imu::SimImu;
    use rins_firmware::sim::SimClock;

    #[cfg(feature = "board-h743")]
    use defmt_rtt as _;
    #[cfg(feature = "qemu")]
    use defmt_semihosting as _;
    #[cfg(feature = "board-h743")]
    use panic_probe as _;

    const REPS: u32 = 1000;
    static CLOCK: SimClock = SimClock::new();

    /// A counter that counts up.
    struct Stopwatch;

    #[cfg(feature = "qemu")]
    impl Stopwatch {
        fn start(core: &mut cortex_m::Peripherals) -> Self {
            core.SYST
                .set_clock_source(cortex_m::peripheral::syst::SystClkSource::Core);
            core.SYST.set_reload(0x00FF_FFFF);
            core.SYST.clear_current();
            core.SYST.enable_counter();
            Self
        }
        fn now(&self) -> u32 {
            0x00FF_FFFF - cortex_m::peripheral::SYST::get_current()
        }
        fn elapsed(&self, from: u32) -> u32 {
            self.now().wrapping_sub(from) & 0x00FF_FFFF
        }
    }

    #[cfg(feature = "board-h743")]
    impl Stopwatch {
        fn start(core: &mut cortex_m::Peripherals) -> Self {
            core.DCB.enable_trace();
            core.DWT.enable_cycle_counter();
            Self
        }
        fn now(&self) -> u32 {
            cortex_m::peripheral::DWT::cycle_count()
        }
        fn elapsed(&self, from: u32) -> u32 {
            self.now().wrapping_sub(from)
        }
    }

    /// A table that follows every command exactly, for timing the controller alone.
    struct IdealTable {
        angle_rad: f64,
        rate_rad_per_s: f64,
    }

    impl MotorDriver for IdealTable {
        type Error = ();
        fn command(&mut self, cmd: TableCommand) -> Result<(), ()> {
            if let TableCommand::Position { rate_rad_per_s, .. } = cmd {
                self.rate_rad_per_s = rate_rad_per_s;
            }
            Ok(())
        }
        fn encoder_angle_rad(&mut self) -> Result<f64, ()> {
            self.angle_rad += self.rate_rad_per_s / f64::from(scenario::CONTROL_RATE_HZ);
            Ok(self.angle_rad)
        }
        fn status(&mut self) -> Result<MotorStatus, ()> {
            Ok(MotorStatus {
                fault: None,
                enabled: true,
            })
        }
    }

    fn mean(total: u32, per_unit_x1000: u32) -> u32 {
        // Units → instructions (×1000 fixed point), then per repetition.
        ((u64::from(total) * u64::from(per_unit_x1000)) / 1000 / u64::from(REPS)) as u32
    }

    fn report(name: &str, value: u32) {
        #[cfg(feature = "qemu")]
        cortex_m_semihosting::heprintln!("RINS-BENCH {}={}", name, value);
        defmt::info!("{=str} = {=u32}", name, value);
    }

    /// One filter step of the fine alignment (the navigator's, at its 0.5 s period):
    /// propagate, a zero-velocity update (vertical hold: E/N), the feedback. Not inlined, so
    /// the bench times exactly this.
    #[inline(never)]
    fn filter_step(
        f: &mut Eskf,
        step: &Propagation,
        v_n: &Vec3,
    ) -> Result<(Update, Correction), FilterError> {
        f.propagate(step)?;
        let u = f.zero_velocity(v_n, 1e-3)?;
        Ok((u, f.take_correction()))
    }

    /// Propagation alone, as [`filter_step`].
    #[inline(never)]
    fn filter_propagate(f: &mut Eskf, step: &Propagation) -> Result<(), FilterError> {
        f.propagate(step)
    }

    /// `FILTER_INPUTS` filter-step inputs 0.5 s apart at 39.95° N: the table turning at
    /// 5 °/s about the scenario's tilted axis (so `C_s^n` turns), the body at rest
    /// (f^n ≈ [0, 0, 9.8]).
    fn filter_inputs() -> [Propagation; FILTER_INPUTS] {
        let axis = Vec3::new(-1.0, 0.0, 1.0) / core::f64::consts::SQRT_2;
        let c_bn = rins_core::attitude::rodrigues(&Vec3::z(), 0.52);
        core::array::from_fn(|k| Propagation {
            dt_s: 0.5,
            c_sn_mean: c_bn * rins_core::attitude::rodrigues(&axis, 0.3 + 0.0436 * k as f64),
            f_n_mean_m_per_s2: Vec3::new(1e-4, -2e-4, 9.8),
            v_n_m_per_s: Vec3::zeros(),
            lat_rad: 0.697_28,
            height_m: 10.0,
        })
    }

    const FILTER_INPUTS: usize = 16;

    fn halt() -> ! {
        loop {
            cortex_m::asm::wfi();
        }
    }

    #[entry]
    fn main() -> ! {
        let Some(mut core) = cortex_m::Peripherals::take() else {
            halt()
        };
        let sw = Stopwatch::start(&mut core);

        // Instructions (QEMU) or cycles (hardware) per stopwatch unit, ×1000.
        let per_unit_x1000 = if cfg!(feature = "qemu") {
            let n = 100_000;
            let t0 = sw.now();
            cortex_m::asm::delay(n);
            let units = sw.elapsed(t0).max(1);
            (u64::from(2 * (n + 1)) * 1000 / u64::from(units)) as u32
        } else {
            1000
        };
        report("instructions_per_systick_x1000", per_unit_x1000);

        // Representative samples: the scenario's IMU through its driver.
        let Ok(mut imu) =
            Imu::new(SimImu::new(scenario::truth(), &CLOCK, &[])).init(scenario::imu_config())
        else {
            fail("imu_init", 0)
        };
        let mut pair = [ImuSample {
            dtheta_rad: [0.0; 3],
            dvel_m_per_s: [0.0; 3],
            dt_s: 0.0,
            seq: 0,
            status: rins_core::sensors::ImuStatus::OK,
        }; 2];
        for s in pair.iter_mut() {
            if let Ok(x) = imu.read_sample() {
                *s = x;
            }
        }

        // 1. One N = 2 navigation update (the mechanisation alone).
        let Some(ins0) = scenario::ins() else { halt() };
        let mut mech =
            Mechanisation::new(ins0.solution().nav, rins_core::strapdown::Vertical::Hold);
        let mut subs = Subsamples::default();
        for s in &pair {
            subs.push(Vec3::from(s.dtheta_rad), Vec3::from(s.dvel_m_per_s), s.dt_s);
        }
        let t0 = sw.now();
        for _ in 0..REPS {
            let _ = black_box(rins_firmware::one_update(
                &mut mech,
                black_box(&subs.interval()),
            ));
        }
        report("update_n2", mean(sw.elapsed(t0), per_unit_x1000));

        // 2. One sample through `Ins::feed` (validation; every second one runs the update).
        let Some(mut ins) = scenario::ins() else {
            halt()
        };
        let t0 = sw.now();
        for i in 0..REPS {
            let mut s = pair[(i % 2) as usize];
            s.seq = i;
            let _ = black_box(rins_firmware::one_feed(&mut ins, black_box(&s), 0.0));
        }
        report("feed_sample", mean(sw.elapsed(t0), per_unit_x1000));

        // 3. One table controller tick (continuous schedule, ideal table).
        let Some(mut ctl) = scenario::controller() else {
            halt()
        };
        let mut table = IdealTable {
            angle_rad: 0.0,
            rate_rad_per_s: 0.0,
        };
        let t0 = sw.now();
        for _ in 0..REPS {
            black_box(ctl.tick(black_box(&mut table)));
        }
        report("controller_tick", mean(sw.elapsed(t0), per_unit_x1000));

        // 4. One filter step (propagate + zero-velocity update + take_correction), the
        //    default configuration (vertical hold), inputs cycling through a turning table;
        //    P evolves from the prior. Every update must be accepted, or the figure is not
        //    the step's: the bench fails.
        let inputs = filter_inputs();
        let Ok(mut filter) = Eskf::new(&FilterConfig::default(), 0.697_28, 10.0) else {
            halt()
        };
        let v_meas = [Vec3::new(1e-4, -2e-4, 0.0), Vec3::new(-1e-4, 1e-4, 0.0)];
        let mut accepted = 0u32;
        let t0 = sw.now();
        for i in 0..REPS {
            let k = i as usize;
            let step = &inputs[k % FILTER_INPUTS];
            if let Ok((u, c)) = filter_step(&mut filter, black_box(step), &v_meas[k % 2]) {
                accepted += u32::from(u.is_accepted());
                black_box(c);
            }
        }
        report("filter_step", mean(sw.elapsed(t0), per_unit_x1000));
        if accepted != REPS {
            fail("filter_step_accepted", accepted);
        }

        // 5. Propagation alone (a fresh filter, the same inputs).
        let Ok(mut filter) = Eskf::new(&FilterConfig::default(), 0.697_28, 10.0) else {
            halt()
        };
        let mut ok = 0u32;
        let t0 = sw.now();
        for i in 0..REPS {
            let step = &inputs[i as usize % FILTER_INPUTS];
            ok += u32::from(filter_propagate(&mut filter, black_box(step)).is_ok());
        }
        report("filter_propagate", mean(sw.elapsed(t0), per_unit_x1000));
        if ok != REPS {
            fail("filter_propagate_ok", ok);
        }

        // 6. One IMU burst read and decode (CRC included; the simulated part's own work —
        //    the exact increments — is timed with it, so this is an upper bound).
        let t0 = sw.now();
        for _ in 0..REPS {
            let _ = black_box(imu.read_burst());
        }
        report("imu_burst_with_sim", mean(sw.elapsed(t0), per_unit_x1000));

        #[cfg(feature = "qemu")]
        cortex_m_semihosting::debug::exit(cortex_m_semihosting::debug::EXIT_SUCCESS);
        loop {
            cortex_m::asm::wfi();
        }
    }

    /// Reports a bench that did not time what it claims, and stops (QEMU: exit code 1).
    fn fail(name: &str, value: u32) -> ! {
        #[cfg(feature = "qemu")]
        cortex_m_semihosting::heprintln!("RINS-BENCH-FAIL {}={}", name, value);
        defmt::error!("{=str} = {=u32}", name, value);
        #[cfg(feature = "qemu")]
        cortex_m_semihosting::debug::exit(cortex_m_semihosting::debug::EXIT_FAILURE);
        halt()
    }

    #[cfg(feature = "qemu")]
    #[panic_handler]
    fn panic(info: &core::panic::PanicInfo) -> ! {
        cortex_m_semihosting::heprintln!("RINS-PANIC {}", info);
        cortex_m_semihosting::debug::exit(cortex_m_semihosting::debug::EXIT_FAILURE);
        halt()
    }
}
