//! Modulation analysis: cycle averages of C_s^b, residuals along the optimal axis, and the
//! scale-factor terms of continuous and reversing rotation (docs/physics.md §6, issue 3 §4).

use core::f64::consts::{PI, TAU};

use proptest::prelude::*;
use rins_core::attitude::rodrigues;
use rins_core::modulation::{
    optimal_axis, scale_factor_attitude_b, scale_factor_drift_b, CycleAverage, OptimalAxis,
    Residuals, SensorErrors,
};
use rins_core::turntable::angle::wrap_pi;
use rins_core::turntable::{Profile, ProfileGenerator, Schedule};
use rins_core::{Mat3, Vec3};

const DEG: f64 = PI / 180.0;
const DEG_PER_H: f64 = DEG / 3600.0;
const UG: f64 = 9.80665e-6;

fn unit() -> impl Strategy<Value = Vec3> {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0).prop_filter_map("non-zero", |(x, y, z)| {
        Vec3::new(x, y, z).try_normalize(0.1)
    })
}

fn arr(v: &Vec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Continuous rotation: ⟨C_s^b⟩ = UUᵀ to 1e-12 (issue 3), both from the analysis and
    /// from the generator's own ticks over one revolution (here exactly M ticks long, so the
    /// tick mean is a sum over the M-th roots of unity: zero up to rounding, ~M·1e-16).
    #[test]
    fn continuous_cycle_average_is_u_ut(u in unit(), m in 50u32..2000, sign in any::<bool>()) {
        let dt = 0.01;
        let w = if sign { 1.0 } else { -1.0 } * TAU / (f64::from(m) * dt);
        let s = Schedule::continuous(arr(&u), w, 0.7).unwrap();
        let uut = s.axis_b() * s.axis_b().transpose();
        let p = Profile::new(&s);
        let avg = CycleAverage::of(&p).c_sb_mean(&s.axis_b());
        prop_assert!((avg - uut).abs().max() < 1e-12, "analysis {}", (avg - uut).abs().max());
        let mut g = ProfileGenerator::new(p.clone(), dt);
        while g.time_s() < p.prologue_s() { g.next_setpoint(); }
        let mut sum = Mat3::zeros();
        for _ in 0..m {
            sum += rodrigues(&s.axis_b(), g.next_setpoint().angle_rad);
        }
        let ticks = sum / f64::from(m);
        prop_assert!((ticks - uut).abs().max() < 1e-12, "ticks {}", (ticks - uut).abs().max());
    }

    /// Along the optimal axis the residual drift and bias are below 1e-12 of the input, and
    /// ε×∇ is perpendicular to both.
    #[test]
    fn optimal_axis_nulls_residuals(e in unit(), b in unit(), w in 0.01f64..1.0) {
        let drift_s = e * 0.005 * DEG_PER_H;
        let bias_s = b * 50.0 * UG;
        prop_assume!(e.cross(&b).norm() > 1e-3);
        let OptimalAxis::Unique { axis } = optimal_axis(&drift_s, &bias_s) else {
            return Err(TestCaseError::fail("not unique"));
        };
        prop_assert!(axis.dot(&e).abs() < 1e-12 && axis.dot(&b).abs() < 1e-12);
        let s = Schedule::continuous(arr(&axis), w, 0.5).unwrap();
        let r = Residuals::of(&s, &SensorErrors { drift_s, bias_s, gyro_matrix_s: Mat3::zeros() });
        prop_assert!(r.drift_b.norm() < 1e-12 * drift_s.norm());
        prop_assert!(r.bias_b.norm() < 1e-12 * bias_s.norm());
    }

    /// Scale factor under continuous rotation: ⟨θ̇C_s^b⟩MU = U(UᵀMU)θ̇ (docs/physics.md §6), for any
    /// axis and error matrix; under reversing it averages to zero over the ± pair.
    #[test]
    fn scale_factor_drift(u in unit(), k in proptest::array::uniform9(-10e-6f64..10e-6), w in 0.01f64..0.5) {
        let m = Mat3::from_row_slice(&k);
        let s = Schedule::continuous(arr(&u), w, 0.5).unwrap();
        let errs = SensorErrors { drift_s: Vec3::zeros(), bias_s: Vec3::zeros(), gyro_matrix_s: m };
        let got = Residuals::of(&s, &errs).rate_drift_b;
        let want = scale_factor_drift_b(&s.axis_b(), &m, w);
        prop_assert!((got - want).norm() <= 1e-12 * (m * s.axis_b()).norm() * w);
        let rev = Schedule::reversing(arr(&u), w, 0.5).unwrap();
        let got = Residuals::of(&rev, &errs).rate_drift_b;
        prop_assert!(got.norm() <= 1e-12 * (m * s.axis_b()).norm() * w);
    }
}

