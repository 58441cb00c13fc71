"""foptsmc: predefined-time fractional-order terminal sliding mode control (FoPtSMC).

Public API:

* :class:`FoPtSMCParams` -- Table 1 gains and the disturbance bound, validated;
* :class:`Robot` -- the arm: the paper's PUMA 560 (default), the shipped UR5 and Panda, or
  any URDF (generated to C and compiled on first use);
* :class:`Trajectory` -- desired trajectories: the paper's, sinusoids, sampled;
* :class:`Controller` -- the controller step, in C;
* :func:`simulate` -- a closed loop (default: the paper's), in C or in the Python reference;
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
from .robot import Robot
from .simulate import SimulationResult, simulate
from .trajectory import Trajectory

try:
    __version__ = _version("foptsmc")
except PackageNotFoundError:  # pragma: no cover
    __version__ = "0.0.0"

__all__ = [
    "BaselineParams", "Controller", "FoPtSMCParams", "gains_for_settling_time", "FoptsmcError", "FractionalDerivative",
    "InvalidInputError", "Robot", "SimulationResult", "Trajectory", "model",
    "predefined_time_bound", "simulate",
    "__version__",
]
