//! The navigator split in two (docs/physics.md §10.6): the front and the filter stage, as
//! two RTOS tasks would run them. Outcomes applied before the next sample give the inline
//! navigator's numbers bit for bit; a late filter lengthens its steps (counted) and still
//! aligns; an outcome for no job, and a correction the loop refuses, change nothing.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rins_core::earth::WGS84_OMEGA_IE_RAD_PER_S;
use rins_core::navigator::{
    FilterJob, FilterOutcome, FilterStage, Front, JobKind, Mode, Navigator, NavigatorConfig,
    NavigatorError,
};
use rins_core::Vec3;
use synth::{misalignment, Truth, DEG, DEG_PER_H, UG};

mod synth;

const LAT: f64 = 39.9461 * DEG;

/// A table turning at 6 °/s about z, drift 0.005 °/h and bias 50 µg on each axis.
fn turning() -> Truth {
    Truth {
        drift_s: Vec3::repeat(0.005 * DEG_PER_H),
        bias_s: Vec3::repeat(50.0 * UG),
        table_rate_rad_per_s: 6.0 * DEG,
        ..Truth::static_at(LAT, [0.4, -0.3, 37.0])
    }
}

fn config(t: &Truth, coarse_s: f64, fine_s: f64) -> NavigatorConfig {
    t.navigator_config(coarse_s, fine_s)
}

/// The two halves with the filter's answers `delay` samples late (0: before the next
/// sample, as the firmware's filter task delivers them).
struct Split {
    front: Front,
    stage: FilterStage,
    queue: Option<(u64, FilterOutcome)>,
    delay: u64,
    /// Stop before the sample when an answer changes the mode (to measure the error at
    /// the last update).
    hold_on_transition: bool,
}

impl Split {
    fn new(cfg: NavigatorConfig, delay: u64) -> Self {
        Self {
            front: Front::new(cfg).unwrap(),
            stage: FilterStage::new(&cfg).unwrap(),
            queue: None,
            delay,
            hold_on_transition: false,
        }
    }

    /// Sample k: the answer due first, then the sample; a new job goes to the stage now,
    /// its answer is due `delay` samples later. True when the mode changed; if the answer
    /// changed it and `hold_on_transition`, sample k is not fed.
    fn feed(&mut self, t: &Truth, k: u64) -> bool {
        if let Some((due, o)) = self.queue {
            if k >= due {
                self.queue = None;
                if self.front.apply(&o).unwrap().transition && self.hold_on_transition {
                    return true;
                }
            }
        }
        let (s, a) = t.sample(k);
        let step = self.front.feed(&s, a).unwrap();
        if let Some(job) = step.job {
            assert!(self.queue.is_none(), "one job outstanding at most");
            self.queue = Some((k + 1 + self.delay, self.stage.run(&job)));
        }
        step.step.transition
    }
}

#[test]
fn outcomes_applied_before_the_next_sample_give_the_inline_numbers_bit_for_bit() {
    let t = turning();
    let cfg = config(&t, 60.0, 240.0);
    let mut inline = Navigator::new(cfg).unwrap();
    let mut split = Split::new(cfg, 0);
    let n = 100 * 360; // 6 min at 100 Hz: coarse, fine and a minute of navigation
    for k in 0..n {
        let (s, a) = t.sample(k);
        inline.feed(&s, a).unwrap();
        split.feed(&t, k);
        // After each sample the split one has its answer still to apply: compare the
        // loop at the samples that issued none, which is every one but the epochs.
        if split.queue.is_none() {
            assert_eq!(inline.ins().nav(), split.front.ins().nav(), "sample {k}");
            assert_eq!(inline.mode(), split.front.mode(), "sample {k}");
        }
    }
    // The answer to the last epoch's job, then everything equal.
    if let Some((_, o)) = split.queue.take() {
        split.front.apply(&o).unwrap();
    }
    assert_eq!(inline.mode(), Mode::Navigate);
    assert_eq!(inline.report(), split.front.report());
    assert_eq!(
        inline.ins().sensor_compensation(),
        split.front.ins().sensor_compensation()
    );
    assert_eq!(split.front.counters().filter_lagged, 0);
    // The filter's covariance too: the same steps, the same measurements.
    assert_eq!(
        inline.filter().unwrap().covariance(),
        split.stage.filter().unwrap().covariance()
    );
}

