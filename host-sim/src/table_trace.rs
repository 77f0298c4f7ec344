//! The table's scheduled angle over its first cycles: what a scheme does, drawn beside the
//! errors it leaves (`table.png` of a run).

use rins_core::turntable::angle::wrap_pi;
use rins_core::turntable::profile::Profile;
use rins_core::turntable::schedule::Schedule;

/// Longest trace (s).
const MOST_S: f64 = 3600.0;
/// Spacing of the trace's points (s).
const STEP_S: f64 = 0.1;

/// The scheduled angle, unwrapped (deg), every 0.1 s from 0 over the schedule's start and
/// its first two cycles, at most 1 h and at most `duration_s`: `(t_s, angle_deg)`. Empty for
/// a table that never turns.
pub fn scheduled(schedule: &Schedule, start_angle_rad: f64, duration_s: f64) -> Vec<(f64, f64)> {
    let p = Profile::new(schedule);
    let span = (p.prologue_s() + 2.0 * p.cycle_s())
        .min(MOST_S)
        .min(duration_s);
    let still = |x: &rins_core::turntable::profile::Piece| {
        x.rate0_rad_per_s == 0.0 && x.accel_rad_per_s2 == 0.0
    };
    if span.is_nan() || span <= 0.0 || p.pieces().iter().all(still) {
        return Vec::new();
    }
    let n = (span / STEP_S).round() as u32;
    let mut out = Vec::with_capacity(n as usize + 1);
    let mut last = start_angle_rad;
    let mut unwrapped = start_angle_rad;
    for k in 0..=n {
        let t = f64::from(k) * STEP_S;
        let a = start_angle_rad + p.at(t).angle_rad;
        unwrapped += wrap_pi(a - last);
        last = a;
        out.push((t, unwrapped.to_degrees()));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rins_core::turntable::schedule::Schedule;

    #[test]
    fn continuous_rotation_climbs_and_reversing_comes_back() {
        // Continuous at 5 °/s climbs by 5° a second once spun up (a wrap mistaken for a step
        // back would drop 360°); four-position-reversing returns to its start after a cycle;
        // a table at rest draws nothing.
        let z = [0.0, 0.0, 1.0];
        let cont = Schedule::continuous(z, 5f64.to_radians(), 10f64.to_radians()).unwrap();
        let tr = scheduled(&cont, 0.0, 72.0 * 3600.0);
        let at = |t: f64| tr.iter().find(|(s, _)| (s - t).abs() < 1e-6).unwrap().1;
        assert!(
            (at(100.0) - at(90.0) - 50.0).abs() < 1e-6,
            "{} {}",
            at(100.0),
            at(90.0)
        );
        assert!(tr.last().unwrap().1 > 700.0);
        let rev =
            Schedule::four_position_reversing(z, 10f64.to_radians(), 10f64.to_radians(), 60.0)
                .unwrap();
        let tr = scheduled(&rev, 0.0, 72.0 * 3600.0);
        let p = Profile::new(&rev);
        let end = p.prologue_s() + p.cycle_s();
        let back = tr.iter().find(|(s, _)| (s - end).abs() < 0.05).unwrap().1;
        assert!(back.abs() < 1e-6, "after a cycle: {back}°");
        assert!(tr.iter().any(|(_, a)| a.abs() > 170.0));
        let rest = Schedule::none(z).unwrap();
        assert!(scheduled(&rest, 0.0, 3600.0).is_empty());
    }
}
