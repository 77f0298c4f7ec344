//! Scale-factor and misalignment terms of the covariance prediction (docs/physics.md §11,
//! (11.5)).
//!
//! A triad with the matrix M (scale factors on the diagonal, misalignments off it) errs by
//! `ε^s = M_g·ω_is^s` and `∇^s = M_a·f^s`. Each entry `M_ij` is a random constant, drawn
//! independently of the drifts, biases and noise. The error model is linear, so its
//! contribution is `Σ σ_ij²·x_ij·x_ijᵀ`, where `x_ij` is the response of the navigation
//! errors (φ, δv, δp) to `M_ij = 1`. That response obeys the navigation block of §10 and
//! is forced by `−C_s^n·e_i·ω_j` (attitude) or `C_s^n·e_i·f_j` (velocity), averaged over
//! each step. This is the 33-state model (15 + 9 + 9 constant states) with the 18 extra
//! states kept as separate responses, which is exact because they never mix: nothing
//! measures them and they do not move. The base's own matrices move the mean in the same way.
//!
//! The installation error δ rotates the whole triad on the table: both sensors measure
//! `R(δ)ᵀ·x ≈ (I − [δ×])·x`, so each of its components δ_k is one more constant with the unit
//! pattern `M_g = M_a = −[e_k×]`, both sensors at once (its response is the sum of the six
//! off-diagonal entries' with those signs; second order in δ, |δ| ≈ 1e-4 of it at 20″, is
//! left out).
//!
//! Along the nominal trajectory, `ω_is^s = R(U, θ)ᵀ·ω_ib^b + θ̇·U` and `f^s = R(U, θ)ᵀ·f^b`.
//! The accelerometer's lever arm is left out: its centripetal term θ̇²r is 7.6e-4 m/s² at
//! 5 °/s and 0.1 m, so times a scale factor of 100 ppm it is 8e-9 g.

use nalgebra::{Matrix3, SVector, Vector3};
use rins_core::filter::model::{transition, Mat9};
use rins_core::filter::{BiasModel, FilterConfig, Propagation};

/// A 9-vector of navigation errors: φ (0..3), δv (3..6), δL δλ δh (6..9).
pub type Nav9 = SVector<f64, 9>;

/// One random constant's response: a matrix entry, or a component of the installation error.
#[derive(Clone, Debug)]
struct Term {
    /// What a unit value of it adds to `M_g` and `M_a`.
    unit: [Matrix3<f64>; 2],
    /// σ of the constant (rad/rad, (m/s²)/(m/s²) or rad).
    sigma: f64,
    /// Its response to a unit value.
    x: Nav9,
}

/// `−[δ×]`: what an installation error δ (rad) adds to both triads' matrices.
pub fn installation_matrix(delta_rad: &Vector3<f64>) -> Matrix3<f64> {
    -delta_rad.cross_matrix()
}

/// The means over one step that force the responses: `c_w[i][j] = ⟨C_s^n e_i ω_j⟩` and
/// `c_f[i][j] = ⟨C_s^n e_i f_j⟩` (ω, f in s).
#[derive(Clone, Copy, Debug, Default)]
pub struct Forcing {
    c_w: [[Vector3<f64>; 3]; 3],
    c_f: [[Vector3<f64>; 3]; 3],
    nodes: u32,
}

impl Forcing {
    /// Adds one node with `C_s^n`, `ω_is^s` and `f^s` there.
    pub fn add(&mut self, c_sn: &Matrix3<f64>, omega_is_s: &Vector3<f64>, f_s: &Vector3<f64>) {
        for i in 0..3 {
            let col = c_sn.column(i).into_owned();
            for j in 0..3 {
                self.c_w[i][j] += col * omega_is_s[j];
                self.c_f[i][j] += col * f_s[j];
            }
        }
        self.nodes += 1;
    }

    fn mean(&self, sensor: usize, i: usize, j: usize) -> Vector3<f64> {
        let n = f64::from(self.nodes.max(1));
        if sensor == 0 {
            self.c_w[i][j] / n
        } else {
            self.c_f[i][j] / n
        }
    }
}

/// The responses of every drawn matrix entry and of the base's matrices.
#[derive(Clone, Debug)]
pub struct MatrixTerms {
    terms: Vec<Term>,
    /// The base's own `M_g`, `M_a`.
    base: [Matrix3<f64>; 2],
    /// The response to them: the mean the base's matrices add.
    mean: Nav9,
    /// The filter's configuration with constant sensor states (the responses have no decay).
    cfg: FilterConfig,
}