#[test]
fn z_axis_keeps_all_of_the_z_drift_and_no_rotation_keeps_everything() {
    let drift_s = Vec3::new(0.005, 0.005, 0.005) * DEG_PER_H;
    let errs = SensorErrors {
        drift_s,
        bias_s: Vec3::new(50.0, 50.0, 50.0) * UG,
        gyro_matrix_s: Mat3::zeros(),
    };
    let z = Residuals::of(
        &Schedule::continuous([0.0, 0.0, 1.0], 5.0 * DEG, 1.0).unwrap(),
        &errs,
    );
    assert!((z.drift_b - Vec3::new(0.0, 0.0, drift_s.z)).norm() < 1e-12 * drift_s.norm());
    let none = Residuals::of(&Schedule::none([0.0, 0.0, 1.0]).unwrap(), &errs);
    assert!((none.drift_b - drift_s).norm() < 1e-15 * drift_s.norm());
}

/// Four-position indexing: the quadrature over dwell, acceleration and cruise phases agrees
/// with a brute-force tick mean at 10 kHz (left Riemann sum over one cycle; the kinks in θ̈
/// make its error O(dt²) at worst; measured ≤ 1.5e-14), and tends to UUᵀ as the dwell grows,
/// off by at most the fraction of the cycle spent moving (measured 0.23, 0.082, 0.011 for
/// 5, 50, 500 s dwells). Bound 1e-10: a wrong piece, sign or weight in the quadrature is
/// off by ≥ 1e-4.
#[test]
fn indexing_average_by_quadrature_matches_ticks() {
    let u = Vec3::new(-1.0, 0.0, 1.0).normalize();
    let uut = u * u.transpose();
    for dwell in [5.0, 50.0, 500.0] {
        let s = Schedule::four_position(arr(&u), 10.0 * DEG, 4.0 * DEG, dwell).unwrap();
        let p = Profile::new(&s);
        let avg = CycleAverage::of(&p).c_sb_mean(&u);
        let dt = 1e-4;
        let mut g = ProfileGenerator::new(p.clone(), dt);
        let n = (p.cycle_s() / dt).round() as u64;
        let mut sum = Mat3::zeros();
        for _ in 0..n {
            sum += rodrigues(&u, g.next_setpoint().angle_rad);
        }
        let ticks = sum / n as f64;
        let agree = (avg - ticks).abs().max();
        println!(
            "dwell {dwell} s: quadrature vs 10 kHz ticks {agree:e}, |C̄ − UUᵀ| {:e}",
            (avg - uut).abs().max()
        );
        assert!(
            agree < 1e-10,
            "dwell {dwell}: quadrature vs ticks {agree:e}"
        );
        let moving = 1.0 - 4.0 * dwell / p.cycle_s();
        let off = (avg - uut).abs().max();
        assert!(
            off <= moving,
            "dwell {dwell}: |C̄ − UUᵀ| = {off} > moving fraction {moving}"
        );
    }
}

