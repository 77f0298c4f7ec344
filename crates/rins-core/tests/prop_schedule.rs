//! Property tests of schedule validation and the profile generator (issue 6 §3).
//!
//! Complements `tests/profile.rs` (limits and tick-to-tick continuity over small random
//! schedules) and `tests/schedule_validation.rs` (one example per refusal): here the inputs
//! are arbitrary f64 (NaN, ±inf, ±0, subnormal, huge), refusals are checked against the
//! single field that was spoiled, acceptance is checked to imply every documented range, and
//! accepted schedules are checked for exact periodicity and their cycle time.
#![allow(missing_docs)]

use core::f64::consts::TAU;

use proptest::prelude::*;
use rins_core::turntable::angle::wrap_pi;
use rins_core::turntable::{
    Profile, ProfileGenerator, Schedule, ScheduleError, ScheduleField as F, ScheduleProblem as P,
    Segment, MAX_SEGMENTS,
};

const Z: [f64; 3] = [0.0, 0.0, 1.0];
/// The documented upper limits (schedule.rs, ScheduleProblem::TooLarge).
const MAX_ANGLE: f64 = 1000.0 * TAU;
const MAX_RATE: f64 = 100.0;
const MAX_ACCEL: f64 = 1000.0;
const MAX_DWELL: f64 = 1e6;

/// Any f64, weighted towards the values validation must get right.
fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(5e-324),
        Just(f64::MIN_POSITIVE),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(MAX_RATE),
        Just(MAX_ACCEL),
        Just(MAX_DWELL),
        Just(MAX_ANGLE),
        any::<f64>(),
        -10.0f64..10.0,
        -2e4f64..2e4,
    ]
}

fn any_segment() -> impl Strategy<Value = Segment> {
    prop_oneof![
        (any_f64(), any_f64(), any_f64()).prop_map(|(a, r, c)| Segment::Rotate {
            angle_rad: a,
            rate_rad_per_s: r,
            accel_rad_per_s2: c,
        }),
        (any_f64(), any_f64()).prop_map(|(r, c)| Segment::Continuous {
            rate_rad_per_s: r,
            accel_rad_per_s2: c,
        }),
        any_f64().prop_map(|time_s| Segment::Dwell { time_s }),
    ]
}

/// The value of `field` in `seg`, if the segment has that field.
fn field_value(seg: &Segment, field: F) -> Option<f64> {
    match (*seg, field) {
        (Segment::Rotate { angle_rad, .. }, F::Angle) => Some(angle_rad),
        (Segment::Rotate { rate_rad_per_s, .. }, F::Rate)
        | (Segment::Continuous { rate_rad_per_s, .. }, F::Rate) => Some(rate_rad_per_s),
        (
            Segment::Rotate {
                accel_rad_per_s2, ..
            },
            F::Accel,
        )
        | (
            Segment::Continuous {
                accel_rad_per_s2, ..
            },
            F::Accel,
        ) => Some(accel_rad_per_s2),
        (Segment::Dwell { time_s }, F::DwellTime) => Some(time_s),
        _ => None,
    }
}

/// The problem the documentation gives for `value` in `field` of `seg` (None: valid).
fn expected_problem(seg: &Segment, field: F, value: f64) -> Option<P> {
    let (low_ok, max) = match (seg, field) {
        (Segment::Rotate { .. }, F::Angle) => (value != 0.0, MAX_ANGLE),
        (Segment::Continuous { .. }, F::Rate) => (value != 0.0, MAX_RATE),
        (_, F::Rate) => (value > 0.0, MAX_RATE),
        (_, F::Accel) => (value > 0.0, MAX_ACCEL),
        _ => (value >= 0.0, MAX_DWELL),
    };
    if !value.is_finite() {
        Some(P::NonFinite)
    } else if !low_ok {
        Some(if field == F::DwellTime {
            P::Negative
        } else {
            P::NotPositive
        })
    } else if value.abs() > max {
        Some(P::TooLarge)
    } else if matches!(field, F::Rate | F::Accel) && value.abs() < 1e-6 {
        Some(P::TooSmall)
    } else {
        None
    }
}

/// Every field of `seg` valid by the documented ranges.
fn segment_valid(seg: &Segment) -> bool {
    [F::Angle, F::Rate, F::Accel, F::DwellTime]
        .into_iter()
        .all(|f| field_value(seg, f).is_none_or(|v| expected_problem(seg, f, v).is_none()))
}

