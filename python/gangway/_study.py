"""Operability studies: run whole in this process, or cell by cell on a Dask cluster.

On a cluster each cell (machine, heading, Hs, period) is one Dask task. The study's files (the
study, its vessel and RAO table, its scatter table, its machines' parameter files) travel to
the workers once, as their contents; a worker needs only this package. The cells' outcomes come
back as records that hold every number as its bits, and are written here by the same code the
command line writes with, so `operability.csv` and the rest are those of `gangway operability`
to the byte.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
import threading
import uuid
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Tuple, Union

from . import _native
from ._tables import read_cells

PathLike = Union[str, os.PathLike]


@dataclass(frozen=True)
class FailedCell:
    """A cell that kept failing on the cluster after its retries: written as not evaluated with
    this error, the other cells kept. `machine` is its machine's name (None for a study of one
    machine), `heading_deg` the mean wave direction (degrees, towards), `hs` the significant
    wave height (m), `period` the bin's period as the scatter table gives it (s: Tp or Tz)."""

    machine: Optional[str]
    heading_deg: float
    hs: float
    period: float
    error: str


@dataclass
class StudyOutput:
    """What a study gave: `summary` is `summary.json`; `table` is `operability.csv` (a DataFrame
    when pandas is installed, otherwise a dict of columns), or for a study of several machines a
    dict of each machine's by name; `directory` where the files are (None when they went to a
    temporary directory); `failed_cells` the cells that failed on a cluster."""

    summary: dict
    table: Any
    directory: Optional[Path]
    failed_cells: List[FailedCell] = field(default_factory=list)


def _read_output(directory: Path, machines: List[Optional[str]], keep: bool, failed: List[FailedCell], as_frame: Optional[bool]) -> StudyOutput:
    summary = json.loads((directory / "summary.json").read_text(encoding="utf-8"))
    if machines == [None]:
        table = read_cells(directory / "operability.csv", as_frame)
    else:
        table = {name: read_cells(directory / name / "operability.csv", as_frame) for name in machines}
    return StudyOutput(summary, table, directory if keep else None, failed)


def _absolute(path: PathLike) -> str:
    """`path` made absolute as it is written: no link resolved and no `..` folded, so that a
    worker's copies, at the same places under a folder of its own, are found by the same
    relative paths (a link's target read for its contents only)."""
    path = os.fspath(path)
    return path if os.path.isabs(path) else os.path.join(os.getcwd(), path)


class StudyBundle:
    """The contents of every file a study was read from, keyed by each file's absolute path as
    the study names it, a digest of them all, and the version of gangway that planned it. A
    worker writes them under a folder of its own at the same places, so that the study's relative
    paths find them there."""

    def __init__(self, study: PathLike, files: List[str]) -> None:
        self.study = _absolute(study)
        self.version = _native.__version__
        self.files: Dict[str, bytes] = {}
        for name in files:
            with open(name, "rb") as file:
                self.files[_absolute(name)] = file.read()
        digest = hashlib.sha256(self.version.encode())
        for name in sorted(self.files):
            digest.update(name.encode() + b"\0" + hashlib.sha256(self.files[name]).digest())
        self.digest = digest.hexdigest()


_plans: "OrderedDict[Tuple[str, Optional[str]], _native.StudyPlan]" = OrderedDict()
_plans_lock = threading.Lock()
#: Studies a process keeps read at once (each holds its vessel's RAO table).
_PLANS_KEPT = 4


def _plan_of(bundle: StudyBundle, method: Optional[str]) -> "_native.StudyPlan":
    """The study of `bundle`, read once per process from its files, written for the reading under
    a folder of this process and removed once read (the study holds what it read)."""
    key = (bundle.digest, method)
    with _plans_lock:
        plan = _plans.get(key)
        if plan is not None:
            _plans.move_to_end(key)
            return plan
        if bundle.version != _native.__version__:
            raise _native.OperabilityError(f"this worker has gangway {_native.__version__}, the client {bundle.version}: install the client's wheel on every worker")
        root = os.path.realpath(tempfile.mkdtemp(prefix="gangway-study-"))
        try:
            for name, contents in bundle.files.items():
                place = root + name
                os.makedirs(os.path.dirname(place), exist_ok=True)
                with open(place, "wb") as file:
                    file.write(contents)
            plan = _native.StudyPlan(root + bundle.study, method)
            outside = [f for f in plan.input_files() if not os.path.realpath(f).startswith(root + os.sep)]
        finally:
            shutil.rmtree(root, ignore_errors=True)
        if outside:
            raise _native.StudyError(
                f"{bundle.study}: the study reads {outside[0]} from outside the files sent with it; "
                "a study on a cluster names its vessel, scatter table and parameter files by paths relative to it"
            )
        _plans[key] = plan
        while len(_plans) > _PLANS_KEPT:
            _plans.popitem(last=False)
        return plan


def evaluate_cell(bundle: StudyBundle, method: Optional[str], machine: int, cell: int, expected: Tuple[float, float, float]) -> str:
    """One cell of the study of `bundle` simulated on this process (a Dask task): its record.
    `expected` is the cell's (heading, Hs, period) as the client planned it, checked here."""
    plan = _plan_of(bundle, method)
    cells = [c for c in plan.cells() if c[0] == machine and c[1] == cell]
    if not cells or tuple(cells[0][2:5]) != tuple(expected):
        raise _native.OperabilityError(f"cell {cell} of machine {machine}: the worker's study does not have the cell {expected} the client planned")
    return plan.evaluate(machine, cell)


