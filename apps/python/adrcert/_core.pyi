# Type stubs of the extension adrcert._core (apps/python/adrcert_module.cc). The commands
# return the CLI's --json object as a dict (docs/json.md): matrices as 2-D float64 arrays,
# interval lists as lists of [lo, hi] (an open end None).
import os
from typing import Any, Mapping, Union

import numpy as np
import numpy.typing as npt

__version__: str

Result = dict[str, Any]
"""A command's result: the keys of the CLI's --json output (docs/json.md)."""
Scenario = Union[Mapping[str, Any], str, os.PathLike[str], None]
"""A scenario dict (the JSON format of docs/json.md), a path to a scenario file, or None for
the built-in default."""
Matrix = npt.NDArray[np.float64]
ArrayLike = npt.ArrayLike

def certify(scenario: Scenario = None, max_seconds: float | None = None) -> Result: ...
def bandwidth(
    scenario: Scenario = None,
    kappa: float | None = None,
    omega_min: float = 1e-4,
    omega_max: float = 1e6,
    points_per_decade: int = 40,
    max_seconds: float | None = None,
) -> Result: ...
def simulate(
    scenario: Scenario = None,
    record: bool = False,
    output_rate: float | None = None,
    max_seconds: float | None = None,
) -> Result: ...
def crosscheck(
    scenario: Scenario = None, worst_case: bool = False, max_seconds: float | None = None
) -> Result: ...
def region(
    scenario: Scenario = None,
    omega: tuple[float, float, int] = (0.01, 1000.0, 64),
    kappa: tuple[float, float, int] = (0.001, 10.0, 64),
    kappa_search: tuple[float, float] = (0.001, 10.0),
    threads: int = 2,
    margins: bool = True,
    max_seconds: float | None = None,
    sampled_robust: bool = False,
) -> Result: ...
def tune(scenario: Scenario = None, bound: str = "tight", max_seconds: float | None = None) -> Result: ...
def scenario(scenario: Scenario = None) -> Result: ...
def lyapunov(H: ArrayLike, Q: ArrayLike) -> Matrix: ...
def discrete_lyapunov(A: ArrayLike, Q: ArrayLike) -> Matrix: ...
def spectral_abscissa(A: ArrayLike) -> float: ...
def verify_hurwitz(A: ArrayLike) -> str: ...
def loop_matrix(scenario: Scenario, omega: float | None = None, kappa: float | None = None) -> Matrix: ...
def error_dynamics(
    scenario: Scenario, omega: float | None = None, kappa: float | None = None
) -> tuple[Matrix, Matrix]: ...
def scaled_lyapunov(scenario: Scenario) -> tuple[Matrix, Matrix]: ...
def qy1(
    scenario: Scenario,
    Pc: ArrayLike | None = None,
    Po: ArrayLike | None = None,
    omega: float | None = None,
    kappa: float | None = None,
) -> Matrix: ...
def search_certificate(
    scenario: Scenario, omega: float | None = None, kappa: float | None = None
) -> Result: ...
def tight_bound(
    A: ArrayLike, G: ArrayLike, input_bounds: ArrayLike, n: int | None = None
) -> Result: ...
