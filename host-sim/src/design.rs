//! `rins-sim design-axis`: the optimal axis for a drift and a bias (docs/physics.md §6) and the
//! residual of each sensor error for every preset scheme about it, from the core's
//! modulation analysis.

use nalgebra::{Matrix3, Vector3};
use rins_core::modulation::{optimal_axis, DualResiduals, OptimalAxis, Residuals, SensorErrors};
use rins_core::turntable::dual::DualSchedule;
use rins_core::turntable::Schedule;
use serde::Serialize;

use crate::units::{ARCSEC, DEG, DEG_PER_H, UG};

/// The residual of one scheme.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SchemeResidual {
    /// Scheme name.
    pub scheme: String,
    /// Axis used (for a two-axis scheme: the inner axis, in the outer gimbal frame).
    pub axis: [f64; 3],
    /// A two-axis scheme's outer axis (in b); null for one axis.
    pub outer_axis: Option<[f64; 3]>,
    /// Constant drift left in b (deg/h).
    pub drift_deg_per_h: [f64; 3],
    /// Constant bias left in b (µg).
    pub bias_ug: [f64; 3],
    /// Rate-driven (scale-factor) drift in b (deg/h).
    pub scale_factor_drift_deg_per_h: [f64; 3],
    /// Its norm (deg/h): drift + scale-factor drift.
    pub total_drift_deg_per_h: f64,
    /// The scheme's period (s): one cycle, or the cycles after which a sequence with a net
    /// angle per cycle returns to its start; null when none up to 10 000 does.
    pub period_s: Option<f64>,
    /// The largest attitude excursion (arcsec) that the drift's modulated part causes within
    /// one period: `max_t |∫(C_s^b − ⟨C_s^b⟩)·ε dτ|` (docs/physics.md §6.3).
    pub peak_attitude_arcsec: f64,
}

/// The period of `s` and the peak excursion of `∫(C_s^b − ⟨C_s^b⟩)·ε dτ` over one period
/// of its repeating part, by the midpoint rule with 20 000 steps (the integrand is smooth
/// within each piece; its error is far below the excursion itself).
fn excursion(s: &Schedule, c_mean: &Matrix3<f64>, eps_s: &Vector3<f64>, period_s: f64) -> f64 {
    use rins_core::attitude::rodrigues;
    use rins_core::turntable::Profile;
    let p = Profile::new(s);
    let t = if period_s.is_finite() {
        period_s
    } else {
        p.cycle_s()
    };
    if !(t.is_finite() && t > 0.0) {
        return 0.0;
    }
    let u = s.axis_b();
    let n = 20_000;
    let h = t / f64::from(n);
    let (mut phi, mut peak) = (Vector3::zeros(), 0.0f64);
    for k in 0..n {
        let theta = p.at(p.prologue_s() + (f64::from(k) + 0.5) * h).angle_rad;
        phi += (rodrigues(&u, theta) - c_mean) * eps_s * h;
        peak = peak.max(phi.norm());
    }
    peak
}

/// [`excursion`] for a two-axis schedule (docs/physics.md §6.7): the same midpoint rule over
/// one cycle, `C_s^b = R(U_o, α)R(U_i, β)`.
fn excursion_dual(s: &DualSchedule, c_mean: &Matrix3<f64>, eps_s: &Vector3<f64>) -> f64 {
    use rins_core::attitude::rodrigues;
    let t = s.cycle_s();
    let (ui, uo) = (s.inner_axis_g(), s.outer_axis_b());
    let n = 20_000;
    let h = t / f64::from(n);
    let (mut phi, mut peak) = (Vector3::zeros(), 0.0f64);
    for k in 0..n {
        let (alpha, beta) = s.angles_at((f64::from(k) + 0.5) * h);
        phi += (rodrigues(&uo, alpha) * rodrigues(&ui, beta) - c_mean) * eps_s * h;
        peak = peak.max(phi.norm());
    }
    peak
}

/// A unit vector perpendicular to `u`: x made perpendicular (y when `u` is near x), so that
/// an inner axis along z gets the outer axis x.
fn perpendicular(u: &[f64; 3]) -> [f64; 3] {
    let u = Vector3::from(*u);
    let e = if u.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    arr(&(e - u * u.dot(&e)).normalize())
}

