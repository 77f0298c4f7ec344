#!/usr/bin/env bash
# Everything CI needs for the firmware, in order:
#   fmt, clippy -D warnings (target, both boards; host lib and tests), host tests (drivers with
#   embedded-hal-mock, telemetry crate, host reference run), release builds of both boards,
#   the panic check of both images (scripts/panic-check.py), the QEMU self-check (exit 0;
#   an uplink stream on UART0 RX; a system reset at 500.5 s resumed from the warm-restart
#   checkpoint), the fallback run (both checkpoint copies damaged: refused, aligning
#   again), the watchdog run (a hung task, the watchdog's reset, resumed), bit-identical
#   final solution QEMU vs host, the telemetry
#   capture decoded and checked, a run fed from a recorded IMU log (rins-sim export of the QEMU
#   truth, read by semihosting) equal to its host reference, the bench (instructions per
#   update and tick), the footprint against footprint.toml (+10 % fails), and the live run:
#   `rins-sim monitor` attached to the board's UART over TCP receives every frame.
#   Optionally (RINS_CHECK_RATES="400 1000") the QEMU self-check at other IMU rates.
# Needs: rustup target thumbv7em-none-eabihf, qemu-system-arm, llvm-size, llvm-nm,
# llvm-readelf and llvm-cxxfilt (all on the CI image once .ci/run installed them), python3
# (the panic check; a free port for the live run).
set -euo pipefail
cd "$(dirname "$0")"
HOST=x86_64-unknown-linux-gnu
ELF=target/thumbv7em-none-eabihf/release/rins-firmware
BENCH=target/thumbv7em-none-eabihf/release/bench
OUT=target/check
mkdir -p "$OUT"
# The telemetry crate (crates/rins-telemetry) is a member of the host workspace: its fmt,
# clippy and tests run with the workspace's in scripts/test-all.

echo "== rustfmt"
cargo fmt -- --check

echo "== clippy -D warnings: target (qemu, board-h743), host (lib and tests)"
cargo clippy --release -- -D warnings
cargo clippy --release --no-default-features --features board-h743 -- -D warnings
cargo clippy --target "$HOST" --lib --tests -- -D warnings

echo "== host tests (drivers on embedded-hal-mock, host reference run)"
cargo test --target "$HOST" --lib --tests

echo "== release builds"
cargo build --release
cargo build --release --no-default-features --features board-h743 --target-dir target/h743

echo "== panic-free images: no call into core's panic machinery but the listed ones"
# Each board's release ELF, read from its relocations (scripts/panic-check.py lists the
# allowed calls and their reasons; README "A panic-free image").
python3 scripts/panic-check.py "$ELF" target/h743/thumbv7em-none-eabihf/release/rins-firmware

echo "== QEMU self-check (mps2-an500, 10 min of simulated time, an uplink stream on UART0 RX)"
# The boot window gets the configured site as SetPosition (applied), a corrupt frame (dropped)
# and a fix during coarse alignment (refused: no filter yet); see tests/uplink.rs.
RINS_UPLINK_OUT="$OUT/uplink.bin" cargo test --target "$HOST" --test uplink -- --ignored >/dev/null 2>&1
RINS_UPLINK_IN="$OUT/uplink.bin" RINS_TELEMETRY_OUT="$OUT/telemetry.bin" \
  scripts/qemu-run.sh "$ELF" >"$OUT/defmt.bin" 2>"$OUT/qemu.log" || {
  rc=$?; cat "$OUT/qemu.log"; echo "QEMU self-check failed (exit $rc)"; exit 1; }
cat "$OUT/qemu.log"
grep -qx 'RINS-CHECK pass' "$OUT/qemu.log"
grep -qx 'RINS-UPLINK applied=1 refused=1 frames=2 decode_errors=1 overruns=0' "$OUT/qemu.log" || {
  echo "the uplink stream was not received as sent"; exit 1; }
# The warm restart: a cold boot, the reset at 500.5 s, the resume from the checkpoint at
# 500.25 s (sequence 501: one a second since 0.25 s).
grep -qx 'RINS-BOOT cold refused=Store(Empty)' "$OUT/qemu.log"
grep -qx 'RINS-BOOT warm resumed_seq=501 checkpoint_sample=100050 plant_sample=100110' "$OUT/qemu.log" || {
  echo "the reset did not resume from the checkpoint"; exit 1; }

echo "== QEMU warm-restart fallback (RINS_RESET_TEST=corrupt: both checkpoint copies damaged)"
RINS_RESET_TEST=corrupt cargo build --release --bin rins-firmware --target-dir target/reset-corrupt
RINS_TELEMETRY_OUT="$OUT/telemetry-corrupt.bin" \
  scripts/qemu-run.sh target/reset-corrupt/thumbv7em-none-eabihf/release/rins-firmware \
  >/dev/null 2>"$OUT/qemu-corrupt.log" || {
  rc=$?; cat "$OUT/qemu-corrupt.log"; echo "the fallback run failed (exit $rc)"; exit 1; }
