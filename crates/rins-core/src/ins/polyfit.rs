//! Polynomials fitted to integrals over sample periods (docs/physics.md §4.10).
//!
//! An IMU sample is the integral of a rate over its period, not a point value, so a
//! polynomial rate `p(t)` is fitted to the samples by asking that its integral over each
//! sample's period equal the sample: `∫_{t0}^{t1} p(t) dt = y`. With as many terms as samples
//! the fit matches every sample exactly; with fewer it is their least-squares fit. Time is
//! in sample periods; the polynomial is written in `x = (t − centre)/half` so that the fitted
//! span maps onto [−1, 1] and the monomials stay well conditioned. The first constraint's mean
//! rate is taken out before the fit and put back after, so samples that are all equal are
//! rebuilt bit for bit.

use nalgebra::{SMatrix, SVector};

/// Most terms of a fit (degree 5).
pub(crate) const MAX_TERMS: usize = 6;

/// One sample as a constraint: the integral of the `C` components over `[t0, t1]` (periods).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Constraint<const C: usize> {
    pub t0: f64,
    pub t1: f64,
    pub y: SVector<f64, C>,
}

/// The fitted polynomial of `C` components.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fit<const C: usize> {
    centre: f64,
    half: f64,
    /// The first constraint's mean rate, taken out of all.
    base: SVector<f64, C>,
    coef: SMatrix<f64, MAX_TERMS, C>,
}

impl<const C: usize> Fit<C> {
    /// The fit of `terms` terms (1 … [`MAX_TERMS`], at most one per constraint) to the first
    /// [`MAX_TERMS`] `constraints`, over a span of centre `centre` and half-width `half`
    /// (periods, > 0): exact when there are as many constraints as terms, least squares
    /// otherwise. `None` when the system is singular (two constraints over the same period).
    /// Also returns the noise gain of its integral over `gap`: `‖w‖` for the weights `w` that
    /// the integral puts on the constraints (white noise of σ per constraint gives σ·‖w‖).
    pub fn new(
        constraints: &[Constraint<C>],
        terms: usize,
        centre: f64,
        half: f64,
        gap: (f64, f64),
    ) -> Option<(Self, f64)> {
        let cons = constraints.get(..constraints.len().min(MAX_TERMS))?;
        let terms = terms.clamp(1, cons.len().max(1));
        let base = cons
            .first()
            .map_or(SVector::zeros(), |c| c.y / (c.t1 - c.t0));
        let rows = cons
            .iter()
            .map(|c| row((c.t0 - centre) / half, (c.t1 - centre) / half, half, terms));
        let g = row(
            (gap.0 - centre) / half,
            (gap.1 - centre) / half,
            half,
            terms,
        );
        let (coef, gain) = if terms == cons.len() {
            // Square: M·c = y exactly; the weights solve Mᵀ·w = g.
            let mut m = SMatrix::<f64, MAX_TERMS, MAX_TERMS>::identity();
            let mut y = SMatrix::<f64, MAX_TERMS, C>::zeros();
            for (k, (r, c)) in rows.zip(cons).enumerate() {
                m.set_row(k, &r.transpose());
                y.set_row(k, &(c.y - base * (c.t1 - c.t0)).transpose());
            }
            let w = solve(&m.transpose(), &g)?;
            (solve(&m, &y)?, w.norm())
        } else {
            // Least squares: MᵀM·c = Mᵀy, the unused terms pinned to zero; w_k = r_kᵀ(MᵀM)⁻¹g.
            let mut n = SMatrix::<f64, MAX_TERMS, MAX_TERMS>::zeros();
            let mut b = SMatrix::<f64, MAX_TERMS, C>::zeros();
            for (r, c) in rows.clone().zip(cons) {
                n += r * r.transpose();
                b += r * (c.y - base * (c.t1 - c.t0)).transpose();
            }
            for i in terms..MAX_TERMS {
                if let Some(v) = n.get_mut((i, i)) {
                    *v = 1.0;
                }
            }
            let z = solve(&n, &g)?;
            let gain = libm::sqrt(rows.map(|r| r.dot(&z) * r.dot(&z)).sum::<f64>());
            (solve(&n, &b)?, gain)
        };
        let fit = Self {
            centre,
            half,
            base,
            coef,
        };
        let finite = coef.iter().chain(base.iter()).all(|v| v.is_finite()) && gain.is_finite();
        finite.then_some((fit, gain))
    }

    /// `∫_{t0}^{t1} p(t) dt` (periods).
    pub fn integral(&self, t0: f64, t1: f64) -> SVector<f64, C> {
        let r = row(
            (t0 - self.centre) / self.half,
            (t1 - self.centre) / self.half,
            self.half,
            MAX_TERMS,
        );
        (r.transpose() * self.coef).transpose() + self.base * (t1 - t0)
    }
}