/// The whole answer.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DesignReport {
    /// `unique`, `family` or `any`.
    pub kind: String,
    /// The optimal axis (`unique`), or the family member at ψ = 0.
    pub axis: [f64; 3],
    /// For a family: the normal of the plane of solutions.
    pub family_normal: Option<[f64; 3]>,
    /// For a family: members every 30° of ψ.
    pub family_members: Vec<[f64; 3]>,
    /// Residuals of every preset about the optimal axis, about z, and about `--axis`;
    /// components below [`NOISE_FRACTION`] of their input are 0.
    pub residuals: Vec<SchemeResidual>,
}

fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Residual components below this fraction of their input's size are computation noise
/// (f64 rounding of the cycle averages is ~1e-16 of it) and are reported as 0.
pub const NOISE_FRACTION: f64 = 1e-9;

fn clean(v: [f64; 3], scale: f64) -> [f64; 3] {
    v.map(|x| {
        if x.abs() <= NOISE_FRACTION * scale {
            0.0
        } else {
            x
        }
    })
}

/// Computes the report; refuses non-finite input, a non-positive rate or a `user_axis`
/// that is not a unit vector (within 1e-6; then normalised). Residuals are given for every
/// scheme about the optimal axis, about z, and about `user_axis` when given.
pub fn design_axis(
    drift_deg_per_h: [f64; 3],
    bias_ug: [f64; 3],
    scale_factor_ppm: [f64; 3],
    rate_deg_per_s: f64,
    user_axis: Option<[f64; 3]>,
) -> Result<DesignReport, String> {
    let all = drift_deg_per_h
        .iter()
        .chain(&bias_ug)
        .chain(&scale_factor_ppm);
    if !all.clone().all(|x| x.is_finite()) {
        return Err("every component must be finite".into());
    }
    if !(rate_deg_per_s.is_finite() && rate_deg_per_s > 0.0) {
        return Err("--rate-deg-per-s must be > 0".into());
    }
    let eps = Vector3::from(drift_deg_per_h) * DEG_PER_H;
    let nabla = Vector3::from(bias_ug) * UG;
    let opt = optimal_axis(&eps, &nabla);
    let axis = opt.member(0.0);
    let (kind, normal, members) = match opt {
        OptimalAxis::Unique { .. } => ("unique", None, vec![]),
        OptimalAxis::Family { normal } => (
            "family",
            Some(arr(&normal)),
            (0..6)
                .map(|k| arr(&opt.member(f64::from(k) * 30.0 * DEG)))
                .collect(),
        ),
        OptimalAxis::Any => ("any", None, vec![]),
    };
    let errors = SensorErrors {
        drift_s: eps,
        bias_s: nabla,
        gyro_matrix_s: Matrix3::from_diagonal(&Vector3::from(scale_factor_ppm)) * 1e-6,
    };
    let user = match user_axis {
        None => None,
        Some(v) => {
            let v = Vector3::from(v);
            let n = v.norm();
            if !(n.is_finite() && (n - 1.0).abs() <= 1e-6) {
                return Err("--axis must be a unit vector x,y,z (length 1 within 1e-6)".into());
            }
            Some(arr(&(v / n)))
        }
    };
    let w = rate_deg_per_s * DEG;
    let a = 5.0 * DEG;
    let u = arr(&axis);
    let z = [0.0, 0.0, 1.0];
    let mut axes = vec![("", u), (" about z", z)];
    if let Some(x) = user {
        axes.push((" about --axis", x));
    }
    let size = |v: [f64; 3]| Vector3::from(v).norm();
    let (drift_size, bias_size) = (size(drift_deg_per_h), size(bias_ug));
    // The scale-factor drift is ε_SF ~ δK·θ̇: its input size in °/h.
    let sf_size = size(scale_factor_ppm) * 1e-6 * rate_deg_per_s * 3600.0;
    let mut residuals = Vec::new();
    for (label, ax) in axes {
        let schemes: [(&str, Result<Schedule, _>); 7] = [
            ("none", Schedule::none(ax)),
            ("continuous", Schedule::continuous(ax, w, a)),
            ("reversing", Schedule::reversing(ax, w, a)),
            ("four-position", Schedule::four_position(ax, w, a, 60.0)),
            ("eight-position", Schedule::eight_position(ax, w, a, 60.0)),
            (
                "four-position-reversing",
                Schedule::four_position_reversing(ax, w, a, 60.0),
            ),
            (
                "eight-position-reversing",
                Schedule::eight_position_reversing(ax, w, a, 60.0),
            ),
        ];
        for (name, s) in schemes {
            let s = s.map_err(|e| format!("{name}: {e:?}"))?;
            let r = Residuals::of(&s, &errors);
            let period = r.average.duration_s;
            let c_mean = r.average.c_sb_mean(&s.axis_b());
            let peak_rad = excursion(&s, &c_mean, &eps, period);
            let drift = clean(arr(&(r.drift_b / DEG_PER_H)), drift_size);
            let rate = clean(arr(&(r.rate_drift_b / DEG_PER_H)), sf_size);
            residuals.push(SchemeResidual {
                scheme: format!("{name}{label}"),
                axis: ax,
                drift_deg_per_h: drift,
                bias_ug: clean(arr(&(r.bias_b / UG)), bias_size),
                scale_factor_drift_deg_per_h: rate,
                total_drift_deg_per_h: (Vector3::from(drift) + Vector3::from(rate)).norm(),
                // A table that never moves has no period.
                period_s: (period.is_finite() && s.max_rate_rad_per_s() > 0.0).then_some(period),
                peak_attitude_arcsec: peak_rad / ARCSEC,
                outer_axis: None,
            });
        }
        // Two axes: this one inner, a perpendicular one outer (docs/physics.md §6.7).
        let outer = perpendicular(&ax);
        let d = DualSchedule::sixteen_position(ax, outer, w, a, 60.0)
            .map_err(|e| format!("dual-16-position: {e:?}"))?;
        let r = DualResiduals::of(&d, &errors);
        let drift = clean(arr(&(r.drift_b / DEG_PER_H)), drift_size);
        let rate = clean(arr(&(r.rate_drift_b / DEG_PER_H)), sf_size);
        residuals.push(SchemeResidual {
            scheme: format!("dual-16-position{label}"),
            axis: ax,
            outer_axis: Some(outer),
            drift_deg_per_h: drift,
            bias_ug: clean(arr(&(r.bias_b / UG)), bias_size),
            scale_factor_drift_deg_per_h: rate,
            total_drift_deg_per_h: (Vector3::from(drift) + Vector3::from(rate)).norm(),
            period_s: Some(r.period_s),
            peak_attitude_arcsec: excursion_dual(&d, &r.c_sb_mean, &eps) / ARCSEC,
        });
    }
    Ok(DesignReport {
        kind: kind.to_string(),
        axis: u,
        family_normal: normal,
        family_members: members,
        residuals,
    })
}

