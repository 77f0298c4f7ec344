#!/usr/bin/env python3
"""Proves a release ELF panic-free: no call into core's panic machinery but the listed ones.

    scripts/panic-check.py ELF [ELF ...]

Every call and address reference is read from the relocations that the firmware's build
keeps in the ELF (`--emit-relocs`, build.rs): those in `.text` are charged to the function
that holds them, those in data sections (vtables) to the section. A reference through a
section symbol, whose target this script cannot decode, fails the image.
The image fails when
  - a function outside core's panic machinery refers to a panicking function (core::panicking,
    `Option`/`Result` unwrap and expect failures, slice and str index failures, RefCell borrow
    failures), unless the pair is in ALLOWED below with its reason; or
  - core's float formatting is linked at all (`core::fmt::float`, `flt2dec`, `bignum`): defmt
    carries floats to the host, and core's formatter holds bounds panics of its own.

A disassembly cannot do this reliably: data in code (literal pools, `$d`) decodes as
instructions and hides calls. Exit status 0 when every image passes, 1 otherwise.
"""

import bisect
import re
import subprocess
import sys

PANICKING = re.compile(
    r"^(core::panicking::|core::option::(expect|unwrap)_failed|core::result::unwrap_failed"
    r"|core::slice::index::|core::str::slice_error_fail|core::cell::panic_already"
    r"|core::cell::panic_)"
)
FLOAT_FORMATTING = re.compile(
    r"(core::fmt::float::|core::num::flt2dec::|core::num::bignum::|<f(32|64) as core::fmt::)"
)

# (caller, callee, reason): regular expressions on demangled names, hashes removed.
ALLOWED = [
    (
        r"^(UART4|UART5|UART4RX|UART4TX)$|::app::[A-Za-z0-9_]+::_\{\{closure\}\}$",
        r"^core::panicking::panic_const::panic_const_async_fn_resumed$",
        "an RTIC software task is an async fn; the compiler makes polling it again after it "
        "returned panic. RTIC's executor never polls a finished task (rtic/src/export/"
        "executor.rs), so the call is unreachable; it cannot be removed without giving up "
        "async tasks.",
    ),
    (
        r"^_defmt_(acquire|release|write)$",
        r"^core::panicking::panic(_fmt)?$",
        "the defmt logger's misuse guards (defmt-rtt on the H743, defmt-semihosting on QEMU): "
        "acquire takes a critical section, so only a log call made while formatting another "
        "log frame, or a release without an acquire, reaches them; defmt's macros pair the two "
        "and no Format impl here logs.",
    ),
]

HASH = re.compile(r"::h[0-9a-f]{16}$")


def run(*args):
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout


def demangle(names):
    out = subprocess.run(
        ["llvm-cxxfilt"], input="\n".join(names), check=True, capture_output=True, text=True
    ).stdout.splitlines()
    return {m: tidy(d) for m, d in zip(names, out)}


LEGACY = {"$LT$": "<", "$GT$": ">", "$u20$": " ", "$RF$": "&", "$C$": ",", "$u7b$": "{",
          "$u7d$": "}", "$LP$": "(", "$RP$": ")", "$BP$": "*", "$u5b$": "[", "$u5d$": "]",
          "$u3b$": ";", "$u27$": "'", "..": "::"}


def tidy(name):
    """The demangled name without its hash, legacy Rust escapes decoded."""
    name = HASH.sub("", name)
    if "$" in name:
        for k, v in LEGACY.items():
            name = name.replace(k, v)
        name = name.lstrip("_")
    return name


def check(elf):
    functions = []  # (start, end, mangled)
    for line in run("llvm-nm", "-S", "--defined-only", elf).splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[2] in "tTwW":
            start = int(parts[0], 16) & ~1
            functions.append((start, start + int(parts[1], 16), parts[3]))
    functions.sort()
    starts = [f[0] for f in functions]
    relocs = []  # (section, offset, target mangled)
    section = None
    for line in run("llvm-readelf", "-r", "-W", elf).splitlines():
        if line.startswith("Relocation section"):
            section = line.split("'")[1]
            continue
        parts = line.split()
        if (
            section
            and not section.startswith(".rel.debug")
            and len(parts) >= 5
            and parts[2].startswith("R_ARM_")
        ):
            relocs.append((section, int(parts[0], 16), parts[4]))
    if not relocs:
        print(f"{elf}: no relocations (build without --emit-relocs?)")
        return False
    names = demangle(sorted({n for _, _, n in relocs} | {f[2] for f in functions}))
    ok = True
    floats = sorted({names[f[2]] for f in functions if FLOAT_FORMATTING.search(names[f[2]])})
    if floats:
        ok = False
        print(f"{elf}: core float formatting is linked ({len(floats)} functions), e.g.:")
        for n in floats[:5]:
            print(f"    {n}")
    edges = {}
    for section, off, target in relocs:
        if target.startswith(".text"):
            # A reference through the section symbol: its target is in the instruction's
            # addend, which this script does not decode. None is emitted today; refuse to
            # pass an image it cannot read.
            ok = False
            print(f"{elf}: UNRESOLVED reference at {off:#x} through section symbol {target}")
            continue
        callee = names.get(target, target)
        if not PANICKING.search(callee):
            continue
        if section != ".rel.text":
            # A panicking function's address stored in data (a vtable, a table of handlers).
            key = (f"data in {section[4:]}", callee)
            edges[key] = edges.get(key, 0) + 1
            continue
        i = bisect.bisect_right(starts, off) - 1
        caller = "?"
        if i >= 0 and functions[i][0] <= off < max(functions[i][1], functions[i][0] + 1):
            caller = names[functions[i][2]]
        if PANICKING.search(caller) or FLOAT_FORMATTING.search(caller):
            continue
        edges[(caller, callee)] = edges.get((caller, callee), 0) + 1
    for (caller, callee), n in sorted(edges.items()):
        reason = next(
            (r for c, t, r in ALLOWED if re.search(c, caller) and re.search(t, callee)), None
        )
        if reason is None:
            ok = False
            print(f"{elf}: PANIC PATH {caller} -> {callee} ({n}x)")
        else:
            print(f"{elf}: allowed {caller} -> {callee} ({n}x): {reason}")
    print(f"{elf}: {'panic-free but for the allowed calls' if ok else 'FAILED'}")
    return ok


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    results = [check(elf) for elf in sys.argv[1:]]
    return 0 if all(results) else 1


if __name__ == "__main__":
    sys.exit(main())
