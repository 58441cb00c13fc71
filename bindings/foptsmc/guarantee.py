"""Did the predefined-time guarantee hold?  ``run.guarantee`` of a FoPtSMC run.

The predefined-time argument of the paper (eq. 20 and 28) holds when the lumped uncertainty
stays inside the robust term rho sign(sigma): then sigma reaches zero within the
reaching-phase bound T2 (eq. 28) and the error follows within the sliding-phase bound T1
(eq. 20).  On a plant the controller's model does not describe (joint terms it does not
know, MuJoCo, a payload) nothing in the law says so; the monitor measures it.  The C loop
updates a ``fop_monitor`` at every processed sample (logged or not; a few comparisons per
joint): per joint, when |sigma| first reached its layer, max |e| after T1 + T2, max |e| and
|e(0)|, the peak joint speed and the range of positions.  From these:

* ``sigma_reached[i]``: |sigma_i| <= layer by T2 (layer: the boundary layer phi when one is
  set, else :data:`SIGN_LAYER_PERIODS` x phi1 x dt, the size of sign(sigma)'s chattering);
* ``band_held[i]``: |e_i| < band (default :data:`BAND`, the project's behaviour bound) for
  every t >= T1 + T2;
* ``diverged[i]``: after T1 + T2 the error exceeds its start |e_i(0)| (the loop did not
  contract at all), or the run stopped on a non-finite state;
* ``speed_ok[i]``, ``position_ok[i]``: the peak |qd_i| within the robot's velocity limit,
  the positions within its limits (None where the robot has none).

``held`` = every joint's sigma reached its layer, its band held and it did not diverge.
Limits are reported beside it, not in it: the guarantee is about the error, a violated
limit is about the arm.

**Which laws** (:data:`MONITORED`, :func:`monitored`, :func:`reason_none`):

* ``foptsmc``: the paper's law; the lumped uncertainty is what its model M(q), h(q, qd)
  does not describe.
* ``foptsmc_tde`` and ``foptsmc_tde_hybrid``: the same surface (eq. 6) and the same
  reaching law (the bracket of eq. 10), so the same argument and the same T1 (eq. 20) and
  T2 (eq. 28) from the same gains; the lumped uncertainty is the estimation error of the
  time-delay estimate (M_bar u + H_hat against the true M(q) qdd + H, or the hybrid's model
  plus residual against the plant), which the argument needs inside rho = phi1 + phi2 |q| +
  phi3 |qd|^2.  The monitor checks exactly the same things as for ``foptsmc``.  With the
  limit options on (``tau_max``: the reaching terms scaled by lambda < 1 while a bound
  binds; ``v_max``: the acceleration clamped at a velocity limit) the argument is
  suspended while they act and T2 stretches by about 1 / lambda
  (``symbolic/actuator_limits.py``): the monitor still checks the unstretched T1 + T2,
  so "not held" there says the limits cost the predefined time (and ``diverged`` whether
  the error was at least contracting).
* Every other law: ``run.guarantee`` is None and ``run.guarantee_reason`` says why
  (:func:`reason_none`): the comparison law ``baseline``, ``computed_torque`` and
  ``super_twisting`` converge without the paper's predefined-time bound, and a user's law
  declares none.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from ._ffi import ffi, lib

#: Default error band (rad) after T1 + T2 (tests/test_c_vs_python.py's behaviour bound).
BAND = 1e-4
#: sign(sigma)'s layer, in controller periods times phi1 (the chattering size rho dt).
SIGN_LAYER_PERIODS = 10.0


@dataclasses.dataclass
class Guarantee:
    """The monitor's verdict of one run (see the module docstring); per-joint tuples."""
    held: bool
    t_band: float
    t_sigma: float
    sigma_layer: float
    band: float
    joint_names: tuple
    sigma_reached_at: tuple      # s, or None: never
    sigma_reached: tuple
    max_abs_e_after: tuple       # rad, or None: the run ended before T1 + T2
    band_held: tuple
    max_abs_e: tuple
    diverged: tuple
    peak_speed: tuple
    velocity_limit: tuple | None
    speed_ok: tuple | None
    q_min: tuple
    q_max: tuple
    position_ok: tuple | None

    def lines(self) -> list[str]:
        """A short human-readable report (``foptsmc run`` prints it)."""
        verdict = "HELD" if self.held else "NOT HELD"
        out = [f"guarantee (sigma within {self.sigma_layer:.3g} by T2 = {self.t_sigma:.4f} s, "
               f"|e| < {self.band:g} rad after T1 + T2 = {self.t_band:.4f} s): {verdict}"]
        for i, jn in enumerate(self.joint_names):
            at = self.sigma_reached_at[i]
            after = self.max_abs_e_after[i]
            bits = [f"sigma {'at ' + format(at, '.4f') + ' s' if at is not None else 'never'}",
                    "max |e| after " + ("n/a" if after is None else f"{after:.2e}"),
                    f"peak speed {self.peak_speed[i]:.3g}"
                    + ("" if self.velocity_limit is None else
                       f"/{self.velocity_limit[i]:.3g} rad/s")]
            flags = []
            if not self.sigma_reached[i]:
                flags.append("sigma late")
            if not self.band_held[i]:
                flags.append("band missed")
            if self.diverged[i]:
                flags.append("diverged")
            if self.speed_ok is not None and not self.speed_ok[i]:
                flags.append("over velocity limit")
            if self.position_ok is not None and not self.position_ok[i]:
                flags.append("outside position limits")
            out.append(f"    {jn:24s} " + ", ".join(bits)
                       + (f"  [{'; '.join(flags)}]" if flags else ""))
        return out