def operability(
    study: PathLike,
    out: Optional[PathLike] = None,
    client: Any = None,
    method: Optional[str] = None,
    threads: Optional[int] = None,
    resume: bool = False,
    retries: int = 2,
    task: Callable[..., str] = evaluate_cell,
    as_frame: Optional[bool] = None,
) -> StudyOutput:
    """Runs an operability study as `gangway operability` does.

    `study` is a study file; `method` (`time-domain` or `spectral`) overrides its own. With
    `out` the outputs are written there (a directory that exists must be an
    earlier output, marked by its `.gangway-output`),
    without into a temporary directory read and removed.

    Without `client` the study runs in this process on `threads` threads (all cores when
    None), `resume` keeping and reusing finished cells as `--resume` does. With `client`, a
    `distributed.Client`, each cell is a Dask task on its workers: a task that fails is retried
    `retries` times by Dask, and a cell that still fails is written as not evaluated with its
    error (in `summary.json`'s `cells.not_evaluated` and in `failed_cells`), the others kept. The
    spectral screening (one linearisation, milliseconds a cell) runs in this process even with a
    client. `task` is what each worker runs for a cell (`evaluate_cell`; a wrapper of it may
    log or time cells). Bad input raises `StudyError` or `OperabilityError` with the command
    line's text, and writes nothing.
    """
    if threads is not None and (not isinstance(threads, int) or threads < 1):
        raise _native.OperabilityError(f"threads {threads!r}: give at least one thread")
    if resume and out is None:
        raise _native.OperabilityError("resume keeps finished cells beside `out`: give out= (a study written to a temporary directory has nothing to resume)")
    if client is None or _spectral(study, method):
        if client is not None and resume:
            raise _native.OperabilityError("resume keeps the time domain's simulated cells: the spectral screening has none to keep")
        return _in_process(study, out, method, threads, resume, as_frame)
    if resume:
        raise _native.OperabilityError("resume with a client: a distributed study's cells are not kept between runs; run it again whole, or run it without a client to resume")
    if threads is not None:
        raise _native.OperabilityError("threads with a client: the cluster's workers decide their threads")
    if out is not None:
        return _distributed(study, Path(out), True, client, method, retries, task, as_frame)
    with tempfile.TemporaryDirectory(prefix="gangway-study-") as scratch:
        return _distributed(study, Path(scratch) / "study", False, client, method, retries, task, as_frame)


def _spectral(study: PathLike, method: Optional[str]) -> bool:
    return (method or _native.StudyPlan(os.fspath(study), None).method) == "spectral"


def _machines(study: PathLike, method: Optional[str]) -> List[Optional[str]]:
    return _native.StudyPlan(os.fspath(study), method).machines


def _in_process(study: PathLike, out: Optional[PathLike], method: Optional[str], threads: Optional[int], resume: bool, as_frame: Optional[bool]) -> StudyOutput:
    if out is not None:
        _native.run_operability(os.fspath(study), os.fspath(out), method, threads, resume)
        return _read_output(Path(out), _machines(study, method), True, [], as_frame)
    with tempfile.TemporaryDirectory(prefix="gangway-study-") as scratch:
        directory = Path(scratch) / "study"
        _native.run_operability(os.fspath(study), os.fspath(directory), method, threads, resume)
        return _read_output(directory, _machines(study, method), False, [], as_frame)


def _distributed(study: PathLike, out: Path, keep: bool, client: Any, method: Optional[str], retries: int, task: Callable[..., str], as_frame: Optional[bool]) -> StudyOutput:
    from distributed import wait

    plan = _native.StudyPlan(os.fspath(study), method)
    plan.check_output(os.fspath(out))
    bundle = StudyBundle(study, plan.input_files())
    # Checked here first, so that a study the workers cannot read fails at once.
    _plan_of(bundle, method)
    [sent] = client.scatter([bundle], broadcast=True, hash=False)
    run = uuid.uuid4().hex[:8]
    cells = plan.cells()
    futures = [
        client.submit(task, sent, method, machine, cell, (heading, hs, period), key=f"gangway-cell-{bundle.digest[:12]}-{run}-{machine}-{cell}", retries=retries, pure=False)
        for (machine, cell, heading, hs, period, _tp, _probability) in cells
    ]
    try:
        wait(futures)
        machines = plan.machines
        records: List[List[str]] = [[] for _ in machines]
        failed: List[FailedCell] = []
        finished = [f for f in futures if f.status == "finished"]
        results = dict(zip((f.key for f in finished), client.gather(finished)))
        for future, (machine, cell, heading, hs, period, _tp, _probability) in zip(futures, cells):
            if future.key in results:
                records[machine].append(results[future.key])
                continue
            if future.status == "error":
                error = future.exception()
                message = f"{type(error).__name__}: {error}"
            else:
                message = f"the task was {future.status}"
            failed.append(FailedCell(machines[machine], heading, hs, period, message))
            reason = f"failed on the cluster (retried up to {retries} times): {message}"
            records[machine].append(json.dumps({"not_evaluated": reason}))
    finally:
        # Nothing left running on the cluster, whether the cells came back or this was interrupted.
        client.cancel(futures)
    plan.write(os.fspath(out), records)
    return _read_output(out, machines, keep, failed, as_frame)
