// Headless Chromium against a running `rins-sim monitor --replay`: the page must show what
// the capture holds. Usage: node monitor.mjs URL EXPECTED.json SCREENSHOT.png
// EXPECTED holds the values the Rust test built the capture from (not from the monitor).
import { chromium } from "playwright-core";
import { readFileSync } from "node:fs";

const [url, expectedPath, shot] = process.argv.slice(2);
const want = JSON.parse(readFileSync(expectedPath, "utf8"));
const failures = [];
const check = (what, ok, detail) => {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}: ${detail}`);
  if (!ok) failures.push(what);
};

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync"],
});
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 1100 } });
  const external = [];
  page.on("request", (r) => { if (!r.url().startsWith(url)) external.push(r.url()); });
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(url);
  const text = (id) => page.locator("#" + id).textContent();
  const num = async (id) => Number(await text(id));

  // Live, at 1× (a slot of three frames a second): the counters move, and a healthy stream
  // is never shown stale, sampled every 100 ms for 3 s.
  await page.waitForFunction(() => Number(document.getElementById("frames").textContent) > 0);
  const f1 = await num("frames");
  let staleSeen = 0;
  for (let i = 0; i < 30; i++) {
    await page.waitForTimeout(100);
    if (await page.locator("#stale").isVisible()) staleSeen++;
  }
  const f2 = await num("frames");
  check("frames grow while replaying", f2 > f1 && f2 < want.frames, `${f1} -> ${f2} of ${want.frames}`);
  check("replay controls shown", await page.locator("#replay").isVisible(), "visible");
  check("never stale while frames arrive at 1 Hz", staleSeen === 0, `stale in ${staleSeen} of 30 looks`);

  // The page's own control: as fast as it can, then the end of the capture.
  await page.click('#replay button[data-cmd="speed=max"]');
  await page.waitForFunction(() => document.getElementById("source-state").textContent === "ended",
    null, { timeout: 20000 });
  const endedAt = Date.now();
  check("not stale at the last frame", await page.locator("#stale").isHidden(), "hidden");
  await page.waitForTimeout(300);

  check("frames", (await num("frames")) === want.frames, `${await text("frames")} (want ${want.frames})`);
  check("lost", (await num("lost")) === want.lost, `${await text("lost")} (want ${want.lost})`);
  check("out of order", (await num("out-of-order")) === want.out_of_order,
    `${await text("out-of-order")} (want ${want.out_of_order})`);
  check("CRC errors", (await num("crc-errors")) === want.crc_errors,
    `${await text("crc-errors")} (want ${want.crc_errors})`);
  check("junk", (await num("junk")) === want.junk, `${await text("junk")} (want ${want.junk})`);
  check("truncated", (await num("truncated")) === want.truncated,
    `${await text("truncated")} (want ${want.truncated})`);
  // Shown with 3 decimals: within half of the last digit.
  const angle = await num("table-angle");
  check("table angle", Math.abs(angle - want.table_angle_deg) <= 5e-4,
    `${angle} (want ${want.table_angle_deg})`);
  const rate = await num("table-rate");
  check("table rate", Math.abs(rate - want.table_rate_deg_per_s) <= 5e-4,
    `${rate} (want ${want.table_rate_deg_per_s})`);
  check("controller mode", (await text("table-mode")) === want.table_mode, await text("table-mode"));
  check("latched fault", (await text("table-fault")) === want.table_fault, await text("table-fault"));
  check("fault time", (await text("table-fault-time")).startsWith(`sample ${want.table_fault_sample},`),
    await text("table-fault-time"));
  check("navigation mode", (await text("nav-mode")) === want.nav_mode, await text("nav-mode"));
  const sig = await num("sigma-heading");
  check("heading sigma", Math.abs(sig - want.sigma_heading_arcmin) <= 5e-4,
    `${sig} (want ${want.sigma_heading_arcmin})`);
  check("IMU overruns", (await num("imu-overruns")) === want.imu_overruns, await text("imu-overruns"));
  check("last seq", (await text("last-seq")) === `${want.last_seq} / ${want.last_sample}`,
    await text("last-seq"));

  check("counter restarts", (await num("restarts")) === 0, await text("restarts"));

  // The replay is over: no frame comes. Stale is one frame interval (1 s here) plus a
  // second without a frame; the page must say so by then, within its 200 ms refresh.
  await page.locator("#stale").waitFor({ state: "visible", timeout: 4000 });
  const staleAfter = (Date.now() - endedAt) / 1000;
  check("stale within a second of the next frame being due", staleAfter <= 2.4,
    `${staleAfter.toFixed(2)} s after the last frame`);
  await page.screenshot({ path: shot, fullPage: true });
  console.log(`screenshot: ${shot}`);
  check("nothing fetched from elsewhere", external.length === 0, external.join(" ") || "none");
  check("no script errors", errors.length === 0, errors.join("; ") || "none");
} finally {
  await browser.close();
}
if (failures.length) {
  console.log(`browser test: ${failures.length} failed: ${failures.join(", ")}`);
  process.exit(1);
}
console.log("browser test: all passed");
