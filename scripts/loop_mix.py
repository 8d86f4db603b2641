#!/usr/bin/env python3
"""The instruction mix of the time loop's compiled loops, where `perf` has no
counters (this VM): every backward jump of at least 20 instructions in the
functions whose names contain PATTERN, with its instructions counted by
mnemonic, `[stack]` marking an operand on the stack (a spill, a reload or a
value the compiler keeps there) and `[mem]` any other memory operand.

    cargo bench --profile dev --bench simulate --no-run
    python3 scripts/loop_mix.py target/debug/deps/simulate-<hash> split_passes_avx2

A heave–pitch step at four lanes is 96 multiply-adds on matrix vectors (8 × 8
Φ and 8 × 2 × 2 input terms), the roll step 60; what else a loop holds is what
it pays beyond them.
"""
import collections
import re
import subprocess
import sys


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    binary, pattern = sys.argv[1], sys.argv[2]
    asm = subprocess.run(
        ["objdump", "-d", "--no-show-raw-insn", "-C", binary],
        check=True, capture_output=True, text=True,
    ).stdout
    funcs, cur = [], None
    for line in asm.split("\n"):
        m = re.match(r"^([0-9a-f]+) <(.*)>:$", line)
        if m:
            cur = (m.group(2), []) if pattern in m.group(2) else None
            if cur:
                funcs.append(cur)
            continue
        m = re.match(r"^\s+([0-9a-f]+):\s+(\S+)\s*(.*)$", line)
        if m and cur:
            cur[1].append((int(m.group(1), 16), m.group(2), m.group(3)))
    for name, ins in funcs:
        start = ins[0][0] if ins else 0
        for addr, mnemonic, ops in ins:
            m = re.match(r"([0-9a-f]+)", ops) if mnemonic.startswith("j") else None
            if not m or not start <= int(m.group(1), 16) < addr:
                continue
            target = int(m.group(1), 16)
            body = [x for x in ins if target <= x[0] <= addr]
            if len(body) < 20:
                continue
            mix = collections.Counter()
            for _, mn, op in body:
                kind = "[stack]" if "rsp" in op or "rbp" in op else "[mem]" if "(" in op else ""
                mix[mn + kind] += 1
            print(f"{name} loop {target:x}-{addr:x}: {len(body)} instructions")
            for k, v in mix.most_common(12):
                print(f"    {v:4} {k}")


if __name__ == "__main__":
    main()
