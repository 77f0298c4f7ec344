//! The uplink commands through the navigation path (`NavLoop::on_uplink`): the boot position
//! before the alignment, position fixes once the filter runs, each refusal typed and counted,
//! and the wire frames decoded by the telemetry crate's uplink decoder.

mod common;

use rins_firmware::app::nav::{settle, NavLoop, UplinkOutcome, UplinkRefused};
use rins_firmware::app::{scenario, selfcheck};
use rins_firmware::rins_core::navigator::{Mode, NavigatorError};
use rins_firmware::rins_telemetry::{
    encode_uplink, Uplink, UplinkError, UplinkFrame, UplinkSplitter, MAX_UPLINK_WIRE_LEN,
};

fn site() -> (f64, f64, f64) {
    let (lat, lon, h) = scenario::SITE_DEG_DEG_M;
    (lat.to_radians(), lon.to_radians(), h)
}

/// Runs the scenario's navigation path for `samples` samples, calling `at(k, nav)` first;
/// the filter's jobs (from the samples and from `at`) are settled inline.
fn run(
    samples: u32,
    mut at: impl FnMut(u32, &mut NavLoop) -> Option<rins_firmware::rins_core::navigator::FilterJob>,
) -> NavLoop {
    let (_clock, mut imu, mut encoder) = common::scenario_parts();
    let (mut nav, mut stage) = NavLoop::new(scenario::navigator_config()).unwrap();
    for k in 0..samples {
        let job = at(k, &mut nav);
        settle(&mut nav, &mut stage, job);
        let job = nav.on_sample(&mut imu, || encoder.read_angle_rad()).job();
        settle(&mut nav, &mut stage, job);
    }
    nav
}

#[test]
fn the_boot_position_comes_from_an_uplink_frame_before_the_alignment_only() {
    let (lat, lon, _) = site();
    // Received as bytes, as on the UART: encoded, split at the delimiter, decoded.
    let cmd = UplinkFrame {
        seq: 0,
        msg: Uplink::SetPosition {
            lat_rad: lat + 1e-3,
            lon_rad: lon,
            height_m: 50.0,
        },
    };
    let mut buf = [0u8; MAX_UPLINK_WIRE_LEN];
    let wire = encode_uplink(&cmd, &mut buf).unwrap().to_vec();
    let mut split = UplinkSplitter::default();
    let got: Vec<_> = wire.iter().filter_map(|b| split.push(*b)).collect();
    assert_eq!(got.len(), 1);
    let msg = got[0].unwrap().msg;
    let nav = run(1, |k, nav| {
        if k == 0 {
            assert_eq!(nav.on_uplink(&msg), Ok(UplinkOutcome::BootPosition));
        }
        None
    });
    let sol = nav.solution();
    assert_eq!(sol.nav.lat_rad, lat + 1e-3);
    assert_eq!(sol.nav.height_m, 50.0);
    assert_eq!(nav.counters().uplink_applied, 1);
    // After the first sample the coarse alignment runs at the configured position.
    let nav = run(2, |k, nav| {
        if k == 1 {
            assert_eq!(nav.on_uplink(&msg), Err(UplinkRefused::AlignmentStarted));
        }
        None
    });
    assert_eq!(nav.solution().nav.lat_rad, lat);
    assert_eq!(nav.counters().uplink_refused, 1);
}

#[test]
fn position_fixes_go_to_the_filter_gated_and_counted() {
    let (lat, lon, h) = site();
    let fix = |dlat: f64, sigma_m: f64| Uplink::PositionFix {
        lat_rad: lat + dlat,
        lon_rad: lon,
        height_m: h,
        sigma_m,
    };
    let end = ((scenario::COARSE_S + scenario::FINE_S) as u32 + 30) * scenario::IMU_RATE_HZ;
    let mut outcomes = Vec::new();
    let mut verdicts = Vec::new();
    let nav = run(end, |k, nav| {
        // The verdict of the fix sent at the previous sample (settled since).
        if k == end - 2 || k == end - 1 {
            verdicts.push(nav.last_fix());
        }
        let r = match k {
            // Coarse alignment: no filter yet.
            100 => nav.on_uplink(&fix(0.0, 5.0)),
            k if k == end - 5 => {
                assert_eq!(nav.front().mode(), Mode::Navigate);
                nav.on_uplink(&fix(0.0, 0.0)) // σ = 0: not a fix
            }
            k if k == end - 4 => nav.on_uplink(&fix(f64::NAN, 5.0)),
            k if k == end - 3 => nav.on_uplink(&fix(0.0, 5.0)), // the truth, 5 m σ
            k if k == end - 2 => nav.on_uplink(&fix(1e-3, 5.0)), // 6.4 km off, 5 m σ
            _ => return None,
        };
        outcomes.push(r);
        match r {
            Ok(UplinkOutcome::Fix(job)) => job,
            _ => None,
        }
    });
    assert_eq!(
        outcomes[0],
        Err(UplinkRefused::Fix(NavigatorError::FilterNotRunning))
    );
    assert_eq!(outcomes[1], Err(UplinkRefused::Invalid(UplinkError::Sigma)));
    assert_eq!(
        outcomes[2],
        Err(UplinkRefused::Invalid(UplinkError::NonFinite))
    );
    assert!(matches!(outcomes[3], Ok(UplinkOutcome::Fix(Some(_)))));
    assert!(matches!(outcomes[4], Ok(UplinkOutcome::Fix(Some(_)))));
    assert!(
        matches!(verdicts[0], Some(u) if u.is_accepted()),
        "{verdicts:?}"
    );
    assert!(
        matches!(verdicts[1], Some(u) if !u.is_accepted()),
        "{verdicts:?}"
    );
    let c = nav.counters();
    assert_eq!((c.uplink_applied, c.uplink_refused), (1, 4));
    let r = nav.report().counters;
    assert_eq!((r.position_accepted, r.position_rejected), (1, 1));
    // The accepted fix (the truth) leaves the solution at the truth.
    let e = selfcheck::nav_errors(&nav.solution());
    assert!(e.position_m < 1e-3, "{e:?}");
}

