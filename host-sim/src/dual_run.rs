//! A static navigation run on a two-axis table (docs/physics.md §6.7): the IMU of
//! [`DualStaticImu`] through the core's two-axis loop (`InsConfig::outer_axis_b`, fed both
//! encoder angles with `Ins::feed_dual`), and the position and attitude errors against the
//! truth (the same outcome as `static_run`'s). The mechanisation runs in s and needs no table
//! angle; the loop's body attitude is `C_s^n·(C_s^b)ᵀ` with (6.14) at the two encoder
//! angles. [`run_dual_static`] reads them from the profile exactly; [`run_scenario`] does so
//! too, or, with `control_rate_hz`, from the encoders of the servo-driven gimbals.

use std::time::Instant;

use nalgebra::Vector3;
use rins_core::attitude::Euler;
use rins_core::ins::{InitialState, Ins, InsConfig, Step};
use rins_core::sensors::ImuSensor;
use rins_core::turntable::dual::DualSchedule;

use crate::alignment::Aligned;
use crate::dual_rig::DualRig;
use crate::errors::StaticTruth;
use crate::imu::errors::ErrorModel;
use crate::imu::{ConstantErrors, DualStaticImu};
use crate::run::Sink;
use crate::run::{setup, Done, RunOutput, Setup, Tally};
use crate::scenario::Scenario;
use crate::static_run::{RunError, StaticOutcome};
use crate::table::SimTable;
use rins_core::motor::MotorDriver;
use rins_core::sensors::ImuSample;
use rins_core::turntable::controller::ControllerConfig;
use rins_core::turntable::dual_controller::DualTableController;

type Vec3 = Vector3<f64>;

/// What to run.
#[derive(Clone, Debug, PartialEq)]
pub struct DualRun {
    /// Latitude (deg).
    pub lat_deg: f64,
    /// Longitude (deg).
    pub lon_deg: f64,
    /// Body attitude.
    pub attitude_b: Euler,
    /// Duration (h).
    pub duration_h: f64,
    /// IMU rate (Hz).
    pub imu_rate_hz: f64,
    /// The table.
    pub schedule: DualSchedule,
    /// Constant sensor errors.
    pub errors: ConstantErrors,
}

/// `cfg` for a two-axis table with `schedule`'s axes: no gap bridged (two axes put a gap's
/// periods on the clock, both gimbals' turns from the encoders).
fn dual_config(cfg: InsConfig, schedule: &DualSchedule) -> InsConfig {
    let (inner, outer) = (schedule.inner_axis_g(), schedule.outer_axis_b());
    InsConfig {
        table_axis_b: inner.into(),
        outer_axis_b: Some(outer.into()),
        max_gap_fill: 0,
        ..cfg
    }
}

/// Runs `run`. The outcome is `static_run`'s: the attitude error is that of the body
/// attitude the loop reports from both encoder angles ([`rins_core::ins::Solution::q_bn`]),
/// which in n equals the sensor frame's, `C̃_b^n·C_b^nᵀ = C̃_s^n·C_s^nᵀ`, when the angles are
/// exact.
pub fn run_dual_static(run: &DualRun) -> Result<StaticOutcome, RunError> {
    let lat = run.lat_deg.to_radians();
    let lon = run.lon_deg.to_radians();
    let dt = 1.0 / run.imu_rate_hz;
    let cfg = dual_config(
        InsConfig {
            imu_rate_hz: run.imu_rate_hz,
            ..InsConfig::default()
        },
        &run.schedule,
    );
    let init = InitialState {
        lat_rad: lat,
        lon_rad: lon,
        height_m: 0.0,
        attitude_b: run.attitude_b,
        ..InitialState::default()
    };
    let mut ins = Ins::new(cfg, init).map_err(RunError::Config)?;
    let mut imu = DualStaticImu::new(lat, run.attitude_b, &run.schedule, run.errors, dt);
    let truth = StaticTruth::new(lat, lon, &run.attitude_b);
    let samples = (run.duration_h * 3600.0 * run.imu_rate_hz).round() as u64;
    let mut out = StaticOutcome::starting_at(truth.error(&ins.solution()));
    for k in 0..samples {
        let sample = imu.read_sample().unwrap_or_else(|e| match e {});
        let (alpha, beta) = imu.angles_at((k + 1) as f64 * dt);
        if let Step::Updated(sol) = ins.feed_dual(&sample, beta, alpha).map_err(RunError::Ins)? {
            out.record(truth.error(&sol), sol.updates);
        }
    }
    Ok(out)
}

