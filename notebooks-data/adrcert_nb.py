"""Helpers shared by the notebooks: the adrcert Python module (build/python), scenario
variants, simulations as DataFrames, figures.

The numbers in every notebook come from adrcert; the notebooks only plot and explain.
Environment:
  ADRCERT_QUICK=1          small grids and short runs (CI's smoke variant)
  ADRCERT_FIGURES_DIR=DIR  where PNGs go (default notebooks-data/figures)
"""
import copy
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
import adrcert  # noqa: E402  (the module the default build makes in build/python)

SCENARIOS = os.path.join(HERE, "scenarios")
QUICK = os.environ.get("ADRCERT_QUICK", "") not in ("", "0")
FIGURES = os.environ.get("ADRCERT_FIGURES_DIR", os.path.join(HERE, "figures"))
os.makedirs(FIGURES, exist_ok=True)
ARCSEC = 180.0 / 3.141592653589793 * 3600.0


def scenario(base, **changes):
    """A scenario dict: a file (path) or a dict, with nested changes {"simulation.t_final": 3}."""
    if isinstance(base, dict):
        s = copy.deepcopy(base)
    else:
        with open(base) as f:
            s = json.load(f)
    for key, value in changes.items():
        node = s
        parts = key.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = value
    return s


def simulate(base, **changes):
    """(metrics dict, time series DataFrame with t and the CSV's columns) of adrcert.simulate."""
    r = adrcert.simulate(scenario(base, **changes), record=True)
    ts = pd.DataFrame(r.pop("rows"), columns=r.pop("columns"))
    ts.insert(0, "t", r.pop("times"))
    return r, ts


def save(fig, name):
    path = os.path.join(FIGURES, name)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    print("wrote", os.path.relpath(path, ROOT))