#: The laws whose runs the monitor reports (see the module docstring).
MONITORED = ("foptsmc", "foptsmc_tde", "foptsmc_tde_hybrid")

#: Why a built-in law has no monitor (``run.guarantee_reason``).
REASONS = {
    "baseline": "the comparison law (ref. 31 restated) has its own surface and no "
                "predefined-time bound T1 + T2 to check",
    "computed_torque": "computed torque has no sliding surface and no predefined-time "
                       "bound (exponential convergence set by kp, kd)",
    "super_twisting": "super-twisting converges in finite time on the paper's surface, but "
                      "its time depends on sigma(0) and the gains: no predefined bound",
}


def _law_name(controller):
    """(name, built in?) of a law given by name or as a foptsmc.Law."""
    if isinstance(controller, str):
        return controller, True
    return getattr(controller, "name", None), bool(getattr(controller, "is_builtin", False))


def monitored(controller) -> bool:
    """Whether runs of ``controller`` (a built-in name or a foptsmc.Law) get a monitor."""
    name, builtin = _law_name(controller)
    return builtin and name in MONITORED


def reason_none(controller) -> str | None:
    """None for a monitored law; else why its runs have no guarantee to report."""
    if monitored(controller):
        return None
    name, builtin = _law_name(controller)
    if not builtin:
        return (f"a user's law ({name}) declares no predefined-time bound; the monitor "
                "checks the FoPtSMC laws' T1 + T2 only")
    return REASONS.get(name, f"law {name} declares no predefined-time bound")


def surface_params(params):
    """The FoPtSMCParams of the surface and reaching law inside ``params``: itself for
    FoPtSMCParams; the paper's rows (a1 ... error_layer) of a TDE law's parameters (a typed
    class or a LawParams; rows not given: the law table's defaults)."""
    from .params import FoPtSMCParams
    if isinstance(params, FoPtSMCParams):
        return params
    names = [f.name for f in dataclasses.fields(FoPtSMCParams)]
    values = getattr(params, "values", None)
    law = getattr(params, "law", None)
    if isinstance(values, dict) and law is not None:  # a LawParams
        defaults = {r.name: r.default for r in law.table()}
        return FoPtSMCParams(**{k: values.get(k, defaults[k]) for k in names})
    return FoPtSMCParams(**{k: getattr(params, k) for k in names})


def settings(params, robot, dt: float, band: float = BAND) -> tuple[float, float, float, float]:
    """(t_band, t_sigma, sigma_layer, band) of a FoPtSMC run (or a TDE law's: the same
    surface and gains, :func:`surface_params`)."""
    from .params import predefined_time_bound
    params = surface_params(params)
    t1, t2 = predefined_time_bound(params, n=robot.n)
    layer = params.boundary_layer if params.boundary_layer > 0 else \
        SIGN_LAYER_PERIODS * params.phi1 * dt
    return t1 + t2, t2, layer, band


def new_monitor(params, robot, dt: float):
    """A fop_monitor (cdata) initialised for a run of a monitored law (:data:`MONITORED`)."""
    monitor = ffi.new("fop_monitor *")
    lib.fop_monitor_init(monitor, *settings(params, robot, dt))
    return monitor


def _limit_ok(values, limits, test):
    if limits is None:
        return None
    return tuple(bool(test(v, lim)) for v, lim in zip(values, limits))


def from_monitor(monitor, robot, t_end: float, failed: bool = False) -> Guarantee:
    """The verdict from a filled fop_monitor (``t_end``: the last sample's time)."""
    n = robot.n
    get = lambda name: tuple(float(getattr(monitor, name)[i]) for i in range(n))  # noqa: E731
    reached_at = tuple(None if v < 0 else v for v in get("sigma_reached_at"))
    after = tuple(None if v < 0 else v for v in get("max_abs_e_after"))
    return _verdict(robot, monitor.t_band, monitor.t_sigma, monitor.sigma_layer,
                    monitor.band, reached_at, after, get("max_abs_e"), get("abs_e0"),
                    get("peak_speed"), get("q_min"), get("q_max"), t_end, failed)


