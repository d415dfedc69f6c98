"""Shared fixtures: the repository, the command line to compare with, and a small study."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPOSITORY = Path(__file__).resolve().parents[2]
MODELS = REPOSITORY / "models"


def cli_path() -> Path:
    """The `gangway` command line built from the same sources (scripts/test builds it)."""
    path = Path(os.environ.get("GANGWAY_CLI", REPOSITORY / "target" / "release" / "gangway"))
    if not path.exists():
        pytest.fail(f"{path}: build the command line first (cargo build --release --bin gangway), or set GANGWAY_CLI")
    return path


def cli(*arguments, check=True):
    """Runs the command line; returns the completed process."""
    done = subprocess.run([str(cli_path()), "--quiet", *map(str, arguments)], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"gangway {' '.join(map(str, arguments))} failed: {done.stderr}")
    return done


def cli_error(*arguments) -> str:
    """The command line's error text (after `error: `) for arguments it must refuse."""
    done = cli(*arguments, check=False)
    assert done.returncode == 1, (done.returncode, done.stderr)
    line = done.stderr.strip()
    assert line.startswith("error: "), line
    return line[len("error: "):]


def without_times(marker):
    """An output's `.gangway-output` without the files' modification times (its third field),
    which differ between two runs of the same files."""
    return [line.split("\t")[:2] for line in marker.read_text().splitlines()]


def same_files(a, b):
    """Both folders hold the same files, byte for byte (their markers: the same files and
    sizes)."""
    names = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    assert names == sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    for name in names:
        if name.name == ".gangway-output":
            assert without_times(a / name) == without_times(b / name), name
        else:
            assert (a / name).read_bytes() == (b / name).read_bytes(), name


SCATTER = "# A small table for the tests (occurrences)\nhs,6.0,8.0\n0.3,5,10\n0.8,5,10\n2.5,1,2\n"

STUDY = """description = "a small study for the Python tests"
vessel = "vessels/barge-60m.toml"
p_base = [20.0, -6.0, 4.0]
platform = "level"
gangway = "track"
load = "full"
landing = [2.3, 0.3, 1.0]
scatter = "scatter.csv"
scatter_periods = "tp"
headings_deg = [165.0, 180.0]
spectrum = "jonswap"
duration = 60.0
time_step = 0.05
seeds = [1, 2]
frequencies = 64
max_tail_energy = 0.1

[limits]
leg_stroke = 1.0
leg_force = 3000.0
leg_speed = 0.5
slew_torque = 2000.0
luff_force = 40000.0
telescope_force = 3000.0
telescope_stroke = 1.0
tip_error = 0.05
"""


@pytest.fixture
def small_study(tmp_path) -> Path:
    """A study of 12 cells (6 bins x 2 headings) over a minute each, on the shipped barge, its
    files beside it (named relative to it, as a study on a cluster names them)."""
    folder = tmp_path / "inputs"
    (folder / "vessels").mkdir(parents=True)
    for name in ("barge-60m.toml", "barge-60m.csv"):
        shutil.copy(MODELS / "vessels" / name, folder / "vessels" / name)
    (folder / "scatter.csv").write_text(SCATTER)
    study = folder / "study.toml"
    study.write_text(STUDY)
    return study
