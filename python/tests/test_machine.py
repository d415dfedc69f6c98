"""Machine.solve and Parameters: the command line's numbers to the bit, its messages word for
word, the GIL released, several threads at once."""

import sys
import threading
import time

import numpy as np
import pytest

import gangway
from gangway._native import read_numeric_csv
from conftest import MODELS, cli, cli_error


def columns_of(path):
    names, buffers = read_numeric_csv(str(path))
    return {name: np.frombuffer(b, dtype=np.float64) for name, b in zip(names, buffers)}


def bits(array):
    """The values' bits; a CSV file writes a zero without its sign, so −0 is taken as 0."""
    return (np.ascontiguousarray(array, dtype=np.float64) + 0.0).view(np.uint64)


def states(rows, seed=7):
    """Random states inside the default machine's ranges, a moving deck and a walking person."""
    rng = np.random.default_rng(seed)
    table = {
        "t": np.arange(rows) * 0.05,
        "gamma": rng.uniform(-0.5, 0.5, rows),
        "alpha": rng.uniform(-0.2, 0.2, rows),
        "alpha_d": rng.uniform(-0.1, 0.1, rows),
        "l5": rng.uniform(1.8, 2.6, rows),
        "l5_dd": rng.uniform(-0.2, 0.2, rows),
        "l_pp": rng.uniform(0.0, 1.6, rows),
        "m_pp": np.full(rows, 80.0),
    }
    for k, name in enumerate(["surge", "sway", "heave", "roll", "pitch", "yaw"]):
        scale = 0.5 if k < 3 else 0.04
        table[name] = rng.uniform(-scale, scale, rows)
        table[name + "_d"] = rng.uniform(-scale, scale, rows)
        table[name + "_dd"] = rng.uniform(-scale, scale, rows)
    return table


def write_csv(path, table):
    names = list(table)
    matrix = np.column_stack([table[n] for n in names])
    with open(path, "w") as file:
        file.write(",".join(names) + "\n")
        for row in matrix:
            file.write(",".join(repr(float(v)) for v in row) + "\n")


@pytest.mark.parametrize("machine_file", [None, MODELS / "studies" / "machines" / "six-legs.toml"], ids=["3upu-up", "hexapod"])
def test_solve_equals_the_command_line_to_the_bit(tmp_path, machine_file):
    table = states(500)
    path = tmp_path / "states.csv"
    write_csv(path, table)
    out = tmp_path / "cli.csv"
    arguments = ["solve", "--states", path, "--out", out] + (["--params", machine_file] if machine_file else [])
    cli(*arguments)
    expected = columns_of(out)
    parameters = gangway.Parameters.load(machine_file) if machine_file else gangway.Parameters()
    machine = gangway.Machine(parameters)
    # The states read back from the file, as the command line read them.
    solved = machine.solve(columns_of(path), as_frame=False)
    assert list(solved) == list(expected) == machine.output_columns
    for name in expected:
        assert np.array_equal(bits(solved[name]), bits(expected[name])), name
    # solve_file writes the same file byte for byte.
    again = tmp_path / "python.csv"
    assert machine.solve_file(path, again) == 500
    assert again.read_bytes() == out.read_bytes()
    # On any number of threads.
    for threads in (1, 3):
        assert machine.solve_file(path, again, threads=threads) == 500
        assert again.read_bytes() == out.read_bytes(), threads
    with pytest.raises(gangway.StatesError, match="threads 0"):
        machine.solve_file(path, tmp_path / "none.csv", threads=0)
    assert not (tmp_path / "none.csv").exists()


def test_a_dataframe_in_gives_a_dataframe_out():
    pandas = pytest.importorskip("pandas")
    frame = pandas.DataFrame(states(20))
    forces = gangway.Machine().solve(frame)
    assert isinstance(forces, pandas.DataFrame)
    assert list(forces.columns) == gangway.Machine().output_columns
    assert np.array_equal(forces["t"].to_numpy(), frame["t"].to_numpy())
    plain = gangway.Machine().solve({k: frame[k].to_numpy() for k in frame}, as_frame=False)
    assert all(np.array_equal(bits(plain[c]), bits(forces[c].to_numpy())) for c in plain)