def from_log(run, robot, params, band: float = BAND) -> Guarantee:
    """The same verdict from a run's logged samples (the Python reference; with
    ``log_every`` > 1 it sees the logged samples only)."""
    t_band, t_sigma, layer, band = settings(params, robot, run.dt, band)
    e = np.abs(run.e)
    late = run.t >= t_band
    reached = []
    for i in range(robot.n):
        hit = np.flatnonzero(np.abs(run.sigma[:, i]) <= layer)
        reached.append(float(run.t[hit[0]]) if hit.size else None)
    after = tuple(float(e[late, i].max()) if late.any() else None for i in range(robot.n))
    return _verdict(robot, t_band, t_sigma, layer, band, tuple(reached), after,
                    tuple(e.max(axis=0)), tuple(e[0]), tuple(np.abs(run.qd).max(axis=0)),
                    tuple(run.q.min(axis=0)), tuple(run.q.max(axis=0)), float(run.t[-1]),
                    False)


def _verdict(robot, t_band, t_sigma, layer, band, reached_at, after, max_e, e0, speed,
             q_min, q_max, t_end, failed) -> Guarantee:
    n = robot.n
    sigma_ok = tuple(at is not None and at <= t_sigma for at in reached_at)
    band_ok = tuple(a is not None and a < band for a in after)
    diverged = tuple(failed or not math.isfinite(max_e[i])
                     or (after[i] is not None and after[i] > max(e0[i], band))
                     for i in range(n))
    speed_ok = _limit_ok(speed, robot.velocity_limit, lambda v, lim: v <= lim)
    lo, hi = robot.position_lower, robot.position_upper
    position_ok = None if lo is None or hi is None else tuple(
        bool(lo[i] <= q_min[i] and q_max[i] <= hi[i]) for i in range(n))
    held = bool(t_end >= t_band and all(sigma_ok) and all(band_ok) and not any(diverged))
    return Guarantee(held=held, t_band=float(t_band), t_sigma=float(t_sigma),
                     sigma_layer=float(layer), band=float(band),
                     joint_names=tuple(robot.joint_names), sigma_reached_at=reached_at,
                     sigma_reached=sigma_ok, max_abs_e_after=after, band_held=band_ok,
                     max_abs_e=tuple(max_e), diverged=diverged, peak_speed=tuple(speed),
                     velocity_limit=robot.velocity_limit, speed_ok=speed_ok,
                     q_min=tuple(q_min), q_max=tuple(q_max), position_ok=position_ok)


def realised_uncertainty(run, robot) -> dict:
    """Offline, from a fully logged run (log_every = 1): the lumped uncertainty the robust
    term had to cover, per joint, in acceleration units, against rho.

    The law (eq. 10) assumes qdd = M^-1 (tau - h) of its own model plus a disturbance
    bounded by rho = phi1 + phi2 |q| + phi3 |qd|^2 (after eq. 9).  The realised one is
    ``delta = qdd_true - M_model^-1 (tau - h_model)`` with qdd_true by central differences
    of the logged qd (second order in dt, at the interior samples).  Returns ``t``,
    ``delta`` (N, n), ``rho`` (N,) for the run's parameters, ``fraction_above`` (per joint:
    share of samples with |delta_i| > rho), ``peak`` (max |delta_i|) and ``phi1_needed``:
    the phi1 that would have covered every sample with phi2, phi3 unchanged."""
    if run.log_every != 1:
        raise ValueError("realised_uncertainty needs every sample (log_every = 1)")
    p = surface_params(run.params)
    dt = run.dt
    idx = np.arange(1, len(run.t) - 1)
    qdd = (run.qd[idx + 1] - run.qd[idx - 1]) / (2 * dt)
    # tau over [t_k, t_k + dt) is held; the central difference at t_k straddles tau_{k-1}
    # and tau_k: their mean is the torque of the same second-order accuracy.
    tau = 0.5 * (run.tau[idx - 1] + run.tau[idx])
    delta = np.empty_like(qdd)
    for j, k in enumerate(idx):
        m = robot.mass_matrix(run.q[k])
        h = robot.bias(run.q[k], run.qd[k])
        delta[j] = qdd[j] - np.linalg.solve(m, tau[j] - h)
    rho = p.phi1 + p.phi2 * np.linalg.norm(run.q[idx], axis=1) \
        + p.phi3 * np.sum(run.qd[idx] ** 2, axis=1)
    above = np.abs(delta) > rho[:, None]
    need = np.abs(delta).max(axis=1) - (rho - p.phi1)
    return {"t": run.t[idx], "delta": delta, "rho": rho,
            "fraction_above": above.mean(axis=0), "peak": np.abs(delta).max(axis=0),
            "phi1_needed": float(max(need.max(), 0.0))}


__all__ = ["BAND", "Guarantee", "MONITORED", "from_log", "from_monitor", "monitored",
           "realised_uncertainty", "reason_none", "surface_params"]
