#!/usr/bin/python3
"""Benchmarks of the Python module (Google Benchmark cannot time Python):

  in-process adrcert.bandwidth() on the default scenario against the CLI `adrcert --json`
  (process start included), and sweep throughput on a 2-worker dask LocalCluster against
  the serial sweep.

  PYTHONPATH=build/python /usr/bin/python3 apps/bench/module_bench.py [--repetitions N] [--cli PATH]

Prints medians (and min/max) over the repetitions.
"""
import argparse
import copy
import os
import statistics
import subprocess
import time

import adrcert


def timed(fn, repetitions):
    out = []
    for _ in range(repetitions):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def report(name, samples, unit=1e3, suffix="ms"):
    print(f"{name:48s} median {statistics.median(samples) * unit:9.2f} {suffix}"
          f"  (min {min(samples) * unit:.2f}, max {max(samples) * unit:.2f}, n = {len(samples)})")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    ap = argparse.ArgumentParser()
    ap.add_argument("--repetitions", type=int, default=21)
    ap.add_argument("--cli", default=os.path.join(root, "build", "bin", "adrcert"))
    ap.add_argument("--sweep-size", type=int, default=48)
    a = ap.parse_args()

    adrcert.bandwidth()  # warm (page cache, first-touch allocations)
    report("adrcert.bandwidth() in process", timed(adrcert.bandwidth, a.repetitions))
    report("adrcert --json (CLI, process included)",
           timed(lambda: subprocess.run([a.cli, "--json"], check=True, capture_output=True),
                 a.repetitions))

    # A sweep: the default scenario's bandwidth over kappa and T (no uncertainty box).
    base = adrcert.scenario()
    base = {"plant": {"B": base["B"], "T": base["T"]},
            "gains": {"omega": 4.0, "kappa": 0.1, "observer": [3, 3, 1], "controller": [1, 2]}}
    scenarios = []
    for i in range(a.sweep_size):
        s = copy.deepcopy(base)
        s["plant"]["T"] = [0.05 + 0.1 * (i % 6) / 5]
        s["gains"]["kappa"] = 0.01 * 100 ** ((i // 6) / max(1, (a.sweep_size - 1) // 6))
        scenarios.append(s)
    reps = max(3, a.repetitions // 4)
    from distributed import Client, LocalCluster
    serial, dist = [], []
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        adrcert.sweep(scenarios[:8], client=client, chunk_size=1, progress=False)  # both import it
        # Alternated, so that a drift of the machine's speed affects both alike.
        for _ in range(reps):
            serial += timed(lambda: adrcert.sweep(scenarios, progress=False), 1)
            dist += timed(lambda: adrcert.sweep(scenarios, client=client, progress=False), 1)
    report(f"sweep of {len(scenarios)} bandwidth jobs, serial", serial, 1.0, "s")
    report(f"sweep of {len(scenarios)} bandwidth jobs, 2 workers", dist, 1.0, "s")
    print(f"speed-up 2 workers / serial (medians): "
          f"{statistics.median(serial) / statistics.median(dist):.2f}x")


if __name__ == "__main__":
    main()
