#!/usr/bin/env python3
"""RAOs of the shipped box barge, computed with Capytaine 3.0.0, written as a vessel file.

What it computes
----------------
A 60 m x 16 m box barge with 4 m draft, freely floating in deep water at zero speed: its
hydrostatics, radiation (added mass, radiation damping) and diffraction (excitation) for a grid of
frequencies and wave headings, the six-degree-of-freedom motion RAOs at the reference point O with
an additional linear roll damping, converted into this project's conventions (docs/vessels.md) and
written as models/vessels/barge-60m.toml with its table models/vessels/barge-60m.csv.
scripts/check_vessel.py then checks the table's long-wave limits and symmetries.

Assumptions (all stated, none measured)
---------------------------------------
- Hull: rectangular box, length L = 60 m (x), beam B = 16 m (y), draft T = 4 m; sharp bilges, no
  bilge keels. Hull coordinates: origin at midship, on the centre plane, on the calm waterline; x
  towards the bow (the box is fore-aft symmetric, so "bow" is +x by definition), y to port, z up.
- Sea water rho = 1025 kg/m^3, g = 9.81 m/s^2 (the project's g), infinite depth.
- Mass = displaced mass, rho*L*B*T = 3 936 000 kg (freely floating, in equilibrium).
- Centre of gravity at (0, 0, +1.0) m: on the centre plane at midship, 1 m above the waterline
  (KG = 5.0 m above the keel). Then GM_T = KB + BM_T - KG = 2 + 5.333 - 5 = 2.333 m and
  GM_L = 2 + 75 - 5 = 72 m.
- Radii of gyration about the centre of gravity: roll 0.35*B = 5.6 m, pitch 0.25*L = 15 m,
  yaw 0.26*L = 15.6 m (rules of thumb for barges); no products of inertia.
- Additional linear roll damping (viscous: eddies at the bilges, friction), which potential flow
  lacks (its roll radiation damping at resonance is about 0.6 % of critical, which would give an
  unrealistically sharp peak): 5 % of critical, B44_add = 0.05 * 2*sqrt(C44*(I44 + A44(w_n))) at
  the undamped roll natural frequency w_n (found by iterating w_n^2 = C44/(I44 + A44(w_n)) on the
  computed added mass), the same at every frequency. No additional damping in any other degree of
  freedom. Linear: the same fraction at every wave height.
- Mesh: the immersed hull in panels of 0.75 m (x) x 0.8 m (y) x 0.667 m (z) (80 x 20 x 6, 2 800
  panels), with a lid on the interior waterplane in 1 600 panels of 0.75 m x 0.8 m for the
  removal of irregular frequencies (the first one of this box is at about 1.72 rad/s; without
  the lid the heave excitation has spurious spikes at 1.75 and 2.4 rad/s). Both meshes are built
  with Capytaine's reflection symmetries across xOz and yOz, which cut the cost about four times.
  The largest panel side (0.8 m) is below a sixth of the shortest wavelength,
  2*pi*g/3.5^2 / 6 = 0.84 m. Against a mesh of 0.5 m panels (120 x 32 x 8 and a 3 840-panel
  lid, 10 112 panels), the RAOs at 0.1, 0.7, 1.0, 1.1, 2.0, 3.0 and 3.5 rad/s differ by at most
  0.9 % of each degree of freedom's largest value (roll in beam seas at resonance: 13.28 against
  13.35 deg/m), and by at most 1.1 % of the value itself wherever it exceeds a tenth of that
  largest value; the natural periods agree to 0.01 s.
- Frequencies: 76 from 0.10 to 3.50 rad/s (periods 63 s to 1.8 s): 0.05 steps in the long-wave
  tail, 0.01 steps across the roll resonance (0.65-0.75 rad/s, over which the beam-seas roll
  phase turns by 106 deg), 0.025 steps across heave and pitch (0.8-1.3 rad/s), 0.05 steps to
  2.0 rad/s and 0.1 steps beyond (heave below 0.02 m/m there). Between two neighbouring
  frequencies the phase of every response above a tenth of its largest value turns by at most
  17 deg (so linear interpolation of the parts loses at most 1.1 % of the amplitude), except yaw
  in nearly head or following seas, below 0.0025 rad/m, at most 46 deg.
  Headings 0 to 180 deg every 15 deg (the hull is symmetric port-starboard).

Conventions: Capytaine's and the conversion (what was read, where)
------------------------------------------------------------------
Sources: the Capytaine repository at tag v3.0.0 (github.com/capytaine/capytaine), and the
installed capytaine 3.0.0 package.
- Time convention: docs/user_manual/conventions.rst, "Time dependency": complex amplitudes are
  x(t) = Re(X e^{-i w t}). The same page says the loads' phase "lags" where WAMIT's "leads".
- Incoming wave: docs/user_manual/conventions.rst, "Incoming potential":
  Phi_0 = -i g/w e^{kz} e^{ik(x cos b + y sin b)}, and capytaine/bem/airy_waves.py,
  airy_waves_free_surface_elevation: eta = i w/g Phi_0(z=0) = e^{ik(x cos b + y sin b)}, i.e. a
  unit amplitude (docs/user_manual/problem_setup.rst says "the wave height is implicitly assumed to
  be 1 m"; the source shows it is the amplitude, and heave -> 1, not 1/2, in long waves confirms
  it) whose crest is at the origin (0, 0, 0) at t = 0 (conventions.rst, section on Hydrostar:
  "in Capytaine, the reference point is (0, 0, 0)").
- Wave direction: docs/user_manual/problem_setup.rst, footnote of the parameter table: 0 rad is a
  wave propagating along x from x = -inf to x = +inf, in radians; with the potential above, b is
  the direction the waves travel towards, measured from x towards y.
- Degrees of freedom and the rotation centre: docs/user_manual/body.rst, "Dofs":
  rigid_body_dofs(rotation_center=...) (default (0, 0, 0)); capytaine/bodies/dofs.py:
  Surge/Sway/Heave are translations along x/y/z, Roll/Pitch/Yaw are RotationDof about x/y/z through
  rotation_center with the motion direction x (point - rotation_center), i.e. right-handed small
  rotations in rad. Here rotation_center = (0, 0, 0) = O.
- The RAO: capytaine/post_pro/rao.py and capytaine/post_pro/impedance.py solve
  [-w^2 (M + A) - i w (B + D) + C] X = F_exc per frequency and heading, M = inertia_matrix,
  C = hydrostatic_stiffness, D = the `dissipation` argument; X per unit wave amplitude, m/m and
  rad/m. docs/changelog.rst, "New in version 3.0": "The RAO used to be computed wrongly with the
  transpose of the actual transfer function" (issue #891, pull request #892); hence the pin to
  capytaine==3.0.0 (scripts/requirements-vessel.txt).
- Hydrostatics: docs/user_manual/hydrostatics.rst (mass defaults to the displaced mass) and
  capytaine/bodies/hydrostatics.py (stiffness of the rotations about rotation_center, with the
  centre of mass). The RAO uses the box's exact stiffness about O, against which Capytaine's
  (the waterplane integrals by the midpoint rule, 0.57 % low in roll on this mesh) is checked,
  and an inertia matrix built here about O instead of Capytaine's uniform-density estimate.
- Symmetric meshes and the lid: docs/user_manual/symmetries.rst, docs/user_manual/body.rst ("Lid
  mesh"), capytaine/meshes/predefined/rectangles.py (mesh_parallelepiped, reflection_symmetry).
Conversion into the project's conventions (docs/vessels.md):
- Axes and heading: the same as the project's (x bow, y port, z up; b towards, from x to y), so
  heading_deg = degrees(b) and the dofs keep their signs: roll about +x (port side up), pitch about
  +y (bow down), yaw about +z.
- Reference point: O is the origin of Capytaine's coordinates, both the rotation centre and the
  phase reference of the incoming wave, so no shift is needed.
- Phase: with Capytaine's X and the elevation at O, eta = Re(e^{-iwt}) = cos(wt), the response is
  Re(X e^{-iwt}) = |X| cos(wt - arg X); the project writes it |H| cos(wt + arg H) (phase lead).
  For a component of phase e, eta = a cos(wt + e) has Capytaine amplitude a e^{-ie} and the
  response is a |X| cos(wt + e - arg X). So H = conj(X): H_re = Re X, H_im = -Im X.

Rerun
-----
    pip install -r scripts/requirements-vessel.txt
    OMP_NUM_THREADS=1 python3 scripts/capytaine_vessel.py     # writes models/vessels/barge-60m.*
    python3 scripts/check_vessel.py models/vessels/barge-60m.toml
(`--out-dir DIR` writes elsewhere.) It took 6 min 19 s and 6 min 51 s in two runs here, on one
core of a two-core machine shared with a compilation (at nice 10, OMP_NUM_THREADS=1), at most
1.2 GB of memory. Both runs wrote byte-identical files: the result is deterministic for a given
installation (one thread keeps the linear algebra's order of summation fixed).
"""

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np
import xarray as xr

