//! Run i's constants: the base's drift and bias + N(0, σ²) per axis, and its noise seed, all
//! from a ChaCha8 stream keyed by the campaign seed and numbered by i. Nothing else enters:
//! the same (seed, i) gives the same run whatever the thread, shard or order, and run i
//! draws the same at every grid point.

use nalgebra::Vector3;
use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::spec::Campaign;
use crate::scenario::resolve::triad_matrix;
use crate::scenario::Scenario;

/// What run i draws.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Draw {
    /// Constant gyro drift ε in s (°/h).
    pub drift_deg_per_h: [f64; 3],
    /// Constant accelerometer bias ∇ in s (µg).
    pub bias_ug: [f64; 3],
    /// The run's own seed (its noise, and anything else the scenario draws).
    pub noise_seed: u64,
    /// Gyro scale factors (ppm) and misalignments `[xy, xz, yx, yz, zx, zy]` (arcsec).
    pub gyro_scale_factor_ppm: [f64; 3],
    /// Gyro misalignments (arcsec).
    pub gyro_misalignment_arcsec: [f64; 6],
    /// Accelerometer scale factors (ppm).
    pub accel_scale_factor_ppm: [f64; 3],
    /// Accelerometer misalignments (arcsec).
    pub accel_misalignment_arcsec: [f64; 6],
    /// Installation error about x, y, z of s (arcsec).
    pub installation_arcsec: [f64; 3],
}

/// Run `index`'s draw: six standard normals (drift x, y, z, bias x, y, z), then the seed, then
/// (only when `[sigma]` has scale-factor or misalignment σ's) eighteen more: gyro scale
/// factors, gyro misalignments, accelerometer scale factors, accelerometer misalignments;
/// then (only when `[sigma]` has an installation σ) three: the installation error about x,
/// y, z. Drawn after the seed, so a campaign without them draws what it always did.
pub fn draw(c: &Campaign, index: u64) -> Draw {
    let mut rng = ChaCha8Rng::seed_from_u64(c.file.seed);
    rng.set_stream(index);
    let mut axis = |base: f64, sigma: f64| {
        let z: f64 = rng.sample(StandardNormal);
        base + sigma * z
    };
    let (g, a, s) = (&c.base.file.gyro, &c.base.file.accel, &c.file.sigma);
    let drift_deg_per_h = [0, 1, 2].map(|k| axis(g.drift_deg_per_h[k], s.drift_deg_per_h[k]));
    let bias_ug = [0, 1, 2].map(|k| axis(a.bias_ug[k], s.bias_ug[k]));
    let noise_seed = rng.next_u64();
    let mut d = Draw {
        drift_deg_per_h,
        bias_ug,
        noise_seed,
        gyro_scale_factor_ppm: g.scale_factor_ppm,
        gyro_misalignment_arcsec: g.misalignment_arcsec,
        accel_scale_factor_ppm: a.scale_factor_ppm,
        accel_misalignment_arcsec: a.misalignment_arcsec,
        installation_arcsec: c.base.file.imu.installation_arcsec,
    };
    if s.draws_matrices() {
        let mut more = |base: f64, sigma: f64| {
            let z: f64 = rng.sample(StandardNormal);
            base + sigma * z
        };
        d.gyro_scale_factor_ppm =
            [0, 1, 2].map(|k| more(g.scale_factor_ppm[k], s.gyro_scale_factor_ppm[k]));
        d.gyro_misalignment_arcsec =
            core::array::from_fn(|k| more(g.misalignment_arcsec[k], s.gyro_misalignment_arcsec[k]));
        d.accel_scale_factor_ppm =
            [0, 1, 2].map(|k| more(a.scale_factor_ppm[k], s.accel_scale_factor_ppm[k]));
        d.accel_misalignment_arcsec = core::array::from_fn(|k| {
            more(a.misalignment_arcsec[k], s.accel_misalignment_arcsec[k])
        });
    }
    if s.draws_installation() {
        let base = c.base.file.imu.installation_arcsec;
        d.installation_arcsec = [0, 1, 2].map(|k| {
            let z: f64 = rng.sample(StandardNormal);
            base[k] + s.installation_arcsec[k] * z
        });
    }
    d
}

/// The base scenario with `d`'s constants and seed, converted to SI exactly as the scenario
/// loader converts `[gyro] drift_deg_per_h` and `[accel] bias_ug` (so a draw equal to the
/// base's values gives the base's run, bit for bit).
pub fn scenario(c: &Campaign, d: &Draw) -> Scenario {
    scenario_at(c, 0, d)
}

/// [`scenario`] at grid point `point` (its table; the sensors are the base's at every point).
pub fn scenario_at(c: &Campaign, point: usize, d: &Draw) -> Scenario {
    let (deg_per_h, ug) = (crate::units::DEG_PER_H, crate::units::UG);
    let mut sc = c.points.get(point).map_or(&c.base, |p| &p.scenario).clone();
    sc.file.gyro.drift_deg_per_h = d.drift_deg_per_h;
    sc.file.accel.bias_ug = d.bias_ug;
    sc.file.seed = d.noise_seed;
    sc.errors.gyro.bias = Vector3::from(d.drift_deg_per_h) * deg_per_h;
    sc.errors.accel.bias = Vector3::from(d.bias_ug) * ug;
    if c.file.sigma.draws_matrices() {
        let (g, a) = (&mut sc.file.gyro, &mut sc.file.accel);
        g.scale_factor_ppm = d.gyro_scale_factor_ppm;
        g.misalignment_arcsec = d.gyro_misalignment_arcsec;
        a.scale_factor_ppm = d.accel_scale_factor_ppm;
        a.misalignment_arcsec = d.accel_misalignment_arcsec;
        sc.errors.gyro.matrix = triad_matrix(d.gyro_scale_factor_ppm, d.gyro_misalignment_arcsec);
        sc.errors.accel.matrix =
            triad_matrix(d.accel_scale_factor_ppm, d.accel_misalignment_arcsec);
    }
    if c.file.sigma.draws_installation() {
        sc.file.imu.installation_arcsec = d.installation_arcsec;
        sc.errors.installation_rad = Vector3::from(d.installation_arcsec) * crate::units::ARCSEC;
    }
    sc
}