/// With the filter in a task of its own, a fix can arrive while a job is out: it waits,
/// goes out once the outcome is in, and a second one meanwhile is refused.
#[test]
fn a_fix_that_finds_the_filter_busy_waits_for_its_outcome() {
    let (lat, lon, h) = site();
    let fix = Uplink::PositionFix {
        lat_rad: lat,
        lon_rad: lon,
        height_m: h,
        sigma_m: 5.0,
    };
    let (_clock, mut imu, mut encoder) = common::scenario_parts();
    let (mut nav, mut stage) = NavLoop::new(scenario::navigator_config()).unwrap();
    let mut held = None;
    let mut k = 0u32;
    // Run until an epoch in navigation issues a job, and hold it (the filter task is busy).
    while held.is_none() {
        let job = nav.on_sample(&mut imu, || encoder.read_angle_rad()).job();
        if nav.front().mode() == Mode::Navigate && job.is_some() {
            held = job;
        } else {
            settle(&mut nav, &mut stage, job);
        }
        k += 1;
        assert!(k < 200 * 700, "no epoch in navigation");
    }
    assert!(nav.front().awaiting_outcome());
    assert_eq!(nav.on_uplink(&fix), Ok(UplinkOutcome::Fix(None)));
    assert_eq!(nav.on_uplink(&fix), Err(UplinkRefused::FixPending));
    assert_eq!(nav.next_fix_job(), None, "still busy");
    let outcome = stage.run(&held.unwrap());
    nav.on_outcome(&outcome).unwrap();
    let job = nav
        .next_fix_job()
        .expect("the fix goes out once the filter is free");
    nav.on_outcome(&stage.run(&job)).unwrap();
    assert!(matches!(nav.last_fix(), Some(u) if u.is_accepted()));
    let c = nav.counters();
    assert_eq!((c.uplink_applied, c.uplink_refused), (1, 1));
    // An outcome applied twice is refused, and counted.
    assert_eq!(
        nav.on_outcome(&outcome),
        Err(NavigatorError::UnexpectedOutcome)
    );
}

/// The QEMU self-check's uplink stream (`check.sh` writes it with
/// `RINS_UPLINK_OUT=… cargo test --test uplink -- --ignored`): the configured site as a
/// `SetPosition` (so the run's numbers stay the host replay's, bit for bit), a corrupt
/// frame, and a fix that arrives during coarse alignment. The target must report
/// `RINS-UPLINK applied=1 refused=1 frames=2 decode_errors=1`.
#[test]
#[ignore = "writes the QEMU uplink stream; run by check.sh"]
fn write_the_qemu_uplink_stream() {
    let path = std::env::var("RINS_UPLINK_OUT").expect("RINS_UPLINK_OUT names the file");
    let (lat, lon, h) = site();
    let mut wire = Vec::new();
    let mut buf = [0u8; MAX_UPLINK_WIRE_LEN];
    let set = UplinkFrame {
        seq: 0,
        msg: Uplink::SetPosition {
            lat_rad: lat,
            lon_rad: lon,
            height_m: h,
        },
    };
    wire.extend_from_slice(encode_uplink(&set, &mut buf).unwrap());
    // A frame with one payload byte flipped: its CRC fails.
    let mut bad = encode_uplink(&set, &mut buf).unwrap().to_vec();
    bad[3] ^= 0x10;
    wire.extend_from_slice(&bad);
    let fix = UplinkFrame {
        seq: 1,
        msg: Uplink::PositionFix {
            lat_rad: lat,
            lon_rad: lon,
            height_m: h,
            sigma_m: 5.0,
        },
    };
    wire.extend_from_slice(encode_uplink(&fix, &mut buf).unwrap());
    std::fs::write(&path, &wire).unwrap();
    println!("uplink stream: {} bytes to {path}", wire.len());
}