/// Integrates the first-order b-frame scale-factor attitude error `Σ C_s^b(θ_mid)·M·U·Δθ`
/// along 72 h of profile ticks at 20 Hz; returns (max |δφ|, final δφ, unwrapped θ).
fn scale_factor_attitude_72h(s: &Schedule, m: &Mat3) -> (f64, Vec3, f64) {
    let u = s.axis_b();
    let mu = m * u;
    let mut g = ProfileGenerator::new(Profile::new(s), 0.05);
    let mut prev = g.next_setpoint().angle_rad;
    let (mut theta, mut phi, mut worst) = (0.0, Vec3::zeros(), 0.0f64);
    for _ in 0..(72 * 3600 * 20) {
        let a = g.next_setpoint().angle_rad;
        let d = wrap_pi(a - prev);
        phi += rodrigues(&u, theta + 0.5 * d) * mu * d;
        theta += d;
        prev = a;
        worst = worst.max(phi.norm());
    }
    (worst, phi, theta)
}

#[test]
fn reversing_bounds_the_scale_factor_attitude_error_continuous_grows_it() {
    let u = Vec3::new(-1.0, 0.0, 1.0).normalize();
    let k = 5e-6;
    let m = Mat3::identity() * k;
    // Reversing at 1 °/s: δφ = k·θ·U with θ ∈ [0, 2π], so |δφ| ≤ 2πk = 31.4 µrad (6.5″) all
    // 72 h. Midpoint-rule slack 1e-3 relative.
    let rev = Schedule::reversing(arr(&u), DEG, DEG).unwrap();
    let (worst, last, theta) = scale_factor_attitude_72h(&rev, &m);
    println!("reversing: max |δφ| {worst:e} rad (2πk = {:e})", TAU * k);
    assert!(worst <= TAU * k * (1.0 + 1e-3), "reversing max {worst:e}");
    assert!(
        worst >= 0.99 * TAU * k,
        "reversing reaches its bound: {worst:e}"
    );
    assert!((last - scale_factor_attitude_b(&u, &m, theta)).norm() < 1e-12);
    // Continuous at 1 °/s: k·θ̇·t along U (3.3 mrad = 11′ after 72 h); 1e-6 relative covers
    // the spin-up (1 s of 259 200 s) and rounding.
    let cont = Schedule::continuous(arr(&u), DEG, DEG).unwrap();
    let (_, last, theta) = scale_factor_attitude_72h(&cont, &m);
    let want = u * (k * DEG * (72.0 * 3600.0 - 0.5));
    assert!(
        (last - want).norm() < 1e-6 * want.norm(),
        "continuous {last:?} vs {want:?}"
    );
    assert!((last - scale_factor_attitude_b(&u, &m, theta)).norm() < 1e-9 * want.norm());
    // Anisotropic δK: reversing is still bounded by max over θ ∈ [0, 2π] of the closed form.
    let m = Mat3::from_diagonal(&Vec3::new(3e-6, -5e-6, 7e-6));
    let bound = (0..=3600)
        .map(|i| scale_factor_attitude_b(&u, &m, f64::from(i) * TAU / 3600.0).norm())
        .fold(0.0, f64::max);
    let (worst, _, _) = scale_factor_attitude_72h(&rev, &m);
    assert!(
        worst <= bound * (1.0 + 1e-3),
        "anisotropic reversing {worst:e} > {bound:e}"
    );
}

