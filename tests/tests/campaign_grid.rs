//! Campaign grids over the table's scheme, rate, dwell and axis (issue 14, item 1): each
//! point is the campaign of its own base, bit for bit; an axis sweep finds the axes the
//! first-order residual (docs/physics.md §6) says null the drift; shards of a grid equal one
//! run; a bad grid is refused naming file, line and key.
#![allow(missing_docs, clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use rins_sim::campaign::{self, Campaign, Shard};
use rins_sim::scenario::builtin;

fn fresh_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rins-grid-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn parse(text: &str, dir: &Path) -> Campaign {
    campaign::parse(text, "grid.toml", dir).unwrap()
}

const HEAD: &str = "base = \"paper-3.3-optimal-axis\"\nduration_h = 1.0\nruns = 3\nseed = 11\n\
                    [sigma]\ndrift_deg_per_h = [0.002, 0.002, 0.002]\nbias_ug = [5.0, 5.0, 5.0]\n";

const AXIS_TILTED: &str = "[-0.7071067811865476, 0.0, 0.7071067811865476]";

#[test]
fn each_grid_point_is_the_campaign_of_its_own_base_bit_for_bit() {
    // The grid changes the table and nothing else, and run i draws the same sensors at every
    // point: so point (scheme, axis) must give exactly the statistics of a campaign without
    // a grid whose base scenario has that table. A grid that leaked one point's table into
    // another, drew per point, or mislaid the records' order would differ in the last bit.
    let dir = fresh_dir("points");
    let grid = parse(
        &format!(
            "{HEAD}[grid]\nscheme = [\"none\", \"continuous\"]\naxis = [[0.0, 0.0, 1.0], {AXIS_TILTED}]\n"
        ),
        &dir,
    );
    assert_eq!((grid.points.len(), grid.jobs()), (4, 12));
    let out = fresh_dir("points-out");
    let j = campaign::run(&grid, &out, None, true)
        .unwrap()
        .merged
        .unwrap();
    assert_eq!(j.points.len(), 4);
    let base_text = builtin::source("paper-3.3-optimal-axis").unwrap();
    assert!(base_text.contains("scheme = \"continuous\"") && base_text.contains(AXIS_TILTED));
    for (k, (scheme, axis)) in [
        ("none", "[0.0, 0.0, 1.0]"),
        ("none", AXIS_TILTED),
        ("continuous", "[0.0, 0.0, 1.0]"),
        ("continuous", AXIS_TILTED),
    ]
    .into_iter()
    .enumerate()
    {
        let text = base_text
            .replace("scheme = \"continuous\"", &format!("scheme = \"{scheme}\""))
            .replace(&format!("axis = {AXIS_TILTED}"), &format!("axis = {axis}"));
        let file = format!("point{k}.toml");
        std::fs::write(dir.join(&file), text).unwrap();
        let alone = parse(&HEAD.replace("paper-3.3-optimal-axis", &file), &dir);
        let d = fresh_dir(&format!("alone{k}"));
        let a = campaign::run(&alone, &d, None, true)
            .unwrap()
            .merged
            .unwrap();
        let p = &j.points[k];
        assert_eq!(p.final_, a.points[0].final_, "point {k}: {}", p.label);
        let t = p.table.as_ref().unwrap();
        assert_eq!(t.scheme, scheme, "{}", p.label);
        assert!(p.label.contains(&format!("scheme={scheme}")), "{}", p.label);
        let _ = std::fs::remove_dir_all(d);
    }
    // The rotation matters at these points (a grid that ran the base four times would have
    // passed the loop above only if the base equalled every point).
    assert_ne!(j.points[0].final_, j.points[3].final_);
    let md = std::fs::read_to_string(out.join("campaign.md")).unwrap();
    assert!(
        md.contains("3 runs at each of 4 grid points") && md.contains("| 1 |"),
        "{md}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn an_axis_sweep_puts_the_axes_perpendicular_to_the_drift_first() {
    // The paper's §3.3 sensors (ε = 0.005 °/h and ∇ = 50 µg on each axis), no spread: a
    // continuously turning table leaves the first-order residual ⟨C_s^b⟩ε = (U·ε)U
    // (docs/physics.md §6.2). Axes perpendicular to (1, 1, 1) null it; z, x and y leave
    // |U·ε| = 0.005 °/h. Over 8 h that residual is worth kilometres, while a nulled one
    // leaves tens of metres: the perpendicular axes must rank first, each below a tenth of
    // the best other one (measured ratios are printed; a tenth leaves a wide margin for
    // the second-order terms and none for a sweep that mixed up its axes).
    let dir = fresh_dir("sweep");
    let text = "base = \"paper-3.3-optimal-axis\"\nduration_h = 8.0\nruns = 1\nseed = 3\n\
                [sigma]\ndrift_deg_per_h = [0.0, 0.0, 0.0]\nbias_ug = [0.0, 0.0, 0.0]\n\
                [grid]\naxis = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [-0.7071067811865476, 0.0, \
                0.7071067811865476], [0.0, 1.0, 0.0], [0.7071067811865476, -0.7071067811865476, 0.0]]\n";
    let j = campaign::run(&parse(text, &dir), &dir, None, true)
        .unwrap()
        .merged
        .unwrap();
    let cep: Vec<f64> = j.points.iter().map(|p| p.final_.dpos_m.cep95).collect();
    eprintln!(
        "axis sweep, 8 h CEP95 (m): z {:.1}, x {:.1}, (-1,0,1) {:.1}, y {:.1}, (1,-1,0) {:.1}",
        cep[0], cep[1], cep[2], cep[3], cep[4]
    );
    let worst_null = cep[2].max(cep[4]);
    let best_other = cep[0].min(cep[1]).min(cep[3]);
    assert!(worst_null < 0.1 * best_other, "{cep:?}");
    assert!(dir.join("axis_map.png").exists());

    // The same over the hemisphere: the best of 24 near-uniform axes lies within the
    // lattice's spacing (√(2/24) ≈ 0.29 rad) of the great circle perpendicular to (1, 1, 1).
    let dir2 = fresh_dir("sweep-hemisphere");
    let c = parse(
        &text.replace(&text[text.find("axis = ").unwrap()..], "axis_count = 24\n"),
        &dir2,
    );
    assert_eq!(c.points.len(), 24);
    let j = campaign::run(&c, &dir2, None, true)
        .unwrap()
        .merged
        .unwrap();
    let best = j
        .points
        .iter()
        .min_by(|a, b| a.final_.dpos_m.cep95.total_cmp(&b.final_.dpos_m.cep95))
        .unwrap();
    let u = best.table.as_ref().unwrap().axis_b;
    let off_circle = ((u[0] + u[1] + u[2]) / 3f64.sqrt()).asin().abs();
    eprintln!(
        "hemisphere sweep: best {} at {:.1} m, {off_circle:.3} rad off the null circle",
        best.label, best.final_.dpos_m.cep95
    );
    assert!(off_circle < (2.0f64 / 24.0).sqrt(), "{}", best.label);
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&dir2);
}

