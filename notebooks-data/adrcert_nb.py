"""Helpers shared by the notebooks: run build/bin/adrcert, read what it writes, save figures.

The numbers in every notebook come from adrcert; the notebooks only plot and explain.
Environment:
  ADRCERT_QUICK=1          small grids and short runs (CI's smoke variant)
  ADRCERT_FIGURES_DIR=DIR  where PNGs go (default notebooks-data/figures)
"""
import atexit
import json
import os
import shutil
import subprocess
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CLI = os.path.join(ROOT, "build", "bin", "adrcert")
SCENARIOS = os.path.join(HERE, "scenarios")
QUICK = os.environ.get("ADRCERT_QUICK", "") not in ("", "0")
FIGURES = os.environ.get("ADRCERT_FIGURES_DIR", os.path.join(HERE, "figures"))
os.makedirs(FIGURES, exist_ok=True)
WORK = tempfile.mkdtemp(prefix="adrcert_nb_")
atexit.register(shutil.rmtree, WORK, ignore_errors=True)  # the scratch scenario copies
ARCSEC = 180.0 / 3.141592653589793 * 3600.0


def run(*args):
    """Runs adrcert with --json and returns the parsed object (raises on failure)."""
    out = subprocess.run([CLI, *args, "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def scenario(path, **changes):
    """Loads a scenario file, applies nested changes {"simulation.t_final": 3}, writes a copy."""
    with open(path) as f:
        s = json.load(f)
    for key, value in changes.items():
        node = s
        parts = key.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = value
    fd, out = tempfile.mkstemp(suffix=".json", dir=WORK)
    with os.fdopen(fd, "w") as f:
        json.dump(s, f)
    return out


def simulate(path, **changes):
    """(metrics dict, time series DataFrame) of `adrcert simulate`."""
    p = scenario(path, **changes)
    csv = p + ".csv"
    metrics = run("simulate", p, "--csv", csv)
    return metrics, pd.read_csv(csv)


def save(fig, name):
    path = os.path.join(FIGURES, name)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    print("wrote", os.path.relpath(path, ROOT))
