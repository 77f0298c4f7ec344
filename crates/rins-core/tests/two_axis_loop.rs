//! The loop on a two-axis table (`InsConfig::outer_axis_b`, docs/physics.md (6.14)): the body
//! attitude through both gimbals, the refusals of what two axes do not model, the wrong number
//! of angles, a non-finite outer angle and a frozen IMU on a turning outer gimbal. The 72 h
//! runs and the gaps on a turning table are in `tests/tests/dual_axis.rs` (they need the
//! simulator's two-axis IMU).
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rins_core::attitude::{dcm_from_euler, dcm_from_quat, rodrigues, Euler};
use rins_core::ins::{
    ConfigError, ConfigField, ConfigProblem, InitialState, Ins, InsConfig, InsError, SampleField,
};
use rins_core::navigator::{Navigator, NavigatorConfig, NavigatorConfigError};
use rins_core::sensors::{ImuSample, ImuStatus};
use rins_core::{Mat3, Vec3};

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
    // The navigator's alignment and filter see one table angle.
    let nav = NavigatorConfig {
        ins: two_axis(),
        ..NavigatorConfig::at(0.7, 0.0, 0.0)
    };
    assert!(matches!(
        Navigator::new(nav),
        Err(NavigatorConfigError::Ins(ConfigError {
            field: ConfigField::OuterAxis,
            problem: ConfigProblem::NotForTwoAxes
        }))
    ));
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
