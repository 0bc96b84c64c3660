"""Local scaling of the Dask example (docs/scaling.md, "What a shard
costs"): the same sharded 4-axis grid on LocalClusters of 1 and 2 worker
processes, against one in-process sweep on one thread, and the cost of an
empty-ish shard (one point). Build in release first (`maturin develop
--release`)."""

import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python"))
import dask_sweep  # noqa: E402
from dask.distributed import Client, LocalCluster  # noqa: E402

import auxblade  # noqa: E402


def timed(f, reps=3):
    best = float("inf")
    for _ in range(reps):
        t = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t)
    return best


def main(scale=8, coordinates=None):
    g = dask_sweep.grid(scale)
    n_points = int(np.prod([len(v) for v in g.values()]))
    spec = dask_sweep.spec(g)
    if coordinates:
        spec["coordinates"] = coordinates
    m = auxblade.Model(aux=spec["aux"], coordinates=coordinates)
    serial = timed(lambda: m.sweep(g, count=spec["count"], threads=1))
    print(f"{n_points} points at {m.n_coordinates} coordinates; one in-process sweep on one thread: {serial:.3f} s ({serial / n_points * 1e6:.0f} µs/point)")
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as c, Client(c) as client:
            for shards in (workers, len(g["k_beta"])):
                dask_sweep.run(client, g, shards, spec)  # warm: every worker builds its model once
                t = timed(lambda: dask_sweep.run(client, g, shards, spec))
                print(f"  {workers} worker(s), {shards:3d} shards: {t:.3f} s, speed-up over one thread {serial / t:.2f}×")
            one = {**spec, "grid": {k: v[:1] for k, v in g.items()}}
            client.submit(auxblade.run_case, one, pure=False).result()
            t = timed(lambda: client.submit(auxblade.run_case, one, pure=False).result(), reps=20)
            print(f"  a one-point shard, round trip through the scheduler: {t * 1e3:.1f} ms")


if __name__ == "__main__":
    # python bench_dask.py SCALE [COORDINATES_PER_SERIES]
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 8, int(sys.argv[2]) if len(sys.argv) > 2 else None)
