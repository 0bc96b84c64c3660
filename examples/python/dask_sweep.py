"""A 4-axis design sweep on a dask.distributed cluster, through
auxblade.run_case and auxblade.shard (docs/scaling.md).

The grid (root flap, lag and pitch springs of the articulated blade, and
the rotor speed) is split on its outermost axis into shards; each shard is
one picklable task (plain types in, numpy arrays out) whose tracking along
the inner axes is complete; auxblade.merge puts the results back in grid
order with unique track ids.

    python examples/python/dask_sweep.py                      # a LocalCluster here
    python examples/python/dask_sweep.py tcp://scheduler:8786 # an existing cluster

On a cluster, every worker needs `pip install auxblade` (or this
repository's `pip install .`) and the same `.aux` text: the spec carries
the text itself, so no shared file system is needed.
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

import auxblade

HERE = os.path.dirname(os.path.abspath(__file__))
AUX = os.path.join(HERE, "..", "constraints", "articulated.aux")


def grid(scale: int = 1) -> dict:
    """The 4-axis grid: k_beta (outermost) × k_zeta × k_theta × rotor speed."""
    return {
        "k_beta": np.logspace(3, 5, 8 * scale).tolist(),
        "k_zeta": np.logspace(4, 6, 4).tolist(),
        "k_theta": [3e4, 6.7787e4, 1.5e5],
        "rotor_speed_rpm": np.linspace(0, 400, 5).tolist(),
    }


def spec(g: dict) -> dict:
    """The plain-typed case every task gets: the conditions' text travels
    with it (no shared file system), threads=1 as each task is one core."""
    with open(AUX, encoding="utf-8") as f:
        text = f.read()
    return {"aux": text, "grid": g, "count": 8, "track": True, "threads": 1}


def run(client, g: dict, shards: int, base: dict | None = None) -> auxblade.SweepResult:
    """Solve `g` in `shards` tasks on `client` and merge them in order
    (`base`: the case, default `spec(g)`)."""
    base = spec(g) if base is None else base
    futures = [client.submit(auxblade.run_case, {**base, "shard": [i, shards]}, pure=False) for i in range(shards)]
    return auxblade.merge(client.gather(futures))


def main(address: str | None = None) -> None:
    from dask.distributed import Client, LocalCluster

    g = grid()
    n_points = int(np.prod([len(v) for v in g.values()]))
    if address is None:
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    else:
        cluster, client = None, Client(address)
    try:
        shards = len(g["k_beta"])
        t0 = time.perf_counter()
        result = run(client, g, shards)
        dt = time.perf_counter() - t0
        print(f"{n_points} points in {shards} shards on {len(client.scheduler_info()['workers'])} workers: {dt:.2f} s, {len(result['point'])} rows")
        lowest = result["frequency_hz"][result["mode"] == 1]
        print(f"lowest frequency over the grid: {lowest.min():.4f} to {lowest.max():.4f} Hz")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