impl MatrixTerms {
    /// The terms of the σ matrices `sigma_g`, `sigma_a` (one σ per entry, 0 on what is not
    /// drawn), the installation σ's `sigma_install` (rad, about x, y, z of s) and the base's
    /// `base_g`, `base_a` (its installation error included, [`installation_matrix`]), for a
    /// vertical channel `vertical_hold`. `None` when all are zero: nothing to propagate.
    pub fn new(
        sigma: [Matrix3<f64>; 2],
        sigma_install: Vector3<f64>,
        base: [Matrix3<f64>; 2],
        vertical_hold: bool,
    ) -> Option<Self> {
        let mut terms = Vec::new();
        for (sensor, s) in sigma.iter().enumerate() {
            for i in 0..3 {
                for j in 0..3 {
                    if s[(i, j)] != 0.0 {
                        let mut unit = [Matrix3::zeros(); 2];
                        unit[sensor][(i, j)] = 1.0;
                        terms.push(Term {
                            unit,
                            sigma: s[(i, j)].abs(),
                            x: Nav9::zeros(),
                        });
                    }
                }
            }
        }
        for k in 0..3 {
            if sigma_install[k] != 0.0 {
                let m = installation_matrix(&Vector3::ith(k, 1.0));
                terms.push(Term {
                    unit: [m, m],
                    sigma: sigma_install[k].abs(),
                    x: Nav9::zeros(),
                });
            }
        }
        if terms.is_empty() && base.iter().all(|m| *m == Matrix3::zeros()) {
            return None;
        }
        let constant = BiasModel::Constant {
            random_walk_per_sqrt_s: 0.0,
        };
        Some(Self {
            terms,
            base,
            mean: Nav9::zeros(),
            cfg: FilterConfig {
                drift_model: constant,
                bias_model: constant,
                vertical_hold,
                ..FilterConfig::default()
            },
        })
    }

    /// Propagates every response over `step` (its `C̄_s^n` is not used: the forcing carries
    /// it) with the step's means `f`: `x ← A·x + B_I·u`, where A is §10's navigation block and
    /// `B_I` the coupling of a sensor error already in n (`C̄ = I`): a constant input over the step,
    /// integrated to the same order as the filter's own Φ.
    pub fn propagate(&mut self, step: &Propagation, f: &Forcing) {
        let at_identity = Propagation {
            c_sn_mean: Matrix3::identity(),
            ..*step
        };
        let tr = transition(&at_identity, &self.cfg);
        let input = |sensor: usize, u: &Vector3<f64>| -> Nav9 {
            let cols = tr.b.fixed_columns::<3>(3 * sensor);
            cols * u
        };
        // The forcing of the matrices `m`: Σ_ij m_ij·⟨C_s^n e_i ω_j⟩ (gyro), ⟨C_s^n e_i f_j⟩.
        let forced = |m: &[Matrix3<f64>; 2]| -> Nav9 {
            let mut x = Nav9::zeros();
            for (sensor, m) in m.iter().enumerate() {
                let mut u = Vector3::zeros();
                for i in 0..3 {
                    for j in 0..3 {
                        if m[(i, j)] != 0.0 {
                            u += f.mean(sensor, i, j) * m[(i, j)];
                        }
                    }
                }
                x += input(sensor, &u);
            }
            x
        };
        for t in &mut self.terms {
            t.x = tr.a * t.x + forced(&t.unit);
        }
        self.mean = tr.a * self.mean + forced(&self.base);
    }

    /// Their covariance, `Σ σ²·x·xᵀ` (9×9).
    pub fn covariance(&self) -> Mat9 {
        self.terms.iter().fold(Mat9::zeros(), |p, t| {
            p + t.x * t.x.transpose() * (t.sigma * t.sigma)
        })
    }

    /// The mean the base's matrices add.
    pub fn mean(&self) -> &Nav9 {
        &self.mean
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::imu::errors::{ErrorModel, ImuErrors};

    #[test]
    fn the_installation_pattern_is_the_error_models_rotation() {
        // The simulated triad with only an installation error δ measures (I + M)·x with
        // M = installation_matrix(δ), to second order in δ (|δ|² ≈ 4e-8 here): a sign or an
        // axis swapped would be off by |δ| ≈ 2e-4 of x.
        let delta = Vector3::new(20.0, -30.0, 40.0) * crate::units::ARCSEC;
        let mut e = ErrorModel::new(
            ImuErrors {
                installation_rad: delta,
                ..ImuErrors::default()
            },
            1,
        );
        let m = installation_matrix(&delta);
        for x in [
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            Vector3::new(0.3, -1.2, 0.7),
        ] {
            let (dth, dv) = e.apply(x, x * 2.0, 0.01);
            let want = x + m * x;
            assert!(
                (dth - want).norm() < 2.0 * delta.norm_squared(),
                "{dth:?} vs {want:?}"
            );
            assert!((dv - want * 2.0).norm() < 4.0 * delta.norm_squared());
        }
    }
}