grep -E '^RINS-(BOOT|WARM|CHECK)' "$OUT/qemu-corrupt.log"
grep -qx 'RINS-BOOT warm refused=Store(Corrupt)' "$OUT/qemu-corrupt.log"
grep -qx 'RINS-CHECK pass' "$OUT/qemu-corrupt.log"

echo "== QEMU watchdog reset (RINS_RESET_TEST=watchdog: the IMU task hangs at 500.5 s)"
# No reset is requested: the hung IMU task starves the others, nobody feeds the CMSDK
# watchdog (app::liveness), its NMI comes 2.5 s after its last feed and its reset 2.5 s
# later. The warm boot resumes from the checkpoint, holds through the 4.8 s gap (on the
# clock, not bridged) and passes the same self-check as the default run.
RINS_RESET_TEST=watchdog cargo build --release --bin rins-firmware --target-dir target/reset-watchdog
RINS_TELEMETRY_OUT="$OUT/telemetry-watchdog.bin" \
  scripts/qemu-run.sh target/reset-watchdog/thumbv7em-none-eabihf/release/rins-firmware \
  >/dev/null 2>"$OUT/qemu-watchdog.log" || {
  rc=$?; cat "$OUT/qemu-watchdog.log"; echo "the watchdog run failed (exit $rc)"; exit 1; }
grep -E '^RINS-(HANG|BOOT|WARM|ERRORS|CHECK)' "$OUT/qemu-watchdog.log"
grep -qx 'RINS-HANG sample=100100 the IMU task stops; watchdog reset due in 903 samples' \
  "$OUT/qemu-watchdog.log"
grep -qx 'RINS-BOOT warm resumed_seq=501 checkpoint_sample=100050 plant_sample=101013' \
  "$OUT/qemu-watchdog.log" || { echo "the watchdog reset did not resume from the checkpoint"; exit 1; }
grep -qx 'RINS-CHECK pass' "$OUT/qemu-watchdog.log"

echo "== QEMU end of fine alignment and final solution = host run (bit for bit)"
cargo test --target "$HOST" --test same_numbers -- --nocapture 2>/dev/null |
  grep -E '^RINS-(ALIGN|FINAL) ' >"$OUT/host-final.txt"
grep -E '^RINS-(ALIGN|FINAL) ' "$OUT/qemu.log" >"$OUT/qemu-final.txt"
[ "$(wc -l <"$OUT/host-final.txt")" -eq 2 ] || { echo "host run: no RINS-ALIGN/RINS-FINAL lines"; exit 1; }
if ! diff "$OUT/qemu-final.txt" "$OUT/host-final.txt"; then
  echo "QEMU and host final solutions differ"; exit 1
fi
echo "identical: $(cut -c1-60 "$OUT/host-final.txt")…"

echo "== QEMU fed from a recorded IMU log (host-in-the-loop with recorded data) = host run"
# The QEMU truth exported by the simulator as a rins binary log; the board built with
# RINS_REPLAY_LOG reads it by semihosting instead of its closed-form plant (sim/log.rs), through
# the same frames, drivers, tasks and reset; the host reference reads the same bytes.
LOG="$(pwd)/$OUT/qemu-truth.rins-bin"
(cd .. && cargo run -q --release -p rins-sim -- --quiet export firmware/scripts/qemu-truth.toml \
  --format rins-bin --out "$LOG")
RINS_REPLAY_LOG="$LOG" cargo build --release --bin rins-firmware --target-dir target/log-replay
RINS_TELEMETRY_OUT="$OUT/telemetry-log.bin" \
  scripts/qemu-run.sh target/log-replay/thumbv7em-none-eabihf/release/rins-firmware \
  >/dev/null 2>"$OUT/qemu-log.log" || {
  rc=$?; cat "$OUT/qemu-log.log"; echo "the log-fed run failed (exit $rc)"; exit 1; }
grep -E '^RINS-(ERRORS|CHECK)' "$OUT/qemu-log.log"
grep -qx 'RINS-CHECK pass' "$OUT/qemu-log.log"
RINS_LOG_REPLAY_FILE="$LOG" cargo test --target "$HOST" --test same_numbers_log -- --ignored --nocapture 2>/dev/null |
  grep -E '^RINS-(ALIGN|FINAL) ' >"$OUT/host-log-final.txt"
grep -E '^RINS-(ALIGN|FINAL) ' "$OUT/qemu-log.log" >"$OUT/qemu-log-final.txt"
[ "$(wc -l <"$OUT/host-log-final.txt")" -eq 2 ] || { echo "log-fed host run: no RINS-ALIGN/RINS-FINAL lines"; exit 1; }
if ! diff "$OUT/qemu-log-final.txt" "$OUT/host-log-final.txt"; then
  echo "log-fed QEMU and host final solutions differ"; exit 1
