"""Actuator forces of motion-compensated offshore gangways (walk-to-work systems), from Python.

The package is the `gangway` command line's engine: the same solver, scenario runs, operability
studies and duty, compiled from the same Rust crate, so a number here equals the command line's
to the bit. Arrays go in and out as numpy arrays (pandas DataFrames when pandas is installed)
without any Python work per row, and long calls release the GIL.

    import gangway
    machine = gangway.Machine()                       # the default machine (docs/model.md)
    forces = machine.solve({"gamma": [0.0, 0.1], "alpha": [0.0, 0.0], "l5": [2.2, 2.2]})
    run = gangway.run("models/scenarios/transfer.toml")
    study = gangway.operability("models/studies/north-atlantic.toml", out="study")
    study = gangway.operability("models/studies/north-atlantic.toml", out="study", client=client)

`client` is a `distributed.Client`: the study's cells run as Dask tasks on its workers (a
`LocalCluster`, a scheduler at `tcp://host:8786`, or a batch system through dask-jobqueue), and
the outputs written are those of the command line, to the byte.

Units are SI throughout (m, rad, s, kg, N, N·m); docs/model.md names every column.
"""

from ._native import (
    DutyError,
    GangwayError,
    OperabilityError,
    ParameterError,
    ScenarioError,
    StatesError,
    StudyError,
    VesselError,
    __version__,
)
from ._machine import Machine, Parameters
from ._runs import RunResult, duty, run
from ._study import FailedCell, StudyOutput, evaluate_cell, operability
from . import vessel

__all__ = [
    "DutyError",
    "FailedCell",
    "GangwayError",
    "Machine",
    "OperabilityError",
    "ParameterError",
    "Parameters",
    "RunResult",
    "ScenarioError",
    "StatesError",
    "StudyError",
    "StudyOutput",
    "VesselError",
    "__version__",
    "duty",
    "evaluate_cell",
    "operability",
    "run",
    "vessel",
]
