"""adrcert: certify ADRC loops (extended state observer + PD law) on plants with a
first-order input lag u' = (v - u)/T. See help(adrcert._core) for the commands' reference,
docs/python.md for the guide, and `python3 -m adrcert --help` for the command line."""

# numpy first: the extension imports it on first use, and a first use from several threads
# at once must not import it concurrently.
import numpy as _numpy  # noqa: F401

from . import _core
from ._core import (
    __version__,
    bandwidth,
    certify,
    crosscheck,
    discrete_lyapunov,
    error_dynamics,
    loop_matrix,
    lyapunov,
    qy1,
    region,
    scaled_lyapunov,
    scenario,
    search_certificate,
    simulate,
    spectral_abscissa,
    tight_bound,
    tune,
    verify_hurwitz,
)
from ._report import report
from ._sweep import sweep

__doc__ = _core.__doc__
__all__ = [
    "__version__",
    "bandwidth",
    "certify",
    "crosscheck",
    "discrete_lyapunov",
    "error_dynamics",
    "loop_matrix",
    "lyapunov",
    "qy1",
    "region",
    "report",
    "scaled_lyapunov",
    "scenario",
    "search_certificate",
    "simulate",
    "spectral_abscissa",
    "sweep",
    "tight_bound",
    "tune",
    "verify_hurwitz",
]