/// `rins-sim run` of a scenario with a two-axis table (`scheme = "dual-16-position"`): a
/// static body, the exact increments of [`DualStaticImu`] through the scenario's whole error
/// model ([`ErrorModel`]: drift, bias, matrices, noise, quantisation, installation), the
/// core's two-axis loop fed both encoder angles, and the recorder's rows with the body
/// attitude it reports (docs/physics.md §6.7). With `[align]` the navigator aligns from
/// the yaw guess on both gimbals' angles (coarse, then fine with the filter, docs/physics.md §9.6) and then
/// navigates, as on one axis. What is not modelled for two axes yet is refused: a moving
/// body, a lever arm, IMU delivery faults or a first sequence number, a site above height 0
/// (the scenario refuses the single-axis keys a two-axis table does not model). With
/// `control_rate_hz` given both gimbals are servo-driven by the two-axis controller
/// ([`DualRig`], [`DualTableController`]) and the loop takes both encoders' readings;
/// without it the table follows its profile exactly ([`DualStaticImu`]).
pub fn run_scenario(
    sc: &Scenario,
    dual: &DualSchedule,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<RunOutput, crate::run::RunError> {
    let refuse = |what: &str| {
        Err(crate::run::RunError::Config(format!(
            "a two-axis table runs on a static body with the IMU at its centre and without \
             delivery faults, so far: {what}"
        )))
    };
    if !sc.trajectory.is_static() {
        return refuse("[trajectory] moves");
    }
    if sc.lever_arm_s_m != [0.0; 3] {
        return refuse("[accel] lever_arm_m is not zero");
    }
    if !sc.file.imu.faults.is_empty() {
        return refuse("[[imu.faults]] are given");
    }
    if sc.file.imu.first_sequence != 0 {
        return refuse("[imu] first_sequence is not 0");
    }
    // DualStaticImu senses gravity at height 0.
    if sc.file.site.height_m != 0.0 {
        return refuse("[site] height_m is not 0");
    }
    let start = Instant::now();
    let Setup {
        dt,
        total,
        truth0,
        init,
        cfg,
        ..
    } = setup(sc)?;
    let mut source = Source::new(sc, dual, &truth0, dt)?;
    let (beta0, alpha0) = source.angles();
    let init = InitialState {
        table_angle_rad: beta0,
        outer_angle_rad: alpha0,
        ..init
    };
    let cfg = dual_config(cfg, dual);
    let mut tally = Tally::default();
    let mut rec = tally.recorder(sc, dt);
    let mut next = |k: u64, rec: &mut crate::run::Recorder<'_>| {
        if k % 65_536 == 0 {
            progress(k, total);
        }
        let (s, angles) = source.next(rec);
        (s, angles, k + 1 == total)
    };
    let (status, time_s, align_rows, alignment) = match &sc.align {
        None => {
            let mut ins =
                Ins::new(cfg, init).map_err(|e| crate::run::RunError::Config(format!("{e:?}")))?;
            rec.first_row(&ins);
            for k in 0..total {
                let (s, angles, last) = next(k, &mut rec);
                rec.feed_dual(&mut ins, &s, angles, last);
            }
            let _ = ins.flush();
            (ins.solution().status, ins.time_s(), Vec::new(), None)
        }
        Some(a) => {
            let mut ncfg = crate::alignment::navigator_config(sc, a, cfg, &truth0, beta0);
            ncfg.outer_angle_rad = alpha0;
            let mut al = Aligned::new(sc, a, ncfg).map_err(crate::run::RunError::Config)?;
            rec.track_max = false;
            for k in 0..total {
                let (s, angles, last) = next(k, &mut rec);
                al.feed_dual(&mut rec, &s, angles, last);
            }
            let (status, time_s) = (al.nav.ins().solution().status, al.nav.ins().time_s());
            (status, time_s, al.rows, al.summary)
        }
    };
    tally.counters.final_table_mode = source.final_mode();
    progress(total, total);
    let done = Done {
        start,
        status,
        time_s,
        total,
        dt,
        alignment,
    };
    Ok(done.output(sc, tally, align_rows, Vec::new()))
}

/// Where a two-axis run's samples and encoder angles come from: the exact profile
/// ([`DualStaticImu`]), or both gimbals servo-driven by the two-axis controller
/// ([`DualRig`], `control_rate_hz` given).
// One per run: the variants' sizes do not matter.
#[allow(clippy::large_enum_variant)]
enum Source {
    Exact {
        imu: DualStaticImu,
        errors: ErrorModel,
        dt: f64,
        k: u64,
    },
    Servo {
        rig: Box<DualRig>,
        ctl: Box<DualTableController>,
        /// The gimbal whose fault latched both, at the first such tick.
        latched_by: Option<rins_core::turntable::dual::Gimbal>,
        /// The last encoder angles read (β, α): a failed read keeps them, as on one axis.
        angles: (f64, f64),
    },
}