/// Solves `a·x = b` by Gaussian elimination with partial pivoting (the largest pivot in
/// each column), then back substitution; `None` when a pivot is zero or not finite (`a`
/// singular). Written out on arrays rather than with nalgebra's LU, whose permutation and
/// view checks link bounds panics into the target image; every index here is below `N` or
/// `C` by construction (the pivot row is clamped), so none is linked.
fn solve<const N: usize, const C: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, C>,
) -> Option<SMatrix<f64, N, C>> {
    let mut m: [[f64; N]; N] =
        core::array::from_fn(|i| core::array::from_fn(|j| a.get((i, j)).copied().unwrap_or(0.0)));
    let mut r: [[f64; C]; N] =
        core::array::from_fn(|i| core::array::from_fn(|j| b.get((i, j)).copied().unwrap_or(0.0)));
    let last = N.saturating_sub(1);
    for k in 0..N {
        let mut p = k;
        let mut best = 0.0;
        for (i, row) in m.iter().enumerate().skip(k) {
            let v = libm::fabs(row.get(k).copied().unwrap_or(0.0));
            if v > best {
                best = v;
                p = i;
            }
        }
        if !(best > 0.0 && best.is_finite()) {
            return None;
        }
        let p = p.min(last);
        m.swap(k, p);
        r.swap(k, p);
        let (m_upper, m_lower) = m.split_at_mut((k + 1).min(N));
        let (r_upper, r_lower) = r.split_at_mut((k + 1).min(N));
        let (pivot_m, pivot_r) = (m_upper.last()?, r_upper.last()?);
        let pivot = pivot_m.get(k).copied()?;
        for (row, row_r) in m_lower.iter_mut().zip(r_lower.iter_mut()) {
            let f = row.get(k).copied()? / pivot;
            for (e, pe) in row.iter_mut().zip(pivot_m).skip(k) {
                *e -= f * pe;
            }
            for (e, pe) in row_r.iter_mut().zip(pivot_r) {
                *e -= f * pe;
            }
        }
    }
    let mut x = [[0.0; C]; N];
    for k in (0..N).rev() {
        let (mk, rk) = (m.get(k)?, r.get(k)?);
        let d = mk.get(k).copied()?;
        let (head, tail) = x.split_at_mut((k + 1).min(N));
        let xk = head.last_mut()?;
        for (c, (e, rkc)) in xk.iter_mut().zip(rk).enumerate() {
            let s = tail
                .iter()
                .zip(mk.iter().skip(k + 1))
                .fold(*rkc, |s, (xj, mkj)| {
                    s - mkj * xj.get(c).copied().unwrap_or(0.0)
                });
            *e = s / d;
        }
    }
    Some(SMatrix::from_fn(|i, c| {
        x.get(i)
            .and_then(|row| row.get(c))
            .copied()
            .unwrap_or(f64::NAN)
    }))
}

