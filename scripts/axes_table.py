#!/usr/bin/env python3
"""The axes table of docs/benchmarks.md: wall-clock medians of `bandwidth` and `certify` for
n = 1 ... 8 coupled axes.

The scenarios: B = M^-1 with M = A A^T / n + I (A standard normal, numpy seed 7: an inertia),
distinct lags T_i from 0.05 to 0.1 s, the default gains with kappa = 0.05 (alike on every axis,
so the robust sets split in modal coordinates, docs/theory.md section 11), the default box.
And the 2-axis coupled box with friction (B_scale [0.8, 1.25], fc 0.05, ft 10), and n = 3
with cond(B) = 3e7. With --unlike-gains, also the same plants with K1-bar alternating 3, 3.1
on the axes (n = 2 ... 6, one run each): those loops do not split and keep the coupled
searches. With --beyond, n = 9, 10, 12, 16 (one run each, under the default budget of 120 s
beyond 8 axes), and the unlike-gains plants of 10 and 16 axes under --max-seconds 30, with
each run's termination and the sections cut short.

Run from the repository root after the build:
    /usr/bin/python3 scripts/axes_table.py [--max-certify-axes 8] [--repeat 3] [--unlike-gains]
                                           [--beyond]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

BIN = os.path.join("build", "bin", "adrcert")


def coupled(n):
    rng = np.random.default_rng(7)
    a = rng.normal(size=(n, n))
    m = a @ a.T / n + np.eye(n)
    T = list(np.linspace(0.05, 0.1, n)) if n > 1 else [0.1]
    return {"plant": {"B": np.linalg.inv(m).tolist(), "T": T},
            "gains": {"omega": 1.0, "kappa": 0.05}}


def unlike(n):
    sc = coupled(n)
    sc["gains"]["observer"] = [[3.0 + 0.1 * (i % 2) for i in range(n)], 3, 1]
    return sc


def friction_box():
    return {"plant": {"B": [[1.0, 0.3], [0.3, 0.8]], "T": [0.1, 0.1]},
            "gains": {"omega": 1.0, "kappa": 0.05},
            "disturbance": {"friction": {"fc": [0.05, 0.05], "ft": 10.0}},
            "uncertainty": {"B_scale": [0.8, 1.25]}}


def ill_conditioned():
    rng = np.random.default_rng(11)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    b = q @ np.diag([1.0, np.sqrt(1.0 / 3e7), 1.0 / 3e7]) @ q.T
    return {"plant": {"B": b.tolist(), "T": [0.1, 0.1, 0.1]},
            "gains": {"omega": 1.0, "kappa": 0.05}}


def median_seconds(args, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = subprocess.run([BIN] + args + ["--quiet"], capture_output=True, text=True)
        times.append(time.perf_counter() - t0)
        if r.returncode != 0:
            sys.exit(f"{' '.join(args)}: exit {r.returncode}: {r.stderr.strip()}")
    return statistics.median(times)


def timed_json(args):
    t0 = time.perf_counter()
    r = subprocess.run([BIN] + args + ["--json", "--quiet"], capture_output=True, text=True)
    seconds = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit(f"{' '.join(args)}: exit {r.returncode}: {r.stderr.strip()}")
    j = json.loads(r.stdout)
    cut = ", ".join(j["cut_short"]) or "-"
    return f"{seconds:.3g} | {j['termination']} | {cut}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max-certify-axes", type=int, default=8)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--unlike-gains", action="store_true")
    ap.add_argument("--beyond", action="store_true")
    o = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        def write(name, sc):
            path = os.path.join(d, name)
            with open(path, "w") as f:
                json.dump(sc, f)
            return path
        base_bw = base_c = None
        print("| n | bandwidth [s] | × one axis | certify [s] | × one axis |")
        print("|---|---|---|---|---|")
        for n in range(1, 9):
            path = write(f"n{n}.json", coupled(n))
            bw = median_seconds(["bandwidth", path], o.repeat)
            c = (median_seconds(["certify", path], 1 if n > 4 else o.repeat)
                 if n <= o.max_certify_axes else None)
            if n == 1:
                base_bw, base_c = bw, c
            cs = f"{c:.3g} | {c / base_c:.0f}×" if c is not None else "not run |"
            print(f"| {n} | {bw:.3g} | {bw / base_bw:.0f}× | {cs} |")
        default_bw = median_seconds(["bandwidth"], o.repeat)
        fb = median_seconds(["bandwidth", write("friction_box.json", friction_box())], 1)
        print(f"\n2-axis coupled box with friction: bandwidth {fb:.3g} s = "
              f"{fb / default_bw:.0f}× the one-axis default ({default_bw:.3g} s)")
        ic = write("cond3e7.json", ill_conditioned())
        icb = median_seconds(["bandwidth", ic], 1)
        icc = median_seconds(["certify", ic], 1)
        print(f"n = 3, cond(B) = 3e7: bandwidth {icb:.3g} s, certify {icc:.3g} s")
        if o.unlike_gains:
            print("\n| n (K1-bar 3, 3.1, ...) | bandwidth [s] | × one axis | certify [s] | × one axis |")
            print("|---|---|---|---|---|")
            for n in range(2, 7):
                path = write(f"u{n}.json", unlike(n))
                bw = median_seconds(["bandwidth", path], 1)
                c = median_seconds(["certify", path], 1)
                print(f"| {n} | {bw:.3g} | {bw / base_bw:.0f}× | {c:.3g} | {c / base_c:.0f}× |")
        if o.beyond:
            print("\n| n | gains | budget | bandwidth [s] | termination | cut short "
                  "| certify [s] | termination | cut short |")
            print("|---|---|---|---|---|---|---|---|---|")
            rows = [(n, "alike", coupled(n), []) for n in (9, 10, 12, 16)]
            rows += [(n, "unlike", unlike(n), ["--max-seconds", "30"]) for n in (10, 16)]
            for n, kind, sc, budget in rows:
                path = write(f"b{kind}{n}.json", sc)
                bw = timed_json(["bandwidth", path] + budget)
                c = timed_json(["certify", path] + budget)
                print(f"| {n} | {kind} | {'30 s' if budget else '120 s (default)'} | {bw} | {c} |")


if __name__ == "__main__":
    main()
