#!/usr/bin/env python3
"""The shipped operability study in one process and on a Dask LocalCluster, in the same run.

    python3 python/benchmarks/distributed_study.py [--duration 10800] [--workers 2]

Prints, for each way of running it, the wall time and cells per second, and checks that both
wrote the same operability.csv. The overhead per task is measured twice: as the round trip of
tasks that do nothing (submit, schedule, run, gather: what a cell costs beyond its own work), and
as the cluster's wall time times its workers less the cells' own compute (Dask's task stream),
per cell.
"""

import argparse
import filecmp
import shutil
import tempfile
import time
from pathlib import Path

import gangway

REPOSITORY = Path(__file__).resolve().parents[2]


def nothing(x):
    return x


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--duration", type=float, default=10800.0, help="each cell's realisation (s)")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    from distributed import Client, LocalCluster, get_task_stream

    scratch = Path(tempfile.mkdtemp(prefix="gangway-bench-"))
    studies = REPOSITORY / "models" / "studies"
    shutil.copytree(REPOSITORY / "models" / "vessels", scratch / "vessels")
    (scratch / "studies").mkdir()
    shutil.copy(studies / "north-atlantic-scatter.csv", scratch / "studies")
    text = (studies / "north-atlantic.toml").read_text().replace("duration = 10800.0", f"duration = {args.duration!r}")
    study = scratch / "studies" / "study.toml"
    study.write_text(text)

    started = time.perf_counter()
    alone = gangway.operability(study, out=scratch / "alone")
    alone_time = time.perf_counter() - started
    cells = sum(1 for _ in open(scratch / "alone" / "operability.csv")) - 1
    print(f"{cells} cells of {args.duration:g} s each")
    print(f"one process, every core: {alone_time:.1f} s, {cells / alone_time:.2f} cells/s")

    cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None)
    with Client(cluster) as client:
        started = time.perf_counter()
        client.gather(client.map(nothing, range(2000), pure=False))
        round_trip = (time.perf_counter() - started) / 2000
        with get_task_stream(client) as stream:
            started = time.perf_counter()
            spread = gangway.operability(study, out=scratch / "dask", client=client)
            dask_time = time.perf_counter() - started
        assert not spread.failed_cells
        # The cells' own compute on the workers, from Dask's record of each task.
        compute = sum(s["stop"] - s["start"] for task in stream.data if task["key"].startswith("gangway-cell") for s in task["startstops"] if s["action"] == "compute")
    cluster.close()
    same = filecmp.cmp(scratch / "alone" / "operability.csv", scratch / "dask" / "operability.csv", shallow=False)
    print(f"LocalCluster of {args.workers} worker processes: {dask_time:.1f} s, {cells / dask_time:.2f} cells/s; operability.csv identical: {same}")
    print(f"overhead per task: {1e3 * round_trip:.2f} ms round trip of an empty task; "
          f"{1e3 * (dask_time * args.workers - compute) / cells:.2f} ms of each worker's time per cell beyond the cell's own compute "
          f"({compute / cells * 1e3:.1f} ms of compute a cell)")
    shutil.rmtree(scratch)


if __name__ == "__main__":
    main()
