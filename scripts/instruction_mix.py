#!/usr/bin/env python3
"""The instructions a state of the solve executes, by kind: arithmetic, loads, stores, copies.

    cargo build --release --example solve_instructions
    python3 scripts/instruction_mix.py MODE [N] [--by-function] [--binary PATH]

Runs `examples/solve_instructions MODE 0` and `MODE N` (N = 8192 unless given) under valgrind's
callgrind with `--dump-instr=yes`, which counts every instruction address executed; reads each
address's mnemonic and operands from `objdump -d` of the binary and libraries it ran in; and
prints, per state, the difference of the two runs divided by N, grouped:

- f64 arithmetic, packed (SSE2's `addpd`, AVX's `vaddpd` ...: two, four or eight lanes at a time)
  and scalar (`addsd` ...): add, subtract, multiply, divide, square root, minimum, maximum;
- fused multiply-adds (Rust fuses nothing it is not asked to: the project asks only for the
  exact error products of its arc tangent and arc sine, on a build with them, and the C
  library chooses them at run time);
- loads, stores and register copies of floating-point registers (`movapd`, `movups`, `movsd`
  ...), told apart by whether an operand is in memory and on which side;
- other floating-point moves and shuffles, logic, compares and conversions; integer moves;
  branches and calls; integer arithmetic, compares and the rest.

Why: a processor issues a few instructions a cycle and has a fixed number of floating-point
ports, so the arithmetic's count bounds a batch's time from below whatever the schedule, and
the count of everything else says how far a build is from that bound. See the README's "Batched
evaluation". Needs valgrind and binutils' objdump; Python 3 standard library only.
"""

import argparse
import collections
import re
import subprocess
import sys
from pathlib import Path

DEFAULT_BINARY = Path(__file__).resolve().parent.parent / "target" / "release" / "examples" / "solve_instructions"

# The groups, in the order they are printed.
GROUPS = [
    "f64 arithmetic, packed",
    "f64 arithmetic, scalar",
    "fused multiply-add",
    "f64 loads",
    "f64 stores",
    "f64 register copies",
    "f64 other moves and shuffles",
    "f64 logic, compares, conversions",
    "integer moves",
    "branches and calls",
    "integer arithmetic, compares and the rest",
]

ARITHMETIC = re.compile(r"^v?(add|sub|mul|div|sqrt|min|max)(p|s)d$")
FUSED = re.compile(r"^v?fn?m(add|sub)")
FULL_MOVE = re.compile(r"^v?(movap[sd]|movup[sd]|movsd|movdq[au](8|16|32|64)?)$")
OTHER_MOVE = re.compile(r"^v?(movq|movd|movhp[sd]|movlp[sd]|movddup|unpck|shufp|perm|blend|broadcast|insert|extract|pshuf|punpck)")
FLOAT_LOGIC = re.compile(r"^v?(x?orp[sd]|andn?p[sd]|cmp[a-z]*[ps]d|u?comis[sd]|cvt|round|movmskp)")


def group_of(mnemonic, operands):
    """The group of one instruction, from objdump's AT&T mnemonic and operand text."""
    m = mnemonic.lower()
    arithmetic = ARITHMETIC.match(m)
    if arithmetic:
        return "f64 arithmetic, packed" if arithmetic.group(2) == "p" else "f64 arithmetic, scalar"
    if FUSED.match(m):
        return "fused multiply-add"
    if FULL_MOVE.match(m):
        # AT&T order: source first, destination last; a memory operand has parentheses.
        if "(" not in operands:
            return "f64 register copies"
        return "f64 loads" if operands.index("(") < operands.index(",") else "f64 stores"
    if OTHER_MOVE.match(m):
        return "f64 other moves and shuffles"
    if FLOAT_LOGIC.match(m):
        return "f64 logic, compares, conversions"
    if m.startswith(("call", "ret", "j")):
        return "branches and calls"
    if m.startswith(("mov", "lea", "push", "pop")):
        return "integer moves"
    return "integer arithmetic, compares and the rest"


def _named(line, key, names):
    """The object or function a `key=(id) name` line names, remembering its name by its id
    (callgrind writes a name once, then its id alone)."""
    match = re.match(key + r"=\((\d+)\)(?: (.*))?$", line)
    if match is None:
        raise ValueError(f"unreadable callgrind line: {line!r}")
    if match.group(2) is not None:
        names[match.group(1)] = match.group(2)
    return names[match.group(1)]


def _address(text, last):
    """An instruction address of a cost line: absolute (`0x…`), relative to the last (`+n`,
    `-n`, in decimal or hexadecimal) or the same (`*`)."""
    if text == "*":
        return last
    if text[0] in "+-":
        step = int(text[1:], 16) if text[1:].startswith("0x") else int(text[1:])
        return last + step if text[0] == "+" else last - step
    return int(text, 16)