impl Source {
    fn new(
        sc: &Scenario,
        dual: &DualSchedule,
        truth0: &crate::truth::BodyTruth,
        dt: f64,
    ) -> Result<Self, crate::run::RunError> {
        let f = &sc.file;
        let errors = ErrorModel::new(sc.errors, f.seed);
        let ts = &sc.table;
        if !ts.dual_servo {
            let imu = DualStaticImu::new(
                sc.lat_rad,
                truth0.attitude,
                dual,
                ConstantErrors::default(),
                dt,
            );
            return Ok(Self::Exact {
                imu,
                errors,
                dt,
                k: 0,
            });
        }
        let table =
            |faults: &[crate::table::ScriptedFault]| SimTable::new(ts.params(0.0), faults.to_vec());
        let mut rig = Box::new(DualRig::new(
            sc.lat_rad,
            truth0.attitude,
            (table(&ts.faults), table(&ts.outer_faults)),
            (dual.inner_axis_g(), dual.outer_axis_b()),
            errors,
            dt,
            ts.samples_per_tick,
        ));
        let ctl = Box::new(
            DualTableController::new(
                dual,
                ControllerConfig {
                    control_rate_hz: ts.control_rate_hz,
                    ..ControllerConfig::default()
                },
            )
            .map_err(|e| crate::run::RunError::Config(format!("{e:?}")))?,
        );
        let (i, o) = rig.tables_mut();
        let angles = (
            i.encoder_angle_rad().unwrap_or(0.0),
            o.encoder_angle_rad().unwrap_or(0.0),
        );
        Ok(Self::Servo {
            rig,
            ctl,
            latched_by: None,
            angles,
        })
    }

    /// The encoder angles (β inner, α outer) now.
    fn angles(&self) -> (f64, f64) {
        match self {
            Self::Exact { imu, dt, k, .. } => {
                let (alpha, beta) = imu.angles_at(*k as f64 * dt);
                (beta, alpha)
            }
            Self::Servo { angles, .. } => *angles,
        }
    }

    /// The next sample and the encoder angles (β, α) at its end; the controller ticks first
    /// at a tick's start, and the faults it latches go to `rec`.
    fn next(&mut self, rec: &mut crate::run::Recorder<'_>) -> (ImuSample, (f64, f64)) {
        match self {
            Self::Exact { imu, errors, dt, k } => {
                let mut s = imu.read_sample().unwrap_or_else(|e| match e {});
                let (th, dv) = (Vec3::from(s.dtheta_rad), Vec3::from(s.dvel_m_per_s));
                (s.dtheta_rad, s.dvel_m_per_s) = errors.measure(&th, &dv, *dt);
                *k += 1;
                let (alpha, beta) = imu.angles_at(*k as f64 * *dt);
                (s, (beta, alpha))
            }
            Self::Servo {
                rig,
                ctl,
                latched_by,
                angles,
            } => {
                if rig.at_tick_start() {
                    let t = rig.time_s();
                    let (i, o) = rig.tables_mut();
                    let rep = ctl.tick(i, o);
                    if latched_by.is_none() {
                        *latched_by = rep.latched_by.map(|(g, _)| g);
                    }
                    // The fault that latched both first, then the partner's.
                    let (first, second) = match rep.latched_by {
                        Some((rins_core::turntable::dual::Gimbal::Outer, _)) => {
                            (rep.outer.new_fault, rep.inner.new_fault)
                        }
                        _ => (rep.inner.new_fault, rep.outer.new_fault),
                    };
                    for fault in [first, second].into_iter().flatten() {
                        rec.table_fault(t, fault);
                    }
                }
                let s = *rig.next_sample();
                let (i, o) = rig.tables_mut();
                if let Ok(b) = i.encoder_angle_rad() {
                    angles.0 = b;
                }
                if let Ok(a) = o.encoder_angle_rad() {
                    angles.1 = a;
                }
                (s, *angles)
            }
        }
    }

    /// The table controller's mode at the end: that of the gimbal whose fault first latched
    /// both (the other's is `Safe(Partner)` unless it faulted itself later), else the inner
    /// one's (`None` for the exact profile, which has no controller).
    fn final_mode(&self) -> Option<rins_core::turntable::TableMode> {
        use rins_core::turntable::dual::Gimbal;
        match self {
            Self::Exact { .. } => None,
            Self::Servo {
                ctl, latched_by, ..
            } => Some(match latched_by {
                Some(Gimbal::Outer) => ctl.outer().mode(),
                _ => ctl.inner().mode(),
            }),
        }
    }
}
