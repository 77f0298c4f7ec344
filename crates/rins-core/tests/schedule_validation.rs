//! Invalid schedules are refused when built, with a typed error naming the field (issue 3).

use rins_core::turntable::{Schedule, ScheduleError, ScheduleField as F, ScheduleProblem as P};
use rins_core::turntable::{Segment, MAX_SEGMENTS};

const Z: [f64; 3] = [0.0, 0.0, 1.0];

fn err(segment: Option<u8>, field: F, problem: P) -> Result<Schedule, ScheduleError> {
    Err(ScheduleError {
        segment,
        field,
        problem,
    })
}

fn rotate(angle_rad: f64, rate_rad_per_s: f64, accel_rad_per_s2: f64) -> Segment {
    Segment::Rotate {
        angle_rad,
        rate_rad_per_s,
        accel_rad_per_s2,
    }
}

#[test]
fn rates_and_accelerations_must_be_positive_and_finite() {
    assert_eq!(
        Schedule::continuous(Z, 0.0, 1.0),
        err(Some(0), F::Rate, P::NotPositive)
    );
    assert_eq!(
        Schedule::continuous(Z, 0.1, 0.0),
        err(Some(0), F::Accel, P::NotPositive)
    );
    assert_eq!(
        Schedule::continuous(Z, 0.1, -1.0),
        err(Some(0), F::Accel, P::NotPositive)
    );
    assert_eq!(
        Schedule::reversing(Z, -0.1, 1.0),
        err(Some(0), F::Rate, P::NotPositive)
    );
    assert_eq!(
        Schedule::reversing(Z, f64::NAN, 1.0),
        err(Some(0), F::Rate, P::NonFinite)
    );
    assert_eq!(
        Schedule::reversing(Z, 0.1, f64::INFINITY),
        err(Some(0), F::Accel, P::NonFinite)
    );
    assert_eq!(
        Schedule::continuous(Z, 1e3, 1.0),
        err(Some(0), F::Rate, P::TooLarge)
    );
    // A negative continuous rate is a direction, not an error.
    assert!(Schedule::continuous(Z, -0.1, 1.0).is_ok());
}

#[test]
fn axes_must_be_unit() {
    assert_eq!(Schedule::none([0.0; 3]), err(None, F::Axis, P::NotUnit));
    assert_eq!(
        Schedule::none([0.0, 0.0, 1.01]),
        err(None, F::Axis, P::NotUnit)
    );
    assert_eq!(
        Schedule::none([f64::NAN, 0.0, 1.0]),
        err(None, F::Axis, P::NonFinite)
    );
    // Within 1e-6 of unit length: normalised.
    let s = Schedule::none([0.0, 0.0, 1.0 + 5e-7]);
    assert_eq!(s.map(|s| s.axis_b().norm()), Ok(1.0));
}

#[test]
fn sequences_are_checked_segment_by_segment() {
    assert_eq!(Schedule::new(Z, &[]), err(None, F::Segments, P::Empty));
    let too_many = [Segment::Dwell { time_s: 1.0 }; MAX_SEGMENTS + 1];
    assert_eq!(
        Schedule::new(Z, &too_many),
        err(None, F::Segments, P::OverCapacity)
    );
    assert!(Schedule::new(Z, &too_many[..MAX_SEGMENTS]).is_ok());
    let neg_dwell = [rotate(1.0, 0.1, 0.1), Segment::Dwell { time_s: -1.0 }];
    assert_eq!(
        Schedule::new(Z, &neg_dwell),
        err(Some(1), F::DwellTime, P::Negative)
    );
    let zero_angle = [Segment::Dwell { time_s: 1.0 }, rotate(0.0, 0.1, 0.1)];
    assert_eq!(
        Schedule::new(Z, &zero_angle),
        err(Some(1), F::Angle, P::NotPositive)
    );
    let nan_angle = [rotate(f64::NAN, 0.1, 0.1)];
    assert_eq!(
        Schedule::new(Z, &nan_angle),
        err(Some(0), F::Angle, P::NonFinite)
    );
    let spin_first = [
        Segment::Continuous {
            rate_rad_per_s: 0.1,
            accel_rad_per_s2: 0.1,
        },
        Segment::Dwell { time_s: 1.0 },
    ];
    assert_eq!(
        Schedule::new(Z, &spin_first),
        err(Some(0), F::Segments, P::ContinuousNotLast)
    );
    let nothing = [Segment::Dwell { time_s: 0.0 }];
    assert_eq!(
        Schedule::new(Z, &nothing),
        err(None, F::Segments, P::ZeroCycle)
    );
    assert_eq!(
        Schedule::four_position(Z, 0.5, 1.0, -2.0),
        err(Some(0), F::DwellTime, P::Negative)
    );
}

#[test]
fn tiny_rates_and_accelerations_are_refused() {
    // Found by the property tests: 5e-324 rad/s made a cycle of +inf s and NaN setpoints.
    // Below 1e-6 (one turn in 73 days) a rate or acceleration is refused as too small.
    assert_eq!(
        Schedule::continuous(Z, 5e-324, 1.0),
        err(Some(0), F::Rate, P::TooSmall)
    );
    assert_eq!(
        Schedule::continuous(Z, -1e-7, 1.0),
        err(Some(0), F::Rate, P::TooSmall)
    );
    assert_eq!(
        Schedule::reversing(Z, 0.1, 1e-9),
        err(Some(0), F::Accel, P::TooSmall)
    );
    assert!(Schedule::reversing(Z, 1e-6, 1e-6).is_ok());
}
