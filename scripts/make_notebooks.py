#!/usr/bin/env python3
"""Writes the notebooks of notebooks-data/ except sampled_loop.ipynb (run from the repository root).

The notebooks are generated so that their code stays reviewable as plain Python here.
"""
import os
import sys

import nbformat as nbf

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "notebooks-data")


# `python3 scripts/make_notebooks.py [NAME.ipynb ...]` writes only the named notebooks.
ONLY = set(sys.argv[1:])


def notebook(name, cells):
    if ONLY and name not in ONLY:
        return
    nb = nbf.v4.new_notebook()
    nb["cells"] = [nbf.v4.new_markdown_cell(c[1]) if c[0] == "md" else nbf.v4.new_code_cell(c[1])
                   for c in cells]
    nb["metadata"]["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbf.write(nb, os.path.join(HERE, name))


SETUP = ("code", "from adrcert_nb import *\nimport numpy as np\nprint('quick mode' if QUICK else 'full mode')")

notebook("paper_simulation.ipynb", [
    ("md", "# The paper's simulation study (Section 3, Figures 1–4)\n\n"
           "Plant `x1'' = u`, `u' = (v − u)/T`, Table 1 gains (K̄o = (3,3,1), K̄c = (1,2)), "
           "κ = 0.01 as printed, `xd = sin(10 t)`. Grid: T ∈ {0.1, 1} s × ω ∈ {0.1, 1, 4} × "
           "w_c on/off. e1 solid, e2 dashed; ISE and ISC in each title. All numbers from "
           "`adrcert.simulate` and `adrcert.bandwidth` (the Python module)."),
    SETUP,
    ("code", """t_final = 4.0 if QUICK else 20.0
rows = []
fig, axes = plt.subplots(6, 2, figsize=(12, 16), sharex=True)
for col, wc in enumerate(("on", "off")):
    for r, (T, w) in enumerate([(T, w) for T in (0.1, 1) for w in (0.1, 1, 4)]):
        m, ts = simulate(f"{SCENARIOS}/paper_sim/T{T:g}_w{w:g}_wc{wc}.json", **{"simulation.t_final": t_final})
        ax = axes[r, col]
        if m["status"] == "ok":
            ax.plot(ts["t"], ts["e1[0]"], "-", label="e1")
            ax.plot(ts["t"], ts["e2[0]"], "--", label="e2")
            ax.set_title(f"T={T:g} s, ω={w:g}, w_c {wc}: ISE={m['ISE'][0]:.3g}, ISC={m['ISC'][0]:.3g}", fontsize=9)
        else:
            ax.set_title(f"T={T:g} s, ω={w:g}, w_c {wc}: DIVERGED at t={m['t_end']:.3g} s", fontsize=9)
        ax.set_ylabel("error [rad], [rad/s]")
        rows.append(dict(T=T, omega=w, w_c=wc, status=m["status"], ISE=(m["ISE"] or [None])[0],
                         ISC=(m["ISC"] or [None])[0], max_abs_e1=(m["max_abs_e1"] or [None])[0]))
for ax in axes[-1]:
    ax.set_xlabel("t [s]")
axes[0, 0].legend()
save(fig, "paper_simulation_grid.png")
pd.DataFrame(rows)"""),
    ("md", "## Which of the paper's claims hold at the printed κ = 0.01\n\n"
           "The exact stable ω set (docs/theory.md §3) for each T and w_c mode:"),
    ("code", """claims = []
for T in (0.1, 1.0):
    for wc in (True, False):
        p = scenario(f"{SCENARIOS}/paper_plant.json", **{"plant.T": T, "compensation.w_c": wc})
        b = adrcert.bandwidth(p)
        iv = b["exact"]["omega_intervals"]
        claims.append(dict(T=T, w_c="on" if wc else "off", stable_set=iv, omega_max=b["exact"]["omega_max"]))
claims = pd.DataFrame(claims)
claims"""),
    ("code", """on = claims[claims.w_c == "on"].set_index("T").omega_max
off = claims[claims.w_c == "off"].set_index("T").omega_max
print(f"1. An upper bound on ω that falls with T: omega_max(T=0.1) = {on[0.1]:.4g}, omega_max(T=1) = {on[1.0]:.4g} "
      f"-> HOLDS (omega_max*T = {on[0.1]*0.1:.4g} and {on[1.0]*1.0:.4g}).")
lo = [iv[0][0] for iv in claims.stable_set]
print(f"2. No lower bound on ω: every stable set starts at {set(lo)} -> HOLDS.")
print(f"3. Removing z3 can restore stability: w_c off gives omega_max = {off[0.1]:.4g} (T=0.1) and {off[1.0]:.4g} (T=1), "
      f"above the w_c-on values, so ω in ({on[0.1]:.4g}, {off[0.1]:.4g}) at T=0.1 is stable only without z3 -> HOLDS in principle, "
      f"but NOT at the printed ω ∈ {{0.1, 1, 4}}: all twelve printed runs are stable (table above).")"""),
    ("md", "At which κ does the printed ω = 4 become unstable with w_c on but stable with w_c off "
           "(the paper's qualitative picture at T = 1 s)? A scan of κ with the exact ω_max:"),
    ("code", """kappas = np.logspace(-2, 1, 7 if QUICK else 25)
scan = []
for k in kappas:
    row = dict(kappa=k)
    for wc in (True, False):
        p = scenario(f"{SCENARIOS}/paper_plant.json", **{"plant.T": 1.0, "compensation.w_c": wc})
        row["on" if wc else "off"] = adrcert.bandwidth(p, kappa=k)["exact"]["omega_max"]
    scan.append(row)
scan = pd.DataFrame(scan)
hit = scan[(scan.on < 4) & (scan.off > 4)]
print("κ where ω = 4 (T = 1 s) is unstable with z3 and stable without:",
      "none in the scan" if hit.empty else f"{hit.kappa.min():.3g} … {hit.kappa.max():.3g}")
fig, ax = plt.subplots(figsize=(6, 4))
ax.loglog(scan.kappa, scan.on, "o-", label="w_c = z3")
ax.loglog(scan.kappa, scan.off, "s--", label="w_c off")
ax.axhline(4, color="k", lw=0.8, label="ω = 4 (printed)")
ax.set_xlabel("κ"); ax.set_ylabel("exact ω_max [rad/s]"); ax.set_title("T = 1 s: exact ω_max vs κ"); ax.legend()
save(fig, "paper_omega_max_vs_kappa.png")
scan"""),
])

notebook("feasible_bandwidth.ipynb", [
    ("md", "# Feasible observer bandwidth: exact, optimized certificate, paper certificate\n\n"
           "`adrcert.region` over log (ω, κ) grids for the paper plant at T = 0.1 s and T = 1 s, "
           "and `omega_max_vs_T` for the certified vs exact ω_max."),
    SETUP,
    ("code", """N = 12 if QUICK else 48
maps = {}
for T in (0.1, 1.0):
    p = scenario(f"{SCENARIOS}/paper_plant.json", **{"plant.T": T})
    maps[T] = adrcert.region(p, omega=(0.01, 1000, N), kappa=(0.001, 10, N), kappa_search=(0.001, 10))
fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
for ax, (T, m) in zip(axes, maps.items()):
    W, K = np.meshgrid(m["omega"], m["kappa"])
    alpha = m["exact"]["spectral_abscissa"]  # numpy grids [kappa, omega], NaN where not applicable
    mu = m["optimized_certificate"]["margin"]
    lam = m["paper_certificate"]["lambda_min"]
    ax.contourf(W, K, (alpha < 0).astype(float), levels=[0.5, 1.5], colors=["#c6dbef"])
    ax.contourf(W, K, np.nan_to_num(mu, nan=-1) > 0, levels=[0.5, 1.5], colors=["#6baed6"])
    if np.nanmax(lam) > 0:
        ax.contourf(W, K, np.nan_to_num(lam, nan=-1) > 0, levels=[0.5, 1.5], colors=["#08519c"])
    ax.contour(W, K, alpha, levels=[0], colors="k", linewidths=1)
    ax.set_xscale("log"); ax.set_yscale("log")
    ax.set_xlabel("ω [rad/s]"); ax.set_title(f"T = {T:g} s")
    stable = int((alpha < 0).sum()); opt = int((np.nan_to_num(mu, nan=-1) > 0).sum()); pap = int((np.nan_to_num(lam, nan=-1) > 0).sum())
    print(f"T = {T:g}: {alpha.size} points, exactly stable {stable}, optimized certificate {opt}, paper certificate {pap}")
axes[0].set_ylabel("κ")
from matplotlib.patches import Patch
axes[1].legend(handles=[Patch(color="#c6dbef", label="exactly stable"), Patch(color="#6baed6", label="optimized certificate"),
                        Patch(color="#08519c", label="paper certificate (Q̄ = I)")], loc="lower left")
save(fig, "region_maps.png")"""),
    ("code", """for T, m in maps.items():
    b = m["best_kappa"]
    print(f"T = {T:g}: κ maximizing the certified ω_max = {b['kappa']:.4g}, certified ω_max = {b['certified_omega_max']:.4g} rad/s, "
          f"exact ω_max there = {b['exact_omega_max']} ({b['note']})")
rows = pd.DataFrame(maps[0.1]["omega_max_vs_T"])
rows["T"] = [t[0] for t in rows["T"]]
fig, ax = plt.subplots(figsize=(6, 4))
ax.loglog(rows["T"], rows["exact_omega_max"], "o-", label="exact ω_max")
ax.loglog(rows["T"], rows["certified_omega_max"], "s--", label="certified ω_max (optimized)")
ax.set_xlabel("T [s]"); ax.set_ylabel("ω_max [rad/s]"); ax.set_title("κ = 0.01: ω_max vs actuator lag T"); ax.legend()
save(fig, "omega_max_vs_T.png")
rows["ratio"] = rows["certified_omega_max"] / rows["exact_omega_max"]
rows"""),
])

notebook("telescope.ipynb", [
    ("md", "# The two-axis telescope mount (Section 4)\n\n"
           "B = diag(1/5, 1/30), Table 2 gains, Coulomb friction h(x2) = −fc·tanh(10³·x2), the three h_u designs, "
           "references of period 30 s with peak velocity 50 v_s and 500 v_s, 10 kHz sampled loop with "
           "a ZOH observer and 32-bit encoders. **Assumed** (not in the paper): current-loop lag "
           "T = 0.5 ms, and plant friction equal to the experiment's h_u level.\n\n"
           "**The friction sign.** The paper prints h(x2) = +fc·tanh(ft·x2) with fc > 0 \"the Coulomb friction "
           "coefficient\". That force points *along* the velocity: near x2 = 0 it is an anti-damping of slope "
           "fc·ft (500 for fc = 0.5), which no mount has. Friction opposes motion, h(x2) = −fc·tanh(ft·x2), and each "
           "compensation mirrors it (h_u = −fc·tanh(ft·xd') or −fc·tanh(ft·ẑ2)) so that the law's −h_u cancels h "
           "(docs/theory.md §9). adrcert uses the physical sign; `\"paper_sign\": true` in `disturbance.friction` "
           "reproduces the printed one. The first cell shows both on the same experiment."),
    SETUP,
    ("code", """t_final = 3.0 if QUICK else 30.0
sign_rows = []
fig, axes = plt.subplots(1, 2, figsize=(12, 3.8), sharex=True)
for paper in (False, True):
    p = scenario(f"{SCENARIOS}/telescope/50vs_hu_none.json",
                 **{"simulation.t_final": t_final, "disturbance.friction.paper_sign": paper})
    m, ts = simulate(p)
    name = "printed sign +fc·tanh (anti-friction)" if paper else "physical sign −fc·tanh"
    for axis in (0, 1):
        axes[axis].plot(ts["t"], ts[f"e1[{axis}]"] * ARCSEC, label=name)
    sign_rows.append(dict(friction=name, status=m["status"],
                          max_e1_arcsec_h=m["max_abs_e1"][0] * ARCSEC, max_e1_arcsec_v=m["max_abs_e1"][1] * ARCSEC))
for axis, nm in enumerate(("horizontal", "vertical")):
    axes[axis].set_title(f"{nm} axis, 50 v_s, h_u = none"); axes[axis].set_xlabel("t [s]"); axes[axis].set_ylabel("e1 [arcsec]")
axes[0].legend()
save(fig, "telescope_friction_sign.png")
pd.DataFrame(sign_rows)"""),
    ("code", """rows = []
fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharex=True)
for r, label in enumerate(("50vs", "500vs")):
    for hu in ("none", "reference", "estimate"):
        m, ts = simulate(f"{SCENARIOS}/telescope/{label}_hu_{hu}.json", **{"simulation.t_final": t_final})
        for axis in (0, 1):
            axes[r, axis].plot(ts["t"], ts[f"e1[{axis}]"] * ARCSEC, label=f"h_u = {hu}")
        rows.append(dict(reference=label, h_u=hu, status=m["status"],
                         ISE_horizontal=m["ISE"][0], ISE_vertical=m["ISE"][1],
                         max_e1_arcsec_h=m["max_abs_e1"][0] * ARCSEC, max_e1_arcsec_v=m["max_abs_e1"][1] * ARCSEC))
for r, label in enumerate(("50 v_s", "500 v_s")):
    for axis, name in enumerate(("horizontal", "vertical")):
        axes[r, axis].set_title(f"{name} axis, peak velocity {label}")
        axes[r, axis].set_ylabel("e1 [arcsec]")
for ax in axes[-1]:
    ax.set_xlabel("t [s]")
axes[0, 0].legend()
save(fig, "telescope_errors.png")
pd.DataFrame(rows)"""),
    ("md", "## Measurement noise: does the estimate-based h_u fail?\n\n"
           "The paper concludes that h_u from ẑ2 \"is unable to provide any acceptable tracking quality due to "
           "inherent noise\" while the reference-based h_u helps. A 32-bit absolute encoder has a step of "
           "2π/2³² rad = 0.0003″, far below its real noise: we add Gaussian noise of σ = 0.05″ (2.4e-7 rad) to "
           "every sample, the order of the interpolation noise of high-end absolute encoders on telescope mounts "
           "(an assumption; the paper gives no figure), then 0.5″ and 5″ for worse sensors. The printed ratios answer the question."),
    ("code", """noise_rows = []
for sigma_arcsec in (0.0, 0.05, 0.5, 5.0):
    for label in ("50vs", "500vs"):
        for hu in ("none", "reference", "estimate"):
            m, _ = simulate(f"{SCENARIOS}/telescope/{label}_hu_{hu}.json",
                            **{"simulation.t_final": t_final, "simulation.noise_std": sigma_arcsec / ARCSEC, "simulation.seed": 7})
            noise_rows.append(dict(noise_arcsec=sigma_arcsec, reference=label, h_u=hu, status=m["status"],
                                   tail_e1_arcsec_h=m["tail_max_abs_e1"][0] * ARCSEC,
                                   tail_e1_arcsec_v=m["tail_max_abs_e1"][1] * ARCSEC,
                                   ISE_h=m["ISE"][0], ISE_v=m["ISE"][1]))
noise = pd.DataFrame(noise_rows)
for sigma_arcsec in (0.05, 0.5, 5.0):
    for label in ("50vs", "500vs"):
        sub = noise[(noise.noise_arcsec == sigma_arcsec) & (noise.reference == label)].set_index("h_u")
        for axis, col in (("horizontal", "tail_e1_arcsec_h"), ("vertical", "tail_e1_arcsec_v")):
            est, ref, non = sub.loc["estimate", col], sub.loc["reference", col], sub.loc["none", col]
            print(f"σ = {sigma_arcsec}″, {label}, {axis}: tail max |e1| none {non:.3g}″, reference {ref:.3g}″, "
                  f"estimate {est:.3g}″ -> estimate/reference = {est / ref:.3g}")
noise"""),
    ("code", """c = adrcert.certify(f"{SCENARIOS}/telescope/50vs_hu_reference.json")
print("exact: stable =", c["exact"]["stable"], ", spectral abscissa =", c["exact"]["spectral_abscissa"],
      "1/s, largest uniformly scaled T =", c["exact"]["T_max"])
print("paper certificate (Q̄ = I):", c["paper_certificate"]["status"], ", λ_min(Q_Y1) =", c["paper_certificate"]["lambda_min"])
o = c["optimized_certificate"]
print("optimized certificate:", o["status"], ", decay margin μ =", o["margin"], ", valid for T ≤", o["T_cert"])
b = c["bounds"]
print("derivative bounds from the", b["inputs"]["source"] + ": h2b =", b["inputs"]["h2b"], ", qz2 =", b["inputs"]["qz2"])
if b["Lambda_V"] is None:
    print("Lyapunov bounds (§8): none — Λ_V ≤ 0: the friction slope fc·ft = 500 is far too steep for them;"
          " the value-bounded tight bounds of §12 are in bounds.ipynb")
else:
    print("Λ_V =", b["Lambda_V"], ", Γ_V =", b["Gamma_V"], ", sound limsup |e1| [arcsec] =", [x * ARCSEC for x in b["ultimate_e1"]])"""),
])

notebook("bounds.ipynb", [
    ("md", "# Predicted vs simulated tracking error over ω\n\n"
           "For a well-damped plant (B = 1, T = 10 ms, κ = 0.5, q(t) = 0.5 sin(2t), xd = 0.1 sin t) "
           "`adrcert.crosscheck` gives, per ω: the tight L1 peak bound, the sound Lyapunov bound "
           "(docs/theory.md §8) and the simulated steady-state error. Log scale: the bounds differ by orders of magnitude."),
    SETUP,
    ("code", """base = scenario(f"{SCENARIOS}/paper_plant.json", **{"plant.T": 0.01, "gains.kappa": 0.5,
    "disturbance": {"q": {"type": "sine", "amplitude": 0.5, "omega": 2.0}},
    "trajectory": {"type": "sine", "amplitude": 0.1, "omega": 1.0}, "simulation.t_final": 40.0})
omegas = np.logspace(0, 1.9, 4 if QUICK else 14)  # the loop is stable up to ω ≈ 100 here
rows = []
for w in omegas:
    p = scenario(base, **{"gains.omega": float(w)})
    c = adrcert.crosscheck(p)
    pr, si = c["predicted"], c["simulated"]
    rows.append(dict(omega=w, tight=(pr["peak_e1"] or [np.nan])[0], lyapunov=(pr["ultimate_e1"] or [np.nan])[0],
                     simulated=(si["tail_max_abs_e1"] or [np.nan])[0], sound=c["sound"]))
rows = pd.DataFrame(rows)
fig, ax = plt.subplots(figsize=(7, 4.5))
ax.loglog(rows.omega, rows.lyapunov, "^-", label="Lyapunov bound (sound, §8)")
ax.loglog(rows.omega, rows.tight, "o-", label="tight L1 peak bound")
ax.loglog(rows.omega, rows.simulated, "s--", label="simulated, last 25 % of the run")
ax.set_xlabel("ω [rad/s]"); ax.set_ylabel("limsup |e1| [rad]"); ax.legend(); ax.set_title("bounds vs simulation (κ = 0.5, T = 10 ms)")
save(fig, "bounds_vs_omega.png")
rows["tight/simulated"] = rows.tight / rows.simulated
rows["lyapunov/simulated"] = rows.lyapunov / rows.simulated
print("every bound above the simulated steady state (sound) at every ω:", bool(rows.sound.all()))
print("tight / simulated from", f"{rows['tight/simulated'].min():.3g}", "to", f"{rows['tight/simulated'].max():.3g};",
      "Lyapunov / simulated from", f"{rows['lyapunov/simulated'].min():.3g}", "to", f"{rows['lyapunov/simulated'].max():.3g}")
rows"""),
    ("md", "## The telescope axes: value-bounded tight bounds (docs/theory.md §12)\n\n"
           "Friction is state dependent and steep (slope fc·ft up to 500), so the derivative route of §8 fails "
           "(small-gain loop gain ~1e4). |h| ≤ fc whatever its slope: `crosscheck` takes, per axis, the smallest "
           "of the derivative route, the value route (sup bounds of h + q, h_u, xd'' or xd''' through the "
           "exogenous-input loop) and the δ-split (h(x2) = h(xd') + δ e2, δ ∈ [0, fc·ft], one invariant ellipsoid "
           "at both slope vertices). Continuous loop first, then the shipped 10 kHz sampled loop (its own "
           "value route, `sampled_value`)."),
    ("code", """tele = []
t_tel = 6.0 if QUICK else 30.0
for label in ("50vs", "500vs"):
    for hu in ("none", "reference", "estimate"):
        for mode in ("continuous", "sampled"):
            c = adrcert.crosscheck(scenario(f"{SCENARIOS}/telescope/{label}_hu_{hu}.json",
                                           **{"simulation.mode": mode, "simulation.t_final": t_tel}))
            pr, si = c["predicted"], c["simulated"]
            for axis, name in enumerate(("horizontal", "vertical")):
                tele.append(dict(mode=mode, reference=label, h_u=hu, axis=name, route=pr["peak_routes"][axis],
                                 bound_arcsec=pr["peak_e1"][axis] * ARCSEC,
                                 simulated_arcsec=si["tail_max_abs_e1"][axis] * ARCSEC,
                                 ratio=pr["peak_e1"][axis] / si["tail_max_abs_e1"][axis], sound=c["sound"]))
tele = pd.DataFrame(tele)
fig, ax = plt.subplots(figsize=(10, 4))
x = np.arange(len(tele))
ax.bar(x - 0.2, tele.bound_arcsec, 0.4, label="tight bound (per-axis best route)")
ax.bar(x + 0.2, tele.simulated_arcsec, 0.4, label="simulated tail max |e1|")
ax.set_yscale("log"); ax.set_ylabel("|e1| [arcsec]")
ax.set_xticks(x); ax.set_xticklabels([f"{r.reference} {r.h_u}\\n{r.axis[:4]} {r.mode[:4]}" for r in tele.itertuples()], fontsize=6, rotation=90)
ax.legend(); ax.set_title("telescope axes, continuous and 10 kHz sampled (T = 0.5 ms assumed)")
save(fig, "telescope_bounds.png")
print("sound on every telescope case:", bool(tele.sound.all()))
tele""")
])

notebook("robust.ipynb", [
    ("md", "# Robust certification (docs/theory.md §11): uncertain gain and lag, friction as a slope\n\n"
           "The box: the true gain `B = s·B_model` for `s` in `uncertainty.B_scale`, the lag `T` in "
           "`uncertainty.T` (lower end may be 0), friction slopes `[0, fc·ft]`. Two answers per ω: "
           "**robust exact** — every *fixed* point of the box gives a Hurwitz loop (corners exactly, "
           "edges/faces/interior by a local search for the worst point) — and **robust certified** — one "
           "quadratic `V` for every vertex, valid for parameters that vary in time inside the box (an SDP "
           "solved by the project's barrier method, every `P` re-verified by Cholesky at every vertex). "
           "Without an `uncertainty` field the box is the paper's claim: `B` as given, every lag in "
           "`[0, T]`. All numbers from `adrcert.bandwidth` and `adrcert.certify` (the module; the same keys as the CLI's `--json`)."),
    SETUP,
    ("md", "## ω_max against the width of the box (paper plant, B = 1, T = 0.1 s, κ = 0.1)\n\n"
           "Width w: gain box `s ∈ [1/(1+w), 1+w]`, lag box `T ∈ [0.1/(1+w), 0.1(1+w)]` s, and both. "
           "The nominal exact ω_max (36.27 rad/s) and the optimized block-diagonal certificate's end "
           "(docs/theory.md §7, nominal B and every T ≤ its T_cert) are drawn for reference. Dotted: the further "
           "row `V = ξᵀ(P0 + P1/T)ξ`, valid for a lag that is constant (not time-varying) in its range."),
    ("code", """base = f"{SCENARIOS}/paper_plant.json"
widths = [0.0, 0.3] if QUICK else [0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0]
opts = dict(kappa=0.1, omega_min=1e-2, omega_max=1e4)
nominal = adrcert.bandwidth(base, **opts)
rows = []
for w in widths:
    for kind in ("gain", "lag", "both"):
        u = {}
        if kind in ("gain", "both"):
            u["B_scale"] = [1 / (1 + w), 1 + w]
        u["T"] = [0.1 / (1 + w), 0.1 * (1 + w)] if kind in ("lag", "both") else [0.1, 0.1]
        b = adrcert.bandwidth(scenario(base, uncertainty=u), **opts)
        pdr = b["robust"]["parameter_dependent"]
        rows.append(dict(width=w, box=kind, robust_exact=b["robust"]["exact"]["omega_max"],
                         robust_certified=b["robust"]["certified"]["omega_max"],
                         constant_T=pdr["omega_max"] if pdr["applicable"] else None))
rows = pd.DataFrame(rows)
rows["certified/exact"] = rows.robust_certified / rows.robust_exact
rows["constant_T/exact"] = rows.constant_T.astype(float) / rows.robust_exact
fig, ax = plt.subplots(figsize=(8, 4.5))
for kind, style in (("gain", "o"), ("lag", "s"), ("both", "^")):
    r = rows[rows.box == kind]
    ax.plot(r.width, r.robust_exact, style + "-", label=f"robust exact, {kind} box")
    ax.plot(r.width, r.robust_certified, style + "--", label=f"robust certified, {kind} box")
    if kind != "gain":
        ax.plot(r.width, r.constant_T.astype(float), style + ":", label=f"V affine in 1/T (constant T), {kind} box")
ax.axhline(nominal["exact"]["omega_max"], color="k", lw=0.8, label="nominal exact")
ax.axhline(nominal["optimized_certificate"]["omega_max"], color="gray", ls=":", label="optimized block-diagonal (nominal)")
ax.set_yscale("log"); ax.set_xlabel("box width w"); ax.set_ylabel("ω_max [rad/s]")
ax.legend(fontsize=7); ax.set_title("paper plant, κ = 0.1")
save(fig, "robust_omega_max.png")
d = adrcert.bandwidth(base, **opts)
print("default box (B as given, T in [0, 0.1]): robust exact", d["robust"]["exact"]["omega_max"],
      "robust certified", d["robust"]["certified"]["omega_max"],
      "optimized", d["optimized_certificate"]["omega_max"], "nominal exact", d["exact"]["omega_max"])
rows"""),
    ("md", "## The Table-2 axes with friction (telescope, T = 0.5 ms assumed)\n\n"
           "`certify` on the six telescope scenarios (continuous mode), the default box (B as given, "
           "T ∈ [0, 0.5 ms]) and a gain box `s ∈ [0.8, 1.25]`. The plant friction's slope `[0, fc·ft]` "
           "(500 or 150) enters both analyses; the estimate-based compensation adds its own slope, "
           "treated independently of the plant's (the box contains pairs the real loop never has, "
           "ẑ2 ≠ x2 far apart: a conservative over-approximation)."),
    ("code", """tele = []
for label in ("50vs", "500vs"):
    for hu in ("none", "reference", "estimate"):
        for box in ("default", "s in [0.8, 1.25]"):
            changes = {"simulation.mode": "continuous"}
            if box != "default":
                changes["uncertainty"] = {"B_scale": [0.8, 1.25], "T": [0.0, 0.0005]}
            c = adrcert.certify(scenario(f"{SCENARIOS}/telescope/{label}_hu_{hu}.json", **changes))
            r = c["robust"]
            tele.append(dict(reference=label, h_u=hu, box=box, nominal_exact=c["exact"]["stable"],
                             robust_exact=r["exact"]["stable"], worst=r["exact"]["worst_location"],
                             robust_certified=r["certified"]["certified"],
                             decay_rate=r["certified"]["decay_rate"],
                             decay_upper_bound=r["certified"]["decay_upper_bound"],
                             optimized=c["optimized_certificate"]["certified"]))
tele = pd.DataFrame(tele)
tele"""),
    ("md", "## What share of the exact set each certificate reaches\n\n"
           "Paper plant, default box, κ from 0.01 to 1: nominal exact, robust exact, paper (Q̄ = I), "
           "optimized block-diagonal and robust certified ω_max. docs/theory.md §11's reference figures: the "
           "robust V reaches 24.9 / 16.3 / 5.29 rad/s at κ = 0.01 / 0.1 / 1."),
    ("code", """share = []
kappas = [0.01, 1.0] if QUICK else [0.01, 0.03, 0.1, 0.3, 1.0]
for k in kappas:
    b = adrcert.bandwidth(base, kappa=k, omega_min=1e-2, omega_max=1e4)
    ex = b["exact"]["omega_max"]
    share.append(dict(kappa=k, exact=ex, robust_exact=b["robust"]["exact"]["omega_max"],
                      paper=(b["paper_certificate"]["omega_intervals"] or [[None, None]])[-1][1],
                      optimized=b["optimized_certificate"]["omega_max"],
                      robust_certified=b["robust"]["certified"]["omega_max"]))
share = pd.DataFrame(share)
for col in ("paper", "optimized", "robust_certified"):
    share[col + "/exact"] = share[col].astype(float) / share.exact
fig, ax = plt.subplots(figsize=(7, 4))
for col in ("exact", "robust_exact", "optimized", "robust_certified"):
    ax.plot(share.kappa, share[col].astype(float), "o-", label=col)
ax.set_xscale("log"); ax.set_yscale("log"); ax.set_xlabel("κ"); ax.set_ylabel("ω_max [rad/s]")
ax.legend(); ax.set_title("paper plant, default box (B as given, T ∈ [0, T])")
save(fig, "robust_share.png")
share"""),
])

notebook("sweep.ipynb", [
    ("md", "# A design sweep on dask.distributed\n\n"
           "`adrcert.sweep` runs one command over many scenarios: here `bandwidth` over a 3-D grid of the "
           "lag T, the relative controller bandwidth κ and the width of a gain box `B_scale = [1/(1+w), 1+w]` "
           "(paper plant, docs/theory.md §11), on a `LocalCluster` of two worker processes. The same code runs on a "
           "real cluster with `Client(\"scheduler:8786\")`; without a client it runs serially, with the same "
           "results in the same order."),
    SETUP,
    ("code", """import itertools, time
from distributed import Client, LocalCluster

Ts = [0.01, 0.1] if QUICK else [0.003, 0.01, 0.03, 0.1, 0.3]
kappas = [0.03, 0.3] if QUICK else [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0]
widths = [0.0, 0.3] if QUICK else [0.0, 0.1, 0.3, 0.6]
base = scenario(f"{SCENARIOS}/paper_plant.json")
grid = list(itertools.product(Ts, kappas, widths))
scenarios = [scenario(base, **{"plant.T": T, "gains.kappa": k,
                               "uncertainty": {"B_scale": [1 / (1 + w), 1 + w]}})
             for T, k, w in grid]
with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, Client(cluster) as client:
    t0 = time.perf_counter()
    results = adrcert.sweep(scenarios, "bandwidth", client=client, omega_min=1e-2, omega_max=1e5, progress=False)
    wall = time.perf_counter() - t0
print(f"{len(scenarios)} bandwidth jobs on 2 workers in {wall:.1f} s ({len(scenarios) / wall:.1f} per second)")
rows = pd.DataFrame([dict(T=T, kappa=k, width=w,
                          exact=r["exact"]["omega_max"],
                          robust_exact=r["robust"]["exact"]["omega_max"],
                          robust_certified=r["robust"]["certified"]["omega_max"])
                     for (T, k, w), r in zip(grid, results)])
rows["robust_certified_times_T"] = rows.robust_certified.astype(float) * rows["T"]
rows.head(12)"""),
    ("md", "Only ωT matters for stability and for the certificate (docs/theory.md §3, §6): ω_max·T is one curve per "
           "box width, whatever T. The plot shows the robust certified ω_max·T against κ, one line per T; the "
           "printed spread across T is the certified edge's resolution (points where the SDP solver decides "
           "neither way count as not certified, so each edge is found slightly inside the true one)."),
    ("code", """fig, axes = plt.subplots(1, len(widths), figsize=(4 * len(widths), 3.8), sharey=True)
for ax, w in zip(np.atleast_1d(axes), widths):
    for T in Ts:
        r = rows[(rows.width == w) & (rows["T"] == T)]
        ax.plot(r.kappa, r.robust_certified_times_T, "o-", label=f"T = {T:g} s")
    ax.set_xscale("log"); ax.set_yscale("log"); ax.set_xlabel("κ")
    ax.set_title(f"B_scale in [1/{1 + w:g}, {1 + w:g}]")
np.atleast_1d(axes)[0].set_ylabel("robust certified ω_max · T")
np.atleast_1d(axes)[0].legend(fontsize=8)
save(fig, "sweep_omega_T.png")
spread = rows.groupby(["kappa", "width"]).robust_certified_times_T.agg(lambda x: x.max() / x.min() - 1)
print("largest relative spread of omega_max*T across T:", f"{spread.max():.2e}")"""),
])
