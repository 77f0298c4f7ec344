//! The monitor's page in a real browser: headless Chromium (Debian's `chromium`), driven by
//! Playwright (`tests/browser/monitor.mjs`), loads the page while `rins-sim monitor` replays
//! a capture built here, and checks what the page shows against the values the capture was
//! built from: frame counters, bad-data counters, table angle, rate, mode and fault, the
//! navigator's mode and heading σ. It takes a screenshot (target/tmp/monitor-browser/).
//!
//! Needs `chromium` and `npm ci --prefix host-sim/tests/browser` (scripts/test-all installs
//! both when missing). Without them the test fails and says so; it does not skip.

mod monitor_common;

use std::path::Path;
use std::process::{Command, Stdio};

use monitor_common::{capture, start};

#[test]
fn the_page_shows_the_replayed_capture() {
    let browser_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/browser");
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    assert!(
        Path::new(&chromium).exists(),
        "no Chromium at {chromium}: apt-get install -y chromium (scripts/test-all does), or set \
         CHROMIUM"
    );
    assert!(
        browser_dir.join("node_modules/playwright-core").is_dir(),
        "playwright-core is not installed: npm ci --prefix {} (scripts/test-all does)",
        browser_dir.display()
    );
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("monitor-browser");
    std::fs::create_dir_all(&out).unwrap();
    let c = capture(120, 80);
    let cap = out.join("capture.bin");
    std::fs::write(&cap, &c.bytes).unwrap();
    let want = out.join("expected.json");
    std::fs::write(&want, serde_json::to_string_pretty(&c.expected).unwrap()).unwrap();
    // Real time, as a board sends it; after 3 s the page's "max" button plays the rest.
    let m = start(
        &[cap.to_str().unwrap(), "--replay", "--speed", "1"],
        Stdio::null(),
    );
    let shot = out.join("monitor.png");
    let status = Command::new("node")
        .arg(browser_dir.join("monitor.mjs"))
        .arg(format!("http://{}/", m.addr))
        .arg(&want)
        .arg(&shot)
        .env("CHROMIUM", &chromium)
        .status()
        .expect("node runs (Node.js is on the machine)");
    assert!(
        status.success(),
        "the browser test failed (its lines above)"
    );
    assert!(shot.is_file(), "a screenshot at {}", shot.display());
    println!("screenshot: {}", shot.display());
}
