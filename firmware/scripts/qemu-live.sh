#!/usr/bin/env bash
# The QEMU board with its telemetry on a TCP port, for `rins-sim monitor` to attach to:
#   firmware/scripts/qemu-live.sh [ELF] [PORT]      (default: the release build, port 4444)
# then, in another terminal, from the workspace root:
#   cargo run --release -p rins-sim -- monitor tcp:127.0.0.1:PORT
# and open the address it prints. QEMU waits for the monitor before it boots; the 10 minutes
# of simulated time then run as fast as the host allows (-icount, sleep=off: about 10 s), and
# the report goes to stderr as with qemu-run.sh. Set RINS_QEMU_TIMEOUT for a longer wait.
set -euo pipefail
fw="$(cd "$(dirname "$0")/.." && pwd)"
elf=${1:-$fw/target/thumbv7em-none-eabihf/release/rins-firmware}
port=${2:-4444}
[ -f "$elf" ] || { echo "qemu-live: no ELF at $elf (cargo build --release in firmware/)" >&2; exit 2; }
elf="$(realpath "$elf")"
[ -z "${RINS_UPLINK_IN:-}" ] || { echo "qemu-live: RINS_UPLINK_IN needs UART0's pipe; the live run has no uplink" >&2; exit 2; }
cd "$fw"
echo "qemu-live: telemetry on tcp:127.0.0.1:$port; waiting for: rins-sim monitor tcp:127.0.0.1:$port" >&2
RINS_TELEMETRY_TCP="127.0.0.1:$port" exec scripts/qemu-run.sh "$elf" >/dev/null
