"""Parallel use: a 2-worker dask LocalCluster sweep equals the serial one, and two threads
give the serial answers (the GIL is released). Run alone by ctest (RUN_SERIAL), since they
use both cores."""
import json
import threading

import pytest

import adrcert
from conftest import PAPER, plain


def grid():
    """A small 3-D design grid: T x kappa x B_scale box."""
    out = []
    for T in (0.05, 0.1):
        for kappa in (0.03, 0.3):
            for w in (0.0, 0.2):
                s = json.loads(json.dumps(PAPER))
                s["plant"]["T"] = T
                s["gains"]["kappa"] = kappa
                if w:
                    s["uncertainty"] = {"B_scale": [1 - w, 1 + w]}
                out.append(s)
    return out


def test_local_cluster_sweep_equals_serial():
    distributed = pytest.importorskip("distributed")
    scenarios = grid()
    serial = adrcert.sweep(scenarios, progress=False)
    assert [r["scenario"]["kappa"] for r in serial] == [s["gains"]["kappa"] for s in scenarios]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        for chunk in (None, 1, 5):
            got = adrcert.sweep(scenarios, client=client, chunk_size=chunk, progress=False)
            assert plain(got) == plain(serial)
        # Options reach every task; errors in a task come back as the same ValueError.
        got = adrcert.sweep(scenarios[:3], "bandwidth", client=client, kappa=0.2, progress=False)
        assert [r["scenario"]["kappa"] for r in got] == [0.2] * 3
        with pytest.raises(ValueError, match="kappa = -1: expected"):
            adrcert.sweep(scenarios[:2], client=client, kappa=-1, progress=False)
    # An empty sweep is an empty list.
    assert adrcert.sweep([], progress=False) == []


def test_two_threads_give_the_serial_answers():
    """Concurrent calls from two threads (the GIL is released inside the library) return
    what the serial calls return. How much faster they run is a benchmark's question, not
    a test's: a loaded machine must not fail this."""
    s = json.loads(json.dumps(PAPER))
    s["uncertainty"] = {"B_scale": [0.8, 1.25], "T": [0.05, 0.1]}
    t = json.loads(json.dumps(PAPER))
    t["gains"]["kappa"] = 0.3
    serial = [plain(adrcert.bandwidth(x)) for x in (s, t)]
    got = [None, None]

    def run(i, x):
        got[i] = plain(adrcert.bandwidth(x))

    for _ in range(3):
        ts = [threading.Thread(target=run, args=(i, x)) for i, x in enumerate((s, t))]
        for th in ts:
            th.start()
        for th in ts:
            th.join()
        assert got == serial
