"""Scenario runs, duty and vessel files from Python: the command line's files byte for byte."""

import json
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

import gangway
from conftest import MODELS, cli, cli_error, same_files

SCENARIO = MODELS / "scenarios" / "transfer.toml"


def test_run_writes_what_the_command_line_writes(tmp_path):
    cli("run", SCENARIO, "--out", tmp_path / "cli")
    result = gangway.run(SCENARIO, out=tmp_path / "python", as_frame=False)
    same_files(tmp_path / "cli", tmp_path / "python")
    assert result.summary == json.loads((tmp_path / "cli" / "summary.json").read_text())
    series = result.timeseries
    assert len(series["t"]) == int(round(result.summary["duration"] / result.summary["time_step"])) + 1
    # The series read back to the bit: the summary's largest F1 is the series' own.
    assert series["F1"].max() == result.summary["forces"]["F1"]["max"]
    assert series["F1"].min() == result.summary["forces"]["F1"]["min"]


def test_run_without_out_leaves_nothing_and_a_dict_runs_as_its_file(tmp_path, monkeypatch):
    if sys.version_info < (3, 11):
        pytest.skip("tomllib reads the scenario into a dict")
    import tomllib
    scratch = lambda: {p.name for p in Path(tempfile.gettempdir()).glob("gangway-run-*")}
    before = scratch()
    alone = gangway.run(SCENARIO, summary_only=True)
    assert alone.directory is None and alone.timeseries is None
    assert scratch() == before
    monkeypatch.chdir(SCENARIO.parent)
    as_dict = gangway.run(tomllib.loads(SCENARIO.read_text()), summary_only=True)
    assert as_dict.summary == alone.summary


def test_a_bad_scenario_has_the_command_line_text(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(SCENARIO.read_text().replace("duration = ", "duration = -", 1))
    with pytest.raises(gangway.ScenarioError) as raised:
        gangway.run(bad, out=tmp_path / "out")
    assert str(raised.value) == cli_error("run", bad, "--out", tmp_path / "out")
    assert not (tmp_path / "out").exists()
    with pytest.raises(gangway.ScenarioError, match="unknown field `wheels`"):
        gangway.run({"wheels": 4})
    with pytest.raises(gangway.ScenarioError, match=r"^scenario \(dict\): `duration` is None"):
        gangway.run({"duration": None})


def test_duty_writes_what_the_command_line_writes(tmp_path):
    run = tmp_path / "run"
    cli("run", SCENARIO, "--out", run)
    series = run / "timeseries.csv"
    cli("duty", series, "--column", "F4:l4_d", "--column", "T1", "--out", tmp_path / "cli")
    result = gangway.duty(series, ["F4:l4_d", "T1"], out=tmp_path / "python")
    same_files(tmp_path / "cli", tmp_path / "python")
    assert result == json.loads((tmp_path / "cli" / "duty.json").read_text())
    # The same series as columns (a run's own time series) gives the same duty.
    timeseries = gangway.run(SCENARIO, as_frame=False).timeseries
    assert gangway.duty(timeseries, ["F4:l4_d", "T1"], out=tmp_path / "columns") == result
    same_files(tmp_path / "cli", tmp_path / "columns")
    timeseries["T1"][7] = float("inf")
    with pytest.raises(gangway.DutyError, match=r"^series: row 8: column `T1`: non-finite value `inf`$"):
        gangway.duty(timeseries, ["T1"])
    timeseries["t"][3] = timeseries["t"][2]
    with pytest.raises(gangway.DutyError, match=r"^series: row 4: column `t`: time .* does not increase"):
        gangway.duty(timeseries, ["F4"])
    with pytest.raises(gangway.DutyError, match="no column `F9`"):
        gangway.duty(timeseries, ["F9"])
    with pytest.raises(gangway.DutyError) as raised:
        gangway.duty(series, ["F9"])
    assert str(raised.value) == cli_error("duty", series, "--column", "F9", "--out", tmp_path / "never")


def test_a_vessel_from_arrays_reads_back_and_runs_as_the_shipped_one(tmp_path):
    shipped = MODELS / "vessels" / "barge-60m.toml"
    info = gangway.vessel.show(shipped)
    table = np.loadtxt(MODELS / "vessels" / "barge-60m.csv", delimiter=",", skiprows=1)
    omega = np.unique(table[:, 0])
    headings = np.unique(table[:, 1])
    raos = np.zeros((omega.size, headings.size, 6), dtype=complex)
    for row in table:
        i, j = np.searchsorted(omega, row[0]), np.searchsorted(headings, row[1])
        raos[i, j] = row[2::2] + 1j * row[3::2]
    written = gangway.vessel.from_arrays(
        tmp_path / "barge-60m.toml", "barge-60m", omega, headings, raos,
        description=info["description"], source=info["source"], heading_symmetry="port-starboard",
    )
    assert written["frequencies"] == info["frequencies"] and written["headings_deg"] == info["headings_deg"]
    # A scenario on the written vessel gives the shipped vessel's numbers.
    scenario = (MODELS / "scenarios" / "sea-state.toml").read_text().replace("../vessels/barge-60m.toml", str(tmp_path / "barge-60m.toml"))
    (tmp_path / "sea.toml").write_text(scenario)
    ours = gangway.run(tmp_path / "sea.toml", summary_only=True).summary
    theirs = gangway.run(MODELS / "scenarios" / "sea-state.toml", summary_only=True).summary
    assert ours["forces"] == theirs["forces"]
    with pytest.raises(gangway.VesselError, match="shape"):
        gangway.vessel.from_arrays(tmp_path / "v.toml", "v", omega, headings, raos[:, :, :5])
    with pytest.raises(gangway.VesselError):
        gangway.vessel.from_arrays(tmp_path / "v.toml", "v", omega[::-1], headings, raos)
    assert not (tmp_path / "v.toml").exists()
    with pytest.raises(gangway.VesselError, match="the vessel file is the TOML file"):
        gangway.vessel.from_arrays(tmp_path / "v.csv", "v", omega, headings, raos, heading_symmetry="port-starboard")
    assert not (tmp_path / "v.csv").exists()


def test_the_wamit_import_writes_what_the_command_line_writes(tmp_path):
    # A WAMIT .4 file of two periods and four headings: heave only, in WAMIT's units.
    lines = []
    for period in (20.0, 10.0):
        for heading in (0.0, 90.0, 180.0, 270.0):
            for dof in range(1, 7):
                value = (1.0, 0.0) if dof == 3 else (1e-6, 0.0)
                lines.append(f"{period:.6E} {heading:.6E} {dof} {abs(complex(*value)):.6E} 0.0 {value[0]:.6E} {value[1]:.6E}")
    source = tmp_path / "hull.4"
    source.write_text("\n".join(lines) + "\n")
    cli("vessel", "import-wamit", source, "--ulen", "1", "--name", "hull", "--out", tmp_path / "cli.toml")
    gangway.vessel.import_wamit(source, tmp_path / "python.toml", ulen=1.0, name="hull")
    assert (tmp_path / "cli.csv").read_bytes() == (tmp_path / "python.csv").read_bytes()
    assert (tmp_path / "cli.toml").read_text().replace("cli.csv", "python.csv") == (tmp_path / "python.toml").read_text()
    with pytest.raises(gangway.VesselError) as raised:
        gangway.vessel.import_wamit(source, tmp_path / "x.toml", ulen=-1.0, name="hull")
    assert str(raised.value) == cli_error("vessel", "import-wamit", source, "--ulen=-1", "--name", "hull", "--out", tmp_path / "x.toml")
