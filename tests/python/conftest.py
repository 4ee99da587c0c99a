"""Shared set-up of the module's tests (run by ctest: PYTHONPATH=build/python, ADRCERT_CLI,
ADRCERT_SOURCE_DIR)."""
import json
import math
import os
import subprocess

import numpy as np
import pytest

SOURCE_DIR = os.environ.get("ADRCERT_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(__file__))))
SCENARIOS = os.path.join(SOURCE_DIR, "notebooks-data", "scenarios")
CLI = os.environ.get("ADRCERT_CLI", os.path.join(SOURCE_DIR, "build", "bin", "adrcert"))

# The paper's simulation plant with the bandwidth tuning (docs/theory.md §9), as a dict.
PAPER = {
    "plant": {"B": 1.0, "T": 0.1},
    "gains": {"omega": 4.0, "kappa": 0.1, "observer": [3, 3, 1], "controller": [1, 2]},
    "compensation": {"w_c": True, "h_u": "none"},
    "trajectory": {"type": "sine", "amplitude": 1.0, "omega": 10.0},
}


def shipped(*sub):
    """Every shipped scenario file under notebooks-data/scenarios[/sub], sorted."""
    root = os.path.join(SCENARIOS, *sub)
    out = []
    for d, _, files in os.walk(root):
        out += [os.path.join(d, f) for f in files if f.endswith(".json")]
    return sorted(out)


def cli(*args):
    """(exit code, parsed --json stdout or None, stderr) of the CLI."""
    p = subprocess.run([CLI, *args, "--json", "--quiet"] if args[0] in
                       ("region", "simulate", "crosscheck", "tune") else [CLI, *args, "--json"],
                       capture_output=True, text=True, check=False)
    return p.returncode, (json.loads(p.stdout) if p.returncode == 0 else None), p.stderr


def plain(x):
    """A module result as the CLI's JSON has it: numpy arrays as lists, NaN as None."""
    if isinstance(x, dict):
        return {k: plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return plain(x.tolist())
    if isinstance(x, float) and math.isnan(x):
        return None
    return x


@pytest.fixture
def paper():
    return json.loads(json.dumps(PAPER))
