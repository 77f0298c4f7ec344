#!/usr/bin/env bash
# Runs a firmware ELF on QEMU mps2-an500 (Cortex-M7) — the `cargo run` runner.
#   -icount shift=0,sleep=off  one instruction per virtual ns; idle time is skipped, so the
#                              10-minute scenario runs in seconds and every run is identical
#   semihosting                exit code, and the plain-text report on stderr
#   UART0 (-serial)            telemetry, to $RINS_TELEMETRY_OUT (default target/telemetry.bin),
#                              or with $RINS_TELEMETRY_TCP=HOST:PORT to a TCP server there
#                              (scripts/qemu-live.sh);
#                              with $RINS_UPLINK_IN set, UART0 also receives that file's bytes
#                              (uplink frames: SetPosition, PositionFix) from boot on
#   stdout                     defmt frames (decode: defmt-print -e ELF); when stdout is a
#                              terminal they go to $RINS_DEFMT_OUT (default target/defmt.bin)
#                              instead, so the terminal shows only the text report
# The run is killed after $RINS_QEMU_TIMEOUT seconds (default 300), exit code 124.
set -euo pipefail
elf=${1:?usage: qemu-run.sh ELF}
out=${RINS_TELEMETRY_OUT:-target/telemetry.bin}
mkdir -p "$(dirname "$out")"
serial=(-serial "file:$out")
if [ -n "${RINS_TELEMETRY_TCP:-}" ]; then
  # Live: UART0 is a TCP server at HOST:PORT; QEMU waits for the first client (rins-sim
  # monitor tcp:HOST:PORT) before it starts, so not one frame goes out unseen.
  serial=(-serial "tcp:$RINS_TELEMETRY_TCP,server=on,wait=on")
fi
if [ -n "${RINS_UPLINK_IN:-}" ] && [ -n "${RINS_TELEMETRY_TCP:-}" ]; then
  echo "qemu-run: RINS_UPLINK_IN and RINS_TELEMETRY_TCP both want UART0" >&2; exit 2
fi
if [ -n "${RINS_UPLINK_IN:-}" ]; then
  # QEMU 7.2's `file` chardev has no input; its `pipe` one reads PATH.in and writes PATH.out,
  # regular files included (opened, not created: both made here, the output emptied).
  pipe=$(mktemp -d)
  trap 'rm -rf "$pipe"' EXIT
  : >"$out"
  ln -s "$(realpath "$RINS_UPLINK_IN")" "$pipe/uart.in"
  ln -s "$(realpath "$out")" "$pipe/uart.out"
  serial=(-chardev "pipe,id=uart0,path=$pipe/uart" -serial chardev:uart0)
fi
run=(timeout "${RINS_QEMU_TIMEOUT:-300}" qemu-system-arm
  -machine mps2-an500 -cpu cortex-m7
  -nographic -monitor none "${serial[@]}"
  -semihosting-config enable=on,target=native
  -icount shift=0,sleep=off
  -kernel "$elf")
if [ -t 1 ]; then
  defmt_out=${RINS_DEFMT_OUT:-target/defmt.bin}
  echo "qemu-run: defmt frames to $defmt_out (defmt-print -e $elf < $defmt_out)" >&2
  exec >"$defmt_out"
fi
if [ -n "${RINS_UPLINK_IN:-}" ]; then
  "${run[@]}"
else
  exec "${run[@]}"
fi
