#!/usr/bin/env bash
# Measures the footprint and the bench figures and compares them with footprint.toml:
# any figure more than 10 % above its pinned value fails. `--write` re-pins them.
#   footprint.sh ELF QEMU_STDERR_LOG BENCH_STDERR_LOG [--write]
set -euo pipefail
cd "$(dirname "$0")/.."
elf=$1 log=$2 bench=$3 mode=${4:-check}
pinned=footprint.toml

size_tool=""
for t in "${LLVM_SIZE:-}" llvm-size llvm-size-14 \
  "$(rustc --print sysroot)/lib/rustlib/x86_64-unknown-linux-gnu/bin/llvm-size"; do
  if [ -n "$t" ] && command -v "$t" >/dev/null 2>&1; then size_tool=$t; break; fi
done
[ -n "$size_tool" ] || { echo "footprint: no llvm-size found (apt-get install llvm)"; exit 1; }

sections=$("$size_tool" -A "$elf")
sec() { awk -v s="$1" '$1 == s { print $2 }' <<<"$sections" | head -1; }
n() { local v; v=$(sec "$1"); echo "${v:-0}"; }
flash=$(( $(n .vector_table) + $(n .text) + $(n .rodata) + $(n .data) ))
ram=$(( $(n .data) + $(n .bss) + $(n .uninit) ))
# The largest of the figure's lines (the QEMU run boots twice: cold, then warm after the reset).
val() { sed -n "s/.*$1=\([0-9]*\).*/\1/p" "$2" | sort -n | tail -1; }
declare -A m=(
  [flash_bytes]=$flash
  [static_ram_bytes]=$ram
  [stack_init_bytes]=$(val init_high_water_bytes "$log")
  [stack_tasks_bytes]=$(val tasks_high_water_bytes "$log")
  [update_n2_instructions]=$(val update_n2 "$bench")
  [feed_sample_instructions]=$(val feed_sample "$bench")
  [controller_tick_instructions]=$(val controller_tick "$bench")
  [filter_step_instructions]=$(val filter_step "$bench")
)
keys=(flash_bytes static_ram_bytes stack_init_bytes stack_tasks_bytes update_n2_instructions
  feed_sample_instructions controller_tick_instructions filter_step_instructions)

if [ "$mode" = "--write" ]; then
  {
    echo "# Pinned footprint of the QEMU (mps2-an500) build and its bench under -icount shift=0."
    echo "# check.sh fails when a figure grows more than 10 % above these; re-pin with"
    echo "# scripts/footprint.sh ELF QEMU_LOG BENCH_LOG --write after an intended change."
    for k in "${keys[@]}"; do echo "$k = ${m[$k]}"; done
  } >"$pinned"
  echo "footprint: pinned to $pinned"
  exit 0
fi

fail=0
printf '%-30s %10s %10s\n' figure measured pinned
for k in "${keys[@]}"; do
  v=${m[$k]}
  p=$(sed -n "s/^$k *= *\([0-9]*\).*/\1/p" "$pinned")
  if [ -z "$v" ] || [ -z "$p" ]; then echo "footprint: $k missing (measured '$v', pinned '$p')"; fail=1; continue; fi
  flag=""
  if [ $((v * 10)) -gt $((p * 11)) ]; then flag="  > +10 %: FAIL"; fail=1; fi
  printf '%-30s %10s %10s%s\n' "$k" "$v" "$p" "$flag"
done
exit $fail
