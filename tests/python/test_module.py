"""The module against the CLI, its validation, its numpy shapes and the identities between
its building blocks (docs/theory.md section numbers in the comments)."""
import json
import os
import threading
import time
import warnings

import numpy as np
import pytest

import adrcert
from conftest import PAPER, SCENARIOS, cli, plain, shipped



def quiet(fn, *args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return fn(*args, **kw)


@pytest.mark.parametrize("command", ["certify", "bandwidth", "simulate", "crosscheck"])
@pytest.mark.parametrize("path", shipped(), ids=os.path.basename)
def test_module_equals_cli(command, path):
    # All 21 shipped scenarios, the four commands: the same keys and the same numbers.
    rc, expected, err = cli(command, path)
    assert rc == 0, err
    assert plain(quiet(getattr(adrcert, command), path)) == expected


def test_options_match_the_cli_flags():
    path = os.path.join(SCENARIOS, "paper_plant.json")
    rc, expected, _ = cli("bandwidth", path, "--kappa", "0.3", "--omega-min", "0.5",
                          "--omega-max", "5000", "--points-per-decade", "20")
    assert rc == 0
    got = adrcert.bandwidth(path, kappa=0.3, omega_min=0.5, omega_max=5000, points_per_decade=20)
    assert plain(got) == expected
    rc, expected, _ = cli("region", path, "--omega", "0.1:100:5", "--kappa", "0.01:1:4",
                          "--kappa-search", "0.01:1", "--threads", "1")
    assert rc == 0
    got = adrcert.region(path, omega=(0.1, 100, 5), kappa=(0.01, 1, 4), kappa_search=(0.01, 1),
                         threads=1)
    assert plain(got) == expected
    rc, expected, _ = cli("region", path, "--omega", "0.1:100:5", "--kappa", "0.01:1:4",
                          "--no-margins")
    assert rc == 0
    got = adrcert.region(path, omega=(0.1, 100, 5), kappa=(0.01, 1, 4), margins=False)
    assert plain(got) == expected
    rc, expected, _ = cli("tune", path, "--bound", "lyapunov")
    assert rc == 0
    assert plain(adrcert.tune(path, bound="lyapunov")) == expected


def test_a_dict_equals_its_file(tmp_path, paper):
    f = tmp_path / "s.json"
    f.write_text(json.dumps(paper))
    a, b = adrcert.certify(paper), adrcert.certify(str(f))
    a["scenario"].pop("source")
    b["scenario"].pop("source")
    assert plain(a) == plain(b)
    # os.PathLike works as a path.
    assert adrcert.scenario(f)["source"] == str(f)


def test_numpy_values_are_accepted_in_scenarios(paper):
    arr = json.loads(json.dumps(paper))
    arr["plant"] = {"B": np.eye(1), "T": np.array([0.1])}
    arr["gains"]["observer"] = np.array([3, 3, 1], dtype=np.int64)
    arr["gains"]["omega"] = np.float32(4.0)
    arr["trajectory"]["amplitude"] = np.float64(1.0)
    assert plain(adrcert.bandwidth(arr)) == plain(adrcert.bandwidth(paper))


# ----------------------------------------------------------------------------------------
# Bad input: ValueError with the CLI's message.

HOSTILE = {
    "negative_T": {"plant": {"B": 1, "T": -1}},
    "unknown_key": dict(PAPER, extra=1),
    "string_B": dict(PAPER, plant={"B": "one", "T": 0.1}),
    "no_gains": {"plant": {"B": 1, "T": 0.1}},
    "bad_uncertainty": dict(PAPER, uncertainty={"B_scale": [2, 1]}),
    "singular_B": dict(PAPER, plant={"B": [[1, 1], [1, 1]], "T": [0.1, 0.1]}),
}


@pytest.mark.parametrize("case", sorted(HOSTILE))
def test_bad_scenarios_raise_the_cli_message(case, tmp_path):
    f = tmp_path / (case + ".json")
    f.write_text(json.dumps(HOSTILE[case]))
    rc, _, err = cli("certify", str(f))
    assert rc == 2
    with pytest.raises(ValueError) as e:
        adrcert.certify(str(f))
    assert "adrcert: error: " + str(e.value) == err.strip()
    # A dict gives the same message, its source called "scenario".
    with pytest.raises(ValueError) as d:
        adrcert.certify(HOSTILE[case])
    assert str(d.value) == str(e.value).replace(str(f), "scenario", 1)


class Weird:
    pass


@pytest.mark.parametrize("scenario, message", [
    ({"plant": {"B": 1, "T": float("nan")}}, "plant.T = nan: expected a finite number"),
    ({"plant": {"B": float("inf"), "T": 0.1}}, "plant.B = inf: expected a finite number"),
    ({"plant": {"B": 1, "T": [0.1, 10 ** 400]}}, "plant.T[1] = "),
    ({1: 2}, "scenario: key 1: expected a str key"),
    # a lone surrogate cannot be encoded: bad input (ValueError), shown escaped
    ({"\ud800": 1}, "scenario: key '\\ud800': expected a str that UTF-8 can encode"),
    ({"description": "a\ud800"}, "description 'a\\ud800': expected a str that UTF-8"),
    # echoed input is escaped: an ESC in a key cannot reach the terminal
    ({"plant": {"B": 1, "T": 0.1}, "k\x1b[2Jy": 1}, "unknown key 'k\\e[2Jy'"),
    ({"plant": {"B": Weird()}}, "plant.B = <"),
    (42, "scenario = 42: expected a dict (the scenario JSON) or a path"),
    ("/nonexistent/file.json", "/nonexistent/file.json"),
])
def test_bad_python_values(scenario, message):
    with pytest.raises(ValueError) as e:
        adrcert.certify(scenario)
    assert message in str(e.value)


def test_a_list_that_contains_itself():
    x = []
    x.append(x)
    with pytest.raises(ValueError, match="nested deeper than 64 levels"):
        adrcert.certify({"plant": {"B": x, "T": 0.1}})


@pytest.mark.parametrize("call, message", [
    (lambda p: adrcert.bandwidth(p, kappa=-1), "kappa = -1: expected a number in [1e-06, 1000]"),
    (lambda p: adrcert.bandwidth(p, omega_min=-1), "omega_min = -1: expected"),
    (lambda p: adrcert.bandwidth(p, omega_min=10, omega_max=1), "omega_max = 1: expected"),
    (lambda p: adrcert.bandwidth(p, points_per_decade=0), "points_per_decade = 0: expected"),
    (lambda p: adrcert.region(p, omega=(1, 0.1, 4)), "omega"),
    (lambda p: adrcert.region(p, kappa=(0.1, 1, 0)), "kappa.count = 0"),
    (lambda p: adrcert.region(p, threads=0), "threads = 0"),
    (lambda p: adrcert.region(p, kappa_search=(1, 0.1)), "kappa_search"),
    (lambda p: adrcert.tune(p, bound="l2"), "bound = l2: expected tight or lyapunov"),
    (lambda p: adrcert.simulate(p, output_rate=-1), "output_rate = -1: expected"),
    (lambda p: adrcert.simulate(p, max_seconds=-1), "max_seconds = -1: expected"),
    (lambda p: adrcert.crosscheck(p, max_seconds=0), "max_seconds = 0: expected"),
    (lambda p: adrcert.loop_matrix(p, omega=0), "omega = 0: expected a number in"),
    (lambda p: adrcert.qy1(p, kappa=1e9), "kappa = 1000000000: expected"),
    (lambda p: adrcert.qy1(p, Pc=np.eye(2)), "Pc, Po: expected both or neither"),
    (lambda p: adrcert.qy1(p, Pc=np.eye(3), Po=np.eye(3)), "Pc: expected 2x2"),
    (lambda p: adrcert.qy1(p, Pc=np.eye(2), Po=np.ones((3, 2))), "Po: expected a non-empty square"),
    (lambda p: adrcert.qy1(p, Pc=[[1, 2], [0, 1]], Po=np.eye(3)), "expected symmetric"),
    (lambda p: adrcert.sweep([p, {"plant": {"B": 1, "T": -1}}]), "scenarios[1]: scenario: "),
    (lambda p: adrcert.sweep([p], command="plot"), "command = plot: expected one of"),
    (lambda p: adrcert.sweep([p], chunk_size=0), "chunk_size = 0: expected an integer >= 1"),
    (lambda p: adrcert.sweep(p), "scenarios: expected a list"),
])
def test_bad_options(call, message, paper):
    with pytest.raises(ValueError) as e:
        call(paper)
    assert message in str(e.value)


@pytest.mark.parametrize("call, message", [
    (lambda: adrcert.lyapunov(np.ones((2, 3)), np.eye(2)), "H: expected a non-empty square"),
    (lambda: adrcert.lyapunov(np.eye(2), np.eye(3)), "Q"),
    (lambda: adrcert.lyapunov([[1, np.nan], [0, 1]], np.eye(2)), "H[0, 1] = nan"),
    (lambda: adrcert.lyapunov([[1, 2], [3]], np.eye(2)), "H = "),
    (lambda: adrcert.lyapunov("abc", np.eye(2)), "H = 'abc': expected a 2-D array"),
    (lambda: adrcert.lyapunov(np.zeros(3), np.eye(3)), "H: expected a 2-D array, got 1"),
    (lambda: adrcert.lyapunov(np.zeros((2, 2)), np.eye(2)), "summing to ~0: expected lambda_i + lambda_j != 0"),
    (lambda: adrcert.discrete_lyapunov(-np.eye(2), np.eye(2)), "expected no eigenvalue at -1"),
    (lambda: adrcert.spectral_abscissa(np.ones((2, 3))), "A: expected a non-empty square"),
    (lambda: adrcert.verify_hurwitz([[np.inf]]), "A[0, 0] = inf"),
    # a complex array is refused, not cut to its real part (-1 + 100j is not "stable")
    (lambda: adrcert.verify_hurwitz([[-1 + 100j]]), "A: a complex array (dtype complex128)"),
    (lambda: adrcert.lyapunov(np.eye(2, dtype=complex), np.eye(2)), "H: a complex array"),
    (lambda: adrcert.tight_bound(-np.eye(2), np.ones((3, 1)), [1]), "G: expected 2 rows"),
    (lambda: adrcert.tight_bound(-np.eye(2), np.ones((2, 1)), [1, 2]), "input_bounds: expected 1"),
    (lambda: adrcert.tight_bound(-np.eye(2), np.ones((2, 1)), [-1]), "expected entries >= 0"),
    (lambda: adrcert.tight_bound(-np.eye(2), np.ones((2, 1)), [1], n=3), "n = 3: expected"),
    # sizes: up to the loop matrix of 32 axes (192 rows), checked before any solve
    (lambda: adrcert.lyapunov(-np.eye(5000), np.eye(5000)),
     "H: a 5000x5000 matrix: expected at most 192 rows and columns"),
    (lambda: adrcert.tight_bound(-np.eye(2), np.ones((2, 1000)), np.ones(1000)),
     "G: a 2x1000 matrix: expected at most 192"),
])
def test_bad_arrays(call, message):
    with pytest.raises(ValueError) as e:
        call()
    assert message in str(e.value)


# ----------------------------------------------------------------------------------------
# numpy shapes

def two_axis(paper):
    s = json.loads(json.dumps(paper))
    s["plant"] = {"B": [[1.0, 0.2], [0.1, 0.8]], "T": [0.1, 0.05]}
    s["trajectory"] = {"type": "sine", "amplitude": [1.0, 0.5], "omega": [10.0, 5.0]}
    return s


@pytest.mark.parametrize("n", [1, 2])
def test_shapes(n, paper):
    s = paper if n == 1 else two_axis(paper)
    c = quiet(adrcert.certify, s)
    oc = c["optimized_certificate"]
    assert oc["certified"]
    for key, shape in [("Pc", (2 * n, 2 * n)), ("Po", (3 * n, 3 * n)), ("QY1", (6 * n, 6 * n))]:
        assert isinstance(oc[key], np.ndarray) and oc[key].dtype == np.float64
        assert oc[key].shape == shape and type(oc[key]) is np.ndarray  # never np.matrix
    assert c["exact"]["poles"].shape == (6 * n, 2)
    assert c["scenario"]["B"].shape == (n, n)
    assert isinstance(c["bounds"]["ultimate_e1"], list) and len(c["bounds"]["ultimate_e1"]) == n
    b = quiet(adrcert.bandwidth, s)
    assert isinstance(b["exact"]["omega_intervals"], list)
    assert all(len(i) == 2 for i in b["exact"]["omega_intervals"])
    r = adrcert.simulate(s, record=True, output_rate=50)
    k = len(r["times"])
    assert r["times"].shape == (k,) and r["rows"].shape == (k, 10 * n) and len(r["columns"]) == 10 * n
    assert r["columns"][:2] == ["xd[0]", "x1[0]"]
    assert np.all(np.diff(r["times"]) > 0)
    assert "times" not in adrcert.simulate(s)
    assert adrcert.loop_matrix(s).shape == (6 * n, 6 * n)
    A, G = adrcert.error_dynamics(s)
    assert A.shape == (6 * n, 6 * n) and G.shape == (6 * n, 2 * n)
    Pc, Po = adrcert.scaled_lyapunov(s)
    assert Pc.shape == (2 * n, 2 * n) and Po.shape == (3 * n, 3 * n)
    assert adrcert.qy1(s).shape == (6 * n, 6 * n)


def test_region_grids(paper):
    r = adrcert.region(paper, omega=(0.1, 1000, 7), kappa=(0.01, 1, 3))
    assert r["omega"].shape == (7,) and r["kappa"].shape == (3,)
    np.testing.assert_allclose(r["omega"], np.logspace(-1, 3, 7), rtol=1e-12)
    for grid in (r["exact"]["spectral_abscissa"], r["optimized_certificate"]["margin"],
                 r["paper_certificate"]["lambda_min"]):
        assert grid.shape == (3, 7) and grid.dtype == np.float64
    # Where the loop is unstable no certificate exists: the margin is NaN (null in JSON).
    unstable = r["exact"]["spectral_abscissa"] > 0
    assert unstable.any() and np.isnan(r["optimized_certificate"]["margin"][unstable]).all()
    # The certified map (one SDP per kappa row) with and without the per-point margins.
    certified = np.array(r["optimized_certificate"]["certified"], dtype=bool)
    assert certified.shape == (3, 7) and certified.any()
    assert not (certified & unstable).any()
    margin = r["optimized_certificate"]["margin"]
    assert (certified == (np.nan_to_num(margin, nan=-1.0) > 0)).all()
    lean = adrcert.region(paper, omega=(0.1, 1000, 7), kappa=(0.01, 1, 3), margins=False)
    assert (np.array(lean["optimized_certificate"]["certified"], dtype=bool) == certified).all()
    assert np.isnan(np.array(lean["optimized_certificate"]["margin"], dtype=float)).all()


# ----------------------------------------------------------------------------------------
# The building blocks compose to the commands' answers.

def test_lyapunov_residual_and_symmetry():
    rng = np.random.default_rng(7)
    for n in (1, 3, 8):
        H = rng.standard_normal((n, n)) - 3 * n * np.eye(n)
        Q = rng.standard_normal((n, n))
        Q = Q @ Q.T + np.eye(n)
        P = adrcert.lyapunov(H, Q)
        assert np.linalg.norm(H.T @ P + P @ H + Q) <= 1e-12 * np.linalg.norm(Q) * np.linalg.cond(H)
        np.testing.assert_array_equal(P, P.T)
        assert np.linalg.eigvalsh(P).min() > 0  # H Hurwitz, Q > 0
        A = rng.standard_normal((n, n))
        A *= 0.9 / max(abs(np.linalg.eigvals(A)))
        Pd = adrcert.discrete_lyapunov(A, Q)
        assert np.linalg.norm(A.T @ Pd @ A - Pd + Q) <= 1e-10 * np.linalg.norm(Pd)
    # np.matrix in, plain ndarray out.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PendingDeprecationWarning)
        P = adrcert.lyapunov(np.matrix([[-1.0, 0], [0, -2]]), np.matrix(np.eye(2)))
    assert type(P) is np.ndarray
    np.testing.assert_allclose(P, np.diag([0.5, 0.25]), rtol=1e-15)


def test_spectral_abscissa_of_the_loop_is_certifys(paper):
    c = adrcert.certify(paper)
    M = adrcert.loop_matrix(paper)
    alpha = adrcert.spectral_abscissa(M)
    assert alpha == pytest.approx(c["exact"]["spectral_abscissa"], rel=1e-12)
    assert alpha == pytest.approx(max(np.linalg.eigvals(M).real), rel=1e-8)
    assert adrcert.verify_hurwitz(M) == "stable"
    # Past the exact edge (36.27 rad/s at kappa = 0.1, T = 0.1 s) the loop is unstable.
    assert adrcert.verify_hurwitz(adrcert.loop_matrix(paper, omega=40)) == "unstable"
    assert adrcert.verify_hurwitz(np.zeros((2, 2))) == "undecided"


def test_qy1_reproduces_the_certificates(paper):
    c = adrcert.certify(paper)
    pc = c["paper_certificate"]
    np.testing.assert_allclose(adrcert.qy1(paper), pc["QY1"], rtol=0, atol=1e-12 * abs(pc["QY1"]).max())
    assert np.linalg.eigvalsh(adrcert.qy1(paper)).min() == pytest.approx(pc["lambda_min"], rel=1e-9)
    # The optimized certificate's Q_Y1 from its own Pc, Po (an independent recomputation).
    oc = adrcert.search_certificate(paper)
    assert oc["certified"] and oc["status"] == "certified"
    q = adrcert.qy1(paper, oc["Pc"], oc["Po"])
    np.testing.assert_allclose(q, oc["QY1"], rtol=0, atol=1e-10 * abs(q).max())
    assert np.linalg.eigvalsh(q).min() > 0
    assert plain(oc) == plain(c["optimized_certificate"])
    # Above the certified edge no certificate: not_found, with nulls.
    far = adrcert.search_certificate(paper, omega=30.0)
    assert far["status"] == "not_found" and far["Pc"] is None


def test_tight_bound_is_the_derivative_route_of_crosscheck(paper):
    # h = 0, q = 0: z3' = 0, and |xd'''| <= A w^3 = 1000 for xd = sin(10 t) (docs/theory.md §8).
    A, G = adrcert.error_dynamics(paper)
    tb = adrcert.tight_bound(A, G, [1000.0, 0.0], n=1)
    assert tb["stable"] and tb["converged"] and tb["norms"].shape == (6, 2)
    cc = adrcert.crosscheck(paper)
    assert tb["peak"][0] == pytest.approx(cc["predicted"]["peak_routes_detail"]["derivative_e1"][0],
                                          rel=1e-9)
    # An unstable A: no bound.
    assert adrcert.tight_bound(np.eye(2), np.ones((2, 1)), [1.0])["peak"] is None


def test_warnings_are_python_warnings(paper):
    s = json.loads(json.dumps(paper))
    s["plant"]["B"] = [[1.0, 0.0], [0.0, 1e-7]]  # cond(B) = 1e7 > 1e6: a numerical warning
    s["plant"]["T"] = [0.1, 0.1]
    s["trajectory"] = {"type": "sine", "amplitude": [1.0, 1.0], "omega": [10.0, 10.0]}
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        r = adrcert.certify(s)
    assert r["warnings"]
    assert [str(x.message) for x in w] == ["adrcert: " + m for m in r["warnings"]]
    assert all(x.category is RuntimeWarning for x in w)


def test_help_is_readable():
    doc = adrcert.__doc__
    for name in ("certify", "bandwidth", "simulate", "crosscheck", "region", "tune", "sweep",
                 "lyapunov", "spectral_abscissa", "qy1", "search_certificate", "tight_bound"):
        assert name in doc
        assert getattr(adrcert, name).__doc__, name
    assert adrcert.__version__


# ----------------------------------------------------------------------------------------
# The GIL is released during solves: another Python thread keeps running meanwhile.

def test_gil_is_released_during_a_solve(paper):
    s = json.loads(json.dumps(paper))
    s["uncertainty"] = {"B_scale": [0.8, 1.25], "T": [0.05, 0.1]}
    t0 = time.perf_counter()
    adrcert.bandwidth(s)
    solo = time.perf_counter() - t0
    done = threading.Event()

    def work():
        adrcert.bandwidth(s)
        done.set()

    th = threading.Thread(target=work)
    last, gap = time.perf_counter(), 0.0
    th.start()
    while not done.is_set():
        now = time.perf_counter()
        gap, last = max(gap, now - last), now
    th.join()
    # Held, the GIL would stop this loop for the whole solve (~solo); released, only
    # scheduling gaps remain.
    assert gap < 0.25 * solo, (gap, solo)


# A long call returns on Ctrl-C with KeyboardInterrupt, soon after the signal (the module
# checks for signals every 50 ms and the library stops at its next safe point), and the
# module works normally afterwards. Uninterrupted, each call below runs for 20 s (the
# sampled runs: 1.9e8 plant steps) to many minutes (the 65536-point map with margins).
# The building blocks (lyapunov, ...) are bounded by their size instead (192 rows: < 1 s).
LONG_SAMPLED = {"mode": "sampled", "sample_rate": 1e4, "t_final": 1.9e4}
LONG_CALLS = {
    "region": lambda s: adrcert.region(s, omega=(0.01, 1000.0, 256), kappa=(0.001, 10.0, 256)),
    "simulate": lambda s: adrcert.simulate(dict(s, simulation=LONG_SAMPLED)),
    "crosscheck": lambda s: adrcert.crosscheck(dict(s, simulation=LONG_SAMPLED)),
}


@pytest.mark.parametrize("name", sorted(LONG_CALLS))
def test_ctrl_c_interrupts_a_long_call(name, paper):
    import signal

    def interrupt():  # from the timer's thread: Python runs the handler on the main thread
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(0.5, interrupt)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        try:
            LONG_CALLS[name](paper)
        finally:
            timer.cancel()
    # Uninterrupted, the call would run for 20 s to minutes (no wall clock is asserted: the
    # latency, 0.001–0.06 s here, is measured by hand; a call that ignored the cancel would
    # still raise, at its end, and run into ctest's timeout for the region map).
    assert adrcert.certify(paper)["exact"]["stable"] in (True, False)  # still usable


def test_no_scenario_is_the_cli_default_run():
    # `adrcert` without arguments runs bandwidth on the built-in default scenario.
    import subprocess
    from conftest import CLI
    out = subprocess.run([CLI, "--json"], capture_output=True, text=True, check=True).stdout
    assert plain(adrcert.bandwidth()) == json.loads(out)
    assert adrcert.scenario()["source"] == "<built-in default>"


@pytest.mark.parametrize("command", ["certify", "bandwidth"])
def test_a_budget_reports_the_stages_not_begun(command, paper):
    # 1 ns: spent within the first stage (the nominal loop, milliseconds), which always runs;
    # every later stage is left out, null in the dict and named in not_computed, as in the CLI.
    fn = getattr(adrcert, command)
    part = fn(paper, max_seconds=1e-9)
    assert part["termination"] == "time_limit"
    assert "optimized_certificate" in part["not_computed"]
    assert part["optimized_certificate"] is None
    assert part["robust"]["exact"] is None
    full = fn(paper)
    assert full["termination"] == "complete" and full["not_computed"] == []
    assert plain(part)["exact"]["stable" if command == "certify" else "omega_intervals"] == \
        plain(full)["exact"]["stable" if command == "certify" else "omega_intervals"]
    with pytest.raises(ValueError, match="max_seconds = 0"):
        fn(paper, max_seconds=0)
