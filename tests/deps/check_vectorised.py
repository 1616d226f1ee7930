#!/usr/bin/env python3
"""Checks that the step's kernels' AVX-512 and AVX2 copies hold packed double arithmetic.

The bond and contact lanes (solver/bond_lanes.cpp, solver/contact_lanes.cpp) are loops that
GCC vectorises across pairs, and the integration (solver/ball_motion.cpp) one across balls. The
laws the lanes share with the scalar code must be written so that GCC still can
(ARCHITECTURE.md, "A contact or bond law"). When it cannot, the build succeeds, every bitwise
test passes, and the step runs more than twice as slowly: a failure test that returned its two
bools as a struct left no vector instruction in the bond kernel. This check reads the compiled
kernels from the solver library and fails where a copy holds no packed multiplies at its width.

  check_vectorised.py LIBFRAGKIT_SOLVER_A
"""
import re
import subprocess
import sys

# (object in the archive, copy, register the packed multiplies must use)
KERNELS = [
    ("bond_lanes.cpp.o", "avx512", "zmm"),
    ("bond_lanes.cpp.o", "avx2", "ymm"),
    ("contact_lanes.cpp.o", "avx512", "zmm"),
    ("contact_lanes.cpp.o", "avx2", "ymm"),
    ("ball_motion.cpp.o", "avx512", "zmm"),
    ("ball_motion.cpp.o", "avx2", "ymm"),
]
# The bond kernel holds 468 packed multiplies a copy, the contact kernel 134 and the
# integration 76 (g++ 12, -O3); a loop left scalar holds none.
MIN_PACKED_MULTIPLIES = 10


def functions(archive, member):
    """{function name: [instruction lines]} of one archive member's disassembly."""
    out = subprocess.run(["objdump", "-dC", "--no-show-raw-insn", archive], check=True,
                         capture_output=True, text=True).stdout
    found, body, name, inside = {}, [], None, False
    for line in out.splitlines():
        if "file format" in line:  # "bond_lanes.cpp.o:     file format elf64-x86-64"
            inside = line.split(":", 1)[0].strip() == member
            continue
        if not inside:
            continue
        m = re.match(r"^[0-9a-f]+ <(.*)>:$", line)
        if m:
            name, body = m.group(1), []
            found[name] = body
        elif name is not None:
            body.append(line)
    return found


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    archive = sys.argv[1]
    failures = 0
    for member, copy, reg in KERNELS:
        funcs = functions(archive, member)
        prefix = f"fragkit::(anonymous namespace)::{copy}("
        bodies = [b for n, b in funcs.items() if n.startswith(prefix)]
        if not bodies:
            print(f"{member}: no {copy} copy found ({len(funcs)} functions read)")
            failures += 1
            continue
        packed = sum(1 for b in bodies for line in b
                     if re.search(r"\bvmulpd\b", line) and f"%{reg}" in line)
        verdict = "ok" if packed >= MIN_PACKED_MULTIPLIES else "NOT VECTORISED"
        print(f"{member} {copy}: {packed} packed multiplies on {reg} registers: {verdict}")
        failures += packed < MIN_PACKED_MULTIPLIES
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
