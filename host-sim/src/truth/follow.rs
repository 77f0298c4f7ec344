//! The truth along the navigation loop's updates: where the body is at every update (all a
//! position error needs), and the whole truth only when something asks for it (a CSV row,
//! an alignment trace).

use rins_core::earth::radii_m;

use super::phases::{PhaseCarry, Phases};
use super::ship::{Place, Trajectory};
use super::BodyTruth;

/// Follows a trajectory from update to update.
#[derive(Clone, Debug)]
pub struct Follower {
    traj: Trajectory,
    /// The truth's time at the loop's time 0 (s): 0 for a run, a replay's window start.
    time_offset_s: f64,
    /// The motions' phases, carried from update to update of the nominal period
    /// (`update_s`): the same sequence of update times gives the same bits, in a run and in
    /// its replay.
    phases: PhaseCarry,
    update_s: f64,
    /// The truth at the loop's time 0.
    truth0: BodyTruth,
    /// Where the body was at the last update, the truth's time and the phases then.
    place: Place,
    t_now_s: f64,
    phases_now: Phases,
    /// Radii at the true latitude (m): meridian, and prime vertical times cos L.
    rm_m: f64,
    rn_cos_m: f64,
    /// The whole truth at the last update (a static body's: `truth0`), when `fresh`.
    truth_now: BodyTruth,
    fresh: bool,
}

impl Follower {
    /// Follows `traj` from its time `time_offset_s` (the loop's 0), with updates every
    /// `update_s` (s) nominally.
    pub fn new(traj: &Trajectory, time_offset_s: f64, update_s: f64) -> Self {
        let truth0 = traj.at(time_offset_s);
        let phases_now = traj.phases(time_offset_s);
        let r0 = radii_m(truth0.lat_rad.sin());
        Self {
            traj: *traj,
            time_offset_s,
            phases: PhaseCarry::default(),
            update_s,
            truth0,
            place: traj.place_at_phases(time_offset_s, &phases_now),
            t_now_s: time_offset_s,
            phases_now,
            rm_m: r0.meridian_m,
            rn_cos_m: r0.prime_vertical_m * truth0.lat_rad.cos(),
            truth_now: truth0,
            fresh: true,
        }
    }

    /// Moves to the loop's `time_s`: the place and the radii there. A static body's stay
    /// those at 0.
    #[inline]
    pub fn move_to(&mut self, time_s: f64) {
        if self.traj.is_static() {
            return;
        }
        let t = time_s + self.time_offset_s;
        self.phases_now = self.phases.start(&self.traj, t, self.update_s);
        self.t_now_s = t;
        self.place = self.traj.place_at_phases(t, &self.phases_now);
        let (sl, cl) = self.place.sin_cos_lat;
        let r = radii_m(sl);
        self.rm_m = r.meridian_m;
        self.rn_cos_m = r.prime_vertical_m * cl;
        self.fresh = false;
    }

    /// Where the body is (at the last [`Self::move_to`]).
    #[inline]
    pub fn place(&self) -> &Place {
        &self.place
    }

    /// The radii there (m): meridian, and prime vertical times cos L.
    #[inline]
    pub fn radii_m(&self) -> (f64, f64) {
        (self.rm_m, self.rn_cos_m)
    }

    /// The whole truth there.
    #[inline]
    pub fn truth(&mut self) -> &BodyTruth {
        if !self.fresh {
            self.truth_now = self.traj.at_phases(self.t_now_s, &self.phases_now);
            self.fresh = true;
        }
        &self.truth_now
    }

    /// The truth at the loop's time 0.
    pub fn truth0(&self) -> &BodyTruth {
        &self.truth0
    }

    /// Whether the body moves.
    pub fn moving(&self) -> bool {
        !self.traj.is_static()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rins_core::attitude::Euler;

    #[test]
    fn the_followed_truth_is_the_trajectorys() {
        // Along 2000 updates of 20 ms (re-anchored every 16), with a window offset, the place
        // and the whole truth asked for at some updates: within the carried phases' bound of
        // the truth from libm (5e-15 of each sine plus the rounding of libm's own argument,
        // ω·t·ε ≈ 3e-13 at t = 1840 s, times the 5° roll: 3e-14), and the place equal to the
        // whole truth's own to the bit. A truth left stale by one update
        // would be off by the ship's motion over 20 ms (~1e-9 rad of latitude, 1e-3 rad of roll).
        let ship = crate::truth::ship::test_ship_motion(3.0);
        let traj = Trajectory::ship(0.7, 2.4, 5.0, Euler::default(), ship);
        let offset = 1800.0;
        let mut f = Follower::new(&traj, offset, 0.02);
        assert_eq!(*f.truth0(), traj.at(offset));
        assert_eq!(*f.truth(), traj.at(offset));
        for k in 1..2000u32 {
            let t = f64::from(k) * 0.02;
            f.move_to(t);
            let want = traj.at(t + offset);
            let p = *f.place();
            assert!((p.lat_rad - want.lat_rad).abs() < 1e-15, "k = {k}");
            assert!((p.height_m - want.height_m).abs() < 1e-12, "k = {k}");
            if k % 7 == 0 {
                let got = *f.truth();
                assert_eq!(
                    (got.lat_rad, got.lon_rad, got.height_m),
                    (p.lat_rad, p.lon_rad, p.height_m)
                );
                let d = got.attitude.roll_rad - want.attitude.roll_rad;
                assert!(d.abs() < 5e-14, "k = {k}: roll off by {d:e}");
                assert!((got.f_b - want.f_b).norm() < 1e-12, "k = {k}");
            }
        }
        let still = Follower::new(
            &Trajectory::fixed(0.7, 2.4, 5.0, Euler::default()),
            0.0,
            0.02,
        );
        let mut s = still.clone();
        s.move_to(99.0);
        assert_eq!(*s.truth(), *still.truth0());
        assert!(!s.moving());
    }
}
