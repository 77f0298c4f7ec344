//! The uplink commands through the navigation path (`NavLoop::on_uplink`): the boot position
//! before the alignment, position fixes once the filter runs, each refusal typed and counted,
//! and the wire frames decoded by the telemetry crate's uplink decoder.

use rins_firmware::app::nav::{NavLoop, UplinkOutcome, UplinkRefused};
use rins_firmware::app::{scenario, selfcheck};
use rins_firmware::drivers::encoder::Encoder;
use rins_firmware::drivers::imu::Imu;
use rins_firmware::rins_core::navigator::{Mode, NavigatorError};
use rins_firmware::rins_telemetry::{
    encode_uplink, Uplink, UplinkError, UplinkFrame, UplinkSplitter, MAX_UPLINK_WIRE_LEN,
};
use rins_firmware::sim::encoder::SimEncoder;
use rins_firmware::sim::imu::SimImu;
use rins_firmware::sim::SimClock;

fn site() -> (f64, f64, f64) {
    let (lat, lon, h) = scenario::SITE_DEG_DEG_M;
    (lat.to_radians(), lon.to_radians(), h)
}

/// Runs the scenario's navigation path for `samples` samples, calling `at(k, nav)` first.
fn run(samples: u32, mut at: impl FnMut(u32, &mut NavLoop)) -> NavLoop {
    let clock = SimClock::new();
    let truth = scenario::truth();
    let mut imu = Imu::new(
        SimImu::new(truth.clone(), &clock, &[]),
        scenario::imu_config(),
    );
    imu.init(scenario::imu_config()).unwrap();
    let mut encoder = Encoder::new(SimEncoder::new(truth, &clock), scenario::encoder_config());
    let mut nav = NavLoop::new(scenario::navigator_config()).unwrap();
    for k in 0..samples {
        at(k, &mut nav);
        nav.on_sample(&mut imu, || encoder.read_angle_rad());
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
    let nav = run(end, |k, nav| {
        if k == 100 {
            // Coarse alignment: no filter yet.
            outcomes.push(nav.on_uplink(&fix(0.0, 5.0)));
        }
        if k == end - 3 {
            assert_eq!(nav.navigator().mode(), Mode::Navigate);
            outcomes.push(nav.on_uplink(&fix(0.0, 0.0))); // σ = 0: not a fix
            outcomes.push(nav.on_uplink(&fix(f64::NAN, 5.0)));
            outcomes.push(nav.on_uplink(&fix(0.0, 5.0))); // the truth, 5 m σ
            outcomes.push(nav.on_uplink(&fix(1e-3, 5.0))); // 6.4 km off, 5 m σ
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
    assert!(matches!(outcomes[3], Ok(UplinkOutcome::Fix(u)) if u.is_accepted()));
    assert!(matches!(outcomes[4], Ok(UplinkOutcome::Fix(u)) if !u.is_accepted()));
    let c = nav.counters();
    assert_eq!((c.uplink_applied, c.uplink_refused), (1, 4));
    let r = nav.report().counters;
    assert_eq!((r.position_accepted, r.position_rejected), (1, 1));
    // The accepted fix (the truth) leaves the solution at the truth.
    let e = selfcheck::nav_errors(&nav.solution());
    assert!(e.position_m < 1e-3, "{e:?}");
}
