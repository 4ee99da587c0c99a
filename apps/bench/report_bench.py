#!/usr/bin/python3
"""Benchmark of the certification report (docs/python.md "The certification report"):
per shipped scenario, the in-process adrcert.report() against the calls it is made of,
certify + crosscheck + bandwidth one after the other (the target: the report within 2x of
them). The report also runs simulate(record=True) for its e1(t) figure, and draws.

  PYTHONPATH=build/python /usr/bin/python3 apps/bench/report_bench.py [--repetitions N]

Prints medians over the repetitions (the first, warm-up run of each is not counted).
"""
import argparse
import os
import statistics
import time

import adrcert


def median_time(fn, repetitions):
    fn()  # warm-up: imports, first-use caches
    samples = []
    for _ in range(repetitions):
        t0 = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - t0)
    return statistics.median(samples)


def main():
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap = argparse.ArgumentParser()
    ap.add_argument("--repetitions", type=int, default=5)
    args = ap.parse_args()
    scenarios = []
    for d, _, files in os.walk(os.path.join(root, "notebooks-data", "scenarios")):
        scenarios += [os.path.join(d, f) for f in files if f.endswith(".json")]
    scenarios.sort()
    print("| scenario | certify + crosscheck + bandwidth [s] | report [s] | ratio |")
    print("|---|---|---|---|")
    ratios = []
    for path in scenarios:
        calls = median_time(lambda: (adrcert.certify(path), adrcert.crosscheck(path),
                                     adrcert.bandwidth(path)), args.repetitions)
        page = median_time(lambda: adrcert.report(path), args.repetitions)
        ratios.append(page / calls)
        print("| %s | %.3f | %.3f | %.2f |" % (os.path.relpath(path, os.path.join(
            root, "notebooks-data", "scenarios")), calls, page, page / calls))
    print("median ratio %.2f, max %.2f over %d scenarios" % (
        statistics.median(ratios), max(ratios), len(ratios)))


if __name__ == "__main__":
    main()