def test_errors_have_the_command_line_text(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("h0 = -1.0\n")
    with pytest.raises(gangway.ParameterError) as raised:
        gangway.Parameters.load(bad)
    assert str(raised.value) == cli_error("params", "--params", bad)

    unknown = tmp_path / "unknown.toml"
    unknown.write_text("leg_mass = 10.0\nwheels = 4\n")
    with pytest.raises(gangway.ParameterError) as raised:
        gangway.Parameters.load(unknown)
    assert str(raised.value) == cli_error("params", "--params", unknown)

    table = states(5)
    table["l5"][3] = 9.0  # beyond the telescope's stroke
    path = tmp_path / "states.csv"
    write_csv(path, table)
    out = tmp_path / "out.csv"
    with pytest.raises(gangway.StatesError) as raised:
        gangway.Machine().solve_file(path, out)
    assert str(raised.value) == cli_error("solve", "--states", path, "--out", out)
    assert not out.exists()
    # The same row refused from columns: its row and the solver's own reason.
    with pytest.raises(gangway.StatesError) as from_columns:
        gangway.Machine().solve(table)
    reason = str(raised.value).split("(row 4): ")[1]
    assert str(from_columns.value) == f"states: row 4: {reason}"
    assert issubclass(gangway.StatesError, gangway.GangwayError)


def test_bad_columns_are_refused_with_what_and_where():
    machine = gangway.Machine()
    with pytest.raises(gangway.StatesError, match="unknown column `gama`"):
        machine.solve({"gama": [0.0], "alpha": [0.0], "l5": [2.2]})
    with pytest.raises(gangway.StatesError, match="column `alpha` has 2 values where `gamma` has 1"):
        machine.solve({"gamma": [0.0], "alpha": [0.0, 0.0], "l5": [2.2]})
    with pytest.raises(gangway.StatesError, match=r"row 2: column `l5`: non-finite value `NaN`"):
        machine.solve({"gamma": [0.0, 0.0], "alpha": [0.0, 0.0], "l5": [2.2, float("nan")]})
    with pytest.raises(gangway.StatesError, match="one-dimensional"):
        machine.solve({"gamma": [[0.0]], "alpha": [0.0], "l5": [2.2]})
    with pytest.raises(gangway.StatesError, match="unknown load model `heavy`"):
        machine.solve({"gamma": [0.0], "alpha": [0.0], "l5": [2.2]}, load="heavy")
    with pytest.raises(gangway.StatesError, match="6ups hexapod"):
        machine.solve({"gamma": [0.0], "alpha": [0.0], "l5": [2.2]}, platform="hold")


def test_columns_of_other_kinds_than_numbers_are_refused_with_their_name():
    machine = gangway.Machine()
    good = {"gamma": [0.0, 0.1], "alpha": [0.0, 0.0], "l5": [2.2, 2.2]}
    for bad, kind in [([True, False], "bool"), (["a", "b"], "<U1"), (np.array(["2026-01-01", "2026-01-02"], dtype="datetime64[D]"), "datetime64"), ([1j, 2j], "complex")]:
        with pytest.raises(gangway.StatesError, match=f"states: column `t` holds {kind}"):
            machine.solve({**good, "t": bad})
    with pytest.raises(gangway.StatesError, match=r"states: column `t` has shape \(\)"):
        machine.solve({**good, "t": 1.0})
    with pytest.raises(gangway.StatesError, match="states: column `t`: "):
        machine.solve({**good, "t": [[0.0], [1.0, 2.0]]})
    with pytest.raises(gangway.DutyError, match="series: column `t` holds bool"):
        gangway.duty({"t": [True, False], "F4": [0.0, 1.0]}, "F4")
    with pytest.raises(gangway.StatesError, match="give a mapping"):
        machine.solve([1.0, 2.0])
    with pytest.raises(TypeError, match="Machine takes Parameters"):
        gangway.Machine({"h0": 1.8})


def test_parameters_from_a_dict_are_checked_as_a_file_is():
    assert gangway.Parameters({"h0": 1.9})["h0"] == 1.9
    assert gangway.Parameters({"h0": 1.9}) != gangway.Parameters()
    with pytest.raises(gangway.ParameterError, match="unknown parameter `wheels`"):
        gangway.Parameters({"wheels": 4})
    assert gangway.Parameters().to_dict()["platform_kind"] == "3upu-up"
    # numpy numbers are numbers; a value TOML cannot hold, or one that is not finite, names its key.
    assert gangway.Parameters({"h0": np.float64(1.9)}) == gangway.Parameters({"h0": 1.9})
    with pytest.raises(gangway.ParameterError, match="`h0`.*inf"):
        gangway.Parameters({"h0": float("inf")})
    with pytest.raises(gangway.ParameterError, match=r"^parameters \(dict\): `h0` is None"):
        gangway.Parameters({"h0": None})
    with pytest.raises(TypeError, match="Parameters takes a dict"):
        gangway.Parameters("machine.toml")


def test_the_gil_is_released_while_rows_are_solved():
    machine = gangway.Machine()
    table = states(600_000)
    done = threading.Event()
    result = {}

    def solve():
        result["forces"] = machine.solve(table, as_frame=False)
        done.set()

    # A thread that holds the GIL keeps it for the whole interval: then this thread could run
    # again only once the solve is over. One that releases it lets this thread run meanwhile.
    interval = sys.getswitchinterval()
    sys.setswitchinterval(0.5)
    try:
        worker = threading.Thread(target=solve)
        worker.start()
        time.sleep(0.05)
        turns = 0
        while not done.is_set():
            turns += 1
        worker.join()
    finally:
        sys.setswitchinterval(interval)
    assert turns > 1000, turns
    assert len(result["forces"]["T1"]) == 600_000


def test_several_threads_at_once_give_the_same_numbers():
    machine = gangway.Machine()
    tables = [states(3000, seed=s) for s in range(6)]
    alone = [machine.solve(t, as_frame=False) for t in tables]
    together = [None] * len(tables)

    def solve(k):
        together[k] = machine.solve(tables[k], as_frame=False)

    threads = [threading.Thread(target=solve, args=(k,)) for k in range(len(tables))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(alone, together):
        assert all(np.array_equal(bits(a[c]), bits(b[c])) for c in a)
