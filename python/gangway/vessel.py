"""Vessel files: RAO tables from WAMIT, from Capytaine or from arrays, in the project's
conventions (docs/vessels.md): V with x to the bow, y to port, z up; headings the direction the
waves travel towards, from x towards y; RAOs per unit wave amplitude, their phase a lead on the
elevation at the reference point O.

Every vessel written here is checked as a vessel file is when it is read (`VesselError` with
what and where), and is written whole: the TOML file and its CSV table beside it.
"""

from __future__ import annotations

import json
import os
from typing import Any, Optional, Sequence, Union

import numpy as np

from . import _native

PathLike = Union[str, os.PathLike]

DEGREES_OF_FREEDOM = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def show(path: PathLike) -> dict:
    """What the vessel file at `path` holds: name, description, source, reference point (m),
    water depth, heading symmetry, frequencies (rad/s) and headings (degrees, towards)."""
    return json.loads(_native.show_vessel(os.fspath(path)))


def import_wamit(
    file: PathLike,
    out: PathLike,
    ulen: float,
    name: str,
    reference_point: Sequence[float] = (0.0, 0.0, 0.0),
    port_starboard_symmetric: bool = False,
    water_depth: Optional[float] = None,
) -> dict:
    """Imports a WAMIT `.4` file (motion RAOs) into the vessel file `out`, as
    `gangway vessel import-wamit` does; `ulen` is the run's length scale (m), `water_depth`
    None for deep water. An existing `out` (and its `.csv` table) is replaced only when an
    earlier import wrote it, and never the file read; otherwise `VesselError` says why and
    nothing is written. Returns `show(out)`."""
    point = [float(x) for x in reference_point]
    _native.import_wamit(os.fspath(file), os.fspath(out), float(ulen), name, point, port_starboard_symmetric, water_depth)
    return show(out)


def from_arrays(
    out: PathLike,
    name: str,
    omega: Any,
    heading_deg: Any,
    raos: Any,
    description: str = "",
    source: str = "",
    reference_point: Sequence[float] = (0.0, 0.0, 0.0),
    water_depth: Optional[float] = None,
    heading_symmetry: str = "none",
) -> dict:
    """Writes the vessel file `out` from RAOs already in the project's conventions.

    `omega` (rad/s, increasing) and `heading_deg` (degrees, towards) are 1-D; `raos` is complex
    with shape (len(omega), len(heading_deg), 6), the degrees of freedom in the order surge,
    sway, heave (m/m), roll, pitch, yaw (rad/m). `heading_symmetry="port-starboard"` for a hull
    symmetric about its centre plane given over 0°–180°. An existing `out` (and its `.csv`
    table) is replaced only when this package or the command line wrote it. Returns `show(out)`.
    """
    if os.path.splitext(os.fspath(out))[1].lower() == ".csv":
        raise _native.VesselError(f"{os.fspath(out)}: the vessel file is the TOML file; its RAO table is written beside it with the extension .csv")
    omega = np.asarray(omega, dtype=np.float64)
    heading_deg = np.asarray(heading_deg, dtype=np.float64)
    raos = np.asarray(raos, dtype=np.complex128)
    expected = (omega.size, heading_deg.size, len(DEGREES_OF_FREEDOM))
    if omega.ndim != 1 or heading_deg.ndim != 1 or raos.shape != expected:
        raise _native.VesselError(f"{name}: raos has shape {raos.shape} where omega and heading_deg give {expected} (frequency, heading, degree of freedom)")
    header = ["omega", "heading_deg"] + [f"{dof}_{part}" for dof in DEGREES_OF_FREEDOM for part in ("re", "im")]
    lines = [",".join(header)]
    # A block of rows per heading, frequencies increasing in each (docs/vessels.md).
    for j, heading in enumerate(heading_deg):
        for i, w in enumerate(omega):
            values = [float(w), float(heading)]
            for k in range(len(DEGREES_OF_FREEDOM)):
                values += [float(raos[i, j, k].real), float(raos[i, j, k].imag)]
            lines.append(",".join(repr(v) for v in values))
    table = "\n".join(lines) + "\n"
    point = [float(x) for x in reference_point]
    _native.vessel_from_table(os.fspath(out), name, description, source, point, table, heading_symmetry, water_depth, f"{name} (RAO table)")
    return show(out)


def from_capytaine(
    rao: Any,
    out: PathLike,
    name: str,
    description: str = "",
    source: Optional[str] = None,
    reference_point: Sequence[float] = (0.0, 0.0, 0.0),
    water_depth: Optional[float] = None,
    heading_symmetry: str = "none",
) -> dict:
    """Writes the vessel file `out` from Capytaine's motion RAOs.

    `rao` is what `capytaine.post_pro.rao(dataset, ...)` returns (an xarray DataArray over
    `omega`, `wave_direction` in radians and `radiating_dof` Surge … Yaw, with its rotation
    centre and phase reference at the hull coordinates' origin), or a dataset holding it as
    `rao`. The conversion (docs/vessels.md): Capytaine writes x(t) = Re(X·e^{-iωt}), a phase
    lag, so the project's RAO is H = conj(X); the axes and the wave direction (towards, from x to
    y) are the same; headings are rounded to 1e-9° (radians to degrees). Returns `show(out)`.
    """
    if hasattr(rao, "data_vars") and "rao" in rao.data_vars:
        rao = rao["rao"]
    degrees_of_freedom = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]
    missing = [d for d in degrees_of_freedom if d not in list(rao.coords["radiating_dof"].values)]
    if missing:
        raise _native.VesselError(f"{name}: the Capytaine RAOs lack the degrees of freedom {', '.join(missing)}")
    rao = rao.sortby("omega").sortby("wave_direction").transpose("omega", "wave_direction", "radiating_dof").sel(radiating_dof=degrees_of_freedom)
    omega = np.asarray(rao.coords["omega"].values, dtype=np.float64)
    heading_deg = np.round(np.degrees(np.asarray(rao.coords["wave_direction"].values, dtype=np.float64)), 9)
    raos = np.conj(np.asarray(rao.values, dtype=np.complex128))
    if source is None:
        source = "Capytaine RAOs, converted by gangway.vessel.from_capytaine (H = conj(X))"
    return from_arrays(out, name, omega, heading_deg, raos, description, source, reference_point, water_depth, heading_symmetry)
