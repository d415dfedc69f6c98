"""Scenario runs and the duty of a series, each as its command does it."""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Sequence, Union

from . import _native
from ._tables import read_numbers, states_columns
from ._toml_text import toml_text

PathLike = Union[str, os.PathLike]


@dataclass
class RunResult:
    """What a scenario run gave.

    `summary` is `summary.json` (peaks, statistics, duty, tip error per scheme); `timeseries`
    the scenario's own scheme's time series (a DataFrame when pandas is installed, otherwise a
    dict of numpy arrays; None with `summary_only`); `directory` where the files are (None when
    the run went to a temporary directory). A sweep's run has no series of its own: `cases`
    holds each value's run by its label (`name=value`).
    """

    summary: Optional[dict]
    timeseries: Any
    directory: Optional[Path]
    cases: Dict[str, "RunResult"] = field(default_factory=dict)


def _read_run(directory: Path, keep: bool, as_frame: Optional[bool]) -> RunResult:
    place = directory if keep else None
    summary_path = directory / "summary.json"
    if summary_path.exists():
        summary = json.loads(summary_path.read_text(encoding="utf-8"))
        series_path = directory / "timeseries.csv"
        series = read_numbers(series_path, as_frame) if series_path.exists() else None
        return RunResult(summary, series, place)
    cases = {case.name: _read_run(case, keep, as_frame) for case in sorted(directory.iterdir()) if case.is_dir()}
    return RunResult(None, None, place, cases)


def run(scenario: Union[PathLike, Mapping[str, Any]], out: Optional[PathLike] = None, summary_only: bool = False, as_frame: Optional[bool] = None) -> RunResult:
    """Runs a scenario as `gangway run` does.

    `scenario` is a scenario file, or a dict of its keys (the TOML file's tables as nested
    dicts; relative paths in it are from the working directory). With `out`, the run's files
    are written there as the command line writes them (a directory that exists must be an
    earlier output of this tool, marked by its `.gangway-output`); without, into a temporary directory removed after it is read. A scenario that
    cannot be run raises `ScenarioError` with the command line's text, and writes nothing.

    The GIL is released while it runs.
    """
    if isinstance(scenario, Mapping):
        arguments = {"text": toml_text(scenario, _native.ScenarioError, "scenario (dict)"), "name": "scenario (dict)"}
    else:
        arguments = {"path": os.fspath(scenario)}
    if out is not None:
        _native.run_scenario(os.fspath(out), summary_only=summary_only, **arguments)
        return _read_run(Path(out), True, as_frame)
    with tempfile.TemporaryDirectory(prefix="gangway-run-") as scratch:
        directory = Path(scratch) / "run"
        _native.run_scenario(os.fspath(directory), summary_only=summary_only, **arguments)
        return _read_run(directory, False, as_frame)


def duty(series: Union[PathLike, Mapping[str, Any]], columns: Union[str, Sequence[str]], out: Optional[PathLike] = None, settings: Optional[PathLike] = None) -> dict:
    """The duty of columns of a series, as `gangway duty` computes it: rainflow cycles,
    damage-equivalent loads, Miner damage with an S–N curve, power and hydraulic flow.

    `series` is a CSV file with a time column `t` (a run's `timeseries.csv`, a measured log), or
    the series itself: a mapping of column name to 1-D values, or a DataFrame (a run's
    `timeseries`), with `t` (s) among them. `columns` are the forces, each `FORCE` or
    `FORCE:SPEED` (e.g. `"F4:l4_d"`); `settings` a duty settings file. With `out`, `duty.json` and
    the range histograms are written there. Returns `duty.json`'s contents. Bad input raises
    `DutyError` (a file's row and line, or a column's row).
    """
    if isinstance(columns, str):
        columns = [columns]
    settings_path = os.fspath(settings) if settings is not None else None
    out_path = os.fspath(out) if out is not None else None
    if hasattr(series, "items"):
        names, buffers = states_columns(series, _native.DutyError, "series")
        return json.loads(_native.duty_of_columns(names, buffers, list(columns), out_path, settings_path))
    if out_path is not None:
        _native.duty_of_series(os.fspath(series), list(columns), out_path, settings_path)
        return json.loads((Path(out_path) / "duty.json").read_text(encoding="utf-8"))
    with tempfile.TemporaryDirectory(prefix="gangway-duty-") as scratch:
        directory = Path(scratch) / "duty"
        _native.duty_of_series(os.fspath(series), list(columns), os.fspath(directory), settings_path)
        return json.loads((directory / "duty.json").read_text(encoding="utf-8"))