/// Rate and acceleration limits of segment `i` (0 for a dwell).
fn limits(s: &Schedule, i: u8) -> (f64, f64) {
    s.segments()
        .get(usize::from(i))
        .map_or((0.0, 0.0), Segment::limits)
}

/// A schedule-valid segment list of 1…=MAX_SEGMENTS entries over wide ranges (log-uniform
/// rates 1e-3…100 rad/s, accelerations 1e-3…1000 rad/s², angles to ±1000 rad, dwells to
/// 1e4 s), with an optional final continuous segment.
fn valid_segments() -> impl Strategy<Value = Vec<Segment>> {
    let log = |lo: f64, hi: f64| (lo.log10()..hi.log10()).prop_map(|e| 10f64.powf(e));
    let seg = prop_oneof![
        (
            log(1e-3, 1e3),
            any::<bool>(),
            log(1e-3, 100.0),
            log(1e-3, 1e3)
        )
            .prop_map(|(a, neg, r, c)| Segment::Rotate {
                angle_rad: if neg { -a } else { a },
                rate_rad_per_s: r,
                accel_rad_per_s2: c,
            }),
        prop_oneof![Just(0.0), log(1e-3, 1e4)].prop_map(|time_s| Segment::Dwell { time_s }),
    ];
    (
        proptest::collection::vec(seg, 1..MAX_SEGMENTS),
        proptest::option::of((log(1e-3, 100.0), any::<bool>(), log(1e-3, 1e3))),
    )
        .prop_map(|(mut segs, spin)| {
            if let Some((r, neg, c)) = spin {
                segs.push(Segment::Continuous {
                    rate_rad_per_s: if neg { -r } else { r },
                    accel_rad_per_s2: c,
                });
            }
            segs
        })
        .prop_filter("a cycle that lasts some time", |segs| {
            segs.iter()
                .any(|s| !matches!(s, Segment::Dwell { time_s } if *time_s == 0.0))
        })
}

/// A bad value for `field` of `seg`, from class `k`: non-finite, too low, or too large.
fn spoil(seg: &mut Segment, field_pick: usize, class: usize, x: f64) -> F {
    let bad = |low: f64, max: f64| match class % 5 {
        0 => f64::NAN,
        1 => f64::INFINITY.copysign(x - 0.5),
        2 => low,
        3 => -0.0,
        _ => max * (1.0 + 1e-12) + x * max,
    };
    match seg {
        Segment::Rotate {
            angle_rad,
            rate_rad_per_s,
            accel_rad_per_s2,
        } => match field_pick % 3 {
            0 => {
                // Negative angles are fine; too low means zero.
                let sign = match class {
                    3 => -1.0,
                    4 => x - 0.5,
                    _ => 1.0,
                };
                *angle_rad = bad(0.0, MAX_ANGLE).copysign(sign);
                F::Angle
            }
            1 => {
                *rate_rad_per_s = bad(-x * 10.0, MAX_RATE);
                F::Rate
            }
            _ => {
                *accel_rad_per_s2 = bad(-x * 10.0, MAX_ACCEL);
                F::Accel
            }
        },
        Segment::Continuous {
            rate_rad_per_s,
            accel_rad_per_s2,
        } => {
            if field_pick % 2 == 0 {
                // A negative continuous rate is a direction, so too low means zero.
                *rate_rad_per_s = bad(0.0, MAX_RATE).copysign(x - 0.5);
                F::Rate
            } else {
                *accel_rad_per_s2 = bad(-x * 10.0, MAX_ACCEL);
                F::Accel
            }
        }
        Segment::Dwell { time_s } => {
            // -0.0 is a valid dwell (≥ 0): use a negative time for that class too.
            *time_s = match class % 5 {
                2 | 3 => -(x + 1e-9) * 10.0,
                _ => bad(0.0, MAX_DWELL),
            };
            F::DwellTime
        }
    }
}

/// Whole-tick segments at `hz`: each move's ramp and cruise last a whole number of ticks,
/// each dwell too, and a continuous rate turns once in a whole number of ticks (≤ 2π·hz/20
/// rad/s, within the rate limit).
#[derive(Clone, Debug)]
enum TickSeg {
    /// Ramp ticks, cruise ticks, peak rate (rad/s), sign.
    Move(u32, u32, f64, bool),
    /// Dwell ticks.
    Dwell(u32),
    /// Spin-up acceleration (rad/s²; the spin-up is the prologue, whole ticks or not),
    /// ticks per revolution, sign.
    Spin(f64, u32, bool),
}

