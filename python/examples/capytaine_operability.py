#!/usr/bin/env python3
"""From a hull's hydrodynamics to the gangway's operability, in one script (notebook style).

1. Capytaine solves the shipped 60 m barge's radiation and diffraction, with the repository's
   own script (scripts/capytaine_vessel.py: the mesh, the mass, the roll damping), into motion
   RAOs as an xarray DataArray.
2. gangway.vessel.from_capytaine turns them into a vessel file, in the project's conventions
   (H = conj(X): Capytaine's phase lags, ours leads).
3. The shipped North Atlantic study runs on that vessel (shortened with --duration), in this
   process or, with --dask, on a Dask LocalCluster.
4. matplotlib draws one heading's heat map: each cell's largest utilisation, what binds, and
   the workability.

    pip install -r scripts/requirements-vessel.txt matplotlib   # Capytaine 3.0.0 and friends
    pip install target/wheels/gangway-*.whl                      # or: cd python && maturin develop --release
    python3 python/examples/capytaine_operability.py --out example --quick

--quick solves every third frequency (26 instead of 76); the BEM then takes about two minutes
on one core instead of six.
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

REPOSITORY = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPOSITORY / "scripts"))

import capytaine_vessel as barge  # noqa: E402  (the repository's script, for its hull)
import gangway  # noqa: E402

# %% Options
parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
parser.add_argument("--out", type=Path, default=Path("example"), help="folder for the vessel, the study and the plot")
parser.add_argument("--quick", action="store_true", help="every third frequency only")
parser.add_argument("--duration", type=float, default=1800.0, help="each cell's realisation (s); the shipped study's is 10800")
parser.add_argument("--heading", type=float, default=180.0, help="the heading of the heat map (degrees, towards)")
parser.add_argument("--dask", action="store_true", help="run the cells on a Dask LocalCluster")
args = parser.parse_args()
args.out.mkdir(parents=True, exist_ok=True)

# %% 1. Capytaine: the barge's motion RAOs (xarray, Capytaine's conventions)
started = time.monotonic()
omegas = barge.frequencies()[::3] if args.quick else barge.frequencies()
rao, facts = barge.motion_raos(omegas)
print(f"Capytaine: {rao.sizes['omega']} frequencies x {rao.sizes['wave_direction']} headings in {time.monotonic() - started:.0f} s; "
      f"roll natural period {2 * np.pi / facts['natural']['Roll']:.2f} s")

# %% 2. The vessel file, in the project's conventions
vessel = gangway.vessel.from_capytaine(
    rao, args.out / "barge.toml", name="barge-60m",
    description="A 60 m x 16 m x 4 m draft box barge (python/examples/capytaine_operability.py)",
    heading_symmetry="port-starboard",
)
print(f"vessel: {len(vessel['frequencies'])} frequencies, headings {vessel['headings_deg'][0]}–{vessel['headings_deg'][-1]}°")

# %% 3. The shipped study on this vessel
studies = REPOSITORY / "models" / "studies"
(args.out / "north-atlantic-scatter.csv").write_text((studies / "north-atlantic-scatter.csv").read_text())
text = (studies / "north-atlantic.toml").read_text()
text = text.replace('vessel = "../vessels/barge-60m.toml"', 'vessel = "barge.toml"')
text = text.replace("duration = 10800.0", f"duration = {args.duration!r}")
study = args.out / "study.toml"
study.write_text(text)

client = None
if args.dask:
    from distributed import Client, LocalCluster
    client = Client(LocalCluster(threads_per_worker=1))
started = time.monotonic()
result = gangway.operability(study, out=args.out / "operability", client=client)
print(f"study: {time.monotonic() - started:.1f} s; workability " +
      ", ".join(f"{h}°: {100 * w:.1f} %" for h, w in result.summary["workability"].items() if h != "best"))

# %% 4. One heading's heat map
import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

table = result.table
columns = {name: np.asarray(table[name]) for name in table}
here = columns["heading_deg"] == args.heading
utilisation = np.nanmax(np.column_stack([columns[c][here] for c in columns if c.startswith("utilisation_")]), axis=1)
hs, tp = columns["hs"][here], columns["tp"][here]
figure, axes = plt.subplots(figsize=(8, 5))
points = axes.scatter(tp, hs, c=np.minimum(utilisation, 2.0), cmap="RdYlBu_r", vmin=0.0, vmax=2.0, s=60, marker="s")
axes.scatter(tp[utilisation > 1.0], hs[utilisation > 1.0], facecolors="none", edgecolors="black", s=60, marker="s", linewidths=0.6)
figure.colorbar(points, label="largest utilisation (1 = at a limit; capped at 2)")
axes.set_xlabel("Tp (s)")
axes.set_ylabel("Hs (m)")
axes.set_title(f"Barge from Capytaine, heading {args.heading:g}°: workability {100 * result.summary['workability'][f'{args.heading:g}']:.1f} %")
figure.tight_layout()
figure.savefig(args.out / "heat_map.png", dpi=120)
print(f"wrote {args.out / 'heat_map.png'}")
