//! Property tests of the attitude algebra (docs/physics.md §1, issue 6 §3).
//!
//! Every tolerance is stated in units of `EPS` (f64 machine epsilon, 2.2e-16, one ulp of 1)
//! scaled by the magnitudes involved, with the count of rounding steps it covers. Each
//! property also has a reference that is independent of the code under test (the
//! quaternion sandwich `q ⊗ v ⊗ q*`, the vector form of Rodrigues, closed-form `cos`/`sin`),
//! so a consistent sign or convention error in a pair of inverse functions is still caught.
#![allow(missing_docs)]

use core::f64::consts::{FRAC_PI_2, PI, TAU};

use proptest::prelude::*;
use rins_core::attitude::{
    dcm_from_euler, dcm_from_quat, euler_from_dcm, quat_from_dcm, quat_from_rotvec,
    quat_from_small_rotvec, rodrigues, rotvec_from_quat, skew, Euler,
};
use rins_core::{Mat3, Quat, Vec3};

const EPS: f64 = f64::EPSILON;
/// Where `quat_from_rotvec` switches from its series to the closed form (|φ|², rad²).
const SERIES_SWITCH: f64 = 1e-4;
/// Where `quat_from_small_rotvec` switches to `quat_from_rotvec` (|φ|², rad²).
const SMALL_SWITCH: f64 = 1e-8;

/// Largest absolute entry of a matrix.
fn max_abs(m: &Mat3) -> f64 {
    m.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// Distance between two quaternions up to sign (q and −q are the same rotation).
fn quat_dist(a: &Quat, b: &Quat) -> f64 {
    (a - b).norm().min((a + b).norm())
}

/// `a − b` wrapped to [−π, π] in magnitude.
fn angle_diff(a: f64, b: f64) -> f64 {
    libm::remainder(a - b, TAU).abs()
}

/// `q ⊗ [0, v] ⊗ q*`: the rotation of v by q, using only nalgebra's Hamilton product.
fn sandwich(q: &Quat, v: &Vec3) -> Vec3 {
    (q * Quat::from_imag(*v) * q.conjugate()).imag()
}

/// A unit vector, uniform enough over the sphere for these properties.
fn unit() -> impl Strategy<Value = Vec3> {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)
        .prop_filter("not near zero", |(x, y, z)| x * x + y * y + z * z > 1e-2)
        .prop_map(|(x, y, z)| Vec3::new(x, y, z).normalize())
}

/// A rotation vector of angle in [0, π − 1e-6): inside the principal range, away from the
/// ±π ambiguity, so that `rotvec_from_quat` must give it back.
fn principal_rotvec() -> impl Strategy<Value = Vec3> {
    let angle = prop_oneof![
        0.0f64..(PI - 1e-6),
        // Log-uniform small angles, down to where the s < 1e-300 branch is taken.
        (-300.0f64..-1.0).prop_map(|e| 10f64.powf(e)),
    ];
    (unit(), angle).prop_map(|(u, a)| u * a)
}

/// A unit quaternion from any rotation vector up to ±4π in each component.
fn unit_quat() -> impl Strategy<Value = Quat> {
    (
        -4.0 * PI..4.0 * PI,
        -4.0 * PI..4.0 * PI,
        -4.0 * PI..4.0 * PI,
    )
        .prop_map(|(x, y, z)| quat_from_rotvec(&Vec3::new(x, y, z)))
}

/// A finite f64 of "interesting" size: zero, signed zero, tiny, subnormal, ordinary, ±1e3.
fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-0.0),
        Just(1e3),
        Just(-1e3),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        -1e3f64..1e3,
        -1e-3f64..1e-3,
    ]
}