fn tick_segments() -> impl Strategy<Value = (u32, Vec<TickSeg>)> {
    let seg = prop_oneof![
        (1u32..200, 0u32..400, 0.01f64..3.0, any::<bool>())
            .prop_map(|(a, c, r, n)| TickSeg::Move(a, c, r, n)),
        (0u32..300).prop_map(TickSeg::Dwell),
    ];
    (
        prop_oneof![
            Just(8u32),
            Just(10),
            Just(50),
            Just(64),
            Just(100),
            Just(200)
        ],
        proptest::collection::vec(seg, 1..8),
        proptest::option::of((0.1f64..1000.0, 20u32..2000, any::<bool>())),
    )
        .prop_map(|(hz, mut segs, spin)| {
            if let Some((a, m, n)) = spin {
                segs.push(TickSeg::Spin(a, m, n));
            }
            (hz, segs)
        })
}

/// The segments of whole-tick pieces, and the cycle length in ticks.
fn build(hz: u32, segs: &[TickSeg]) -> (Vec<Segment>, u64) {
    let dt = 1.0 / f64::from(hz);
    let mut cycle_ticks = 0u64;
    let out = segs
        .iter()
        .map(|s| match *s {
            TickSeg::Move(na, nc, r, neg) => {
                // Ramp r/a = na·dt; angle = r²/a + r·nc·dt = r·dt·(na + nc).
                let a = r / (f64::from(na) * dt);
                let angle = r * dt * f64::from(na + nc);
                cycle_ticks += u64::from(2 * na + nc);
                Segment::Rotate {
                    angle_rad: if neg { -angle } else { angle },
                    rate_rad_per_s: r,
                    accel_rad_per_s2: a,
                }
            }
            TickSeg::Dwell(n) => {
                cycle_ticks += u64::from(n);
                Segment::Dwell {
                    time_s: f64::from(n) * dt,
                }
            }
            TickSeg::Spin(a, m, neg) => {
                let w = TAU / (f64::from(m) * dt);
                // The cycle is one revolution.
                cycle_ticks = u64::from(m);
                Segment::Continuous {
                    rate_rad_per_s: if neg { -w } else { w },
                    accel_rad_per_s2: a,
                }
            }
        })
        .collect();
    (out, cycle_ticks)
}