#[test]
fn a_late_filter_lengthens_its_steps_counts_them_and_still_beats_the_limit() {
    let t = turning();
    // Answers 60 samples (0.6 s) late: every epoch (0.5 s) finds the job still out.
    let mut split = Split::new(config(&t, 120.0, 1800.0), 60);
    split.hold_on_transition = true;
    let mut k = 0u64;
    while !(split.feed(&t, k) && split.front.mode() == Mode::Navigate) {
        k += 1;
        assert!(k < 100 * 2000, "never reached Navigate");
    }
    let time = split.front.ins().time_s();
    let c_sn = rins_core::attitude::dcm_from_quat(&split.front.ins().nav().quat());
    let phi = misalignment(&c_sn, &t.c_sn(time));
    let c = split.front.counters();
    println!(
        "late filter: φ = {:?}″, counters {c:?}",
        phi / (DEG / 3600.0)
    );
    // A job at update sample k (odd) is answered at k + 61 and the next goes out at the
    // first update after, k + 62: a 0.62 s step, so 1800 s / 0.62 s = 2903 steps in fine
    // alignment (±2 at its ends), and each found its epoch busy once.
    let steps = f64::from(c.zero_velocity_accepted);
    assert!((steps - 1800.0 / 0.62).abs() <= 2.0, "{c:?}");
    assert!((f64::from(c.filter_lagged) - steps).abs() <= 2.0, "{c:?}");
    // A 1 s filter period is still within the 1–10 Hz the filter is built for: the heading
    // is still ≥ 10× below the static limit ε_E/(ω_ie cosL) = 1.49′ (as inline, 2 Hz).
    let limit = t.drift_s.x / (WGS84_OMEGA_IE_RAD_PER_S * LAT.cos());
    assert!(phi.z.abs() < 0.1 * limit, "{phi:?} vs limit {limit}");
}

/// The first fine-alignment job and its outcome, from a fresh split.
fn first_step(t: &Truth) -> (Split, FilterJob, FilterOutcome, u64) {
    let mut split = Split::new(config(t, 20.0, 100.0), 0);
    let mut k = 0u64;
    loop {
        let (s, a) = t.sample(k);
        k += 1;
        let step = split.front.feed(&s, a).unwrap();
        if let Some(job) = step.job {
            let o = split.stage.run(&job);
            if matches!(job.kind, JobKind::Step { .. }) {
                return (split, job, o, k);
            }
            split.front.apply(&o).unwrap();
        }
    }
}

#[test]
fn an_outcome_for_no_outstanding_job_is_refused_and_changes_nothing() {
    let t = turning();
    let (mut split, _, o, _) = first_step(&t);
    split.front.apply(&o).unwrap();
    let (nav, report) = (*split.front.ins().nav(), split.front.report());
    assert_eq!(
        split.front.apply(&o),
        Err(NavigatorError::UnexpectedOutcome)
    );
    assert_eq!(*split.front.ins().nav(), nav);
    assert_eq!(split.front.report(), report);
    // A made-up id, with a job outstanding, is refused as well.
    let (mut split, _, o, _) = first_step(&t);
    let forged = FilterOutcome { id: o.id + 7, ..o };
    assert_eq!(
        split.front.apply(&forged),
        Err(NavigatorError::UnexpectedOutcome)
    );
    assert!(split.front.awaiting_outcome());
    split.front.apply(&o).unwrap();
}

