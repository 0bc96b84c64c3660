"""The Dask example on a real dask.distributed LocalCluster (two worker
processes): the sharded result equals the single-process sweep point for
point, and equals the same shards merged in one process, tracks included."""

import numpy as np
import pytest

import auxblade

distributed = pytest.importorskip("dask.distributed")
import dask_sweep  # examples/python/dask_sweep.py  # noqa: E402
from test_api import same  # noqa: E402


def test_dask_local_cluster_equals_the_single_process_sweep():
    g = dask_sweep.grid()
    assert len(g) == 4
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            assert len(client.scheduler_info()["workers"]) == 2
            result = dask_sweep.run(client, g, shards=len(g["k_beta"]))
    spec = dask_sweep.spec(g)
    m = auxblade.Model(aux=spec["aux"])
    whole = m.sweep(g, count=spec["count"], threads=1)
    assert result.points == whole.points == int(np.prod([len(v) for v in g.values()]))
    assert list(result) == list(whole)
    for k in whole:
        if k != "track":
            assert same(result[k], whole[k]), k
    local = auxblade.merge([m.sweep(g, count=spec["count"], shard=(i, len(g["k_beta"]))) for i in range(len(g["k_beta"]))])
    for k in whole:
        assert same(result[k], local[k]), k
    # Track ids are unique across shards: no id appears in two shards.
    per_shard = [set(result["track"][(result["k_beta"] == v)].tolist()) for v in g["k_beta"]]
    assert all(not (a & b) for i, a in enumerate(per_shard) for b in per_shard[i + 1 :])
