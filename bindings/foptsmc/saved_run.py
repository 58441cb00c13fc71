"""Runs saved by ``foptsmc run --out DIR`` (an NPZ), read back for ``foptsmc report``.

The NPZ holds the logged series (t, q, qd, q_des, qd_des, e, tau, sigma, tau_command),
``joint_names``, ``scenario`` (JSON: seed, log_every, dt, plant and the run's options) and
``meta`` (JSON, :func:`meta`: the law, robot, backend, parameters and every field of the
monitor's verdict).  :func:`load` gives back an object with the attributes the report and
the video read; an NPZ written before ``meta`` existed loads too, without a verdict.
"""
from __future__ import annotations

import dataclasses
import json
import math
import pathlib
from types import SimpleNamespace

import numpy as np

from .errors import InvalidInputError

SERIES = ("t", "q", "qd", "q_des", "qd_des", "e", "tau", "sigma", "tau_command")


def plain(value):
    """JSON-ready data of a value: dataclasses, numpy arrays and scalars, tuples, objects
    (their public attributes); NaN and inf as strings."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, np.generic):
        return plain(value.item())
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    values = getattr(value, "values", None)  # a LawParams
    if isinstance(values, dict):
        return plain(values)
    if hasattr(value, "__dict__"):
        return {k: plain(v) for k, v in vars(value).items() if not k.startswith("_")}
    return str(value)


def meta(run) -> str:
    """The ``meta`` entry (JSON) of a run's NPZ."""
    return json.dumps({"controller": run.controller, "robot": run.robot,
                       "backend": run.backend, "trajectory": run.trajectory,
                       "params": plain(run.params), "guarantee": plain(run.guarantee),
                       "guarantee_reason": run.guarantee_reason})


class _Guarantee(SimpleNamespace):
    """A saved verdict: its fields as attributes (``held``, ``t_band``, ...)."""


def load(path) -> SimpleNamespace:
    """A saved run (see the module docstring)."""
    path = pathlib.Path(path)
    if not path.is_file():
        raise InvalidInputError(f"saved run {str(path)!r} does not exist")
    try:
        data = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as exc:
        raise InvalidInputError(f"{str(path)!r} is not a run saved by foptsmc run --out: "
                                f"{exc}") from None
    with data:
        missing = [k for k in SERIES[:8] if k not in data.files]
        if missing:
            raise InvalidInputError(f"{str(path)!r} is not a run saved by foptsmc run --out "
                                    f"(no {', '.join(missing)})")
        run = SimpleNamespace(**{k: np.array(data[k]) for k in SERIES if k in data.files})
        run.joint_names = tuple(str(n) for n in data["joint_names"]) \
            if "joint_names" in data.files else None
        scenario = json.loads(str(data["scenario"])) if "scenario" in data.files else {}
        info = json.loads(str(data["meta"])) if "meta" in data.files else {}
    run.dt = scenario.pop("dt", None)
    run.log_every = scenario.pop("log_every", 1)
    run.seed = scenario.pop("seed", None)
    run.plant = scenario.pop("plant", None)
    run.options = scenario
    run.controller = info.get("controller", "run")
    run.robot = info.get("robot", "robot")
    run.backend = info.get("backend")
    run.trajectory = info.get("trajectory")
    run.params = info.get("params")
    g = info.get("guarantee")
    run.guarantee = _Guarantee(**g) if isinstance(g, dict) else None
    run.guarantee_reason = info.get("guarantee_reason") if info else \
        "saved without the monitor's verdict (an NPZ from before foptsmc saved it)"
    return run


__all__ = ["SERIES", "load", "meta", "plain"]