/// A plain-text table of the report.
pub fn table(r: &DesignReport) -> String {
    use std::fmt::Write as _;
    let v = |a: &[f64; 3]| format!("({:+.4}, {:+.4}, {:+.4})", a[0], a[1], a[2]);
    let one = |x: f64| {
        if x == 0.0 {
            "0".to_string()
        } else {
            format!("{x:+.2e}")
        }
    };
    let e = |a: &[f64; 3]| format!("({}, {}, {})", one(a[0]), one(a[1]), one(a[2]));
    let mut s = String::new();
    let _ = writeln!(s, "optimal axis ({}): {}", r.kind, v(&r.axis));
    if let Some(n) = &r.family_normal {
        let _ = writeln!(
            s,
            "every unit U perpendicular to {} works; members every 30°:",
            v(n)
        );
        for m in &r.family_members {
            let _ = writeln!(s, "  {}", v(m));
        }
    }
    let _ = writeln!(
        s,
        "\n{:30} {:28} {:34} {:34} {:34} {:>10} {:>12}",
        "scheme",
        "axis",
        "drift left (deg/h)",
        "bias left (ug)",
        "scale-factor drift (deg/h)",
        "period (s)",
        "peak att (\")"
    );
    for x in &r.residuals {
        let period = x.period_s.map_or("-".to_string(), |p| format!("{p:.1}"));
        let _ = writeln!(
            s,
            "{:30} {:28} {:34} {:34} {:34} {:>10} {:>12.3}",
            x.scheme,
            v(&x.axis),
            e(&x.drift_deg_per_h),
            e(&x.bias_ug),
            e(&x.scale_factor_drift_deg_per_h),
            period,
            x.peak_attitude_arcsec
        );
        if let Some(o) = &x.outer_axis {
            let _ = writeln!(s, "{:30} {:28} (outer axis, in b)", "", v(o));
        }
    }
    s
}