fn finite_vec() -> impl Strategy<Value = Vec3> {
    (finite(), finite(), finite()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// Orthonormality and det = +1: `C·Cᵀ = I` and `det C = 1`, each entry to `tol`.
fn assert_rotation(c: &Mat3, tol: f64) -> Result<(), TestCaseError> {
    let ortho = max_abs(&(c * c.transpose() - Mat3::identity()));
    prop_assert!(ortho <= tol, "|C·Cᵀ − I| = {:e} > {:e}", ortho, tol);
    let det = c.determinant();
    prop_assert!((det - 1.0).abs() <= tol, "det = {} (tol {:e})", det, tol);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// φ → q → φ. Each step (norm, cos/sin or the series, the quotient, atan2, angle/s and
    /// the products) rounds to ≤ 1–2 ulp relative; ~10 steps give 16·EPS·|φ|. A sign error in
    /// either direction moves φ by 2|φ|, far outside.
    #[test]
    fn rotvec_quat_round_trip(phi in principal_rotvec()) {
        let back = rotvec_from_quat(&quat_from_rotvec(&phi));
        // 1e-320: components of φ can be subnormal (absolute precision 5e-324).
        let tol = 16.0 * EPS * phi.norm() + 1e-320;
        prop_assert!((back - phi).norm() <= tol, "{:?} → {:?}", phi, back);
    }

    /// q → φ → q, for any unit q: gives the w ≥ 0 representative, and |φ| ≤ π.
    /// 16·EPS: as above, the quaternion's entries are ≤ 1.
    #[test]
    fn quat_rotvec_round_trip(q in unit_quat()) {
        let phi = rotvec_from_quat(&q);
        prop_assert!(phi.norm() <= PI * (1.0 + 2.0 * EPS));
        let back = quat_from_rotvec(&phi);
        prop_assert!(quat_dist(&back, &q) <= 16.0 * EPS, "{:?} → {:?}", q, back);
    }

    /// q(φ) rotates a vector about φ by |φ|, right-handed: checked against the vector form of
    /// Rodrigues, `v cosθ + (u × v) sinθ + u (u·v)(1 − cosθ)`, through the quaternion
    /// sandwich (no crate function but quat_from_rotvec). Entries ≤ 1 and |v| ≤ 1, ~12
    /// roundings: 32·EPS. A sign error in q's vector part turns the rotation around: an error
    /// of 2 sinθ |u × v|.
    #[test]
    fn quaternion_rotates_right_handed(u in unit(), angle in -TAU..TAU, v in unit()) {
        let q = quat_from_rotvec(&(u * angle));
        let (s, c) = (angle.sin(), angle.cos());
        let want = v * c + u.cross(&v) * s + u * (u.dot(&v) * (1.0 - c));
        prop_assert!((sandwich(&q, &v) - want).norm() <= 32.0 * EPS);
    }

    /// dcm_from_quat(q)·v is the sandwich q ⊗ v ⊗ q*; the DCM is a rotation; and Shepperd's
    /// quat_from_dcm gives q back up to sign. Entry errors of dcm_from_quat: ≤ 3 roundings of
    /// terms ≤ 2, and |q|² − 1 ≤ 4·EPS (it is normalised by quat_from_rotvec): ≤ 16·EPS per
    /// entry of C·Cᵀ − I and of det − 1 (three-term sums). The quaternion back: one sqrt,
    /// one division, a normalisation: 16·EPS.
    #[test]
    fn dcm_quat_agree_and_round_trip(q in unit_quat(), v in unit()) {
        let c = dcm_from_quat(&q);
        prop_assert!((c * v - sandwich(&q, &v)).norm() <= 32.0 * EPS);
        assert_rotation(&c, 16.0 * EPS)?;
        let back = quat_from_dcm(&c);
        prop_assert!(back.w >= 0.0);
        prop_assert!(quat_dist(&back, &q) <= 16.0 * EPS, "{:?} → {:?}", q, back);
    }

    /// Composition: C(q_a ⊗ q_b) = C(q_a)·C(q_b) (the frame chain C_a^c = C_b^c·C_a^b), and
    /// the Shepperd inverse of a product. Entry errors ≤ 16·EPS each, a 3-term product:
    /// 64·EPS. Swapping the factors (a convention error) differs by O(1) for generic q.
    #[test]
    fn composition_matches_dcm_products(a in unit_quat(), b in unit_quat()) {
        let ab = a * b;
        let product = dcm_from_quat(&a) * dcm_from_quat(&b);
        prop_assert!(max_abs(&(dcm_from_quat(&ab) - product)) <= 64.0 * EPS);
        prop_assert!(quat_dist(&quat_from_dcm(&product), &ab) <= 64.0 * EPS);
    }

    /// Rotations about one axis add: q(u·a) ⊗ q(u·b) = q(u·(a + b)), up to sign. The angle
    /// sum rounds to ulp(4π) = 1.8e-15, moving q by half that; 32·EPS.
    #[test]
    fn coaxial_rotation_vectors_add(u in unit(), a in -TAU..TAU, b in -TAU..TAU) {
        let lhs = quat_from_rotvec(&(u * a)) * quat_from_rotvec(&(u * b));
        let rhs = quat_from_rotvec(&(u * (a + b)));
        prop_assert!(quat_dist(&lhs, &rhs) <= 32.0 * EPS);
    }

    /// Rodrigues R(U, θ) equals the DCM of the rotation vector θ·U, is a rotation, rotates U
    /// onto itself, and R(U, a)·R(U, b) = R(U, a + b). |θ| ≤ 4π: sin/cos to ≤ 1 ulp, entries
    /// of 3 terms ≤ 1 each: 32·EPS; ulp(8π) = 3.6e-15 ≈ 16·EPS for the sum of angles.
    #[test]
    fn rodrigues_is_the_rotation_vector_dcm(
        u in unit(), a in -2.0 * TAU..2.0 * TAU, b in -2.0 * TAU..2.0 * TAU,
    ) {
        let r = rodrigues(&u, a);
        prop_assert!(max_abs(&(r - dcm_from_quat(&quat_from_rotvec(&(u * a))))) <= 32.0 * EPS);
        assert_rotation(&r, 32.0 * EPS)?;
        prop_assert!((r * u - u).norm() <= 16.0 * EPS);
        prop_assert!(max_abs(&(r * rodrigues(&u, b) - rodrigues(&u, a + b))) <= 64.0 * EPS);
    }

    /// [v×]·w = v × w (the same two products per entry, in either order: exact up to one
    /// rounding of each product, 4·EPS·|v||w|), [v×] is antisymmetric and [v×]·v = 0
    /// exactly.
    #[test]
    fn skew_is_the_cross_product(v in finite_vec(), w in finite_vec()) {
        let s = skew(&v);
        let tol = 4.0 * EPS * v.norm() * w.norm();
        prop_assert!((s * w - v.cross(&w)).norm() <= tol);
        prop_assert_eq!(s + s.transpose(), Mat3::zeros());
        prop_assert_eq!(s * v, Vec3::zeros());
    }

    /// The series branch (|φ|² < 1e-4) and the closed form agree on both sides of the switch
    /// and everywhere below it: compared with cos(x/2), sin(x/2)/x·φ evaluated here (accurate
    /// to ~2 ulp for x ≥ 1e-9), to 4·EPS per component. The series' first dropped terms are
    /// x⁸/1e7 ≈ 1e-23 at the switch; a wrong x⁴ coefficient (1/382 for 1/384) would be off by
    /// 1.4e-13 there.
    #[test]
    fn series_matches_closed_form_across_the_switch(
        u in unit(),
        x2 in prop_oneof![
            SERIES_SWITCH * (1.0 - 1e-6)..SERIES_SWITCH,
            SERIES_SWITCH..SERIES_SWITCH * (1.0 + 1e-6),
            (-18.0f64..-3.0).prop_map(|e| 10f64.powf(e)),
        ],
    ) {
        let x = x2.sqrt();
        let phi = u * x;
        let q = quat_from_rotvec(&phi);
        let want = Quat::from_parts((x / 2.0).cos(), phi * ((x / 2.0).sin() / x));
        prop_assert!((q - want).norm() <= 4.0 * EPS, "|φ|² = {:e}: {:?} vs {:?}", x2, q, want);
        // And it stays unit length to rounding.
        prop_assert!((q.norm() - 1.0).abs() <= 4.0 * EPS);
    }

    /// quat_from_small_rotvec equals quat_from_rotvec on both sides of its own switch
    /// (|φ|² = 1e-8), and below it: its dropped terms are |φ|⁴/384 ≤ 3e-19 < EPS/2 relative;
    /// 2·EPS on w, 2·EPS relative on the vector part.
    #[test]
    fn small_rotvec_matches_the_general_form(
        u in unit(),
        x2 in prop_oneof![
            SMALL_SWITCH * (1.0 - 1e-6)..SMALL_SWITCH,
            SMALL_SWITCH..SMALL_SWITCH * (1.0 + 1e-6),
            (-30.0f64..-8.0).prop_map(|e| 10f64.powf(e)),
        ],
    ) {
        let phi = u * x2.sqrt();
        let (a, b) = (quat_from_small_rotvec(&phi), quat_from_rotvec(&phi));
        prop_assert!((a.w - b.w).abs() <= 2.0 * EPS);
        prop_assert!((a.imag() - b.imag()).norm() <= 2.0 * EPS * b.imag().norm());
    }

    /// C_b^n = Rz(ψ)·Rx(θp)·Ry(γ) (docs/physics.md §1), built here from Rodrigues about the axes:
    /// three products of entries ≤ 1 with ≤ 32·EPS each: 128·EPS. A swapped order or a
    /// wrong sign of any angle is an O(1) difference.
    #[test]
    fn euler_dcm_is_z_x_y(p in -FRAC_PI_2..FRAC_PI_2, r in -PI..PI, y in -PI..PI) {
        let e = Euler { pitch_rad: p, roll_rad: r, yaw_rad: y };
        let want = rodrigues(&Vec3::z(), y) * rodrigues(&Vec3::x(), p) * rodrigues(&Vec3::y(), r);
        let c = dcm_from_euler(&e);
        prop_assert!(max_abs(&(c - want)) <= 128.0 * EPS);
        assert_rotation(&c, 16.0 * EPS)?;
    }

    /// Euler → DCM → Euler away from the singularity (|pitch| < 89.9°). Pitch comes from
    /// asin(sin θp): a 1-ulp error in sin θp grows by 1/cos θp (≤ 573 here), so
    /// 4·EPS/cos θp + 4·EPS. Roll and yaw are atan2 of two entries that share the factor
    /// cos θp, so they keep ~4 ulp relative: 16·EPS absolute (and the ±π wrap is allowed).
    #[test]
    fn euler_round_trip(p_deg in -89.9f64..89.9, r in -PI..PI, y in -PI..PI) {
        let p = p_deg.to_radians();
        let e = Euler { pitch_rad: p, roll_rad: r, yaw_rad: y };
        let back = euler_from_dcm(&dcm_from_euler(&e));
        let tol_p = 4.0 * EPS / p.cos() + 4.0 * EPS;
        prop_assert!(angle_diff(back.pitch_rad, p) <= tol_p, "{:?} → {:?}", e, back);
        prop_assert!(angle_diff(back.roll_rad, r) <= 16.0 * EPS, "{:?} → {:?}", e, back);
        prop_assert!(angle_diff(back.yaw_rad, y) <= 16.0 * EPS, "{:?} → {:?}", e, back);
    }

    /// DCM → quaternion → DCM for the DCMs the INS builds (Euler angles, Rodrigues):
    /// 32·EPS per entry (Shepperd: one sqrt and a division; the DCM: 3 roundings).
    #[test]
    fn dcm_quat_dcm_round_trip(
        p in -FRAC_PI_2..FRAC_PI_2, r in -PI..PI, y in -PI..PI, u in unit(), a in -TAU..TAU,
    ) {
        for c in [dcm_from_euler(&Euler { pitch_rad: p, roll_rad: r, yaw_rad: y }), rodrigues(&u, a)] {
            prop_assert!(max_abs(&(dcm_from_quat(&quat_from_dcm(&c)) - c)) <= 32.0 * EPS);
        }
    }

    /// No NaN and no panic on finite inputs, including zero vectors, subnormals and ±1e3 rad:
    /// every output is finite; quaternions are unit length and DCMs rotations (to 64·EPS:
    /// cos/sin of 1e3 rad are still correctly reduced by libm). quat_from_dcm and
    /// euler_from_dcm also take matrices that are not rotations at all.
    #[test]
    fn finite_in_finite_out(
        phi in finite_vec(),
        q in (finite(), finite(), finite(), finite()),
        m in proptest::array::uniform9(finite()),
        angle in finite(),
        e in (finite(), finite(), finite()),
    ) {
        for q in [quat_from_rotvec(&phi), quat_from_small_rotvec(&phi)] {
            prop_assert!(q.coords.iter().all(|x| x.is_finite()), "{:?} → {:?}", phi, q);
            prop_assert!((q.norm() - 1.0).abs() <= 64.0 * EPS, "{:?} → |q| = {}", phi, q.norm());
            assert_rotation(&dcm_from_quat(&q), 64.0 * EPS)?;
        }
        // rotvec_from_quat of any finite quaternion, unit or not, zero included.
        let q = Quat::new(q.0, q.1, q.2, q.3);
        let v = rotvec_from_quat(&q);
        prop_assert!(v.iter().all(|x| x.is_finite()), "{:?} → {:?}", q, v);
        let m = Mat3::from_row_slice(&m);
        let qm = quat_from_dcm(&m);
        prop_assert!(qm.coords.iter().all(|x| x.is_finite()), "{:?} → {:?}", m, qm);
        prop_assert!((qm.norm() - 1.0).abs() <= 4.0 * EPS);
        let em = euler_from_dcm(&m);
        prop_assert!([em.pitch_rad, em.roll_rad, em.yaw_rad].iter().all(|x| x.is_finite()));
        let axis = if phi.norm() > 0.0 { phi.normalize() } else { Vec3::z() };
        let r = rodrigues(&axis, angle);
        prop_assert!(r.iter().all(|x| x.is_finite()));
        // Rodrigues needs a unit axis; normalize() of a vector of subnormals is not unit.
        if (axis.norm() - 1.0).abs() <= 4.0 * EPS {
            assert_rotation(&r, 64.0 * EPS)?;
        }
        let ce = dcm_from_euler(&Euler { pitch_rad: e.0, roll_rad: e.1, yaw_rad: e.2 });
        assert_rotation(&ce, 64.0 * EPS)?;
        prop_assert!(skew(&phi).iter().all(|x| x.is_finite()));
    }
}