import capytaine as cpt
from capytaine.io.xarray import problems_from_dataset
from capytaine.tools.block_circulant_matrices import NestedBlockCirculantMatrix

CAPYTAINE_VERSION = "3.0.0"

NAME = "barge-60m"
LENGTH, BEAM, DRAFT = 60.0, 16.0, 4.0     # m
RHO, G = 1025.0, 9.81                      # kg/m^3, m/s^2
ZG = 1.0                                   # m, centre of gravity above the waterline (KG = 5 m)
RADII = (0.35 * BEAM, 0.25 * LENGTH, 0.26 * LENGTH)  # m, roll, pitch, yaw, about the CoG
ROLL_DAMPING_RATIO = 0.05                  # additional roll damping, fraction of critical
RESOLUTION = (80, 20, 6)                   # panels along x, y, z (hull); lid 80 x 20
HEADINGS_DEG = list(range(0, 181, 15))
DOFS = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]
COLUMNS = ["omega", "heading_deg"] + [
    f"{d.lower()}_{part}" for d in DOFS for part in ("re", "im")]


def frequencies():
    """The frequency grid (rad/s), each value the double nearest its decimal."""
    def steps(start, stop, step):
        n = int(round((stop - start) / step))
        return [round(start + i * step, 3) for i in range(n + 1)]
    grid = (steps(0.10, 0.55, 0.05) + [0.60, 0.62, 0.64] + steps(0.65, 0.75, 0.01)
            + [0.76, 0.78] + steps(0.80, 1.30, 0.025) + steps(1.35, 2.00, 0.05)
            + steps(2.1, 3.5, 0.1))
    grid = sorted(set(grid))
    assert len(grid) == 76, len(grid)
    return grid