/// A sequence that walks +90° per cycle repeats only every four cycles: the averages are those
/// of the true period (zero for the cos/sin terms, the cycle's mean rate), checked against a
/// brute-force mean of the profile's own setpoints over the four cycles. Over one cycle alone
/// (the old definition) ⟨cos θ⟩ is far from zero.
#[test]
fn a_walking_sequence_is_averaged_over_its_true_period() {
    use rins_core::turntable::Segment;
    let s = Schedule::new(
        [0.0, 0.0, 1.0],
        &[
            Segment::Dwell { time_s: 30.0 },
            Segment::Rotate {
                angle_rad: 90.0 * DEG,
                rate_rad_per_s: 10.0 * DEG,
                accel_rad_per_s2: 5.0 * DEG,
            },
        ],
    )
    .unwrap();
    let p = Profile::new(&s);
    let one = CycleAverage::of_one_cycle(&p);
    let avg = CycleAverage::of(&p);
    assert!((avg.duration_s - 4.0 * one.duration_s).abs() < 1e-9);
    assert!(
        one.cos_mean.abs() > 0.3,
        "one cycle alone is biased: {}",
        one.cos_mean
    );
    // Brute force: the mean of the setpoints at 1 ms over four cycles (rectangle rule on a
    // smooth periodic integrand: error far below 1e-6).
    let dt = 1e-3;
    let n = (avg.duration_s / dt).round() as u64;
    let (mut c, mut sn, mut r) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let sp = p.at((k as f64 + 0.5) * dt);
        c += sp.angle_rad.cos();
        sn += sp.angle_rad.sin();
        r += sp.rate_rad_per_s;
    }
    let n = n as f64;
    assert!(
        (c / n - avg.cos_mean).abs() < 1e-6,
        "{} vs {}",
        c / n,
        avg.cos_mean
    );
    assert!((sn / n - avg.sin_mean).abs() < 1e-6);
    assert!((r / n - avg.rate_mean_rad_per_s).abs() < 1e-6);
    assert!((avg.rate_mean_rad_per_s - 90.0 * DEG / one.duration_s).abs() < 1e-12);
}

/// Indexing whose moves cancel (docs/physics.md §6.6): for the two `*-reversing` presets,
/// any axis, rate, acceleration and dwell, the residual of a constant drift and bias
/// perpendicular to U and the rate-driven drift of a full scale-factor and misalignment
/// matrix are below 1e-9 of their inputs (the cancellation is exact; what is left is the
/// quadrature's rounding, measured ~1e-16), the component along U is kept whole, and
/// `four-position` (moves +180°, −90°, +180°, −270°) leaves ~10 % across U, so the bound
/// separates the two kinds by eight orders of magnitude.
#[test]
fn reversing_indexing_cancels_its_moves() {
    let m = Mat3::new(5e-6, 2e-6, -1e-6, 3e-6, -4e-6, 2e-6, -2e-6, 1e-6, 6e-6);
    for u in [
        Vec3::z(),
        Vec3::new(-1.0, 0.0, 1.0).normalize(),
        Vec3::new(0.3, -0.5, 0.81).normalize(),
    ] {
        // A drift and bias across U, and one along it.
        let across = u.cross(&Vec3::new(0.2, 0.7, -0.4)).normalize();
        let (eps, nab) = (0.005 * DEG_PER_H, 50.0 * UG);
        let errs = SensorErrors {
            drift_s: across * eps + u * eps,
            bias_s: across * nab + u * nab,
            gyro_matrix_s: m,
        };
        for (rate, accel, dwell) in [(10.0, 10.0, 60.0), (5.0, 2.0, 10.0), (20.0, 50.0, 0.5)] {
            let (w, a) = (rate * DEG, accel * DEG);
            for (name, s) in [
                (
                    "four",
                    Schedule::four_position_reversing(arr(&u), w, a, dwell).unwrap(),
                ),
                (
                    "eight",
                    Schedule::eight_position_reversing(arr(&u), w, a, dwell).unwrap(),
                ),
            ] {
                let r = Residuals::of(&s, &errs);
                let drift_left = (r.drift_b - u * eps).norm() / eps;
                let bias_left = (r.bias_b - u * nab).norm() / nab;
                // The rate-driven input: |M|·θ̇.
                let rate_left = r.rate_drift_b.norm() / (m.norm() * w);
                assert!(
                    drift_left < 1e-9 && bias_left < 1e-9 && rate_left < 1e-9,
                    "{name} about {u:?} at {rate} °/s, {accel} °/s², {dwell} s: drift {drift_left:e}, bias {bias_left:e}, rate {rate_left:e}"
                );
            }
            let old = Residuals::of(
                &Schedule::four_position(arr(&u), w, a, dwell).unwrap(),
                &errs,
            );
            let old_left = (old.drift_b - u * eps).norm() / eps;
            assert!(old_left > 1e-3, "four-position leaves {old_left:e}");
        }
    }
}
