// rins monitor page: reads /events (server-sent events, a snapshot every 200 ms) and shows
// it. Nothing is fetched from anywhere but this monitor.
"use strict";

const QUIET_S = 1.0;        // a page with no event this long is stale (the monitor is gone)
const KEEP = 3600;          // plot points kept
const $ = (id) => document.getElementById(id);
const set = (id, text) => { const e = $(id); if (e.textContent !== text) e.textContent = text; };
const fix = (x, n) => (x === null || x === undefined || !isFinite(x)) ? "–" : x.toFixed(n);
const list = (xs, n) => xs ? xs.map((x) => fix(x, n)).join(", ") : "–";

const points = [];       // [t, angle, rate, yaw]
const alignPoints = [];  // [t, σψ, σE, σN]
let lastMessageAt = 0;   // page clock (ms) of the last event
let serverStale = true;  // the monitor's verdict: no frame for the frame interval + 1 s

function push(dst, src) {
  for (const p of src) dst.push(p);
  if (dst.length > KEEP) dst.splice(0, dst.length - KEEP);
}

function draw(id, data, col, color) {
  const c = $(id), g = c.getContext("2d");
  g.clearRect(0, 0, c.width, c.height);
  if (data.length < 2) return;
  let t0 = data[0][0], t1 = data[data.length - 1][0];
  // NaN arrives as null: a gap in the line, not a zero.
  const ok = (v) => typeof v === "number" && isFinite(v);
  let lo = Infinity, hi = -Infinity;
  for (const p of data) if (ok(p[col])) { lo = Math.min(lo, p[col]); hi = Math.max(hi, p[col]); }
  if (!isFinite(lo)) return;
  if (!(hi > lo)) { hi = lo + 1; lo -= 1; }
  if (!(t1 > t0)) t1 = t0 + 1;
  const L = 48, R = 6, T = 6, B = 18, w = c.width - L - R, h = c.height - T - B;
  g.strokeStyle = "#ccc"; g.strokeRect(L, T, w, h);
  g.fillStyle = "#666"; g.font = "11px sans-serif";
  g.fillText(hi.toPrecision(4), 2, T + 10);
  g.fillText(lo.toPrecision(4), 2, T + h);
  g.fillText(t0.toFixed(0) + " s", L, c.height - 4);
  g.fillText(t1.toFixed(0) + " s", L + w - 40, c.height - 4);
  g.strokeStyle = color; g.beginPath();
  let pen = false;
  for (const p of data) {
    if (!ok(p[col]) || !ok(p[0])) { pen = false; continue; }
    const x = L + (p[0] - t0) / (t1 - t0) * w, y = T + (hi - p[col]) / (hi - lo) * h;
    if (pen) g.lineTo(x, y); else g.moveTo(x, y);
    pen = true;
  }
  g.stroke();
}

function bad(id, n) {
  set(id, String(n));
  $(id).classList.toggle("bad", n > 0);
}

const NONE = ["nav-time", "nav-position", "nav-height", "nav-velocity", "nav-attitude",
  "nav-mode", "sigma-heading", "sigma-level", "drift", "bias", "zupt", "imu-samples",
  "imu-overruns", "control-overruns", "ins-rejected", "imu-crc", "imu-load", "telemetry-dropped"];

