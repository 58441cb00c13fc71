"""foptsmc: predefined-time fractional-order terminal sliding mode control (FoPtSMC).

Public API:

* :class:`FoPtSMCParams` -- Table 1 gains and the disturbance bound, validated;
* :class:`Controller` -- the controller step, in C;
* :func:`simulate` -- the paper's closed loop, in C or in the Python reference;
* :func:`predefined_time_bound` -- (T1, T2) of eq. (20) and (28);
  :func:`gains_for_settling_time` -- the inverse: gains for a chosen (T1, T2);
* :class:`BaselineParams` -- the comparison controller (a restatement of ref. 31);
* :class:`FractionalDerivative` -- the fractional-derivative engine;
* :mod:`foptsmc.model` -- M(q), C(q, qd), G(q) of the PUMA 560 (generated code).
"""
from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version as _version

from . import model
from .controller import Controller
from .errors import FoptsmcError, InvalidInputError
from .fractional import FractionalDerivative
from .params import BaselineParams, FoPtSMCParams, gains_for_settling_time, predefined_time_bound
from .simulate import SimulationResult, simulate

try:
    __version__ = _version("foptsmc")
except PackageNotFoundError:  # pragma: no cover
    __version__ = "0.0.0"

__all__ = [
    "BaselineParams", "Controller", "FoPtSMCParams", "gains_for_settling_time", "FoptsmcError", "FractionalDerivative",
    "InvalidInputError", "SimulationResult", "model", "predefined_time_bound", "simulate",
    "__version__",
]
