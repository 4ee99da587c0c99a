#!/usr/bin/env python3
"""Writes the paper's scenarios (docs/theory.md §9) into notebooks-data/scenarios/.

Run from the repository root: python3 scripts/make_scenarios.py
"""
import json
import math
import os

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "notebooks-data", "scenarios")


def write(path, obj):
    full = os.path.join(ROOT, path)
    os.makedirs(os.path.dirname(full), exist_ok=True)
    with open(full, "w") as f:
        json.dump(obj, f, indent=2)
        f.write("\n")


# Section 3 simulation study: B = 1, Table 1 gains, kappa = 0.01 as printed, xd = sin(10 t).
for T in (0.1, 1.0):
    for omega in (0.1, 1.0, 4.0):
        for wc in (True, False):
            name = f"paper_sim/T{T:g}_w{omega:g}_wc{'on' if wc else 'off'}.json"
            write(name, {
                "description": (f"Paper Section 3 simulation: T = {T:g} s, omega = {omega:g}, "
                                f"kappa = 0.01 (Table 1), w_c {'= z3' if wc else 'off'}, xd = sin(10 t). "
                                "The paper does not give the run length; 20 s is assumed."),
                "plant": {"B": 1.0, "T": T},
                "gains": {"omega": omega, "kappa": 0.01, "observer": [3, 3, 1], "controller": [1, 2]},
                "compensation": {"w_c": wc, "h_u": "none"},
                "trajectory": {"type": "sine", "amplitude": 1.0, "omega": 10.0},
                "simulation": {"t_final": 20.0, "mode": "continuous", "output_rate": 200.0},
            })

# Section 4 telescope mount: Table 2 gains, friction -fc*tanh(ft*x2) (opposing motion; the paper
# prints +fc*tanh, docs/theory.md §9), three h_u designs,
# sine references of period 30 s with peak velocity 50 v_s and 500 v_s, 10 kHz, 32-bit encoders.
VS = 7.268e-5
W = 2 * math.pi / 30.0
for label, peak, fc in (("50vs", 50 * VS, 0.5), ("500vs", 500 * VS, 0.15)):
    for hu in ("none", "reference", "estimate"):
        write(f"telescope/{label}_hu_{hu}.json", {
            "description": (f"Paper Section 4 telescope mount, reference sine of period 30 s with peak "
                            f"velocity {label.replace('vs', ' v_s')} (v_s = 7.268e-5 rad/s), h_u = {hu}, "
                            f"friction fc = {fc} (the paper's h_u level for this experiment, assumed to "
                            "be the plant's true level too), ft = 1e3. ASSUMED current-loop lag "
                            "T = 0.5 ms per axis (not given in the paper). 10 kHz sampled loop, "
                            "zero-order-hold observer, 32-bit absolute encoders."),
            "plant": {"B": [[0.2, 0.0], [0.0, 1.0 / 30.0]], "T": [0.0005, 0.0005]},
            "gains": {"Kp": [225, 225], "Kd": [24, 24], "K1": [1200, 240],
                      "K2": [570000, 22800], "K3": [1e8, 800000]},
            "compensation": {"w_c": True, "h_u": hu},
            "disturbance": {"friction": {"fc": fc, "ft": 1000.0}},
            "trajectory": {"type": "sine", "amplitude": peak / W, "omega": W},
            "simulation": {"t_final": 30.0, "mode": "sampled", "sample_rate": 10000.0,
                           "observer": "zoh", "encoder_bits": 32, "output_rate": 100.0},
        })