def build_body():
    """The immersed box (no deck) and its waterplane lid, with both reflection symmetries."""
    size, center = (LENGTH, BEAM, DRAFT), (0.0, 0.0, -DRAFT / 2)
    hull = cpt.mesh_parallelepiped(size=size, center=center, resolution=RESOLUTION,
                                   missing_sides={"top"}, reflection_symmetry=True,
                                   name="barge hull")
    lid = cpt.mesh_parallelepiped(size=size, center=center, resolution=RESOLUTION,
                                  missing_sides={"bottom", "left", "right", "front", "back"},
                                  reflection_symmetry=True, name="barge lid")
    lid = lid.with_normal_vector_going_down()
    return cpt.FloatingBody(mesh=hull, lid_mesh=lid,
                            dofs=cpt.rigid_body_dofs(rotation_center=(0.0, 0.0, 0.0)),
                            center_of_mass=(0.0, 0.0, ZG), name=NAME)


def inertia_matrix(mass, zg, radii):
    """6x6 rigid-body inertia about O = (0, 0, 0), CoG at (0, 0, zg), dofs in Capytaine's order.

    M = [[m I, -m [r_G]x], [m [r_G]x, I_O]], I_O = I_G + m (|r_G|^2 I - r_G r_G^T)."""
    rx, ry, rz = radii
    m = np.zeros((6, 6))
    m[0:3, 0:3] = mass * np.eye(3)
    m[0, 4] = m[4, 0] = mass * zg        # surge-pitch
    m[1, 3] = m[3, 1] = -mass * zg       # sway-roll
    m[3, 3] = mass * (rx ** 2 + zg ** 2)
    m[4, 4] = mass * (ry ** 2 + zg ** 2)
    m[5, 5] = mass * rz ** 2
    return m


def solve(body, omegas):
    """Radiation and diffraction at every frequency and heading, and the hydrostatics.

    One frequency at a time, emptying between two the cache of the nested-symmetry matrices:
    capytaine/tools/block_circulant_matrices.py (3.0.0) decorates
    NestedBlockCirculantMatrix.to_BlockCirculantMatrix with functools.lru_cache, which keeps
    the expanded influence matrices of up to 128 of them alive (a single fill_dataset over the
    whole grid ran out of 24 GB on this mesh). Emptying the cache changes no result, only the
    memory: at most 1.2 GB here."""
    solver = cpt.BEMSolver()
    cached = NestedBlockCirculantMatrix.to_BlockCirculantMatrix
    results = []
    for omega in omegas:
        test_matrix = xr.Dataset(coords={
            "omega": [omega],
            "wave_direction": [math.radians(h) for h in HEADINGS_DEG],
            "radiating_dof": DOFS,
            "water_depth": np.inf,
            "rho": RHO,
            "g": G,
        })
        problems = problems_from_dataset(test_matrix, body)
        results += solver.solve_all(problems, progress_bar=False)
        cached.cache_clear()
    return cpt.assemble_dataset(results, hydrostatics=True)


