"""Closed-loop simulation of the paper's scenario: in C (one call) or in the Python
reference."""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from ._ffi import as_ptr, ffi, lib
from .arrays import positive_dt, vec3
from .controller import checked_params, create_c_controller
from .errors import InvalidInputError, check_create
from . import reference

LOGGED = ("q", "qd", "q_des", "qd_des", "e", "tau", "sigma")


@dataclasses.dataclass
class SimulationResult:
    """Time series of one run: ``t`` (N,), the others (N, 3); sample k holds the state at
    t_k = k dt and the torque applied over [t_k, t_k + dt)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    q_des: np.ndarray
    qd_des: np.ndarray
    e: np.ndarray
    tau: np.ndarray
    sigma: np.ndarray
    controller: str
    backend: str
    dt: float
    params: object

    def max_abs_error_after(self, t0: float) -> float:
        """max |e_i(t)| over joints and t >= t0 (rad)."""
        mask = self.t >= t0
        return float(np.max(np.abs(self.e[mask]))) if mask.any() else float("nan")


def _samples(t_final: float, dt: float) -> int:
    try:
        t_final = float(t_final)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"t_final must be a number, got {t_final!r}") from exc
    if not math.isfinite(t_final) or t_final < 0:
        raise InvalidInputError(f"t_final = {t_final!r} must be finite and >= 0")
    cfg = ffi.new("fop_loop_config *")
    cfg.t_final = t_final
    n = lib.fop_loop_samples(cfg, dt)
    if n < 0:
        raise InvalidInputError(f"t_final / dt = {t_final / dt:g} samples is too many")
    return int(n)


def simulate(controller: str = "foptsmc", backend: str = "c", t_final: float = 10.0,
             dt: float = 1e-4, q0=(-0.2, -0.2, -0.2), qd0=(0.0, 0.0, 0.0), params=None,
             substeps: int = 1, fractional: dict | None = None,
             progress: bool = False) -> SimulationResult:
    """Run the paper's scenario (Section 4) and return the logged time series.

    ``backend="c"``: the whole run is one call into the C loop (``fop_loop_run``).
    ``backend="python"``: the reference simulation of :mod:`foptsmc.reference` (full-memory
    fractional derivative; minutes-scale for 10 s -- it is the oracle, not the product).
    """
    dt = positive_dt(dt)
    q0, qd0 = vec3(q0, "q0"), vec3(qd0, "qd0")
    if isinstance(substeps, bool) or not isinstance(substeps, (int, np.integer)) or substeps < 1:
        raise InvalidInputError(f"substeps = {substeps!r} must be an integer >= 1")
    n = _samples(t_final, dt)
    if backend == "c":
        ptr, params = create_c_controller(controller, params, dt, fractional)
        out = {name: np.zeros((n, 3)) for name in LOGGED}
        t = np.zeros(n)
        cfg = ffi.new("fop_loop_config *")
        cfg.t_final, cfg.substeps = float(t_final), int(substeps)
        cfg.q0, cfg.qd0 = list(q0), list(qd0)
        log = ffi.new("fop_log *")
        log.capacity = n
        log.t = as_ptr(t)
        for name in LOGGED:
            setattr(log, name, as_ptr(out[name]))
        plant = ffi.new("fop_plant **")
        check_create(lib.fop_plant_create(plant))
        plant_ptr = ffi.gc(plant[0], lib.fop_plant_destroy)
        written = ffi.new("long long *")
        check_create(lib.fop_loop_run(ptr, plant_ptr, cfg, log, written))
    elif backend == "python":
        params = checked_params(controller, params)
        if fractional:
            raise InvalidInputError("the Python reference always uses the full-memory sum; "
                                    "'fractional' applies to backend='c' only")
        bar = None
        if progress:
            from tqdm import tqdm
            bar = tqdm(total=n, desc=f"python reference ({controller})", unit="step")
        try:
            out = reference.simulate(controller, params, dt, n, q0, qd0, int(substeps), bar)
        finally:
            if bar is not None:
                bar.close()
        t = out.pop("t")
    else:
        raise InvalidInputError(f"backend = {backend!r} must be 'c' or 'python'")
    return SimulationResult(t=t, controller=controller, backend=backend, dt=dt,
                            params=params, **{k: out[k] for k in LOGGED})
