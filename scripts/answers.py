#!/usr/bin/env python3
"""Snapshot the program's answers on every shipped scenario, and compare two snapshots.

    answers.py snapshot BIN DIR      run certify, bandwidth, simulate and crosscheck --json on
                                     the built-in default and every scenario under
                                     notebooks-data/scenarios/, keeping stdout, stderr and the
                                     exit code of each run in DIR
    answers.py compare DIR_A DIR_B [--rtol R] [--ignore-key K ...] [--replace OLD NEW ...]
                                     compare two snapshots: the same runs, exit codes and stderr,
                                     the same JSON keys, every number within R relative
                                     (default 1e-9), every string equal (after replacing OLD by
                                     NEW in DIR_A's strings: a renamed reference in a note)

A refactoring that must not change an answer is checked by a snapshot before and after.
Timing keys (`elapsed_seconds`, `seconds`) and `version` are not compared.
"""
import argparse
import json
import math
import pathlib
import subprocess
import sys

COMMANDS = ["certify", "bandwidth", "simulate", "crosscheck"]
UNCOMPARED = {"elapsed_seconds", "seconds", "version"}


def scenarios(root):
    found = sorted(p for p in (root / "notebooks-data" / "scenarios").rglob("*.json"))
    return [None] + found


def snapshot(binary, out, root):
    out.mkdir(parents=True, exist_ok=True)
    count = 0
    for scenario in scenarios(root):
        name = "default" if scenario is None else str(scenario.relative_to(root)).replace("/", "__")
        for command in COMMANDS:
            args = [binary, command] + ([] if scenario is None else [str(scenario)]) + ["--json", "--quiet"]
            run = subprocess.run(args, capture_output=True, text=True, cwd=root)
            record = {"args": args[1:], "rc": run.returncode, "stderr": run.stderr,
                      "stdout": run.stdout}
            (out / f"{name}.{command}.json").write_text(json.dumps(record))
            count += 1
            print(f"{name} {command}: exit {run.returncode}", file=sys.stderr)
    print(f"{count} runs in {out}")


def differences(a, b, rtol, ignored, path="$"):
    if isinstance(a, dict) and isinstance(b, dict):
        if set(a) - ignored != set(b) - ignored:
            yield f"{path}: keys differ: {sorted(set(a) ^ set(b))}"
        for k in sorted(set(a) & set(b)):
            if k not in ignored:
                yield from differences(a[k], b[k], rtol, ignored, f"{path}.{k}")
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            yield f"{path}: lengths {len(a)} and {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            yield from differences(x, y, rtol, ignored, f"{path}[{i}]")
    elif isinstance(a, bool) or isinstance(b, bool) or not (
            isinstance(a, (int, float)) and isinstance(b, (int, float))):
        if a != b:
            yield f"{path}: {a!r} and {b!r}"
    else:
        scale = max(abs(a), abs(b))
        if not (math.isfinite(a) and math.isfinite(b)) or abs(a - b) > rtol * scale:
            yield f"{path}: {a!r} and {b!r}"


def replaced(value, replacements):
    if isinstance(value, str):
        for old, new in replacements:
            value = value.replace(old, new)
        return value
    if isinstance(value, dict):
        return {k: replaced(v, replacements) for k, v in value.items()}
    if isinstance(value, list):
        return [replaced(v, replacements) for v in value]
    return value


def compare(dir_a, dir_b, rtol, ignored, replacements):
    names_a = {p.name for p in dir_a.glob("*.json")}
    names_b = {p.name for p in dir_b.glob("*.json")}
    problems = [f"only in one snapshot: {sorted(names_a ^ names_b)}"] if names_a != names_b else []
    for name in sorted(names_a & names_b):
        a = replaced(json.loads((dir_a / name).read_text()), replacements)
        b = json.loads((dir_b / name).read_text())
        if a["rc"] != b["rc"]:
            problems.append(f"{name}: exit {a['rc']} and {b['rc']}")
        if a["stderr"] != b["stderr"]:
            problems.append(f"{name}: stderr differs:\n  {a['stderr']!r}\n  {b['stderr']!r}")
        try:
            ja, jb = replaced(json.loads(a["stdout"]), replacements), json.loads(b["stdout"])
        except json.JSONDecodeError:
            if a["stdout"] != b["stdout"]:
                problems.append(f"{name}: stdout differs")
            continue
        problems += [f"{name}: {d}" for d in differences(ja, jb, rtol, ignored)]
    for p in problems:
        print(p)
    print(f"{len(names_a & names_b)} runs compared, {len(problems)} differences "
          f"(rtol {rtol:g})")
    return 1 if problems else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="what", required=True)
    s = sub.add_parser("snapshot")
    s.add_argument("binary")
    s.add_argument("dir", type=pathlib.Path)
    c = sub.add_parser("compare")
    c.add_argument("dir_a", type=pathlib.Path)
    c.add_argument("dir_b", type=pathlib.Path)
    c.add_argument("--rtol", type=float, default=1e-9)
    c.add_argument("--ignore-key", action="append", default=[])
    c.add_argument("--replace", nargs=2, action="append", default=[], metavar=("OLD", "NEW"))
    args = parser.parse_args()
    root = pathlib.Path(__file__).resolve().parent.parent
    if args.what == "snapshot":
        snapshot(str(pathlib.Path(args.binary).resolve()), args.dir.resolve(), root)
        return 0
    return compare(args.dir_a, args.dir_b, args.rtol, UNCOMPARED | set(args.ignore_key),
                   args.replace)


if __name__ == "__main__":
    sys.exit(main())