#[test]
fn a_correction_the_loop_refuses_stays_in_the_filter() {
    let t = turning();
    // Accepted: the next job tells the stage to take the correction out of x.
    let (mut split, _, o, mut k) = first_step(&t);
    split.front.apply(&o).unwrap();
    let next = loop {
        let (s, a) = t.sample(k);
        k += 1;
        if let Some(j) = split.front.feed(&s, a).unwrap().job {
            break j;
        }
    };
    assert!(next.take_previous);
    // Refused (a non-finite drift increment): the loop is unchanged, the next job does not
    // confirm, and the stage keeps x as the filter left it.
    let (mut split, _, o, mut k) = first_step(&t);
    let mut bad = o;
    if let Ok(r) = bad.result.as_mut() {
        r.correction.as_mut().unwrap().d_drift_s_rad_per_s.x = f64::NAN;
    }
    let nav = *split.front.ins().nav();
    let comp = split.front.ins().sensor_compensation();
    assert!(matches!(
        split.front.apply(&bad),
        Err(NavigatorError::Filter(_))
    ));
    assert_eq!(*split.front.ins().nav(), nav);
    assert_eq!(split.front.ins().sensor_compensation(), comp);
    let x_before = *split.stage.filter().unwrap().state();
    assert!(x_before.norm() > 0.0);
    let next = loop {
        let (s, a) = t.sample(k);
        k += 1;
        if let Some(j) = split.front.feed(&s, a).unwrap().job {
            break j;
        }
    };
    assert!(!next.take_previous);
    let mut kept = split.stage.clone();
    kept.run(&FilterJob {
        kind: JobKind::Step {
            propagation: None,
            v_n_m_per_s: Vec3::zeros(),
            position: Default::default(),
            measurement: rins_core::navigator::Measurement::None,
            feedback: rins_core::navigator::Feedback::Never,
            gap_attitude_var_rad2: 0.0,
        },
        ..next
    });
    assert_eq!(*kept.filter().unwrap().state(), x_before);
}

#[test]
fn a_gap_s_attitude_variance_goes_into_the_filter_s_covariance() {
    // The front hands the loop's gap variance (docs/physics.md §4.9–§4.10) to the next step;
    // the stage adds it to each attitude axis of P after propagating. Same job, with and
    // without 1e-8 rad²: P differs by exactly that on the attitude diagonal and nowhere else.
    let t = turning();
    let (mut split, _, o, mut k) = first_step(&t);
    split.front.apply(&o).unwrap();
    let job = loop {
        let (s, a) = t.sample(k);
        k += 1;
        assert!(k < 1_000_000);
        if let Some(j) = split.front.feed(&s, a).unwrap().job {
            break j;
        }
    };
    let JobKind::Step {
        gap_attitude_var_rad2,
        ..
    } = job.kind
    else {
        panic!("{job:?}");
    };
    assert_eq!(gap_attitude_var_rad2, 0.0, "no gap yet");
    let with = |var: f64| {
        let mut stage = split.stage.clone();
        let mut j = job;
        if let JobKind::Step {
            gap_attitude_var_rad2,
            ..
        } = &mut j.kind
        {
            *gap_attitude_var_rad2 = var;
        }
        let _ = stage.run(&j);
        *stage.filter().unwrap().covariance()
    };
    let d = with(1e-8) - with(0.0);
    for i in 0..15 {
        for j in 0..15 {
            let want = if i == j && i < 3 { 1e-8 } else { 0.0 };
            assert!(
                (d[(i, j)] - want).abs() < 1e-20,
                "P[{i}][{j}]: {:e}",
                d[(i, j)]
            );
        }
    }
    // Refused as input: the filter says which field.
    let mut f = split.stage.filter().unwrap().clone();
    assert!(f.add_attitude_variance(-1.0).is_err());
    assert!(f.add_attitude_variance(f64::NAN).is_err());
    assert_eq!(f.covariance(), split.stage.filter().unwrap().covariance());
}
