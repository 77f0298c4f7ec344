#!/usr/bin/env bash
# Runs a firmware ELF on QEMU mps2-an500 (Cortex-M7) — the `cargo run` runner.
#   -icount shift=0,sleep=off  one instruction per virtual ns; idle time is skipped, so the
#                              10-minute scenario runs in seconds and every run is identical
#   semihosting                exit code, and the plain-text report on stderr
#   UART0 (-serial)            telemetry, to $RINS_TELEMETRY_OUT (default target/telemetry.bin)
#   stdout                     defmt frames (decode: defmt-print -e ELF)
# The run is killed after $RINS_QEMU_TIMEOUT seconds (default 300), exit code 124.
set -euo pipefail
elf=${1:?usage: qemu-run.sh ELF}
out=${RINS_TELEMETRY_OUT:-target/telemetry.bin}
mkdir -p "$(dirname "$out")"
exec timeout "${RINS_QEMU_TIMEOUT:-300}" qemu-system-arm \
  -machine mps2-an500 -cpu cortex-m7 \
  -nographic -monitor none -serial "file:$out" \
  -semihosting-config enable=on,target=native \
  -icount shift=0,sleep=off \
  -kernel "$elf"