#[test]
fn a_grid_in_shards_equals_one_run_and_resumes() {
    // Jobs are numbered over points × runs and sharded by that number: three shards (which
    // cut across the points) merged must equal the single run bit for bit.
    let dir = fresh_dir("shards");
    let text = format!("{HEAD}[grid]\nrate_deg_per_s = [3.0, 6.0]\n");
    let c = parse(&text, &dir);
    let one = fresh_dir("shards-one");
    let single = campaign::run(&c, &one, None, true).unwrap().merged.unwrap();
    let sharded = fresh_dir("shards-three");
    for index in 0..3 {
        let r = campaign::run(&c, &sharded, Some(Shard { index, count: 3 }), true).unwrap();
        assert_eq!(r.assigned, 2);
    }
    let merged = campaign::merge(&sharded, None).unwrap();
    assert_eq!(merged.points, single.points);
    assert_ne!(merged.points[0].final_, merged.points[1].final_);
    // A lost record of the second point is rerun alone.
    std::fs::remove_file(sharded.join("runs").join("000004.rec")).unwrap();
    assert!(campaign::merge(&sharded, None).is_err());
    let r = campaign::run(&c, &sharded, None, true).unwrap();
    assert_eq!((r.ran, r.skipped), (1, 5));
    assert_eq!(r.merged.unwrap().points, single.points);
    // With a grid, `runs` decides which record is which: another `runs` is another campaign,
    // refused in the same directory (records would land on the wrong points).
    let more = parse(&text.replace("runs = 3", "runs = 4"), &dir);
    let e = campaign::run(&more, &sharded, None, true).unwrap_err();
    assert!(matches!(e, campaign::CampaignError::Foreign { .. }), "{e}");
    for d in [&dir, &one, &sharded] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn a_bad_grid_is_refused_naming_file_line_and_key() {
    let dir = fresh_dir("bad");
    let refused = |grid: &str| {
        campaign::parse(&format!("{HEAD}[grid]\n{grid}"), "bad.toml", &dir)
            .map(|_| ())
            .unwrap_err()
    };
    // HEAD has 7 lines; [grid] is line 8, its first key line 9.
    let cases = [
        (
            "axes = [[0.0, 0.0, 1.0]]\n",
            9,
            "grid.axes",
            "unknown field",
        ),
        (
            "scheme = [\"spinning\"]\n",
            9,
            "grid.scheme",
            "unknown variant",
        ),
        ("scheme = []\n", 9, "grid.scheme", "empty list"),
        (
            "axis = [[0.0, 0.0, 1.0]]\naxis_count = 4\n",
            10,
            "grid.axis_count",
            "not both",
        ),
        ("axis_count = 0\n", 9, "grid.axis_count", "≥ 1"),
        (
            "axis_count = 2000\n",
            9,
            "grid.axis_count",
            "more than max_points = 1000",
        ),
        (
            "rate_deg_per_s = [1.0, 2.0, 3.0]\naxis_count = 10\nmax_points = 20\n",
            11,
            "grid.max_points",
            "expands to 30 points",
        ),
        (
            "axis = [[0.0, 0.0, 1.0], [1.0, 1.0, 0.0]]\n",
            9,
            "grid.axis",
            "at point paper-3.3-optimal-axis [axis=(1.0000, 1.0000, 0.0000)]",
        ),
    ];
    for (grid, line, key, what) in cases {
        let e = refused(grid);
        assert_eq!(
            (e.file.as_str(), e.line, e.key.as_str()),
            ("bad.toml", line, key),
            "{grid}: {e}"
        );
        assert!(e.message.contains(what), "{grid}: {e}");
    }
    // More runs over the grid than records can be named.
    let e = campaign::parse(
        &format!(
            "{}[grid]\naxis_count = 500\n",
            HEAD.replace("runs = 3", "runs = 3000")
        ),
        "bad.toml",
        &dir,
    )
    .map(|_| ())
    .unwrap_err();
    assert_eq!((e.line, e.key.as_str()), (3, "runs"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
