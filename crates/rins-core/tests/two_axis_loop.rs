//! The loop on a two-axis table (`InsConfig::outer_axis_b`, docs/physics.md (6.14)): the body
//! attitude through both gimbals, the refusals of what two axes do not model, the wrong number
//! of angles, a non-finite outer angle and a frozen IMU on a turning outer gimbal, and a lost
//! stretch of samples while either gimbal turns (4.18b). The 72 h runs and the gaps on the
//! 16-position sequence are in `tests/tests/dual_axis.rs` (they need the simulator's two-axis
//! IMU).
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rins_core::attitude::{dcm_from_euler, dcm_from_quat, euler_from_dcm, rodrigues, Euler};
use rins_core::ins::{
    ConfigError, ConfigField, ConfigProblem, InitialState, Ins, InsConfig, InsError, SampleField,
};
use rins_core::navigator::{Navigator, NavigatorConfig, NavigatorConfigError};
use rins_core::sensors::{ImuSample, ImuStatus};
use rins_core::{Mat3, Vec3};
use synth::{misalignment, Truth, DEG};

mod synth;

const Z: [f64; 3] = [0.0, 0.0, 1.0];
const X: [f64; 3] = [1.0, 0.0, 0.0];

fn two_axis() -> InsConfig {
    InsConfig {
        table_axis_b: Z,
        outer_axis_b: Some(X),
        max_gap_fill: 0,
        ..InsConfig::default()
    }
}

fn attitude() -> Euler {
    Euler {
        pitch_rad: 0.02,
        roll_rad: -0.03,
        yaw_rad: 0.9,
    }
}

/// Inner β0 = 0.7 rad, outer α0 = 1.9 rad.
fn init() -> InitialState {
    InitialState {
        lat_rad: 0.7,
        attitude_b: attitude(),
        table_angle_rad: 0.7,
        outer_angle_rad: 1.9,
        ..InitialState::default()
    }
}

fn sample(seq: u32) -> ImuSample {
    ImuSample {
        dtheta_rad: [1e-4, 5.6e-7, 4.7e-7],
        dvel_m_per_s: [0.0, 0.0, 0.098],
        dt_s: 0.01,
        seq,
        status: ImuStatus::OK,
    }
}

