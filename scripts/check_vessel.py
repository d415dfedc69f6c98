#!/usr/bin/env python3
"""Physical checks of a vessel file's RAO table (docs/vessels.md), standard library only.

    python3 scripts/check_vessel.py [models/vessels/barge-60m.toml]

Reads the vessel's TOML file and its CSV table and checks:
- the table: the header, finite numbers, omega > 0, every (omega, heading) pair of the grid
  exactly once, headings 0..180 deg (both included) for heading_symmetry = "port-starboard";
- the long-wave limits at the table's lowest frequency, which a freely floating hull approaches
  in this project's conventions as omega -> 0: heave -> 1∠0° (at every heading), head seas
  (180°) pitch -> k∠-90°, following seas (0°) pitch -> k∠+90°, beam seas (90°) roll -> k∠-90°,
  with k the wave number (omega^2/g in deep water);
- port-starboard symmetry: in head and following seas (0°, 180°) sway, roll and yaw vanish,
  to round-off relative to surge and heave (for sway) and pitch (for roll and yaw).
It prints a table of the errors and exits with status 1 if a check fails. The long-wave limit is
reached only as omega -> 0, so the tolerances (LONG_WAVE_AMPLITUDE, LONG_WAVE_PHASE_DEG) are for
a lowest frequency of about 0.1 rad/s; the printed errors say how close the table gets.
Python 3.11 or newer (tomllib).
"""

import cmath
import csv
import math
import sys
import tomllib
from pathlib import Path

G = 9.81
DOFS = ["surge", "sway", "heave", "roll", "pitch", "yaw"]
COLUMNS = ["omega", "heading_deg"] + [f"{d}_{p}" for d in DOFS for p in ("re", "im")]
LONG_WAVE_AMPLITUDE = 0.02   # relative error of |H| (or |H|/k) at the lowest frequency
LONG_WAVE_PHASE_DEG = 2.0    # error of arg H at the lowest frequency, degrees
SYMMETRY = 1e-9              # antisymmetric dofs at 0 and 180 deg, relative to the others


def wave_number(omega, depth):
    """Deep water k = omega^2/g; finite depth omega^2 = g k tanh(k d) by Newton's method."""
    k = omega * omega / G
    if depth is None:
        return k
    k = max(k, omega / math.sqrt(G * depth))
    for _ in range(100):
        f = G * k * math.tanh(k * depth) - omega * omega
        df = G * math.tanh(k * depth) + G * k * depth / math.cosh(k * depth) ** 2
        step = f / df
        k -= step
        if abs(step) < 1e-15 * k:
            break
    return k


