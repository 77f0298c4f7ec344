//! Monte-Carlo campaigns (issue 14): the σ of the longitude error, at the end and over time,
//! against the first-order prediction of docs/physics.md §7, resume, shards, bad input.
#![allow(missing_docs, clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use rins_core::earth::{normal_gravity_m_per_s2, radii_m, WGS84_OMEGA_IE_RAD_PER_S};
use rins_sim::campaign::{self, Campaign, CampaignError, CampaignJson, Record, Shard};
use rins_sim::run::run;

/// A fresh, empty directory for one test.
fn fresh_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rins-campaign-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Removes the test's directories (left in place when an assertion failed, to look at).
fn clean(dirs: &[&Path]) {
    for d in dirs {
        let _ = std::fs::remove_dir_all(d);
    }
}

fn parse(text: &str) -> Campaign {
    campaign::parse(text, "test.toml", Path::new(".")).unwrap()
}

fn small(seed: u64) -> Campaign {
    parse(&format!(
        "base = \"paper-3.1-no-rotation\"\nduration_h = 0.5\nruns = 16\nseed = {seed}\n\
         [sigma]\ndrift_deg_per_h = [0.01, 0.01, 0.01]\nbias_ug = [20.0, 20.0, 20.0]\n"
    ))
}

/// `campaign.json` without its `"timing"`.
fn json_without_timing(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("campaign.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v.as_object_mut().unwrap().remove("timing");
    v
}

/// Every record of `dir` without its wall time (the one field that differs between reruns).
fn results(dir: &Path, runs: u64) -> Vec<Record> {
    (0..runs)
        .map(|i| {
            let p = dir.join("runs").join(format!("{i:06}.rec"));
            let mut r = Record::decode(&std::fs::read(p).unwrap()).unwrap();
            r.wall_s = 0.0;
            r
        })
        .collect()
}

fn points(j: &CampaignJson) -> &[campaign::Point] {
    &j.points
}

/// The linear static error model (7.3) of docs/physics.md §7, v = 0, height held, no bias:
/// the final δλ (arcmin) after `t_s` per 1 °/h of constant drift along n's east, north and up
/// axes. RK4 at 5 s (ω_s·h = 6e-3: the local error ~(ω_s·h)⁵ is far below what the test
/// resolves).
fn dlon_per_drift_arcmin(lat_deg: f64, t_s: f64) -> [f64; 3] {
    let (s, c) = lat_deg.to_radians().sin_cos();
    let r = radii_m(s);
    let (rm, rn) = (r.meridian_m, r.prime_vertical_m);
    let g = normal_gravity_m_per_s2(s, 0.0);
    let w = WGS84_OMEGA_IE_RAD_PER_S;
    let unit = (1.0f64 / 3600.0).to_radians();
    let mut out = [0.0; 3];
    for (axis, o) in out.iter_mut().enumerate() {
        let mut eps = [0.0; 3];
        eps[axis] = unit;
        // x = [φE, φN, φU, δvE, δvN, δL, δλ]
        let f = |x: &[f64; 7]| -> [f64; 7] {
            let (pe, pn, pu, ve, vn, dl) = (x[0], x[1], x[2], x[3], x[4], x[5]);
            // −ω_ie × φ with ω_ie = (0, Ωc, Ωs)
            let wxp = [w * c * pu - w * s * pn, w * s * pe, -w * c * pe];
            [
                -wxp[0] - vn / rm - eps[0],
                -wxp[1] - w * s * dl + ve / rn - eps[1],
                -wxp[2] + w * c * dl + ve * s / c / rn - eps[2],
                -g * pn + 2.0 * w * s * vn,
                g * pe - 2.0 * w * s * ve,
                vn / rm,
                ve / (rn * c),
            ]
        };
        let h = 5.0;
        let mut x = [0.0; 7];
        let add = |a: &[f64; 7], k: &[f64; 7], m: f64| core::array::from_fn(|i| a[i] + m * k[i]);
        for _ in 0..(t_s / h).round() as u64 {
            let k1 = f(&x);
            let k2 = f(&add(&x, &k1, h / 2.0));
            let k3 = f(&add(&x, &k2, h / 2.0));
            let k4 = f(&add(&x, &k3, h));
            x = core::array::from_fn(|i| {
                x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
        }
        *o = x[6].to_degrees() * 60.0;
    }
    out
}

#[test]
fn sigma_of_final_longitude_matches_first_order_prediction() {
    // The paper's §3.1 case (static, level, yaw 0, no rotation: s = b = n, so a drift on
    // sensor axis k is a drift along n's axis k) with a random constant drift of σ 0.005 °/h
    // per axis, 4 h instead of 72 (200 runs in ~25 s on two cores).
    const SIGMA_DEG_PER_H: f64 = 0.005;
    const HOURS: f64 = 4.0;
    const RUNS: f64 = 200.0;
    let c = parse(
        "base = \"paper-3.1-no-rotation\"\nduration_h = 4.0\nruns = 200\nseed = 7\n\
         [sigma]\ndrift_deg_per_h = [0.005, 0.005, 0.005]\nbias_ug = [0.0, 0.0, 0.0]\n",
    );
    let dir = fresh_dir("sigma");
    let t0 = std::time::Instant::now();
    let rep = campaign::run(&c, &dir, None, true).unwrap();
    let wall = t0.elapsed().as_secs_f64();
    let j = rep.merged.unwrap();
    let f = j.points[0].final_;

    // Prediction. Over 4 h the secular term (7.1), δλ = ε̄_p·t, is not the whole story: the
    // Earth-rate terms of the drift perpendicular to the spin axis are still of its size
    // (ε/ω_ie = 1.1′ against 1.2′). So the first-order map from drift to final δλ is (7.3)
    // integrated over the run (Schuler, Earth-rate and Foucault terms included), and, being
    // linear, σ(δλ) = σ_ε·|r| for the per-°/h responses r of the three axes.
    let lat_deg = c.base.file.site.lat_deg;
    let r = dlon_per_drift_arcmin(lat_deg, HOURS * 3600.0);
    let r_norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
    let sigma_pred = SIGMA_DEG_PER_H * r_norm;
    // (7.1) alone: ε̄_p = ε·[0, cosL, sinL], so σ = σ_ε·t whatever L.
    let sigma_secular = SIGMA_DEG_PER_H * HOURS * 60.0;

    // (7.3) must be the simulator's linear map: one run per axis with 0.01 °/h added to the
    // base's drift, minus the base run, per °/h, against r.
    let base = run(&c.base, &mut |_, _| {})
        .unwrap()
        .summary
        .final_
        .dlon_arcmin;
    for (k, rk) in r.iter().enumerate() {
        let mut d = campaign::draw(&c, 0);
        d.drift_deg_per_h = c.base.file.gyro.drift_deg_per_h;
        d.bias_ug = c.base.file.accel.bias_ug;
        d.drift_deg_per_h[k] += 0.01;
        let o = run(&campaign::scenario(&c, &d), &mut |_, _| {}).unwrap();
        let sim = (o.summary.final_.dlon_arcmin - base) / 0.01;
        eprintln!("axis {k}: dlon per deg/h: simulator {sim:.4}′, (7.3) {rk:.4}′");
        // Measured: within 0.16′ per °/h of |r| = 321′ per °/h (5e-4, the model's neglected
        // terms); 1 % of |r| is well above that and far below what a wrong sign or a missing
        // term would make.
        assert!((sim - rk).abs() <= 0.01 * r_norm, "axis {k}: {sim} vs {rk}");
    }

    // Sampling error (docs/physics.md §11, (11.2)): a σ estimated from n Gaussian samples
    // has a standard error σ/√(2(n − 1)) = 5.0 % for n = 200, a mean σ/√n. Three standard
    // errors: a correct simulator fails this about 3 times in 1000 seeds (and the seed is
    // fixed, so the outcome is too), while a σ off by 15 % or more fails it.
    let se_sigma = sigma_pred / (2.0 * (RUNS - 1.0)).sqrt();
    let se_mean = sigma_pred / RUNS.sqrt();
    let s = f.dlon_arcmin.sigma;
    eprintln!(
        "{RUNS} runs of {HOURS} h in {wall:.1} s ({:.3} s wall per run on one thread): sigma(dlon) {s:.4}′, \
         predicted (7.3) {sigma_pred:.4}′ ± {se_sigma:.4}′ (secular (7.1) alone \
         {sigma_secular:.4}′); mean {:.4}′ vs base run {base:.4}′ ± {se_mean:.4}′; \
         dpos CEP50 {:.1} m, CEP95 {:.1} m",
        j.timing.as_ref().unwrap().run_wall_s_mean,
        f.dlon_arcmin.mean,
        f.dpos_m.cep50,
        f.dpos_m.cep95
    );
    assert!(
        (s - sigma_pred).abs() <= 3.0 * se_sigma,
        "sigma(dlon) {s} vs predicted {sigma_pred} ± {se_sigma}"
    );
    assert!(
        (f.dlon_arcmin.mean - base).abs() <= 3.0 * se_mean,
        "mean dlon {} vs base {base} ± {se_mean}",
        f.dlon_arcmin.mean
    );
    assert!(f.dpos_m.cep50 <= f.dpos_m.cep95);

    // Over time (issue 14 item 2): the σ of δλ at every half hour against (7.3) at that time,
    // within the same three standard errors. The eight times are strongly correlated (the
    // same 200 draws), so this is not eight chances to fail; measured deviations are printed.
    let o = j.points[0].over_time.as_ref().unwrap();
    assert_eq!(o.t_s.len(), 241, "0, 60, ..., 14400 s");
    assert_eq!(o.t_s.last(), Some(&(HOURS * 3600.0)));
    assert_eq!(o.dlon_arcmin.sigma.last(), Some(&f.dlon_arcmin.sigma));
    assert_eq!(o.dpos_m.cep95.last(), Some(&f.dpos_m.cep95));
    assert_eq!((o.dlon_arcmin.sigma[0], o.dpos_m.cep95[0]), (0.0, 0.0));
    for k in (30..=240).step_by(30) {
        let t = o.t_s[k];
        let rt = dlon_per_drift_arcmin(lat_deg, t);
        let pred = SIGMA_DEG_PER_H * rt.iter().map(|x| x * x).sum::<f64>().sqrt();
        let se = pred / (2.0 * (RUNS - 1.0)).sqrt();
        let s = o.dlon_arcmin.sigma[k];
        eprintln!(
            "t = {:.1} h: sigma(dlon) {s:.4}′ vs (7.3) {pred:.4}′ ± {se:.4}′ ({:+.2} SE)",
            t / 3600.0,
            (s - pred) / se
        );
        assert!(
            (s - pred).abs() <= 3.0 * se,
            "t = {t} s: {s} vs {pred} ± {se}"
        );
    }
    clean(&[&dir]);
}

#[test]
fn resume_runs_only_the_missing_half_and_gives_the_same_bits() {
    let c = small(11);
    let dir = fresh_dir("resume");
    // "Killed at half-way": shard 0 of 2 done, and a record half-written when it died.
    let half = campaign::run(&c, &dir, Some(Shard { index: 0, count: 2 }), true).unwrap();
    assert_eq!(
        (half.ran, half.skipped, half.merged.is_none()),
        (8, 0, true)
    );
    std::fs::write(dir.join("runs").join("000003.rec.tmp"), b"partial").unwrap();
    let missing = campaign::merge(&dir, None).unwrap_err();
    let odd: Vec<u64> = (1..16).step_by(2).collect();
    assert!(
        matches!(&missing, CampaignError::Missing { indices, runs: 16, .. } if *indices == odd),
        "{missing:?}"
    );
    assert_eq!(missing.exit_code(), 3);
    assert!(!dir.join("campaign.json").exists());
    let before: Vec<Vec<u8>> = (0..16)
        .step_by(2)
        .map(|i| std::fs::read(dir.join("runs").join(format!("{i:06}.rec"))).unwrap())
        .collect();

    let rest = campaign::run(&c, &dir, None, true).unwrap();
    assert_eq!(
        (rest.ran, rest.skipped),
        (8, 8),
        "only the missing half runs"
    );
    // The first half's records are untouched (their wall times would differ if rerun).
    for (k, i) in (0..16).step_by(2).enumerate() {
        let now = std::fs::read(dir.join("runs").join(format!("{i:06}.rec"))).unwrap();
        assert_eq!(now, before[k], "record {i} rewritten");
    }
    let again = campaign::run(&c, &dir, None, true).unwrap();
    assert_eq!(
        (again.ran, again.skipped),
        (0, 16),
        "a finished campaign redoes nothing"
    );

    let fresh = fresh_dir("resume-fresh");
    let full = campaign::run(&c, &fresh, None, true).unwrap();
    assert_eq!(full.ran, 16);
    assert_eq!(points(&rest.merged.unwrap()), points(&full.merged.unwrap()));
    assert_eq!(json_without_timing(&dir), json_without_timing(&fresh));
    assert_eq!(results(&dir, 16), results(&fresh, 16));
    clean(&[&dir, &fresh]);
}

#[test]
fn four_shards_merged_equal_one_run_bit_for_bit() {
    let c = small(23);
    // The single run on one thread, the shards on the default pool (all cores).
    let one = fresh_dir("shards-one");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let single = pool
        .install(|| campaign::run(&c, &one, None, true))
        .unwrap();
    let sharded = fresh_dir("shards-four");
    for index in 0..4 {
        let r = campaign::run(&c, &sharded, Some(Shard { index, count: 4 }), true).unwrap();
        assert_eq!((r.assigned, r.ran, r.merged.is_none()), (4, 4, true));
    }
    let merged = campaign::merge(&sharded, None).unwrap();
    assert_eq!(points(&merged), points(single.merged.as_ref().unwrap()));
    assert_eq!(json_without_timing(&one), json_without_timing(&sharded));
    assert_eq!(results(&one, 16), results(&sharded, 16));
    // And the statistics are not trivially equal: the draws differ run to run.
    let r = results(&one, 16);
    assert!(r[0].draw != r[1].draw && r[0].dlon_arcmin != r[1].dlon_arcmin);
    clean(&[&one, &sharded]);
}

#[test]
fn bad_campaign_input_is_refused_naming_file_line_and_key() {
    let good = "base = \"paper-3.1-no-rotation\"\nduration_h = 0.02\nruns = 2\nseed = 1\n\
                [sigma]\ndrift_deg_per_h = [0.005, 0.005, 0.005]\nbias_ug = [0.0, 0.0, 0.0]\n";
    let refused = |text: String| {
        campaign::parse(&text, "bad.toml", Path::new("."))
            .map(|_| ())
            .unwrap_err()
    };
    let cases = [
        (
            good.replace("seed = 1\n", "seed = 1\ngrids = 3\n"),
            5,
            "grids",
            "unknown field",
        ),
        (
            good.replace("seed = 1\n", "seed = 1\ngrid = 3\n"),
            5,
            "grid",
            "invalid type",
        ),
        (
            good.replace("bias_ug", "scale_ppm = [1.0, 1.0, 1.0]\nbias_ug"),
            7,
            "sigma.scale_ppm",
            "unknown field",
        ),
        (
            good.replace("[0.005, 0.005, 0.005]", "[0.005, -0.001, 0.0]"),
            6,
            "sigma.drift_deg_per_h",
            "≥ 0",
        ),
        (
            good.replace("[0.0, 0.0, 0.0]", "[0.0, 0.0, -5.0]"),
            7,
            "sigma.bias_ug",
            "≥ 0",
        ),
        (good.replace("runs = 2", "runs = 0"), 3, "runs", "must be 1"),
        (
            format!("{good}gyro_misalignment_arcsec = [1.0, 1.0, -1.0, 1.0, 1.0, 1.0]\n"),
            8,
            "sigma.gyro_misalignment_arcsec",
            "≥ 0",
        ),
        (
            good.replace("seed = 1\n", "seed = 1\ncsv_interval_s = 0.0\n"),
            5,
            "csv_interval_s",
            "> 0",
        ),
        (
            good.replace("seed = 1\n", "seed = 1\ncsv_interval_s = 0.0001\n"),
            5,
            "csv_interval_s",
            "statistics rows per run",
        ),
        (
            // The rows a run records are counted over the campaign's duration, not the base's.
            good.replace("duration_h = 0.02", "duration_h = 1000.0")
                .replace("seed = 1\n", "seed = 1\ncsv_interval_s = 10.0\n"),
            5,
            "csv_interval_s",
            "statistics rows per run",
        ),
        (
            good.replace("seed = 1\n", "seed = 1\nbound_m = -1.0\n"),
            5,
            "bound_m",
            "> 0",
        ),
        (
            good.replace("duration_h = 0.02", "duration_h = -1.0"),
            2,
            "duration_h",
            "(0, 1000]",
        ),
        (
            good.replace("paper-3.1-no-rotation", "no-such-case"),
            1,
            "base",
            "neither a built-in",
        ),
        (good.replace("runs = 2\n", ""), 1, "runs", "missing field"),
        (
            good.replace("runs = 2", "runs = \"two\""),
            3,
            "runs",
            "invalid type",
        ),
    ];
    for (text, line, key, what) in cases {
        let e = refused(text);
        assert_eq!(
            (e.file.as_str(), e.line, e.key.as_str()),
            ("bad.toml", line, key),
            "{e}"
        );
        assert!(e.message.contains(what), "{e}");
        assert!(
            e.to_string()
                .starts_with(&format!("bad.toml:{line}: key `{key}`")),
            "{e}"
        );
        assert_eq!(CampaignError::from(e).exit_code(), 2);
    }
    // From a file, the file is named.
    let dir = fresh_dir("bad");
    let path = dir.join("c.toml");
    std::fs::write(&path, good.replace("runs = 2", "runs = 0")).unwrap();
    let e = campaign::load(&path).unwrap_err();
    assert_eq!((e.file, e.line), (path.display().to_string(), 3));
    // A shard out of range; a directory holding another campaign.
    let c = parse(good);
    let e = campaign::run(&c, &dir, Some(Shard { index: 4, count: 4 }), true).unwrap_err();
    assert!(
        matches!(e, CampaignError::Shard(_)) && e.exit_code() == 2,
        "{e}"
    );
    campaign::run(&c, &dir, None, true).unwrap();
    let other = parse(&good.replace("seed = 1", "seed = 2"));
    let e = campaign::run(&other, &dir, None, true).unwrap_err();
    assert!(matches!(e, CampaignError::Foreign { .. }), "{e}");
    clean(&[&dir]);
}

#[test]
fn cep_quantiles_are_the_empirical_type_1_quantiles() {
    // 1 … 200 in a scrambled order: CEP50 is the 100th smallest, CEP95 the 190th.
    let x: Vec<f64> = (0..200u64).map(|i| ((i * 77) % 200 + 1) as f64).collect();
    let s = campaign::final_stats(&x, &x, &x);
    assert_eq!((s.dpos_m.cep50, s.dpos_m.cep95), (100.0, 190.0));
    assert_eq!(s.dpos_m.mean, 100.5);
    assert_eq!(campaign::quantile(&[3.0], 0.95), 3.0);
    assert_eq!(campaign::mean_sigma(&[2.0]).sigma, 0.0);
}

#[test]
fn a_drawn_scale_factor_turns_the_table_rate_into_a_heading_drift() {
    // σ of the z gyro's scale factor only, the table turning about z at 5 °/s: run j's gyro
    // reads (1 + K_j)·θ̇ about U, so its heading error grows as K_j·θ̇·t and the σ of the yaw
    // error across runs is σ_K·θ̇·t (first order; over 30 min the Earth-rate coupling of the
    // heading into the level errors and back is below 1 % of it). 100 runs: the σ has a
    // standard error of 7.1 % ((11.2)); three of them and 3 % for the neglected terms: 25 %.
    const SIGMA_K_PPM: f64 = 10.0;
    let text = "base = \"paper-3.2-z-axis\"\nduration_h = 0.5\nruns = 100\nseed = 4\n\
                csv_interval_s = 300.0\n[sigma]\ndrift_deg_per_h = [0.0, 0.0, 0.0]\n\
                bias_ug = [0.0, 0.0, 0.0]\ngyro_scale_factor_ppm = [0.0, 0.0, 10.0]\n";
    let c = parse(text);
    let dir = fresh_dir("scale-factor");
    let j = campaign::run(&c, &dir, None, true).unwrap().merged.unwrap();
    let o = j.points[0].over_time.as_ref().unwrap();
    let rate = c.base.file.table.rate_deg_per_s.to_radians();
    for (k, t) in o.t_s.iter().enumerate().skip(1) {
        let pred = SIGMA_K_PPM * 1e-6 * rate * t * 180.0 / core::f64::consts::PI * 3600.0;
        let s = o.dyaw_arcsec.sigma[k];
        eprintln!("t = {t} s: sigma(yaw) {s:.2}″, sigma_K·rate·t {pred:.2}″");
        assert!((s / pred - 1.0).abs() <= 0.25, "t = {t}: {s} vs {pred}");
    }
    // The records carry each run's draw; the x and y scale factors and every misalignment
    // stay the base's (σ 0).
    let r = results(&dir, 100);
    assert!(r[0].draw.gyro_scale_factor_ppm[2] != r[1].draw.gyro_scale_factor_ppm[2]);
    assert!(r
        .iter()
        .all(|x| x.draw.gyro_scale_factor_ppm[..2] == [0.0, 0.0]
            && x.draw.gyro_misalignment_arcsec == [0.0; 6]));
    // σ = 0 everywhere draws what a campaign without the keys draws, bit for bit.
    let plain = parse(&text.replace("gyro_scale_factor_ppm = [0.0, 0.0, 10.0]\n", ""));
    let zero = parse(&text.replace("[0.0, 0.0, 10.0]", "[0.0, 0.0, 0.0]"));
    for i in [0, 7] {
        let (a, b) = (campaign::draw(&plain, i), campaign::draw(&zero, i));
        assert_eq!(a, b);
        assert_eq!(
            campaign::scenario(&plain, &a).errors.gyro.matrix,
            campaign::scenario(&zero, &b).errors.gyro.matrix
        );
    }
    clean(&[&dir]);
}