def self_costs(lines):
    """Instructions executed at each (object, function, address) of a callgrind profile written
    with `--dump-instr=yes` (positions `instr line`, event `Ir`), calls' inclusive costs left
    out."""
    objects, functions = {}, {}
    obj = function = None
    address = 0
    call_cost_next = False
    costs = collections.Counter()
    for line in lines:
        line = line.rstrip("\n")
        if line.startswith("positions:") and line.split()[1:] != ["instr", "line"]:
            raise ValueError(f"profile positions are {line!r}, not 'instr line': run callgrind with --dump-instr=yes")
        if line.startswith("ob="):
            obj = _named(line, "ob", objects)
        elif line.startswith("cob="):
            _named(line, "cob", objects)
        elif line.startswith("fn="):
            function = _named(line, "fn", functions)
        elif line.startswith(("cfn=", "cfi=", "cfl=")):
            if line.startswith("cfn="):
                _named(line, "cfn", functions)
        elif line.startswith("calls="):
            call_cost_next = True
        elif line and (line[0] in "+-*" or line.startswith("0x")):
            fields = line.split()
            address = _address(fields[0], address)
            if call_cost_next:
                call_cost_next = False  # the call's inclusive cost, counted where it was spent
            elif len(fields) >= 3:
                costs[(obj, function, address)] += int(fields[2])
    return costs


def instructions(path):
    """Each address's (mnemonic, operands) in `objdump -d` of the object at `path`; none for an
    object callgrind could not name (`???`), whose instructions count with the rest."""
    if not Path(path).is_file():
        return {}
    text = subprocess.run(["objdump", "-d", "--no-show-raw-insn", path], capture_output=True, text=True, check=True).stdout
    table = {}
    for line in text.splitlines():
        match = re.match(r"\s*([0-9a-f]+):\s+(\S+)\s*(.*)$", line)
        if match:
            table[int(match.group(1), 16)] = (match.group(2), match.group(3))
    return table


def profile(binary, mode, n):
    """The self costs of `binary mode n` under callgrind."""
    out = Path(f"/tmp/instruction-mix-{mode}-{n}.callgrind")
    subprocess.run(
        ["valgrind", "--tool=callgrind", "--dump-instr=yes", f"--callgrind-out-file={out}", str(binary), mode, str(n)],
        check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    with open(out) as f:
        return self_costs(f)


def per_state(base, full, n, by_function):
    """(group or (function, group)) → instructions a state: `full` less `base`, over `n`."""
    tables = {}
    totals = collections.Counter()
    for costs, sign in ((full, 1), (base, -1)):
        for (obj, function, address), count in costs.items():
            if obj not in tables:
                tables[obj] = instructions(obj)
            mnemonic, operands = tables[obj].get(address, ("?", ""))
            group = group_of(mnemonic, operands)
            totals[(function, group) if by_function else group] += sign * count
    return {key: count / n for key, count in totals.items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("mode", help="a mode of examples/solve_instructions: solve, solve-batch, inverse-dynamics-lanes ...")
    parser.add_argument("n", nargs="?", type=int, default=8192, help="states of the counted run (default 8192)")
    parser.add_argument("--by-function", action="store_true", help="also the twenty functions that execute most")
    parser.add_argument("--binary", type=Path, default=DEFAULT_BINARY)
    arguments = parser.parse_args()
    if arguments.n <= 0:
        sys.exit(f"N must be a positive number of states, not {arguments.n}")
    if not arguments.binary.is_file():
        sys.exit(f"{arguments.binary} not found: run `cargo build --release --example solve_instructions` first")
    base, full = profile(arguments.binary, arguments.mode, 0), profile(arguments.binary, arguments.mode, arguments.n)
    mix = per_state(base, full, arguments.n, by_function=False)
    print(f"{arguments.mode}: {sum(mix.values()):.0f} instructions a state")
    for group in GROUPS:
        print(f"  {mix.get(group, 0.0):8.0f}  {group}")
    if arguments.by_function:
        rows = collections.defaultdict(dict)
        for (function, group), count in per_state(base, full, arguments.n, by_function=True).items():
            rows[function][group] = count
        print("\n   total  packed   loads  stores  copies  function")
        ranked = sorted(rows.items(), key=lambda row: -sum(row[1].values()))[:20]
        for function, groups in ranked:
            columns = [sum(groups.values())] + [groups.get(g, 0.0) for g in ("f64 arithmetic, packed", "f64 loads", "f64 stores", "f64 register copies")]
            print("".join(f"{c:8.0f}" for c in columns) + f"  {function[:100]}")


if __name__ == "__main__":
    main()
