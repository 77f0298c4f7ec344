//! A two-axis table in a scenario (docs/physics.md §6.7): `scheme = "dual-16-position"` with
//! `inner_axis` (in the outer gimbal frame) and `outer_axis` (in b) instead of `axis`, at
//! `rate_deg_per_s`, `accel_deg_per_s2` and `dwell_s`. Without `control_rate_hz` the table
//! follows its profile exactly. With it both gimbals are servo-driven by the two-axis
//! controller at that rate (`crate::dual_rig`), each with the servo and encoder keys of a
//! single-axis table (`servo_bandwidth_hz`, `encoder_bits`, `encoder_error_arcsec`) and its
//! own scripted faults: `faults` for the inner gimbal, `outer_faults` for the outer. Those
//! keys are refused without `control_rate_hz` rather than ignored (`servo_bandwidth_hz` when
//! it is not its default, which a file cannot be told apart from).

use rins_core::turntable::dual::{DualSchedule, DualScheduleError, Gimbal};
use rins_core::turntable::ScheduleProblem;

use super::error::ScenarioError;
use super::file::ScenarioFile;
use super::resolve::Ctx;
use crate::units::DEG;

/// The validated two-axis schedule of `f` (its scheme is a two-axis one).
pub(super) fn dual_schedule(f: &ScenarioFile, ctx: &Ctx) -> Result<DualSchedule, ScenarioError> {
    let t = &f.table;
    let tb = Some("table");
    if t.axis.is_some() {
        return Err(ctx.err(
            tb,
            "axis",
            "is for a single-axis scheme; a two-axis table takes `inner_axis` and `outer_axis`"
                .into(),
        ));
    }
    let single_only = [
        ("sequence", !t.sequence.is_empty()),
        ("start_angle_deg", t.start_angle_deg != 0.0),
    ];
    for (key, given) in single_only {
        if given {
            return Err(ctx.err(
                tb,
                key,
                "is not modelled for a two-axis table (its sequence is `dual-16-position`'s \
                 and both gimbals start at 0)"
                    .into(),
            ));
        }
    }
    let servo_only = [
        ("faults", !t.faults.is_empty()),
        ("outer_faults", !t.outer_faults.is_empty()),
        ("encoder_bits", t.encoder_bits != 0),
        ("encoder_error_arcsec", t.encoder_error_arcsec != 0.0),
        ("servo_bandwidth_hz", t.servo_bandwidth_hz != 5.0),
    ];
    if t.control_rate_hz.is_none() {
        for (key, given) in servo_only {
            if given {
                return Err(ctx.err(
                    tb,
                    key,
                    "needs `control_rate_hz`: without it the two-axis table follows its profile \
                     exactly, with no servo, encoder or fault model"
                        .into(),
                ));
            }
        }
    }
    let axis = |key: &str, v: Option<[f64; 3]>| {
        v.ok_or_else(|| ctx.err(tb, key, "is missing: a two-axis scheme needs it".into()))
    };
    let inner = axis("inner_axis", t.inner_axis)?;
    let outer = axis("outer_axis", t.outer_axis)?;
    let (w, a) = (t.rate_deg_per_s * DEG, t.accel_deg_per_s2 * DEG);
    DualSchedule::sixteen_position(inner, outer, w, a, t.dwell_s).map_err(|e| {
        let (key, why) = refusal(e);
        ctx.err(tb, key, why)
    })
}

/// The key and the reason of a refused schedule.
fn refusal(e: DualScheduleError) -> (&'static str, String) {
    let problem = |p: ScheduleProblem| match p {
        ScheduleProblem::NonFinite => "must be finite".to_string(),
        ScheduleProblem::NotUnit => "must be a unit vector (within 1e-6)".to_string(),
        ScheduleProblem::NotPositive => "must be non-zero and positive".to_string(),
        ScheduleProblem::Negative => "must be ≥ 0".to_string(),
        ScheduleProblem::TooSmall => "is too small (at least 1e-6 rad/s or rad/s²)".to_string(),
        other => format!("is refused ({other:?})"),
    };
    let gimbal_key = |g: Gimbal| match g {
        Gimbal::Inner => "inner_axis",
        Gimbal::Outer => "outer_axis",
    };
    match e {
        DualScheduleError::Axis { gimbal, problem: p } => (gimbal_key(gimbal), problem(p)),
        DualScheduleError::ParallelAxes => (
            "outer_axis",
            "is parallel to inner_axis (within 1°): the outer turn would add nothing".into(),
        ),
        DualScheduleError::Step(s) | DualScheduleError::GimbalSchedule(_, s) => {
            let key = match s.field {
                rins_core::turntable::ScheduleField::Rate => "rate_deg_per_s",
                rins_core::turntable::ScheduleField::Accel => "accel_deg_per_s2",
                rins_core::turntable::ScheduleField::DwellTime => "dwell_s",
                _ => "scheme",
            };
            (key, problem(s.problem))
        }
        DualScheduleError::Steps(p) => ("scheme", problem(p)),
        DualScheduleError::NotClosed(g) => (
            "scheme",
            format!("the {g:?} gimbal's moves do not close (whole turns)"),
        ),
        DualScheduleError::ZeroCycle => ("dwell_s", "the cycle lasts no time".into()),
    }
}
