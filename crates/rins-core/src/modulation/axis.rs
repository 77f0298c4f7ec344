//! The optimal table axis, docs/physics.md §6.
//!
//! Turning at a constant rate about U leaves the constant part `U·(Uᵀε)` of a gyro drift ε
//! in b (and `U·(Uᵀ∇)` of an accelerometer bias ∇). Both vanish iff U ⟂ ε and U ⟂ ∇, so
//! `U = ±(ε × ∇)/|ε × ∇|`; when ε ∥ ∇ every U ⟂ ε does (a one-parameter family).

use crate::Vec3;

/// Relative size of |ε × ∇| below which ε and ∇ count as parallel.
const PARALLEL_TOL: f64 = 1e-12;

/// The axes that null the constant drift and bias.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OptimalAxis {
    /// `±axis` (unit), the only two.
    Unique {
        /// `(ε × ∇)/|ε × ∇|`.
        axis: Vec3,
    },
    /// Every unit U ⟂ `normal`: `U(ψ) = cosψ·e1 + sinψ·e2`, see [`OptimalAxis::member`].
    Family {
        /// Unit normal of the plane of solutions (ε, or ∇ when ε = 0).
        normal: Vec3,
    },
    /// ε = ∇ = 0: any axis.
    Any,
}

impl OptimalAxis {
    /// The family member at angle ψ (rad) in the solution plane; for `Unique` it is `±axis`
    /// (cos ψ ≥ 0 gives +), for `Any` the z axis.
    pub fn member(&self, psi_rad: f64) -> Vec3 {
        match self {
            Self::Unique { axis } if libm::cos(psi_rad) >= 0.0 => *axis,
            Self::Unique { axis } => -axis,
            Self::Family { normal } => {
                // e1: the normal crossed with the base axis least aligned with it.
                let a = normal.abs();
                let base = if a.x <= a.y && a.x <= a.z {
                    Vec3::x()
                } else if a.y <= a.z {
                    Vec3::y()
                } else {
                    Vec3::z()
                };
                let e1 = normal.cross(&base).normalize();
                let e2 = normal.cross(&e1);
                e1 * libm::cos(psi_rad) + e2 * libm::sin(psi_rad)
            }
            Self::Any => Vec3::z(),
        }
    }
}

/// The optimal axis for drift `epsilon` and bias `nabla` (any units; only directions count).
pub fn optimal_axis(epsilon: &Vec3, nabla: &Vec3) -> OptimalAxis {
    let (ne, nn) = (epsilon.norm(), nabla.norm());
    let c = epsilon.cross(nabla);
    let nc = c.norm();
    if nc > PARALLEL_TOL * ne * nn && nc > 0.0 {
        return OptimalAxis::Unique { axis: c / nc };
    }
    if ne > 0.0 {
        OptimalAxis::Family {
            normal: epsilon / ne,
        }
    } else if nn > 0.0 {
        OptimalAxis::Family { normal: nabla / nn }
    } else {
        OptimalAxis::Any
    }
}

/// Constant (unmodulated) part in b of a sensor-frame error `x_s` under continuous rotation
/// about the unit `axis`: `⟨C_s^b⟩·x = U·(Uᵀx)` (docs/physics.md §6).
pub fn constant_residual_b(axis: &Vec3, x_s: &Vec3) -> Vec3 {
    axis * axis.dot(x_s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn optimal_axis_nulls_drift_and_bias() {
        let eps = Vec3::new(0.003, 0.004, 0.005);
        let nabla = Vec3::new(50.0, -20.0, 35.0);
        let OptimalAxis::Unique { axis } = optimal_axis(&eps, &nabla) else {
            panic!("not unique")
        };
        assert!((axis.norm() - 1.0).abs() < 1e-15);
        // Residuals below 1e-12 of the input (issue 3).
        assert!(constant_residual_b(&axis, &eps).norm() < 1e-12 * eps.norm());
        assert!(constant_residual_b(&axis, &nabla).norm() < 1e-12 * nabla.norm());
        // A z axis leaves the whole z drift (docs/physics.md §6).
        let z = constant_residual_b(&Vec3::z(), &eps);
        assert!((z - Vec3::new(0.0, 0.0, 0.005)).norm() < 1e-18);
    }

    #[test]
    fn equal_drifts_give_the_plane_l_plus_m_plus_n_zero() {
        // ε ∥ ∇ (equal on all axes): the family U ⟂ (1,1,1), the paper's Fig. 2.
        let fam = optimal_axis(
            &Vec3::new(0.005, 0.005, 0.005),
            &Vec3::new(50.0, 50.0, 50.0),
        );
        assert!(matches!(fam, OptimalAxis::Family { .. }));
        for k in 0..36 {
            let u = fam.member(f64::from(k) * 0.1745);
            assert!((u.norm() - 1.0).abs() < 1e-15 && (u.x + u.y + u.z).abs() < 1e-15);
        }
    }

    #[test]
    fn paper_example_m_zero() {
        // Paper §2.1: ε = (0.003, 0.004, 0.005) °/h, U ⟂ ε with m = 0 ⇒ n = ±0.514, l = ∓0.857.
        // In the plane y = 0 the family member is ±(5, 0, −3)/√34.
        let fam = optimal_axis(
            &Vec3::new(0.003, 0.004, 0.005),
            &Vec3::new(0.003, 0.004, 0.005),
        );
        let OptimalAxis::Family { normal } = fam else {
            panic!("expected a family")
        };
        let u = normal.cross(&Vec3::y()).normalize();
        assert!(u.y.abs() < 1e-15);
        assert!((u.z.abs() - 0.514).abs() < 5e-4 && (u.x.abs() - 0.857).abs() < 5e-4);
        assert!(u.x * u.z < 0.0, "l and n have opposite signs");
    }
}