def hydrostatic_stiffness(mass):
    """6x6 hydrostatic stiffness of the box about O, exact (mass = displacement, CoG at x = y = 0).

    C33 = rho g A_wp; C44 = rho g (I_wp,x + V z_B) - m g z_G; C55 = rho g (I_wp,y + V z_B) - m g z_G,
    with I_wp,x = L B^3/12, I_wp,y = B L^3/12, z_B = -T/2 (the forms of
    capytaine/bodies/hydrostatics.py about the rotation centre); every coupling vanishes."""
    volume = LENGTH * BEAM * DRAFT
    c = np.zeros((6, 6))
    c[2, 2] = RHO * G * LENGTH * BEAM
    c[3, 3] = RHO * G * (LENGTH * BEAM ** 3 / 12 + volume * (-DRAFT / 2)) - mass * G * ZG
    c[4, 4] = RHO * G * (BEAM * LENGTH ** 3 / 12 + volume * (-DRAFT / 2)) - mass * G * ZG
    return c


def natural_frequency(omegas, added, inertia, stiffness):
    """Undamped natural frequency of one dof: w^2 (I + A(w)) = C, A interpolated linearly."""
    w = math.sqrt(stiffness / (inertia + added[0]))
    for _ in range(100):
        w_next = math.sqrt(stiffness / (inertia + float(np.interp(w, omegas, added))))
        if abs(w_next - w) < 1e-12:
            break
        w = w_next
    return w_next