fn max_abs(m: &Mat3) -> f64 {
    m.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

#[test]
fn the_sensor_frame_starts_turned_by_the_outer_then_the_inner_gimbal() {
    let ins = Ins::new(two_axis(), init()).unwrap();
    // C_s^n = C_b^n·R(U_o, α)·R(U_i, β): the outer rotation first (6.14). The other order
    // differs by O(1) at these angles, so 1e-12 (a few rounding steps of unit entries) tells
    // them apart.
    let c_bn = dcm_from_euler(&attitude());
    let want = c_bn * rodrigues(&Vec3::from(X), 1.9) * rodrigues(&Vec3::from(Z), 0.7);
    let swapped = c_bn * rodrigues(&Vec3::from(Z), 0.7) * rodrigues(&Vec3::from(X), 1.9);
    let c_sn = dcm_from_quat(&ins.nav().quat());
    assert!(max_abs(&(c_sn - want)) < 1e-12, "{c_sn} vs {want}");
    assert!(max_abs(&(swapped - want)) > 0.1);
    // The solution turns it back with both angles: the body attitude given.
    let sol = ins.solution();
    assert_eq!((sol.table_angle_rad, sol.outer_angle_rad), (0.7, 1.9));
    assert_eq!(sol.outer_axis_b, Some(X));
    let e = sol.attitude_b();
    let a = attitude();
    for (got, want) in [
        (e.pitch_rad, a.pitch_rad),
        (e.roll_rad, a.roll_rad),
        (e.yaw_rad, a.yaw_rad),
    ] {
        assert!((got - want).abs() < 1e-12, "{e:?}");
    }
}

#[test]
fn set_attitude_b_uses_both_last_angles() {
    let mut ins = Ins::new(two_axis(), init()).unwrap();
    ins.feed_dual(&sample(0), 0.71, 1.95).unwrap();
    let c_bn = dcm_from_euler(&Euler {
        yaw_rad: -0.4,
        ..Euler::default()
    });
    ins.set_attitude_b(&c_bn).unwrap();
    // C_s^n = C_b^n·C_s^b at the angles of the last sample fed.
    let want = c_bn * rodrigues(&Vec3::from(X), 1.95) * rodrigues(&Vec3::from(Z), 0.71);
    let c_sn = dcm_from_quat(&ins.nav().quat());
    assert!(max_abs(&(c_sn - want)) < 1e-12);
    assert_eq!((ins.table_angle_rad(), ins.outer_angle_rad()), (0.71, 1.95));
}

#[test]
fn what_two_axes_do_not_model_is_refused_at_its_field() {
    let err = |cfg: InsConfig| Ins::new(cfg, init()).unwrap_err();
    let e = |field, problem| ConfigError { field, problem };
    // An outer axis within 1e-3 rad of the inner one (here 5e-4 rad off it).
    let nearly_z = [5e-4, 0.0, (1.0f64 - 25e-8).sqrt()];
    assert_eq!(
        err(InsConfig {
            outer_axis_b: Some(nearly_z),
            ..two_axis()
        }),
        e(ConfigField::OuterAxis, ConfigProblem::Parallel)
    );
    // 2e-3 rad off it is accepted.
    let tilted = [2e-3, 0.0, (1.0f64 - 4e-6).sqrt()];
    assert!(Ins::new(
        InsConfig {
            outer_axis_b: Some(tilted),
            ..two_axis()
        },
        init()
    )
    .is_ok());
    assert_eq!(
        err(InsConfig {
            outer_axis_b: Some([1.0, 0.1, 0.0]),
            ..two_axis()
        }),
        e(ConfigField::OuterAxis, ConfigProblem::NotUnit)
    );
    assert_eq!(
        err(InsConfig {
            outer_axis_b: Some([f64::NAN, 0.0, 1.0]),
            ..two_axis()
        }),
        e(ConfigField::OuterAxis, ConfigProblem::NonFinite)
    );
    assert_eq!(
        err(InsConfig {
            lever_arm_s_m: [0.0, 0.0, 0.05],
            ..two_axis()
        }),
        e(ConfigField::LeverArm, ConfigProblem::NotForTwoAxes)
    );
    assert_eq!(
        err(InsConfig {
            max_gap_fill: 1,
            ..two_axis()
        }),
        e(ConfigField::MaxGapFill, ConfigProblem::NotForTwoAxes)
    );
    let bad_init = InitialState {
        outer_angle_rad: f64::INFINITY,
        ..init()
    };
    assert_eq!(
        Ins::new(two_axis(), bad_init).unwrap_err(),
        e(ConfigField::OuterAngle, ConfigProblem::NonFinite)
    );
    // The navigator builds on two axes; a bad outer axis is named by the loop first, a
    // non-finite outer start angle by the navigator's own check.
    let nav = NavigatorConfig {
        ins: two_axis(),
        ..NavigatorConfig::at(0.7, 0.0, 0.0)
    };
    assert!(Navigator::new(nav).is_ok());
    let bent = NavigatorConfig {
        ins: InsConfig {
            outer_axis_b: Some([1.0, 0.1, 0.0]),
            ..two_axis()
        },
        ..nav
    };
    assert!(matches!(
        Navigator::new(bent),
        Err(NavigatorConfigError::Ins(ConfigError {
            field: ConfigField::OuterAxis,
            problem: ConfigProblem::NotUnit
        }))
    ));
    let lost = NavigatorConfig {
        outer_angle_rad: f64::NAN,
        ..nav
    };
    assert!(matches!(
        Navigator::new(lost),
        Err(NavigatorConfigError::Field {
            field: rins_core::navigator::NavigatorField::OuterAngle,
            problem: ConfigProblem::NonFinite
        })
    ));
}

#[test]
fn an_outer_axis_exactly_at_the_limit_is_accepted() {
    // |U_o × U_i| = 1e-3 exactly (z × (1e-3, 0, c) = (0, 1e-3, 0), the axis unit to the last
    // bit): "at least 1e-3 rad from parallel" includes the limit.
    let a = [1e-3, 0.0, (1.0f64 - 1e-6).sqrt()];
    let n = Vec3::from(a).norm();
    assert_eq!(
        n, 1.0,
        "the axis must be unit to the bit for the limit to be exact"
    );
    assert_eq!(Vec3::from(a).cross(&Vec3::from(Z)).norm(), 1e-3);
    assert!(Ins::new(
        InsConfig {
            outer_axis_b: Some(a),
            ..two_axis()
        },
        init()
    )
    .is_ok());
}

#[test]
fn the_wrong_number_of_angles_is_refused_and_loses_nothing() {
    let mut two = Ins::new(two_axis(), init()).unwrap();
    let before = two.clone();
    assert_eq!(
        two.feed(&sample(0), 0.7),
        Err(InsError::TableAxes {
            configured: 2,
            fed: 1
        })
    );
    assert_eq!(two.status().rejected_samples, 1);
    // Nothing but the counter moved: the whole loop equals its copy once that is cleared.
    let mut cleared = two.clone();
    cleared.reset_counters();
    assert_eq!(cleared, before);
    // The same sample with both angles is then taken as the first.
    assert!(two.feed_dual(&sample(0), 0.7, 1.9).is_ok());
    assert_eq!(two.time_s(), 0.01);

    let mut one = Ins::new(InsConfig::default(), InitialState::default()).unwrap();
    assert_eq!(
        one.feed_dual(&sample(0), 0.0, 0.0),
        Err(InsError::TableAxes {
            configured: 1,
            fed: 2
        })
    );
    assert_eq!(one.status().rejected_samples, 1);
    assert!(one.feed(&sample(0), 0.0).is_ok());
}

#[test]
fn a_non_finite_outer_angle_is_named() {
    let mut ins = Ins::new(two_axis(), init()).unwrap();
    assert_eq!(
        ins.feed_dual(&sample(0), 0.7, f64::NAN),
        Err(InsError::NonFinite {
            field: SampleField::OuterAngle
        })
    );
    // The inner angle is named first when both are bad (the order of the fields).
    assert_eq!(
        ins.feed_dual(&sample(0), f64::INFINITY, f64::NAN),
        Err(InsError::NonFinite {
            field: SampleField::TableAngle
        })
    );
}

#[test]
fn a_frozen_imu_is_caught_while_only_the_outer_gimbal_turns() {
    let mut ins = Ins::new(two_axis(), init()).unwrap();
    ins.feed_dual(&sample(0), 0.7, 1.9).unwrap();
    // The same data again, the inner gimbal still and the outer one 0.01 rad on.
    assert_eq!(
        ins.feed_dual(&sample(1), 0.7, 1.91),
        Err(InsError::FrozenData {
            table_turn_rad: 1.91 - 1.9
        })
    );
    // Neither gimbal turned: a repeat is possible (a still table, a quiet sensor).
    assert!(ins.feed_dual(&sample(1), 0.7, 1.9).is_ok());
    // The inner one's turn is reported when it is the larger.
    assert_eq!(
        ins.feed_dual(&sample(2), 0.73, 1.91),
        Err(InsError::FrozenData {
            table_turn_rad: 0.73 - 0.7
        })
    );
}

/// The outer axis 50° from the inner z, in the x–z plane (`U_i·U_o = cos 50° = 0.64`).
fn tilted() -> [f64; 3] {
    [(50.0 * DEG).sin(), 0.0, (50.0 * DEG).cos()]
}

/// A static body (pitch 1°, roll −2°, yaw 37°) on the two-axis table of [`tilted`], one
/// gimbal turning at 20 °/s and the other held: the outer from 0.3 rad with the inner at 90°
/// (`C_s^n = C_b^n·R(U_o, α)·R_i0`: the synthetic single-axis truth about U_o, its sensor
/// frame turned by the constant `R_i0`, its increments `R_i0ᵀ·Δθ`, `R_i0ᵀ·Δv`), or the inner
/// from 0.3 rad with the outer at 50° (`C_s^n = (C_b^n·R_o0)·R(U_i, β)`: the synthetic truth
/// about z of a body `C_b^n·R_o0`). `n` samples, those in `drop` left out; the loop and the
/// misalignment φ (rad, n) of its `C_s^n` against the truth at the end.
fn one_gimbal_turning(outer_turns: bool, n: u64, drop: core::ops::Range<u64>) -> (Ins, Vec3) {
    let body = Euler {
        pitch_rad: 1.0 * DEG,
        roll_rad: -2.0 * DEG,
        yaw_rad: 37.0 * DEG,
    };
    let (held, r_held) = if outer_turns {
        let b = 90.0 * DEG;
        (b, rodrigues(&Vec3::from(Z), b))
    } else {
        let a = 50.0 * DEG;
        (a, rodrigues(&Vec3::from(tilted()), a))
    };
    let lat = 39.9461 * DEG;
    let t = if outer_turns {
        Truth {
            axis_b: Vec3::from(tilted()),
            ..Truth::static_at(lat, [1.0, -2.0, 37.0])
        }
    } else {
        let e = euler_from_dcm(&(dcm_from_euler(&body) * r_held));
        let deg = [e.pitch_rad, e.roll_rad, e.yaw_rad].map(|x| x / DEG);
        Truth {
            axis_b: Vec3::from(Z),
            ..Truth::static_at(lat, deg)
        }
    };
    let t = Truth {
        table0_rad: 0.3,
        table_rate_rad_per_s: 20.0 * DEG,
        ..t
    };
    let cfg = InsConfig {
        outer_axis_b: Some(tilted()),
        ..two_axis()
    };
    let (beta0, alpha0) = if outer_turns {
        (held, 0.3)
    } else {
        (0.3, held)
    };
    let init = InitialState {
        lat_rad: t.lat_rad,
        lon_rad: t.lon_rad,
        attitude_b: body,
        table_angle_rad: beta0,
        outer_angle_rad: alpha0,
        ..InitialState::default()
    };
    let mut ins = Ins::new(cfg, init).unwrap();
    for k in 0..n {
        if drop.contains(&k) {
            continue;
        }
        let (mut s, angle) = t.sample(k);
        let (beta, alpha) = if outer_turns {
            s.dtheta_rad = (r_held.transpose() * Vec3::from(s.dtheta_rad)).into();
            s.dvel_m_per_s = (r_held.transpose() * Vec3::from(s.dvel_m_per_s)).into();
            (held, angle)
        } else {
            (angle, held)
        };
        match ins.feed_dual(&s, beta, alpha) {
            // The first sample after the stretch is refused until the next confirms the count.
            Ok(_) | Err(InsError::SequenceGap { .. }) => {}
            Err(e) => panic!("sample {k}: {e:?}"),
        }
    }
    let sol = ins.solution();
    let c_sn = dcm_from_quat(&sol.nav.quat());
    let c_sn_true = if outer_turns {
        t.c_sn(sol.time_s) * r_held
    } else {
        t.c_sn(sol.time_s)
    };
    (ins, misalignment(&c_sn, &c_sn_true))
}

#[test]
fn a_lost_stretch_while_one_gimbal_turns_keeps_both_gimbals() {
    // 40 s (800°, more than two turns) lost from 10 s on, starting after an even and an odd
    // number of samples (with N = 2 the odd one leaves a sample pending across the stretch),
    // the outer gimbal turning and then the inner one. Each gimbal's turn over it is its rate
    // in the last sample times 40 s plus the wrapped rest, so the rate must be right within
    // 4.5 °/s: the Gram split of Δθ between U_i and R(U_i, −β)U_o, 50° apart (read alone,
    // each projection holds 0.64 of the other gimbal's 20 °/s, predicts a 514° turn of the
    // still gimbal and adds a whole one, 0.09° of error after the hold's share). The hold
    // turns C_s^n by K = C_s^b(α, β)ᵀ·C_s^b(α + a_o, β + a_i) (a turn about U_o itself, or
    // the inner turn backwards, would be radians off).
    for outer_turns in [true, false] {
        for from in [1_000u64, 1_001] {
            let (clean, phi_clean) = one_gimbal_turning(outer_turns, 6_000, 0..0);
            let (ins, phi) = one_gimbal_turning(outer_turns, 6_000, from..from + 4_000);
            let st = ins.status();
            let sol = ins.solution();
            println!(
                "outer turns {outer_turns}, from {from}: φ {phi:?} rad (clean {phi_clean:?}), \
                 {st:?}, {:?}",
                sol.gap
            );
            assert_eq!((st.lost_samples, st.rejected_samples), (4_001, 1), "{st:?}");
            assert!((ins.time_s() - clean.time_s()).abs() < 1e-9);
            // Exact for a static body at a constant rate: the clean run's floor is left, 1e-12
            // rad as on one axis (crates/rins-core/tests/gap_table.rs); bound 1e-11 rad.
            // Measured 2e-14 to 3e-14 rad from the gapless run.
            assert!((phi - phi_clean).norm() < 1e-11, "{phi:?} vs {phi_clean:?}");
            // The solution's body attitude, through both angles at the update: the truth's.
            let e = sol.attitude_b();
            assert!((e.pitch_rad - 1.0 * DEG).abs() < 1e-9, "{e:?}");
            assert!((e.roll_rad + 2.0 * DEG).abs() < 1e-9, "{e:?}");
            assert!((e.yaw_rad - 37.0 * DEG).abs() < 1e-9, "{e:?}");
            // A static body: the hold's uncertainty is the Earth-rate residue, measured 3.3e-6
            // rad (outer turning) and 5.0e-6 rad (inner) over the 40 s; with the Earth's rate
            // turned the wrong way after it, 1.9e-3 rad (tried once). Bound 2e-5 rad: 4× the
            // larger, 1 % of the wrong one.
            assert!(sol.gap.attitude_sigma_rad < 2e-5, "{:?}", sol.gap);
        }
    }
}