/// Duration of segment `seg` by the closed forms: trapezoid `d/r + r/a`, triangle
/// `2√(d/a)`, dwell, one revolution of a continuous segment `2π/|w|` (its ramp is not in
/// the cycle).
fn closed_form_duration(seg: &Segment) -> f64 {
    match *seg {
        Segment::Rotate {
            angle_rad,
            rate_rad_per_s: r,
            accel_rad_per_s2: a,
        } => {
            let d = angle_rad.abs();
            if d >= r * r / a {
                d / r + r / a
            } else {
                2.0 * (d / a).sqrt()
            }
        }
        Segment::Dwell { time_s } => time_s,
        Segment::Continuous { rate_rad_per_s, .. } => TAU / rate_rad_per_s.abs(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Arbitrary inputs never panic. A refusal is consistent with the input: a segment index
    /// names an existing segment whose named field has exactly the named problem, and every
    /// segment before it is valid; acceptance implies every field is in its documented range
    /// and the axis is within 1e-6 of unit length. Accepted schedules then build a profile
    /// that can be evaluated at any time, NaN and infinity included, without panicking.
    #[test]
    fn arbitrary_inputs_are_refused_consistently(
        axis in prop_oneof![
            Just(Z),
            (any_f64(), any_f64(), any_f64()).prop_map(|(x, y, z)| [x, y, z]),
        ],
        segs in proptest::collection::vec(any_segment(), 0..MAX_SEGMENTS + 3),
        times in proptest::collection::vec(any_f64(), 4),
    ) {
        match Schedule::new(axis, &segs) {
            Err(ScheduleError { segment: Some(i), field, problem }) => {
                let i = usize::from(i);
                prop_assert!(i < segs.len());
                prop_assert!(segs[..i].iter().all(segment_valid), "an earlier segment is bad");
                let seg = &segs[i];
                if field == F::Segments {
                    prop_assert_eq!(problem, P::ContinuousNotLast);
                    let spin = matches!(seg, Segment::Continuous { .. });
                    prop_assert!(spin && i + 1 < segs.len(), "{:?} at {}", seg, i);
                } else {
                    let v = field_value(seg, field);
                    prop_assert!(v.is_some(), "{:?} has no {:?}", seg, field);
                    let v = v.unwrap_or(f64::NAN);
                    prop_assert_eq!(expected_problem(seg, field, v), Some(problem));
                }
            }
            Err(ScheduleError { segment: None, field, problem }) => {
                let norm = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
                match (field, problem) {
                    (F::Axis, P::NonFinite) => prop_assert!(axis.iter().any(|x| !x.is_finite())),
                    (F::Axis, P::NotUnit) => prop_assert!((norm - 1.0).abs() > 1e-6),
                    (F::Segments, P::Empty) => prop_assert!(segs.is_empty()),
                    (F::Segments, P::OverCapacity) => prop_assert!(segs.len() > MAX_SEGMENTS),
                    (F::Segments, P::ZeroCycle) => {
                        let zero = |s: &Segment| matches!(s, Segment::Dwell { time_s } if *time_s == 0.0);
                        prop_assert!(segs.iter().all(zero), "{:?}", segs);
                    }
                    other => prop_assert!(false, "unexpected whole-schedule error {:?}", other),
                }
            }
            Ok(s) => {
                let norm = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
                prop_assert!((norm - 1.0).abs() <= 1e-6);
                prop_assert!((s.axis_b().norm() - 1.0).abs() <= 1e-15);
                prop_assert!(!segs.is_empty() && segs.len() <= MAX_SEGMENTS);
                prop_assert!(segs.iter().all(segment_valid));
                prop_assert_eq!(s.segments(), &segs[..]);
                let p = Profile::new(&s);
                // Rates below 1e-6 rad/s are refused (`TooSmall`), so nothing accepted has
                // an overflowing cycle.
                for t in &times {
                    let sp = p.at(*t);
                    if (0.0..=1e9).contains(t) {
                        prop_assert!((0.0..TAU).contains(&sp.angle_rad), "t {}: {:?}", t, sp);
                        prop_assert!(sp.rate_rad_per_s.is_finite(), "t {}: {:?}", t, sp);
                    }
                }
                let mut g = ProfileGenerator::new(p, times[0]);
                for _ in 0..4 {
                    let _ = g.next_setpoint();
                }
            }
        }
    }

    /// The presets with arbitrary arguments never panic, and refuse exactly when a
    /// user sequence of the same segments is refused, with the same error.
    #[test]
    fn presets_agree_with_their_sequences(
        r in any_f64(), a in any_f64(), d in any_f64(),
    ) {
        let rot = |angle_rad| Segment::Rotate {
            angle_rad, rate_rad_per_s: r, accel_rad_per_s2: a,
        };
        let dwell = Segment::Dwell { time_s: d };
        let q = core::f64::consts::FRAC_PI_4;
        let four: Vec<Segment> = [4.0, -2.0, 4.0, -6.0]
            .iter().flat_map(|m| [dwell, rot(m * q)]).collect();
        let eight: Vec<Segment> = [4.0, -2.0, 4.0, -5.0, 4.0, -2.0, 4.0, -7.0]
            .iter().flat_map(|m| [dwell, rot(m * q)]).collect();
        let cont = [Segment::Continuous { rate_rad_per_s: r, accel_rad_per_s2: a }];
        prop_assert_eq!(Schedule::continuous(Z, r, a), Schedule::new(Z, &cont));
        prop_assert_eq!(Schedule::reversing(Z, r, a), Schedule::new(Z, &[rot(TAU), rot(-TAU)]));
        prop_assert_eq!(Schedule::four_position(Z, r, a, d), Schedule::new(Z, &four));
        prop_assert_eq!(Schedule::eight_position(Z, r, a, d), Schedule::new(Z, &eight));
    }

    /// One spoiled field at a known index of an otherwise valid list: the refusal names that
    /// index, that field, and the problem of the bad value.
    #[test]
    fn one_bad_field_is_named(
        mut segs in valid_segments(),
        at in any::<prop::sample::Index>(),
        field_pick in 0usize..3,
        class in 0usize..5,
        x in 0.0f64..1.0,
    ) {
        let i = at.index(segs.len());
        let field = spoil(&mut segs[i], field_pick, class, x);
        let v = field_value(&segs[i], field).unwrap_or(0.0);
        let problem = expected_problem(&segs[i], field, v);
        prop_assert!(problem.is_some(), "spoiling gave a valid {:?}", segs[i]);
        let got = Schedule::new(Z, &segs);
        prop_assert_eq!(got, Err(ScheduleError {
            segment: u8::try_from(i).ok(),
            field,
            problem: problem.unwrap_or(P::NonFinite),
        }), "segment {} of {:?}", i, segs);
    }

    /// Any valid list over wide ranges is accepted, and its cycle lasts the sum of the
    /// closed-form segment durations (relative 1e-12: a few roundings per segment, ≤ 33
    /// segments). A continuous last segment's cycle is one revolution, its ramp (after the
    /// other segments) the prologue. At any time within ten cycles (at most 1e6 s) the
    /// setpoint is finite, in [0, 2π) and within the limits of the segment it names.
    #[test]
    fn valid_lists_are_accepted_with_their_cycle_time(segs in valid_segments()) {
        let s = Schedule::new(Z, &segs);
        prop_assert!(s.is_ok(), "{:?}: {:?}", segs, s);
        let s = s.unwrap_or_else(|_| unreachable!());
        let p = Profile::new(&s);
        let (want, prologue) = match segs.split_last() {
            Some((c @ Segment::Continuous { rate_rad_per_s, accel_rad_per_s2 }, rest)) => (
                closed_form_duration(c),
                rest.iter().map(closed_form_duration).sum::<f64>()
                    + rate_rad_per_s.abs() / accel_rad_per_s2,
            ),
            _ => (segs.iter().map(closed_form_duration).sum(), 0.0),
        };
        prop_assert!(
            (p.cycle_s() - want).abs() <= 1e-12 * want,
            "cycle {} s, closed form {} s", p.cycle_s(), want
        );
        prop_assert!((p.prologue_s() - prologue).abs() <= 1e-12 * prologue.max(1.0));
        let span = (p.prologue_s() + 10.0 * p.cycle_s()).min(1e6);
        for k in 0..=64u32 {
            let sp = p.at(span * f64::from(k) / 64.0);
            prop_assert!((0.0..TAU).contains(&sp.angle_rad), "{:?}", sp);
            let (r, c) = limits(&s, sp.segment);
            prop_assert!(sp.rate_rad_per_s.abs() <= r * (1.0 + 1e-12) + 1e-15, "{:?}", sp);
            prop_assert!(sp.accel_rad_per_s2.abs() <= c, "{:?}", sp);
        }
    }

    /// Whole-tick cycles of M ticks: the generator's setpoint at tick k + M is the one at
    /// tick k advanced by the cycle's net angle (0 for whole turns), to 1e-9 rad (the ticks
    /// differ from whole-tick instants by rounding, ≤ 1e-12 s at rates ≤ 2π·hz/20); every
    /// setpoint is finite, in [0, 2π) and within its segment's limits; tick 0 is at rest at 0;
    /// and the fixed-rate generator agrees with the stateless Profile::at.
    #[test]
    fn whole_tick_cycles_repeat_exactly((hz, tsegs) in tick_segments()) {
        let (segs, m) = build(hz, &tsegs);
        let s = Schedule::new(Z, &segs);
        // The generated segments are within every limit, so the only refusal is a cycle of
        // zero dwells alone; decide it from the input and assert that outcome.
        let zero_cycle = tsegs.iter().all(|t| matches!(t, TickSeg::Dwell(0)));
        if zero_cycle {
            prop_assert_eq!(s, Err(ScheduleError {
                segment: None,
                field: F::Segments,
                problem: P::ZeroCycle,
            }));
            return Ok(());
        }
        prop_assert!(s.is_ok(), "{:?}: {:?}", segs, s);
        let s = s.unwrap_or_else(|_| unreachable!());
        let p = Profile::new(&s);
        let dt = 1.0 / f64::from(hz);
        prop_assert!((p.cycle_s() - m as f64 * dt).abs() <= 1e-9, "{} vs {} ticks", p.cycle_s(), m);
        let net: f64 = match segs.last() {
            Some(Segment::Continuous { .. }) => 0.0,
            _ => segs.iter().map(|g| match g {
                Segment::Rotate { angle_rad, .. } => *angle_rad,
                _ => 0.0,
            }).sum(),
        };
        let pro = (p.prologue_s() / dt).ceil() as u64;
        let mut g = ProfileGenerator::new(p.clone(), dt);
        let total = pro + 3 * m;
        let mut hist = Vec::with_capacity(total as usize);
        for k in 0..total {
            let sp = g.next_setpoint();
            prop_assert!((0.0..TAU).contains(&sp.angle_rad), "tick {}: {:?}", k, sp);
            let (r, c) = limits(&s, sp.segment);
            prop_assert!(sp.rate_rad_per_s.abs() <= r * (1.0 + 1e-12) + 1e-15, "tick {}: {:?}", k, sp);
            prop_assert!(sp.accel_rad_per_s2.abs() <= c, "tick {}: {:?}", k, sp);
            let st = p.at(k as f64 * dt);
            prop_assert!(wrap_pi(st.angle_rad - sp.angle_rad).abs() <= 1e-9);
            prop_assert!((st.rate_rad_per_s - sp.rate_rad_per_s).abs() <= 1e-9);
            hist.push(sp);
        }
        prop_assert_eq!(hist[0].angle_rad, 0.0);
        prop_assert_eq!(hist[0].rate_rad_per_s, 0.0);
        for k in pro..pro + 2 * m {
            let (a, b) = (&hist[k as usize], &hist[(k + m) as usize]);
            let d = wrap_pi(b.angle_rad - a.angle_rad - net).abs();
            prop_assert!(d <= 1e-9, "tick {} vs {}: {:e} rad", k, k + m, d);
            prop_assert!((b.rate_rad_per_s - a.rate_rad_per_s).abs() <= 1e-9);
        }
    }
}

/// The refusal the documentation gives for a one-segment list `seg` (None: accepted). The
/// fields are checked in the order angle, rate, acceleration (a dwell has only its time).
fn expected_single(seg: &Segment) -> Option<ScheduleError> {
    [F::Angle, F::Rate, F::Accel, F::DwellTime]
        .into_iter()
        .find_map(|f| {
            let v = field_value(seg, f)?;
            expected_problem(seg, f, v).map(|problem| ScheduleError {
                segment: Some(0),
                field: f,
                problem,
            })
        })
}

/// Found by `arbitrary_inputs_are_refused_consistently`: validation had no lower bound on a
/// rate, so a tiny positive rate (5e-324, or 1e-305 with a 6000 rad move) was accepted, the
/// cruise time `angle/rate` (or a revolution, `2π/rate`) overflowed to +inf and the cycle
/// lasted forever. Then `t − 0·∞` is NaN: every setpoint of the first two cases below was
/// NaN (angle and rate; the controller would command NaN), and the third never left 0.
/// Fixed: rates and accelerations below 1e-6 are refused as `TooSmall`. The outcome of each
/// case is decided from its input (`expected_problem`) and asserted: the three reproducers
/// and a rate just below the bound are refused with `TooSmall` on the rate of segment 0;
/// rates at the bound are accepted, with a finite cycle and finite setpoints.
#[test]
fn tiny_rates_are_refused_and_the_bound_is_accepted() {
    let rotate = |angle_rad, rate_rad_per_s, accel_rad_per_s2| Segment::Rotate {
        angle_rad,
        rate_rad_per_s,
        accel_rad_per_s2,
    };
    let spin = |rate_rad_per_s| Segment::Continuous {
        rate_rad_per_s,
        accel_rad_per_s2: 1000.0,
    };
    let cases = [
        (rotate(1.0, 5e-324, 1000.0), false),
        (spin(5e-324), false),
        (rotate(6000.0, 1e-305, 1.0), false),
        (rotate(1.0, 0.999_999e-6, 1.0), false),
        (spin(-0.999_999e-6), false),
        (rotate(1.0, 1e-6, 1.0), true),
        (spin(-1e-6), true),
    ];
    for (seg, accepted) in cases {
        let want = expected_single(&seg);
        // The oracle agrees with the case table, so the assertion below is the right one.
        assert_eq!(want.is_none(), accepted, "{seg:?}: {want:?}");
        match want {
            Some(e) => {
                assert_eq!(e.problem, P::TooSmall, "{seg:?}");
                assert_eq!(e.field, F::Rate, "{seg:?}");
                assert_eq!(Schedule::new(Z, &[seg]), Err(e), "{seg:?}");
            }
            None => {
                let s = Schedule::new(Z, &[seg]);
                assert!(s.is_ok(), "{seg:?}: {s:?}");
                let p = Profile::new(&s.unwrap());
                let sp = p.at(1.0);
                assert!(
                    p.cycle_s().is_finite() && sp.angle_rad.is_finite(),
                    "{seg:?}: cycle {} s, setpoint at 1 s {sp:?}",
                    p.cycle_s()
                );
            }
        }
    }
}