function show(s) {
  lastMessageAt = performance.now();
  serverStale = s.stale;
  lastAgeS = s.age_s;
  if (s.reset) {
    // A new generation (a replay started again, or this page reconnected): start over.
    points.length = 0; alignPoints.length = 0;
    for (const id of NONE) set(id, "–");
    for (const id of ["plot-angle", "plot-rate", "plot-sigma"]) {
      const c = $(id); c.getContext("2d").clearRect(0, 0, c.width, c.height);
    }
  }
  set("source-name", s.source.name);
  set("source-state", s.source.state);
  $("source-state").className = "badge " + s.source.state;
  set("last-error", s.source.last_error ? "source: " + s.source.last_error : "");

  const t = s.table;
  set("table-angle", fix(t.angle_deg, 3));
  set("table-rate", fix(t.rate_deg_per_s, 3));
  set("table-mode", t.mode || "–");
  set("table-fault", t.fault || "none");
  $("table-fault").classList.toggle("bad", !!t.fault);
  set("table-fault-time", t.fault ? `sample ${t.fault_sample}` +
    (t.fault_time_s !== null ? `, t = ${fix(t.fault_time_s, 2)} s` : "") : "–");

  const n = s.nav;
  if (n) {
    set("nav-time", fix(n.time_s, 2));
    set("nav-position", `${fix(n.lat_deg, 7)}°, ${fix(n.lon_deg, 7)}°`);
    set("nav-height", fix(n.height_m, 3));
    set("nav-velocity", list(n.v_enu_m_per_s, 4) + " m/s");
    set("nav-attitude", list(n.pitch_roll_yaw_deg, 4) + " °");
  }
  const a = s.align;
  if (a) {
    set("nav-mode", a.mode);
    set("sigma-heading", fix(a.sigma_heading_arcmin, 3));
    set("sigma-level", a.sigma_level_arcsec ? list(a.sigma_level_arcsec, 2) + " ″" : "–");
    set("drift", list(a.drift_deg_per_h, 4));
    set("bias", list(a.bias_ug, 2));
    set("zupt", `${a.zero_velocity[0]} / ${a.zero_velocity[1]}`);
  }
  const st = s.status;
  if (st) {
    set("imu-samples", String(st.imu_samples));
    bad("imu-overruns", st.imu_overruns);
    bad("control-overruns", st.control_overruns);
    bad("ins-rejected", st.ins_rejected);
    bad("imu-crc", st.imu_crc_errors);
    set("imu-load", String(st.imu_max_load_permille));
    bad("telemetry-dropped", st.telemetry_dropped);
  }
  const l = s.link;
  set("frames", String(l.frames));
  bad("lost", l.lost);
  bad("out-of-order", l.out_of_order);
  set("restarts", String(l.restarts));
  bad("crc-errors", l.crc_errors);
  bad("junk", l.junk);
  bad("truncated", l.truncated);
  set("connects", `${l.connects} / ${l.disconnects}`);
  set("data-rate", fix(s.data_rate_bytes_per_s, 0));
  set("bytes", String(l.bytes));
  set("last-seq", s.last_seq === null ? "–" : `${s.last_seq} / ${s.last_sample}`);
  const r = s.recording;
  set("recording", r ? `${r.path}: ${r.bytes} B` + (r.error ? ` — ERROR ${r.error}` : "") : "off");

  if (s.replay) {
    $("replay").hidden = false;
    set("replay-speed", (s.replay.speed === null ? "max" : s.replay.speed + "×") +
      (s.replay.paused ? " (paused)" : ""));
    $("replay-progress").value = s.replay.total_bytes ? s.replay.done_bytes / s.replay.total_bytes : 0;
  }
  push(points, s.points);
  push(alignPoints, s.align_points);
  if (s.points.length) { draw("plot-angle", points, 1, "#1f77b4"); draw("plot-rate", points, 2, "#ff7f0e"); }
  if (s.align_points.length) draw("plot-sigma", alignPoints, 1, "#2ca02c");
  staleness();
}

// Stale: the monitor has had no frame for a frame interval plus a second (its verdict), or
// the page has had no event from the monitor for a second.
let lastAgeS = null;
function staleness() {
  const quiet = (performance.now() - lastMessageAt) / 1000;
  const stale = lastMessageAt === 0 || quiet > QUIET_S || serverStale;
  $("stale").hidden = !stale;
  document.body.dataset.stale = String(stale);
  set("age", lastAgeS === null ? "no frame yet" : `last frame ${fix(lastAgeS + quiet, 1)} s ago`);
}

for (const b of document.querySelectorAll("#replay button")) {
  b.addEventListener("click", () => fetch("/control", {
    method: "POST", body: b.dataset.cmd, headers: { "X-Rins-Monitor": "1" },
  }));
}

const es = new EventSource("/events");
es.onmessage = (e) => show(JSON.parse(e.data));
setInterval(staleness, 200);