def motion_raos(omegas, log=print):
    """The barge's motion RAOs at O over `omegas` (rad/s), as Capytaine gives them (X, phase lag):
    a DataArray over omega, wave_direction (rad) and radiating_dof, with what the vessel file's
    header records about them. python/examples/capytaine_operability.py uses it too."""
    body = build_body()
    log(f"{body.mesh.nb_faces} hull and {body.lid_mesh.nb_faces} lid panels, "
        f"{len(omegas)} frequencies x ({len(DOFS)} radiation + {len(HEADINGS_DEG)} "
        "diffraction) problems")
    ds = solve(body, omegas)

    mass = RHO * LENGTH * BEAM * DRAFT
    assert abs(float(ds["disp_mass"].squeeze()) - mass) < 1e-6 * mass
    m = inertia_matrix(mass, ZG, RADII)
    capytaine_stiffness = ds["hydrostatic_stiffness"]
    ds["inertia_matrix"] = body.add_dofs_labels_to_matrix(m)
    c = hydrostatic_stiffness(mass)
    ds["hydrostatic_stiffness"] = body.add_dofs_labels_to_matrix(c)
    # Capytaine's own stiffness integrates x^2 and y^2 over the waterplane at the panels'
    # centres (the midpoint rule), low by A_wp dx^2/12 and A_wp dy^2/12 (0.57 % of C44 on these
    # 0.8 m wide panels); the box's exact stiffness is used, and Capytaine's checked against it.
    dx, dy = LENGTH / RESOLUTION[0], BEAM / RESOLUTION[1]
    midpoint = np.diag([0, 0, 0, dy ** 2, dx ** 2, 0]) * RHO * G * LENGTH * BEAM / 12
    c_capytaine = capytaine_stiffness.sel(influenced_dof=DOFS, radiating_dof=DOFS).values
    assert np.allclose(c_capytaine, c - midpoint, rtol=1e-9, atol=1e-9 * c.max()), \
        (c_capytaine, c - midpoint)

    def added(i):
        return ds["added_mass"].sel(influenced_dof=DOFS[i], radiating_dof=DOFS[i]).values

    def damping(i):
        return ds["radiation_damping"].sel(influenced_dof=DOFS[i], radiating_dof=DOFS[i]).values

    natural = {DOFS[i]: natural_frequency(omegas, added(i), m[i, i], c[i, i]) for i in (2, 3, 4)}
    w_roll = natural["Roll"]
    i44_total = m[3, 3] + float(np.interp(w_roll, omegas, added(3)))
    critical = 2.0 * math.sqrt(c[3, 3] * i44_total)
    radiation_ratio = float(np.interp(w_roll, omegas, damping(3))) / critical
    dissipation = np.zeros((6, 6))
    dissipation[3, 3] = ROLL_DAMPING_RATIO * critical

    x = cpt.post_pro.rao(ds, dissipation=body.add_dofs_labels_to_matrix(dissipation))
    x = x.transpose("omega", "wave_direction", "radiating_dof").sel(radiating_dof=DOFS)
    return x, {"mass": mass, "stiffness": c, "natural": natural, "radiation_ratio": radiation_ratio,
               "dissipation": dissipation}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out-dir", type=Path,
                        default=Path(__file__).resolve().parent.parent / "models" / "vessels")
    args = parser.parse_args()
    if cpt.__version__ != CAPYTAINE_VERSION:
        sys.exit(f"capytaine {CAPYTAINE_VERSION} is required (found {cpt.__version__}): "
                 "pip install -r scripts/requirements-vessel.txt")
    cpt.set_logging("WARNING")
    started = time.monotonic()

    omegas = frequencies()
    x, facts = motion_raos(omegas, log=lambda line: print(line, flush=True))
    solved = time.monotonic()
    mass, c, natural = facts["mass"], facts["stiffness"], facts["natural"]
    radiation_ratio, dissipation = facts["radiation_ratio"], facts["dissipation"]
    h = np.conj(x.values)  # the project's H (phase lead) from Capytaine's X (e^{-iwt})
    assert np.all(np.isfinite(h))

    args.out_dir.mkdir(parents=True, exist_ok=True)
    csv_path = args.out_dir / f"{NAME}.csv"
    with open(csv_path, "w", newline="\n") as f:
        f.write(",".join(COLUMNS) + "\n")
        # A block of rows per heading, frequencies increasing in each (docs/vessels.md).
        for j, heading in enumerate(HEADINGS_DEG):
            for i, omega in enumerate(omegas):
                values = [float(omega), float(heading)]
                for k in range(len(DOFS)):
                    values += [float(h[i, j, k].real), float(h[i, j, k].imag)]
                f.write(",".join(repr(v) for v in values) + "\n")

    periods = {d: 2 * math.pi / w for d, w in natural.items()}
    toml_path = args.out_dir / f"{NAME}.toml"
    toml_path.write_text(f"""\
# Written by scripts/capytaine_vessel.py (its header says how it was computed and how to rerun
# it); docs/vessels.md describes the format and the conventions.
#
# Hull: box, L x B x T = {LENGTH:g} m x {BEAM:g} m x {DRAFT:g} m, freely floating, deep water,
# rho = {RHO:g} kg/m^3, g = {G:g} m/s^2, zero speed.
# Mass = displaced mass = {mass:.6g} kg; centre of gravity (0, 0, {ZG:+g}) m (KG = {DRAFT + ZG:g} m),
# GM_T = {c[3, 3] / (RHO * G * LENGTH * BEAM * DRAFT):.3f} m, GM_L = {c[4, 4] / (RHO * G * LENGTH * BEAM * DRAFT):.2f} m.
# Radii of gyration about the CoG (assumed): roll {RADII[0]:g} m, pitch {RADII[1]:g} m, yaw {RADII[2]:g} m.
# Undamped natural periods (with the added mass at that period): heave {periods['Heave']:.2f} s,
# roll {periods['Roll']:.2f} s, pitch {periods['Pitch']:.2f} s.
# Roll damping: potential flow {100 * radiation_ratio:.2f} % of critical at the roll natural period, plus a
# linear {100 * ROLL_DAMPING_RATIO:g} % of critical (B44 = {dissipation[3, 3]:.6g} N m s/rad), assumed.
# Table: {len(omegas)} frequencies from {omegas[0]:g} to {omegas[-1]:g} rad/s, headings 0 to 180 deg every 15 deg.
name = "{NAME}"
description = "A {LENGTH:g} m × {BEAM:g} m × {DRAFT:g} m draft box barge"
source = "Capytaine {CAPYTAINE_VERSION}, scripts/capytaine_vessel.py (see the script's header to rerun)"
conventions = "gangway-1"
reference_point = [0.0, 0.0, 0.0]  # m: midship, centre plane, calm waterline (hull coordinates)
water_depth = "infinite"
heading_symmetry = "port-starboard"
rao_table = "{NAME}.csv"
""", encoding="utf-8")

    done = time.monotonic()
    print(f"wrote {toml_path} and {csv_path}")
    print(f"natural periods: heave {periods['Heave']:.2f} s, roll {periods['Roll']:.2f} s, "
          f"pitch {periods['Pitch']:.2f} s; roll radiation damping "
          f"{100 * radiation_ratio:.2f} % of critical, added {100 * ROLL_DAMPING_RATIO:g} %")
    print(f"BEM {solved - started:.0f} s, total {done - started:.0f} s")


if __name__ == "__main__":
    main()