def load(toml_path):
    with open(toml_path, "rb") as f:
        vessel = tomllib.load(f)
    table = Path(toml_path).parent / vessel["rao_table"]
    depth = vessel.get("water_depth", "infinite")
    depth = None if depth == "infinite" else float(depth)
    rows = {}
    errors = []
    with open(table, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        if header != COLUMNS:
            errors.append(f"{table}: header {header} is not {COLUMNS}")
            return vessel, depth, rows, errors
        for line, fields in enumerate(reader, start=2):
            values = [float(v) for v in fields]
            if len(values) != len(COLUMNS) or not all(math.isfinite(v) for v in values):
                errors.append(f"{table}:{line}: not {len(COLUMNS)} finite numbers")
                continue
            omega, heading = values[0], values[1]
            if omega <= 0:
                errors.append(f"{table}:{line}: omega {omega} is not positive")
            if (omega, heading) in rows:
                errors.append(f"{table}:{line}: ({omega}, {heading}) given twice")
            rows[(omega, heading)] = [complex(values[2 + 2 * i], values[3 + 2 * i])
                                      for i in range(len(DOFS))]
    omegas = sorted({o for o, _ in rows})
    headings = sorted({h for _, h in rows})
    missing = [(o, h) for o in omegas for h in headings if (o, h) not in rows]
    if missing:
        errors.append(f"{table}: {len(missing)} grid nodes missing, e.g. {missing[0]}")
    if vessel.get("heading_symmetry") == "port-starboard":
        if headings[0] != 0.0 or headings[-1] != 180.0:
            errors.append(f"{table}: port-starboard headings must run from 0 to 180 deg, "
                          f"found {headings[0]} to {headings[-1]}")
    return vessel, depth, rows, errors


def main():
    toml_path = sys.argv[1] if len(sys.argv) > 1 else str(
        Path(__file__).resolve().parent.parent / "models" / "vessels" / "barge-60m.toml")
    vessel, depth, rows, errors = load(toml_path)
    for e in errors:
        print("FAIL", e)
    if not rows:
        return 1
    omegas = sorted({o for o, _ in rows})
    headings = sorted({h for _, h in rows})
    w0 = omegas[0]
    k0 = wave_number(w0, depth)
    print(f"{vessel['name']}: {len(omegas)} frequencies {omegas[0]:g}..{omegas[-1]:g} rad/s, "
          f"{len(headings)} headings {headings[0]:g}..{headings[-1]:g} deg; lowest omega "
          f"{w0:g} rad/s, k = {k0:.6g} rad/m")
    failed = bool(errors)

    print()
    print("Long-wave limits at the lowest frequency (|H| for heave, |H|/k for rotations)")
    print(f"{'check':<26}{'expected':>12}{'got':>22}{'amp err':>11}{'phase err':>11}  result")
    checks = [(f"heave, {h:g} deg", h, "heave", 1.0, 0.0) for h in headings]
    checks += [("pitch, head seas 180 deg", 180.0, "pitch", k0, -90.0),
               ("pitch, following 0 deg", 0.0, "pitch", k0, 90.0),
               ("roll, beam seas 90 deg", 90.0, "roll", k0, -90.0)]
    for label, heading, dof, scale, phase in checks:
        if (w0, heading) not in rows:
            print(f"{label:<26} heading {heading:g} deg not in the table  FAIL")
            failed = True
            continue
        h = rows[(w0, heading)][DOFS.index(dof)]
        amplitude = abs(h) / scale
        got_phase = math.degrees(cmath.phase(h))
        amp_err = amplitude - 1.0
        phase_err = (got_phase - phase + 180.0) % 360.0 - 180.0
        ok = abs(amp_err) <= LONG_WAVE_AMPLITUDE and abs(phase_err) <= LONG_WAVE_PHASE_DEG
        failed |= not ok
        unit = "" if dof == "heave" else "k"
        print(f"{label:<26}{'1' + unit + f'∠{phase:+.0f}°':>12}"
              f"{f'{amplitude:.5f}{unit}∠{got_phase:+.3f}°':>22}"
              f"{100 * amp_err:>+10.3f}%{phase_err:>+10.3f}°  {'ok' if ok else 'FAIL'}")

    print()
    print("Port-starboard symmetry: largest |dof| over the frequencies, relative to the others")
    print(f"{'heading':<10}{'sway/(surge,heave)':>20}{'roll/pitch':>14}{'yaw/pitch':>14}  result")
    for heading in (0.0, 180.0):
        if heading not in headings:
            continue
        column = [rows[(o, heading)] for o in omegas]
        translation = max(max(abs(r[0]), abs(r[2])) for r in column)
        pitch = max(abs(r[4]) for r in column)
        ratios = [max(abs(r[1]) for r in column) / translation,
                  max(abs(r[3]) for r in column) / pitch,
                  max(abs(r[5]) for r in column) / pitch]
        ok = all(r <= SYMMETRY for r in ratios)
        failed |= not ok
        print(f"{heading:<10g}{ratios[0]:>20.2e}{ratios[1]:>14.2e}{ratios[2]:>14.2e}  "
              f"{'ok' if ok else 'FAIL'}")

    print()
    print("FAILED" if failed else "all checks passed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