fi
echo "identical: $(cut -c1-60 "$OUT/host-log-final.txt")…"

echo "== telemetry capture decoded on the host"
# The test is #[ignore]d in the host-test step above (no capture yet); here it must run.
RINS_TELEMETRY_CAPTURE="$OUT/telemetry.bin" cargo test --target "$HOST" --test telemetry_capture -- --ignored --nocapture 2>&1 |
  grep -E 'frames decoded|test result'

echo "== QEMU live: rins-sim monitor attached by TCP (scripts/qemu-live.sh) gets every frame"
# UART0 as a TCP server; QEMU waits for the monitor, which records what it receives and exits
# when QEMU closes the socket. Every frame of the 10 minutes must arrive: the monitor counts
# none lost, refused or cut off, its recording passes the same capture test as the file's,
# and it equals the file capture byte for byte (the uplink the file run received does not
# change the downlink). The one counter restart is the warm restart at 500.5 s: the frame
# counter starts again at 0 (tests/telemetry_capture.rs).
LIVE="$(pwd)/$OUT/telemetry-live.bin"
SUMMARY="$(pwd)/$OUT/monitor-live.json"
rm -f "$LIVE" "$LIVE.events.csv" "$SUMMARY"
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
scripts/qemu-live.sh "$ELF" "$port" 2>"$OUT/qemu-live.log" &
qemu_pid=$!
trap 'kill "$qemu_pid" 2>/dev/null || true' EXIT
(cd .. && timeout 300 cargo run -q --release -p rins-sim -- monitor "tcp:127.0.0.1:$port" \
  --listen 127.0.0.1:0 --exit-at-end --record "$LIVE" --summary "$SUMMARY") |
  tee "$OUT/monitor-live.txt" || {
  cat "$OUT/qemu-live.log"; echo "the monitor failed on the live stream"; exit 1; }
wait "$qemu_pid" || { cat "$OUT/qemu-live.log"; echo "the live QEMU run failed"; exit 1; }
trap - EXIT
grep -qx 'RINS-CHECK pass' "$OUT/qemu-live.log" || {
  cat "$OUT/qemu-live.log"; echo "the live QEMU self-check did not pass"; exit 1; }
grep -q '^monitor: 1800 frames, 0 lost, 0 out of order, 1 counter restarts, 0 CRC errors, 0 junk, 0 truncated, 1 connects, 1 disconnects' \
  "$OUT/monitor-live.txt" || { echo "the monitor did not receive every frame"; exit 1; }
RINS_TELEMETRY_CAPTURE="$LIVE" cargo test --target "$HOST" --test telemetry_capture -- --ignored 2>&1 |
  grep -E 'test result'
cmp "$LIVE" "$OUT/telemetry.bin" || { echo "the live recording differs from the file capture"; exit 1; }
echo "live recording = file capture, byte for byte"

echo "== bench (QEMU -icount shift=0: instructions)"
RINS_TELEMETRY_OUT="$OUT/bench-uart.bin" scripts/qemu-run.sh "$BENCH" >/dev/null 2>"$OUT/bench.log" || {
  cat "$OUT/bench.log"; echo "bench failed"; exit 1; }
cat "$OUT/bench.log"
upd=$(sed -n 's/^RINS-BENCH update_n2=\([0-9]*\)/\1/p' "$OUT/bench.log")
[ "$upd" -le 3000 ] || { echo "update_n2 = $upd instructions > 3000"; exit 1; }
echo "instructions per N=2 update: $upd (target <= 3000)"

echo "== footprint (footprint.toml, +10 % fails)"
scripts/footprint.sh "$ELF" "$OUT/qemu.log" "$OUT/bench.log"

# Opt-in: the self-check at other IMU rates, e.g. RINS_CHECK_RATES="400 1000" check.sh. Each
# rate builds in its own target dir (so the 200 Hz build above stays fresh); the runs take
# about 2x and 5x the 200 Hz one (1 kHz: 600,000 samples), too long for every check.
for rate in ${RINS_CHECK_RATES:-}; do
  echo "== QEMU self-check at RINS_IMU_RATE_HZ=$rate"
  RINS_IMU_RATE_HZ=$rate cargo build --release --bin rins-firmware --target-dir "target/rate-$rate"
  RINS_TELEMETRY_OUT="$OUT/telemetry-$rate.bin" scripts/qemu-run.sh \
    "target/rate-$rate/thumbv7em-none-eabihf/release/rins-firmware" \
    >/dev/null 2>"$OUT/qemu-$rate.log" || {
    rc=$?; cat "$OUT/qemu-$rate.log"; echo "QEMU self-check at $rate Hz failed (exit $rc)"; exit 1; }
  grep -E '^RINS-(ERRORS|STATUS|CHECK)' "$OUT/qemu-$rate.log"
  grep -qx 'RINS-CHECK pass' "$OUT/qemu-$rate.log"
done
echo "firmware check: all passed"