/// `half·∫_{x0}^{x1} x^i dx` for the first `terms` powers, zero beyond.
fn row(x0: f64, x1: f64, half: f64, terms: usize) -> SVector<f64, MAX_TERMS> {
    let mut r = SVector::<f64, MAX_TERMS>::zeros();
    let (mut p0, mut p1) = (x0, x1);
    for (i, v) in r.iter_mut().enumerate().take(terms) {
        *v = half * (p1 - p0) / (i as f64 + 1.0);
        p0 *= x0;
        p1 *= x1;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve_pivots_solves_and_refuses_a_singular_system() {
        // A known solution: exact to round-off (1e-14 for entries of order 1).
        let a = SMatrix::<f64, 3, 3>::new(2.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 4.0);
        let x = SMatrix::<f64, 3, 1>::new(1.0, -2.0, 0.5);
        let got = solve(&a, &(a * x)).unwrap();
        assert!((got - x).norm() < 1e-14, "{got:?}");
        // A tiny first pivot: without the row swap the elimination loses every digit
        // (1 − 1e20 for the second row); with it, x = (1, 1) to round-off.
        let a = SMatrix::<f64, 2, 2>::new(1e-20, 1.0, 1.0, 1.0);
        let got = solve(&a, &SMatrix::<f64, 2, 1>::new(1.0, 2.0)).unwrap();
        assert!(
            (got - SMatrix::<f64, 2, 1>::new(1.0, 1.0)).norm() < 1e-14,
            "{got:?}"
        );
        // Singular: a zero first column, and a zero last pivot (the third column zero);
        // a non-finite entry. None, never NaN or inf.
        let b = SMatrix::<f64, 3, 1>::new(1.0, 2.0, 3.0);
        for a in [
            SMatrix::<f64, 3, 3>::new(0.0, 1.0, 2.0, 0.0, 3.0, 4.0, 0.0, 5.0, 6.0),
            SMatrix::<f64, 3, 3>::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0),
            SMatrix::<f64, 3, 3>::new(f64::INFINITY, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        ] {
            assert!(solve(&a, &b).is_none(), "{a:?}");
        }
    }

    fn c1(t0: f64, t1: f64, y: f64) -> Constraint<1> {
        Constraint {
            t0,
            t1,
            y: SVector::<f64, 1>::new(y),
        }
    }

    /// A quartic rate is fitted exactly from five periods and its integral over any other
    /// period follows (to rounding: 1e-9 relative for periods 100 apart).
    #[test]
    fn a_quartic_is_recovered_from_five_periods() {
        // The antiderivative of the rate 0.3 − 0.02t + 1e-3t² − 2e-5t³ + 1e-7t⁴.
        let big_p = |t: f64| {
            0.3 * t - 0.01 * t * t + 1e-3 / 3.0 * t.powi(3) - 5e-6 * t.powi(4) + 2e-8 * t.powi(5)
        };
        let y = |a: f64, b: f64| big_p(b) - big_p(a);
        let cs: [Constraint<1>; 5] = [
            c1(-3.0, -2.0, y(-3.0, -2.0)),
            c1(-2.0, -1.0, y(-2.0, -1.0)),
            c1(-1.0, 0.0, y(-1.0, 0.0)),
            c1(100.0, 101.0, y(100.0, 101.0)),
            c1(101.0, 102.0, y(101.0, 102.0)),
        ];
        let (f, _) = Fit::new(&cs, 5, 49.5, 52.5, (0.0, 100.0)).unwrap();
        for (a, b) in [(0.0, 1.0), (49.0, 50.0), (99.0, 100.0), (0.0, 100.0)] {
            let got = f.integral(a, b)[0];
            let want = y(a, b);
            assert!(
                (got - want).abs() <= 1e-9 * want.abs().max(1.0),
                "[{a}, {b}]: {got} vs {want}"
            );
        }
    }

    /// Fewer constraints give a lower degree: one period is a constant, two a straight line.
    #[test]
    fn the_degree_follows_the_constraints() {
        let (f, _) = Fit::new(&[c1(-1.0, 0.0, 2.0)], 5, 0.0, 1.0, (0.0, 1.0)).unwrap();
        assert!((f.integral(5.0, 7.0)[0] - 4.0).abs() < 1e-12);
        // Rate 1 + t: ∫_{-1}^{0} = 0.5, ∫_{3}^{4} = 4.5.
        let (f, _) = Fit::new(
            &[c1(-1.0, 0.0, 0.5), c1(3.0, 4.0, 4.5)],
            2,
            1.5,
            2.5,
            (0.0, 3.0),
        )
        .unwrap();
        assert!((f.integral(0.0, 1.0)[0] - 1.5).abs() < 1e-12);
        assert!(Fit::new(
            &[c1(0.0, 1.0, 1.0), c1(0.0, 1.0, 2.0)],
            2,
            0.0,
            1.0,
            (1.0, 2.0)
        )
        .is_none());
        // Equal samples: rebuilt bit for bit, however far.
        let y = 0.1 + 1e-17;
        let cs: [Constraint<1>; 4] = core::array::from_fn(|k| {
            let t = [-2.0, -1.0, 60.0, 61.0][k];
            c1(t, t + 1.0, y)
        });
        let (f, _) = Fit::new(&cs, 4, 29.5, 32.5, (0.0, 60.0)).unwrap();
        assert!((1..60).all(|j| f.integral(f64::from(j) - 1.0, f64::from(j))[0] == y));
    }

    /// Least squares: a straight line through four periods of a line is that line, and the
    /// noise gain of a mean over n equal periods is 1/√n of one period's, times the span.
    #[test]
    fn fewer_terms_are_a_least_squares_fit_with_its_noise_gain() {
        // Rate 2 − 0.5t over [−2, −1], [−1, 0], [3, 4], [4, 5].
        let y = |a: f64, b: f64| 2.0 * (b - a) - 0.25 * (b * b - a * a);
        let cs: [Constraint<1>; 4] = core::array::from_fn(|k| {
            let t = [-2.0, -1.0, 3.0, 4.0][k];
            c1(t, t + 1.0, y(t, t + 1.0))
        });
        let (f, gain) = Fit::new(&cs, 2, 1.5, 3.5, (0.0, 3.0)).unwrap();
        assert!((f.integral(0.0, 3.0)[0] - y(0.0, 3.0)).abs() < 1e-12);
        assert!(gain > 0.0);
        // One term (a constant) over four periods: the gap's integral over 3 periods is 3/4 of
        // their sum, so each weight is 3/4 and ‖w‖ = 3/4·√4 = 1.5.
        let (_, gain) = Fit::new(&cs, 1, 1.5, 3.5, (0.0, 3.0)).unwrap();
        assert!((gain - 1.5).abs() < 1e-12, "{gain}");
        // Exact (square): four terms through four periods.
        let (f, gain) = Fit::new(&cs, 4, 1.5, 3.5, (0.0, 3.0)).unwrap();
        assert!((f.integral(0.0, 3.0)[0] - y(0.0, 3.0)).abs() < 1e-12 && gain > 1.5);
    }
}
