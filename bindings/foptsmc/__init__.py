"""foptsmc: predefined-time fractional-order terminal sliding mode control (FoPtSMC).

Public API:

* :class:`FoPtSMCParams` -- Table 1 gains and the disturbance bound, validated;
* :class:`Robot` -- the arm: the paper's PUMA 560 (default), the shipped UR5 and Panda (all
  three built into the library), or any URDF (generated to C and compiled on first use);
* :class:`Trajectory` -- desired trajectories: the paper's, sinusoids, sampled;
* :class:`Controller` -- the controller step, in C;
* :func:`simulate` -- a closed loop (default: the paper's), in C or in the Python reference;
  :class:`Loop` -- the same run advanced in chunks; :class:`LoopOptions` -- their loop
  options (dt, torque limits, noise, plant, ...) in one object;
* :func:`predefined_time_bound` -- (T1, T2) of eq. (20) and (28);
  :func:`gains_for_settling_time` -- the inverse: gains for a chosen (T1, T2);
* :class:`BaselineParams` -- the comparison controller (a restatement of ref. 31);
* :class:`FractionalDerivative` -- the fractional-derivative engine;
* :mod:`foptsmc.model` -- M(q), C(q, qd), G(q) of the PUMA 560 (generated code).

``import foptsmc`` loads numpy, cffi and the compiled library only: CasADi (the symbolic
core) is imported where it is needed -- the Python reference (``backend="python"``,
:mod:`foptsmc.reference`), :meth:`Robot.from_urdf`, :attr:`Robot.functions`,
:meth:`Trajectory.reference_evaluator` and code generation -- and scipy by
:meth:`Trajectory.from_samples`.
"""
from __future__ import annotations

from . import model
from .controller import Controller
from .errors import FoptsmcError, InvalidInputError
from .fractional import FractionalDerivative
from .laws import Law, laws
from .loop import Loop
from .loop_options import LoopOptions
from .mujoco_plant import MujocoPlant
from .params import BaselineParams, FoPtSMCParams, gains_for_settling_time, predefined_time_bound
from .law_params import (ComputedTorqueParams, FoPtSMCTDEHybridParams, FoPtSMCTDEParams,
                         SuperTwistingParams)
from .robot import Robot
from .simulate import SimulationResult, simulate
from .trajectory import Trajectory


def __getattr__(name: str):
    # __version__ from the installed metadata, read on first use (importlib.metadata costs
    # about 30 ms of import time).
    if name == "__version__":
        from importlib.metadata import PackageNotFoundError, version

        try:
            value = version("foptsmc")
        except PackageNotFoundError:  # pragma: no cover
            value = "0.0.0"
        globals()["__version__"] = value
        return value
    if name in ("video", "report", "figures"):  # imported on first use (their extras)
        import importlib

        return importlib.import_module(f"foptsmc.{name}")
    raise AttributeError(f"module 'foptsmc' has no attribute {name!r}")


__all__ = [
    "MujocoPlant",
    "Law", "laws",
    "BaselineParams", "ComputedTorqueParams", "FoPtSMCTDEParams", "FoPtSMCTDEHybridParams",
    "SuperTwistingParams", "Controller", "FoPtSMCParams", "gains_for_settling_time", "FoptsmcError", "FractionalDerivative",
    "InvalidInputError", "Loop", "LoopOptions", "Robot", "SimulationResult", "Trajectory", "model",
    "predefined_time_bound", "simulate",
    "__version__",
]
