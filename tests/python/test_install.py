"""Installing the package (docs/python.md "Installing"): pip into a fresh venv and
`cmake --install`, then the package imported from outside the checkout answers as the CLI
does, and `mypy --strict` checks a script against its stubs."""
import json
import os
import subprocess
import sys
import textwrap

import pytest

from conftest import SOURCE_DIR, cli, shipped

BUILD_DIR = os.environ.get("ADRCERT_BUILD_DIR", os.path.join(SOURCE_DIR, "build"))
# Run in the new interpreter: the result as the CLI's JSON has it.
AS_JSON = textwrap.dedent("""
    import json, math, sys
    import numpy as np
    import adrcert
    def plain(x):
        if isinstance(x, dict): return {k: plain(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)): return [plain(v) for v in x]
        if isinstance(x, np.ndarray): return plain(x.tolist())
        if isinstance(x, float) and math.isnan(x): return None
        return x
    print(json.dumps({"file": adrcert.__file__, "version": adrcert.__version__,
                      "bandwidth": plain(adrcert.bandwidth(sys.argv[1]))}))
""")


def clean_env():
    env = dict(os.environ)
    for k in ("PYTHONPATH", "PYTHONHOME"):
        env.pop(k, None)
    return env


@pytest.fixture(scope="module")
def venv(tmp_path_factory):
    root = tmp_path_factory.mktemp("venv")
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(root / "v")],
                   check=True)
    python = str(root / "v" / "bin" / "python")
    p = subprocess.run([python, "-m", "pip", "install", "--no-build-isolation", "--no-index",
                        "--quiet", SOURCE_DIR], cwd=str(root), capture_output=True, text=True,
                       env=dict(clean_env(), ADRCERT_BUILD_DIR=BUILD_DIR), check=False)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    return python, root


def test_pip_install_into_a_venv_answers_as_the_cli(venv):
    python, root = venv
    scenario = [s for s in shipped() if s.endswith("50vs_hu_none.json")][0]
    p = subprocess.run([python, "-c", AS_JSON, scenario], cwd=str(root), capture_output=True,
                       text=True, env=clean_env(), check=False)
    assert p.returncode == 0, p.stderr[-3000:]
    got = json.loads(p.stdout)
    # Imported from the venv, not from the checkout or the build tree.
    assert got["file"].startswith(str(root / "v")), got["file"]
    rc, want, _ = cli("bandwidth", scenario)
    assert rc == 0
    assert got["bandwidth"] == want
    p = subprocess.run([python, "-m", "adrcert", "--help"], cwd=str(root), capture_output=True,
                       text=True, env=clean_env(), check=False)
    assert p.returncode == 0 and "report" in p.stdout


GOOD = """
import adrcert
import numpy as np

b = adrcert.bandwidth(None, kappa=0.1, omega_max=1e5)
omega_max: float = b["exact"]["omega_max"]
P = adrcert.lyapunov(np.array([[-1.0, 0.0], [0.0, -2.0]]), np.eye(2))
rows: int = P.shape[0]
results = adrcert.sweep([None, {"plant": {"B": 1.0, "T": 0.1}}], "certify")
page: str = adrcert.report(None)
print(omega_max, rows, len(results), len(page))
"""
BAD = """
import adrcert
adrcert.bandwidth(None, kappa="0.1")
"""


@pytest.mark.skipif(subprocess.run([sys.executable, "-c", "import mypy"],
                                   check=False).returncode != 0
                    and not os.environ.get("ADRCERT_REQUIRE_TOOLS"),
                    reason="python3-mypy is not installed (scripts/bootstrap.sh installs it)")
def test_mypy_strict_against_the_stubs(venv, tmp_path):
    python, _ = venv
    good, bad = tmp_path / "good.py", tmp_path / "bad.py"  # relative names in mypy's output
    good.write_text(GOOD)
    bad.write_text(BAD)
    # One run over both (mypy's start-up is most of its time): errors only in bad.py, and
    # the one there shows the stubs are what mypy read.
    p = subprocess.run([python, "-m", "mypy", "--strict", "--no-incremental",
                        "--cache-dir=/dev/null", str(good), str(bad)], cwd=str(tmp_path),
                       capture_output=True, text=True, env=clean_env(), check=False)
    errors = [line for line in p.stdout.splitlines() if ": error:" in line]
    assert p.returncode == 1, p.stdout + p.stderr
    assert [e for e in errors if e.startswith("good.py")] == [], p.stdout
    assert len(errors) == 1 and errors[0].startswith("bad.py:3:") and \
        'Argument "kappa" to "bandwidth"' in errors[0], p.stdout


def test_cmake_install_installs_the_package(tmp_path):
    prefix = tmp_path / "prefix"
    p = subprocess.run(["cmake", "--install", BUILD_DIR, "--prefix", str(prefix),
                        "--component", "python"], capture_output=True, text=True, check=False)
    assert p.returncode == 0, p.stdout + p.stderr
    cache = open(os.path.join(BUILD_DIR, "CMakeCache.txt"), encoding="utf-8").read()
    rel = [line.split("=", 1)[1] for line in cache.splitlines()
           if line.startswith("ADRCERT_PYTHON_INSTALL_DIR:")][0]
    site = prefix / rel
    assert (site / "adrcert" / "py.typed").exists() and (site / "adrcert" / "_core.pyi").exists()
    scenario = [s for s in shipped() if s.endswith("paper_plant.json")][0]
    p = subprocess.run([sys.executable, "-c", AS_JSON, scenario], cwd=str(tmp_path), capture_output=True, text=True,
                       env=dict(clean_env(), PYTHONPATH=str(site)), check=False)
    assert p.returncode == 0, p.stderr[-3000:]
    got = json.loads(p.stdout)
    assert got["file"].startswith(str(site))
    rc, want, _ = cli("bandwidth", scenario)
    assert rc == 0 and got["bandwidth"] == want
