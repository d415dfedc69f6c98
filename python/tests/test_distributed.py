"""Operability studies in this process and on a Dask LocalCluster of two worker processes: the
command line's outputs byte for byte; a failing cell retried, then reported by cell."""

import csv
import json

import pytest

import gangway
from conftest import MODELS, cli, cli_error, same_files

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def client():
    import cloudpickle
    import faults

    cloudpickle.register_pickle_by_value(faults)
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    with distributed.Client(cluster) as client:
        yield client
    cluster.close()


def test_in_process_and_on_the_cluster_the_outputs_are_the_command_line_s(tmp_path, small_study, client):
    cli("operability", small_study, "--out", tmp_path / "cli")
    local = gangway.operability(small_study, out=tmp_path / "local")
    same_files(tmp_path / "cli", tmp_path / "local")
    spread = gangway.operability(small_study, out=tmp_path / "dask", client=client)
    same_files(tmp_path / "cli", tmp_path / "dask")
    assert spread.failed_cells == []
    assert spread.summary == json.loads((tmp_path / "cli" / "summary.json").read_text())
    # Both workers took cells: each read the study once.
    assert sorted(client.run(lambda: len(__import__("gangway")._study._plans)).values()) and all(
        n >= 1 for n in client.run(lambda: len(__import__("gangway")._study._plans)).values()
    )


def test_a_study_reached_through_links_travels_with_its_files(tmp_path, small_study, client):
    # The study file a link to it, its vessel a link to another folder: the command line reads
    # them through the links, and so must the workers' copies.
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    vessels = small_study.parent / "vessels"
    (elsewhere / "vessels").mkdir()
    for name in ("barge-60m.toml", "barge-60m.csv"):
        (vessels / name).rename(elsewhere / "vessels" / name)
    (vessels / "barge-60m.toml").symlink_to(elsewhere / "vessels" / "barge-60m.toml")
    (vessels / "barge-60m.csv").symlink_to(elsewhere / "vessels" / "barge-60m.csv")
    # The study's folder reached through a link (its relative paths are followed from there).
    linked = tmp_path / "linked"
    linked.symlink_to(small_study.parent, target_is_directory=True)
    cli("operability", linked / "study.toml", "--out", tmp_path / "cli")
    gangway.operability(linked / "study.toml", out=tmp_path / "dask", client=client)
    same_files(tmp_path / "cli", tmp_path / "dask")


def test_several_machines_on_the_cluster(tmp_path, small_study, client):
    folder = small_study.parent
    for name in ("three-legs.toml", "six-legs.toml"):
        (folder / name).write_text((MODELS / "studies" / "machines" / name).read_text())
    text = small_study.read_text() + '\n[[machines]]\nname = "three"\nparameters = "three-legs.toml"\n\n[[machines]]\nname = "six"\nparameters = "six-legs.toml"\nplatform = "hold"\n'
    study = folder / "machines.toml"
    study.write_text(text)
    cli("operability", study, "--out", tmp_path / "cli")
    result = gangway.operability(study, out=tmp_path / "dask", client=client)
    same_files(tmp_path / "cli", tmp_path / "dask")
    assert set(result.table) == {"three", "six"}


def rows(path):
    with open(path, newline="") as file:
        return list(csv.reader(file))


def test_a_cell_that_keeps_failing_is_reported_and_the_others_kept(tmp_path, small_study, client):
    import faults

    cli("operability", small_study, "--out", tmp_path / "cli")
    result = gangway.operability(small_study, out=tmp_path / "dask", client=client, task=faults.always_failing, retries=1)
    assert len(result.failed_cells) == 1
    failed = result.failed_cells[0]
    assert "a worker lost its disk" in failed.error
    expected, got = rows(tmp_path / "cli" / "operability.csv"), rows(tmp_path / "dask" / "operability.csv")
    assert len(expected) == len(got)
    differing = [k for k, (a, b) in enumerate(zip(expected, got)) if a != b]
    assert differing == [4]  # the header, then cell 3
    assert got[4][4:6] == ["false", "not_evaluated"]
    reasons = result.summary["cells"]["not_evaluated"]
    assert any("failed on the cluster (retried up to 1 times): RuntimeError: a worker lost its disk" in r["reason"] for r in reasons)


def test_a_cell_that_fails_once_is_retried_to_the_same_outputs(tmp_path, small_study, client):
    import faults

    cli("operability", small_study, "--out", tmp_path / "cli")
    markers = tmp_path / "markers"
    markers.mkdir()
    result = gangway.operability(small_study, out=tmp_path / "dask", client=client, task=faults.failing_once(str(markers)))
    assert result.failed_cells == []
    assert (markers / "0-2").exists()
    same_files(tmp_path / "cli", tmp_path / "dask")


def test_bad_studies_are_refused_before_any_task(tmp_path, small_study, client):
    bad = small_study.parent / "bad.toml"
    bad.write_text(small_study.read_text().replace("duration = 60.0", "duration = -60.0"))
    with pytest.raises(gangway.StudyError) as raised:
        gangway.operability(bad, out=tmp_path / "out", client=client)
    assert str(raised.value) == cli_error("operability", bad, "--out", tmp_path / "out")
    # A study that names its vessel by an absolute path cannot travel with its files.
    absolute = small_study.parent / "absolute.toml"
    absolute.write_text(small_study.read_text().replace('"vessels/barge-60m.toml"', f'"{MODELS / "vessels" / "barge-60m.toml"}"'))
    with pytest.raises(gangway.StudyError, match="outside the files sent with it"):
        gangway.operability(absolute, out=tmp_path / "out", client=client)
    assert not (tmp_path / "out").exists()
    with pytest.raises(gangway.OperabilityError, match="resume with a client"):
        gangway.operability(small_study, out=tmp_path / "never", client=client, resume=True)
    with pytest.raises(gangway.OperabilityError, match="threads 0: give at least one thread"):
        gangway.operability(small_study, threads=0)


def test_the_screening_runs_here_even_with_a_client(tmp_path, small_study, client):
    cli("operability", small_study, "--out", tmp_path / "cli", "--method", "spectral")
    gangway.operability(small_study, out=tmp_path / "python", client=client, method="spectral")
    same_files(tmp_path / "cli", tmp_path / "python")
