"""Gains for a torque budget (beyond the paper): which predefined time a torque budget buys
from a box of initial conditions, and which box a predefined time serves.

The paper's gains assume unlimited torque: Table 1 asks 774 / 1174 / 201 N m at t = 0 in
its own scenario, six times the PUMA 560's joint-2 limit (AKB Table 7).  With a torque
budget L (N m per joint) and a box of initial conditions

    q0 - q_des(0) in [-E, E]^n,    qd0 in [-V, V]^n   (speed_about="rest", the default;
                                    "trajectory": qd0 - qd_des(0) in [-V, V]^n),

this module searches, by bisection over closed-loop simulations,

* :func:`shortest_time_for_budget`: the shortest predefined time T = T1 + T2 (T1 / T2 fixed
  at the paper's ratio, 1.7131, or a given one; gains by :func:`gains_for_settling_time`)
  whose command stays within L from every initial condition of the test set;
* :func:`largest_box_for_budget`: for a given (T1, T2), the largest scale s of the box
  (E, V) -> (s E, s V) whose test set stays within L.

**What is guaranteed, and what is only measured.**  Each run is the C loop with *no* torque
limit, and a design passes when ``max_t |tau_command_i(t)| <= L_i`` for every joint and
every run of the test set over the whole run [0, t_final].  For such a run nothing is ever
clipped, so it *is* the unlimited closed loop of the paper and its argument applies
unchanged: the error reaches zero within T1 + T2 (under the paper's assumptions: the
uncertainty bounded by rho, sign() switching -- boundary layers void it).  The peak check
itself is *measured, not proved*: it holds for the sampled initial conditions (the 2^(2n)
corners of the box, or a seeded subsample of them when n is large, the centre, and a seeded
uniform sample inside) at the samples of the run (period dt), not for every point of the
box, and not beyond t_final.  The bisection assumes that the peak grows as T shrinks and
as the box grows (true of every run measured here, not a theorem); the result keeps the
neighbouring design that fails, as evidence of the bracket.

**Which law** (``law=``, ``foptsmc budget --law``): any law with a predefined time T1 + T2 --
the laws of :data:`PREDEFINED_TIME_LAWS`: ``foptsmc`` and the TDE laws ``foptsmc_tde`` and
``foptsmc_tde_hybrid``, which share its surface (eq. 6), reaching law (eq. 10) and bounds
(eq. 20, 28); their other rows (M_bar, the filter) are kept from ``params``, and their
limit options must be off (``tau_max`` scales the reaching terms, so the run would not be
the unclipped closed loop the guarantee is about).  The other laws have no predefined time
to design and are refused with a message naming why (:func:`foptsmc.guarantee.reason_none`).
"""
from __future__ import annotations

import dataclasses
import itertools
import math
import sys

import numpy as np

from .arrays import integer, positive_dt, real_scalar, real_vector, show
from .errors import FoptsmcError, InvalidInputError
from .loop import Loop
from .params import PARAMS_FOR, FoPtSMCParams, gains_for_settling_time, predefined_time_bound
from .robot import resolve as resolve_robot

#: Smallest ``rtol`` the bisections accept: a few float spacings (below it, 1 + rtol cannot
#: separate adjacent doubles and the bisection would never stop).
MIN_RTOL = 4 * sys.float_info.epsilon
#: Upper bound on bisection steps (each halves log(good / bad); 2100 covers the whole
#: double range, so it is a guard, never the reason a search stops).
_MAX_BISECTIONS = 2100
#: Fewest samples a checked run may have (the shortest run is t_final, or 0.25 s).
_MIN_RUN_SAMPLES = 10

#: Fields of FoPtSMCParams set by the (T1, T2) design; the others are kept from ``params``.
_DESIGNED = ("a1", "a2", "b1", "b2")
#: The laws a budget can design (the same T1 + T2 from the same gains; module docstring).
PREDEFINED_TIME_LAWS = ("foptsmc", "foptsmc_tde", "foptsmc_tde_hybrid")
#: Limit options of the TDE laws that must be off in a budget design (0).
_LIMIT_ROWS = ("tau_max", "v_max")

GUARANTEE = (
    "A design passes when max_t |tau_command_i| <= L_i on every joint over every run of "
    "the test set (C loop, no torque limit, samples of period dt over [0, t_final]). Such a "
    "run is never clipped, so it is the paper's unlimited closed loop and its bound "
    "T1 + T2 applies unchanged (sign() switching, uncertainty within rho). The peak check "
    "is measured on the sampled initial conditions and samples, not proved for the whole "
    "box.")


@dataclasses.dataclass
class BudgetResult:
    """A design checked against a torque budget.

    ``T1``, ``T2``, ``params``: the design (``params`` from :func:`gains_for_settling_time`);
    ``scale``: the box scale it serves (1 for :func:`shortest_time_for_budget`), so the box
    is ``error`` = scale E, ``speed`` = scale V; ``feasible``: whether the test set stays
    within the budget (False when no design in the searched range does: then the fields
    describe the best one tried); ``e0``, ``qd0`` (m, n): the test set's initial errors
    q0 - q_des(0) and velocities (qd0, or qd0 - qd_des(0) with ``speed_about="trajectory"``); ``peak_ratio`` (m, n): max_t |tau_command_i| / L_i of each run (inf for a
    run that diverged); ``settling_time`` (m,): time after which max_i |e_i| stays below
    ``band`` (None: not settled by ``t_final`` or diverged); ``failed``: messages of runs
    that diverged (index -> message); ``neighbour``: the nearest failing design of the
    bisection ({"T1", "T2", "scale", "worst_ratio"}, None if none was tried);
    ``evaluations``: every design tried, in order; ``law``: the law designed
    (:data:`PREDEFINED_TIME_LAWS`; ``params`` is its parameter class).
    """

    kind: str
    robot: str
    torque_limit: np.ndarray
    T1: float
    T2: float
    params: object  # the law's parameter class (FoPtSMCParams for foptsmc)
    scale: float
    error: np.ndarray
    speed: np.ndarray
    feasible: bool
    e0: np.ndarray
    qd0: np.ndarray
    peak_ratio: np.ndarray
    settling_time: list
    failed: dict
    neighbour: dict | None
    evaluations: list
    dt: float
    t_final: float
    band: float
    speed_about: str = "rest"
    guarantee: str = GUARANTEE
    law: str = "foptsmc"

    @property
    def bound(self) -> float:
        return self.T1 + self.T2

    @property
    def worst_ratio(self) -> float:
        return float(np.max(self.peak_ratio)) if self.peak_ratio.size else 0.0

    def settling_summary(self) -> dict:
        ts = [v for v in self.settling_time if v is not None]
        return {"min": min(ts) if ts else None, "median": float(np.median(ts)) if ts else None,
                "max": max(ts) if ts else None,
                "not_settled": sum(v is None for v in self.settling_time),
                "runs": len(self.settling_time)}

    def to_dict(self) -> dict:
        def f(x):
            return None if x is None or not math.isfinite(x) else float(x)

        return {
            "kind": self.kind, "law": self.law, "robot": self.robot,
            "torque_limit": [f(v) for v in self.torque_limit],
            "T1": self.T1, "T2": self.T2, "bound": self.bound, "feasible": self.feasible,
            "params": dataclasses.asdict(self.params), "scale": self.scale,
            "error": self.error.tolist(), "speed": self.speed.tolist(),
            "worst_ratio": f(self.worst_ratio),
            "peak_ratio_per_joint": [f(v) for v in self.peak_ratio.max(axis=0)]
            if self.peak_ratio.size else [],
            "settling": self.settling_summary(),
            "runs": [{"e0": e.tolist(), "qd0": v.tolist(),
                      "peak_ratio": [f(x) for x in r], "settling_time": s}
                     for e, v, r, s in zip(self.e0, self.qd0, self.peak_ratio,
                                           self.settling_time)],
            "failed": {str(k): v for k, v in self.failed.items()},
            "neighbour": self.neighbour, "evaluations": self.evaluations,
            "dt": self.dt, "t_final": self.t_final, "band": self.band,
            "speed_about": self.speed_about, "guarantee": self.guarantee,
        }

    def summary(self) -> str:
        s = self.settling_summary()
        lim = " / ".join("inf" if not math.isfinite(v) else f"{v:g}" for v in self.torque_limit)
        what = ("shortest predefined time for the budget" if self.kind == "shortest_time"
                else "largest box for the budget")
        lines = [f"{what}: law {self.law}, robot {self.robot}, torque limit {lim} N m"]
        if not self.feasible and self.kind == "shortest_time":
            lines.append("  NO design in the searched range keeps the command within the "
                         "budget; the longest one tried:")
        elif not self.feasible:
            lines.append("  NO box: even the smallest box tried exceeds the budget (the "
                         "start itself, e.g. the trajectory's initial velocity, needs more):")
        lines += [
            f"  T1 + T2 = {self.T1:.4f} + {self.T2:.4f} = {self.bound:.4f} s "
            f"(a1 = a2 = {self.params.a1:.6g}, b1 = b2 = {self.params.b1:.6g})",
            "  box: |q0 - q_des(0)| <= " + " / ".join(f"{v:.4g}" for v in self.error)
            + (" rad, |qd0| <= " if self.speed_about == "rest" else
               " rad, |qd0 - qd_des(0)| <= ") + " / ".join(f"{v:.4g}" for v in self.speed)
            + f" rad/s (scale {self.scale:.4g})",
            f"  test set: {len(self.settling_time)} initial conditions, dt = {self.dt:g} s, "
            f"t_final = {self.t_final:.4g} s",
            "  peak |tau_command| / limit, worst run: "
            + " / ".join(f"{v:.3f}" for v in self.peak_ratio.max(axis=0))
            + f" (max {self.worst_ratio:.3f})",
        ]
        st = ("n/a" if s["max"] is None else
              f"min {s['min']:.4f} / median {s['median']:.4f} / max {s['max']:.4f} s")
        lines.append(f"  settling time to {self.band:g} rad: {st}"
                     + (f"; {s['not_settled']} of {s['runs']} not settled"
                        if s["not_settled"] else ""))
        if self.failed:
            lines.append(f"  {len(self.failed)} runs diverged (non-finite state)")
        if self.neighbour is not None:
            nb = self.neighbour
            lines.append(f"  nearest failing design: T1 + T2 = {nb['T1'] + nb['T2']:.4f} s, "
                         f"scale {nb['scale']:.4g}, worst ratio {nb['worst_ratio']:.3f}")
        lines.append("  guaranteed: " + self.guarantee)
        return "\n".join(lines)


# --- input checks ------------------------------------------------------------------------
def _positive_scalar(value, name: str, *, allow_zero: bool = False) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(
            value, (int, float, np.integer, np.floating)):
        raise InvalidInputError(f"{name} = {show(value)} must be a number")
    v = real_scalar(value, name, finite=False)
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        raise InvalidInputError(f"{name} = {show(value)} must be a "
                                f"{'non-negative' if allow_zero else 'positive'} finite number")
    return v


def _rtol(value) -> float:
    """The bisection tolerance: a number >= :data:`MIN_RTOL`."""
    v = _positive_scalar(value, "rtol")
    if v < MIN_RTOL:
        raise InvalidInputError(f"rtol = {show(value)} is below {MIN_RTOL:.3g} (4 float "
                                "spacings): the bisection cannot resolve it")
    return v


def _bisect(good, bad, rtol, step):
    """Bisect in log between the passing ``(x, ev)`` and the failing one until their ratio
    is within 1 + rtol or no double lies strictly between them (the float spacing: the
    bisection always stops); ``step(mid) -> (ok, ev)`` says which end moves.  Returns the
    final (good, bad) pairs."""
    for _ in range(_MAX_BISECTIONS):
        a, b = sorted((good[0], bad[0]))
        if b / a <= 1 + rtol:
            break
        mid = math.sqrt(a * b)
        if not a < mid < b:  # adjacent doubles: nothing left to bisect
            break
        ok, ev = step(mid)
        if ok:
            good = (mid, ev)
        else:
            bad = (mid, ev)
    return good, bad


def _box_side(value, name: str, n: int) -> np.ndarray:
    if np.ndim(value) == 0:
        return np.full(n, _positive_scalar(value, name, allow_zero=True))
    v = real_vector(value, name, n, finite=True)
    if np.any(v < 0):
        raise InvalidInputError(f"{name} = {show(value)}: every entry must be >= 0")
    return v


def _limits(robot, torque_limit) -> np.ndarray:
    if torque_limit is None:
        if robot.torque_limit is None:
            raise InvalidInputError(f"robot {robot.name} has no torque limits; pass "
                                    f"torque_limit (N m, {robot.n} values)")
        torque_limit = robot.torque_limit
    if np.ndim(torque_limit) == 0:
        lim = np.full(robot.n, real_scalar(torque_limit, "torque_limit", finite=False))
    else:
        lim = real_vector(torque_limit, "torque_limit", robot.n, finite=False)
    if np.any(np.isnan(lim)) or np.any(lim <= 0):
        raise InvalidInputError(f"torque_limit = {show(torque_limit)}: every limit must be "
                                "positive (inf: an unlimited joint)")
    if not np.any(np.isfinite(lim)):
        raise InvalidInputError("torque_limit: every joint is unlimited; there is no budget "
                                "to design for")
    return lim


def _ratio(n: int, ratio) -> float:
    if ratio is None:
        t1, t2 = predefined_time_bound(FoPtSMCParams(), n=n)  # Table 1: 1.8187 / 1.0617
        return t1 / t2
    return _positive_scalar(ratio, "ratio (T1 / T2)")


def _law(law) -> str:
    """The law's name, checked: a law with a predefined time (module docstring)."""
    from .guarantee import reason_none
    name = getattr(law, "name", law)
    builtin = isinstance(law, str) or bool(getattr(law, "is_builtin", False))
    if not isinstance(name, str) or not builtin or name not in PREDEFINED_TIME_LAWS:
        why = reason_none(law) if isinstance(name, str) else "it is not a law name"
        raise InvalidInputError(
            f"law = {show(law)}: a torque budget designs the predefined time T1 + T2 of "
            f"{', '.join(PREDEFINED_TIME_LAWS)}; this law has none ({why})")
    return name


def _base_params(params, law: str = "foptsmc") -> dict:
    """The kept (non-designed) parameters of ``params`` (the law's class, or None)."""
    if params is None:
        return {}
    cls = PARAMS_FOR[law]
    if not isinstance(params, cls):
        raise InvalidInputError(f"params must be {cls.__name__} for law {law}, got "
                                f"{type(params).__name__}")
    if law != "foptsmc":
        on = [k for k in _LIMIT_ROWS if np.any(np.asarray(getattr(params, k)) != 0)]
        if on:
            raise InvalidInputError(
                f"params has {', '.join(on)} on: a torque budget is designed for the "
                "unclipped closed loop (the limit options scale the reaching terms, and T2 "
                "stretches); set them to 0")
    if params.boundary_layer or params.error_layer:
        # The budget's guarantee is the paper's argument for an unclipped run, which needs
        # sign(): with a layer the error only reaches a band, so "settles within T1 + T2"
        # would not follow.
        raise InvalidInputError(
            f"params has boundary_layer = {params.boundary_layer:g}, error_layer = "
            f"{params.error_layer:g}: a torque budget is designed for the paper's law "
            "(sign(); the predefined-time guarantee does not hold inside a layer); use 0")
    d = dataclasses.asdict(params)
    return {k: v for k, v in d.items() if k not in _DESIGNED}


def _designer(law: str, n: int, base: dict):
    """design(t1, t2) -> the law's parameters with a1 = a2, b1 = b2 for (T1, T2)
    (:func:`gains_for_settling_time`) and every other row kept from ``base``."""
    paper = {f.name for f in dataclasses.fields(FoPtSMCParams)}
    own = {k: v for k, v in base.items() if k in paper}
    extra = {k: v for k, v in base.items() if k not in paper}
    eta, mu = own.pop("eta", FoPtSMCParams().eta), own.pop("mu", FoPtSMCParams().mu)

    def design(t1, t2):
        p = gains_for_settling_time(t1, t2, eta=eta, mu=mu, n=n, **own)
        if law == "foptsmc":
            return p
        return PARAMS_FOR[law](**dataclasses.asdict(p), **extra)
    return design


def initial_conditions(n: int, error, speed, *, samples: int = 16, max_corners: int = 64,
             seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """The deterministic test set of a box: (e0, qd0), each (m, n).

    All 2^(2n) corners (e0_i = +-E_i, qd0_i = +-V_i; duplicates removed where E_i or V_i
    is 0) if there are at most ``max_corners`` of them, else a seeded subsample of
    ``max_corners`` distinct corners; then the centre (0, 0); then ``samples`` points drawn
    uniformly in the box with ``numpy.random.default_rng(seed)``."""
    error = np.asarray(error, dtype=float)
    speed = np.asarray(speed, dtype=float)
    side = np.concatenate([error, speed])
    live = np.flatnonzero(side > 0)
    k = live.size
    rng = np.random.default_rng(seed)
    if k <= 20 and 2 ** k <= max_corners:
        signs = np.array(list(itertools.product((-1.0, 1.0), repeat=k))) if k else \
            np.zeros((0, 0))
    else:
        picks = set()
        while len(picks) < max_corners:
            picks.add(tuple(rng.choice((-1.0, 1.0), size=k)))
        signs = np.array(sorted(picks))
    corners = np.zeros((len(signs), 2 * n))
    if k:
        corners[:, live] = signs * side[live]
    pts = [corners, np.zeros((1, 2 * n))]
    if samples:
        pts.append(rng.uniform(-1.0, 1.0, size=(samples, 2 * n)) * side)
    allp = np.concatenate(pts)
    _, first = np.unique(allp, axis=0, return_index=True)
    allp = allp[np.sort(first)]
    return allp[:, :n].copy(), allp[:, n:].copy()


# --- one design ----------------------------------------------------------------------------
def _run_point(params, robot, trajectory, q0, qd0, dt, t_final, limit, band, stop_above,
               law="foptsmc"):
    """(peak ratio per joint, settling time or None, failure message or None).

    The run is advanced in chunks; with ``stop_above`` it stops as soon as a ratio exceeds
    it (the design has failed; the ratio so far is a lower bound of the run's)."""
    n = robot.n
    loop = Loop(controller=law, params=params, robot=robot, trajectory=trajectory, q0=q0,
                qd0=qd0, dt=dt, t_final=t_final)
    peak = np.zeros(n)
    total = loop.length
    first_in = 0.0        # time after the last sample outside the band
    last_out = False
    chunk = max(1, total // 50)
    finite = np.isfinite(limit)
    try:
        while not loop.done:
            r = loop.advance(chunk)
            chunk = max(1, total // 4)
            peak = np.maximum(peak, np.abs(r.tau_command).max(axis=0))
            out = np.flatnonzero(np.max(np.abs(r.e), axis=1) >= band)
            if out.size:
                k = out[-1]
                last_out = k + 1 >= r.t.size
                first_in = None if last_out else float(r.t[k + 1])
            elif last_out:  # the previous chunk ended outside: back in from this one
                first_in, last_out = float(r.t[0]), False
            ratio = np.where(finite, peak / np.where(finite, limit, 1.0), 0.0)
            if stop_above is not None and ratio.max() > stop_above:
                return ratio, None, None
    except FoptsmcError as exc:
        return np.full(n, np.inf), None, str(exc)
    ratio = np.where(finite, peak / np.where(finite, limit, 1.0), 0.0)
    return ratio, (None if last_out else first_in), None


def check_design(params, robot, trajectory, e0, qd0, dt, t_final, limit, band,
                 stop_early=True, order=None, workers=1, speed_about="rest", law="foptsmc"):
    """Run the test set for one design.  Returns (ratios (m, n), settling times, failed,
    worst ratio).  With ``stop_early``, no run starts once one is above the budget (the
    rows of runs not made are NaN, and the worst ratio is then a lower bound); ``order``
    is the order to try the points in (worst first).  ``workers`` threads run the points
    (each run is its own C loop; whether the design passes does not depend on it)."""
    m, n = e0.shape
    q_des0, qd_des0, _ = trajectory.evaluate(0.0)
    qd_base = qd_des0 if speed_about == "trajectory" else np.zeros(n)
    ratios = np.full((m, n), np.nan)
    settle = [None] * m
    failed = {}
    over = []

    def one(i):
        if stop_early and over:
            return
        r, s, msg = _run_point(params, robot, trajectory, q_des0 + e0[i], qd_base + qd0[i],
                               dt, t_final,
                               limit, band, 1.0 if stop_early else None, law)
        ratios[i], settle[i] = r, s
        if msg is not None:
            failed[int(i)] = msg
        if r.max() > 1.0:
            over.append(i)

    points = list(range(m) if order is None else order)
    if workers <= 1 or m <= 1:
        for i in points:
            one(i)
    else:
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(max_workers=workers) as ex:
            list(ex.map(one, points))
    return ratios, settle, failed, float(np.nanmax(ratios))


class _Search:
    """Shared state of one bisection: robot, set, budget and the cache of evaluations."""

    def __init__(self, robot, trajectory, torque_limit, error, speed, dt, band, samples,
                 max_corners, seed, t_final, workers=1, speed_about="rest", law="foptsmc"):
        self.law = _law(law)
        self.workers = integer(workers, "workers", 1, 64)
        if speed_about not in ("rest", "trajectory"):
            raise InvalidInputError(f"speed_about = {show(speed_about)} must be 'rest' "
                                    "(qd0 in [-V, V]) or 'trajectory' (qd0 - qd_des(0) in "
                                    "[-V, V])")
        self.speed_about = speed_about
        self.robot = resolve_robot(robot if robot is not None else "puma560")
        n = self.robot.n
        from .trajectory import Trajectory
        if trajectory is not None and not isinstance(trajectory, Trajectory):
            raise InvalidInputError(f"trajectory must be a foptsmc.Trajectory or None, got "
                                    f"{type(trajectory).__name__}")
        self.trajectory = trajectory if trajectory is not None else \
            self.robot.default_trajectory()
        self.limit = _limits(self.robot, torque_limit)
        self.error = _box_side(error, "error", n)
        self.speed = _box_side(speed, "speed", n)
        self.dt = positive_dt(dt)
        self.band = _positive_scalar(band, "band")
        self.samples = integer(samples, "samples", 0, 10**6)
        self.max_corners = integer(max_corners, "max_corners", 1, 10**6)
        self.seed = integer(seed, "seed", 0, 2**63 - 1)
        self.t_final_arg = None if t_final is None else _positive_scalar(t_final, "t_final")
        shortest = self.t_final_arg if self.t_final_arg is not None else 0.25
        if self.dt > shortest / _MIN_RUN_SAMPLES:
            # found by fuzzing (issue 21): dt = 1e300 made every run one sample, and every
            # design "passed" without its peak torque being measured
            raise InvalidInputError(
                f"dt = {self.dt!r} s leaves fewer than {_MIN_RUN_SAMPLES} samples in a run "
                f"of {shortest:g} s: the peak torque would not be measured")
        self.evaluations = []
        self.order = None
        self.unit = initial_conditions(n, self.error, self.speed, samples=self.samples,
                             max_corners=self.max_corners, seed=self.seed)

    def t_final(self, bound: float) -> float:
        """Run length: given, or 1.25 (T1 + T2) + 0.25 s (settled and in steady state)."""
        return self.t_final_arg if self.t_final_arg is not None else 1.25 * bound + 0.25

    def evaluate(self, params, t1, t2, scale, stop_early=True):
        e0, qd0 = self.unit[0] * scale, self.unit[1] * scale
        tf = self.t_final(t1 + t2)
        ratios, settle, failed, worst = check_design(
            params, self.robot, self.trajectory, e0, qd0, self.dt, tf, self.limit, self.band,
            stop_early, self.order, self.workers, self.speed_about, self.law)
        ok = bool(worst <= 1.0)
        if ok or not stop_early:
            # worst first next time: the design that fails fails on its first run
            self.order = list(np.argsort(-np.nan_to_num(ratios.max(axis=1), nan=-1.0),
                                         kind="stable"))
        self.evaluations.append({"T1": t1, "T2": t2, "scale": scale,
                                 "worst_ratio": None if not math.isfinite(worst) else worst,
                                 "within_budget": ok,
                                 "runs": int(np.isfinite(ratios[:, 0]).sum()
                                             + np.isinf(ratios[:, 0]).sum())})
        return ok, {"ratios": ratios, "settle": settle, "failed": failed, "worst": worst,
                    "e0": e0, "qd0": qd0, "t_final": tf, "params": params,
                    "T1": t1, "T2": t2, "scale": scale}

    def result(self, kind, best, neighbour, feasible):
        return BudgetResult(
            kind=kind, robot=self.robot.name, torque_limit=self.limit, T1=best["T1"],
            T2=best["T2"], params=best["params"], scale=best["scale"],
            error=self.error * best["scale"], speed=self.speed * best["scale"],
            feasible=feasible, e0=best["e0"], qd0=best["qd0"], peak_ratio=best["ratios"],
            settling_time=best["settle"], failed=best["failed"],
            neighbour=None if neighbour is None else {
                "T1": neighbour["T1"], "T2": neighbour["T2"], "scale": neighbour["scale"],
                "worst_ratio": None if not math.isfinite(neighbour["worst"])
                else neighbour["worst"]},
            evaluations=self.evaluations, dt=self.dt, t_final=best["t_final"], band=self.band,
            speed_about=self.speed_about, law=self.law)


def shortest_time_for_budget(robot=None, torque_limit=None, error=0.5, speed=0.0, *,
                             ratio=None, params=None, trajectory=None, dt: float = 1e-4,
                             t_min: float = 0.05, t_max: float = 60.0, rtol: float = 0.01,
                             start: float | None = None, band: float = 1e-3,
                             samples: int = 16, max_corners: int = 64, seed: int = 0,
                             t_final: float | None = None, workers: int = 2,
                             speed_about: str = "rest", law="foptsmc") -> BudgetResult:
    """The shortest predefined time T = T1 + T2 (T1 / T2 = ``ratio``, default the paper's
    1.8187 / 1.0617) whose design keeps the command within ``torque_limit`` from the box
    ``q0 - q_des(0) in [-error, error]^n, qd0 in [-speed, speed]^n``.

    ``robot``: a :class:`Robot` or built-in name (default the PUMA 560, on its default
    trajectory -- the paper's); ``torque_limit``: n values in N m (inf: unlimited joint;
    default the robot's, AKB Table 7 for the PUMA); ``error``, ``speed``: the box's
    half-sides (a number or n values, >= 0); ``speed_about``: "rest" (qd0 in [-V, V]^n, as
    an arm starting at rest; on the paper's trajectory qd_des(0) = (1.05, 0.42, 0) rad/s,
    so even the box's centre starts with a velocity error) or "trajectory"
    (qd0 - qd_des(0) in [-V, V]^n); ``params``: the other gains (a3, alpha, phi,
    eta, mu, layers) to keep -- a1 = a2, b1 = b2 come from :func:`gains_for_settling_time`;
    ``law``: ``foptsmc`` (default), ``foptsmc_tde`` or ``foptsmc_tde_hybrid``, with
    ``params`` of its class (module docstring).

    Each design runs the test set (:func:`initial_conditions`: corners, centre, ``samples`` seeded
    points) in the C loop without torque limit for ``t_final`` (default 1.25 T + 0.25 s);
    it passes when every run's max |tau_command_i| <= L_i.  T is bracketed from ``start``
    (default: the paper's 2.88 s) by factors of 2 inside [t_min, t_max], then bisected in
    log T until the passing and the failing T differ by less than ``rtol``.  Returns a
    :class:`BudgetResult` (``feasible`` False if even t_max fails; ``neighbour`` is the
    failing design just shorter; its worst ratio is a lower bound, since its runs stop at
    the first excess).  ``workers``: threads for the runs of a design (the answer does not
    depend on it).  See the module docstring for what is guaranteed.
    """
    s = _Search(robot, trajectory, torque_limit, error, speed, dt, band, samples,
                max_corners, seed, t_final, workers, speed_about, law)
    n = s.robot.n
    r = _ratio(n, ratio)
    make = _designer(s.law, n, _base_params(params, s.law))
    t_min = _positive_scalar(t_min, "t_min")
    t_max = _positive_scalar(t_max, "t_max")
    rtol = _rtol(rtol)
    if t_min >= t_max:
        raise InvalidInputError(f"t_min = {t_min:g} must be below t_max = {t_max:g}")
    t = sum(predefined_time_bound(FoPtSMCParams(), n=n)) if start is None else \
        _positive_scalar(start, "start")
    t = min(max(t, t_min), t_max)

    def design(total):
        t1, t2 = total * r / (1 + r), total / (1 + r)
        return s.evaluate(make(t1, t2), t1, t2, 1.0)

    ok, ev = design(t)
    good = bad = None
    if ok:
        good = (t, ev)
        while t > t_min:
            t = max(t / 2, t_min)
            ok, ev = design(t)
            if not ok:
                bad = (t, ev)
                break
            good = (t, ev)
    else:
        bad = (t, ev)
        while t < t_max:
            t = min(2 * t, t_max)
            ok, ev = design(t)
            if ok:
                good = (t, ev)
                break
            bad = (t, ev)
    if good is None:  # nothing within budget: report the longest tried in full
        _, ev = design(t_max) if bad[0] != t_max else (None, bad[1])
        _, full = s.evaluate(ev["params"], ev["T1"], ev["T2"], 1.0, stop_early=False)
        return s.result("shortest_time", full, None, False)
    if bad is not None:
        good, bad = _bisect(good, bad, rtol, design)
    return s.result("shortest_time", good[1], None if bad is None else bad[1], True)


def largest_box_for_budget(T1: float, T2: float, robot=None, torque_limit=None, error=1.0,
                           speed=0.0, *, params=None, trajectory=None, dt: float = 1e-4,
                           s_max: float = 1e3, s_min: float = 1e-3, rtol: float = 0.01,
                           band: float = 1e-3, samples: int = 16, max_corners: int = 64,
                           seed: int = 0, t_final: float | None = None, workers: int = 2,
                           speed_about: str = "rest", law="foptsmc") -> BudgetResult:
    """The largest scale s such that the design for (T1, T2) (:func:`gains_for_settling_time`)
    keeps the command within ``torque_limit`` from the box (s error, s speed) -- ``error``
    and ``speed`` give the box's shape (E and V scale together).

    Same test set, runs and check as :func:`shortest_time_for_budget`; s is bracketed from
    1 by factors of 2 inside [s_min, s_max], then bisected in log s to ``rtol``.  The
    result's ``error`` and ``speed`` are the largest box (``scale`` s);
    ``feasible`` is False if even s_min fails (the trajectory alone needs more than the
    budget), and True with scale s_max if s_max passes.  ``law``: as for
    :func:`shortest_time_for_budget`.
    """
    s = _Search(robot, trajectory, torque_limit, error, speed, dt, band, samples,
                max_corners, seed, t_final, workers, speed_about, law)
    n = s.robot.n
    if not (np.any(s.error > 0) or np.any(s.speed > 0)):
        raise InvalidInputError("error and speed are all 0: the box has no size to scale")
    p = _designer(s.law, n, _base_params(params, s.law))(T1, T2)
    t1, t2 = float(T1), float(T2)
    s_min = _positive_scalar(s_min, "s_min")
    s_max = _positive_scalar(s_max, "s_max")
    rtol = _rtol(rtol)
    if s_min >= s_max:
        raise InvalidInputError(f"s_min = {s_min:g} must be below s_max = {s_max:g}")
    x = min(max(1.0, s_min), s_max)
    ok, ev = s.evaluate(p, t1, t2, x)
    good = bad = None
    if ok:
        good = (x, ev)
        while x < s_max:
            x = min(2 * x, s_max)
            ok, ev = s.evaluate(p, t1, t2, x)
            if not ok:
                bad = (x, ev)
                break
            good = (x, ev)
    else:
        bad = (x, ev)
        while x > s_min:
            x = max(x / 2, s_min)
            ok, ev = s.evaluate(p, t1, t2, x)
            if ok:
                good = (x, ev)
                break
            bad = (x, ev)
    if good is None:
        _, full = s.evaluate(p, t1, t2, s_min, stop_early=False)
        return s.result("largest_box", full, None, False)
    if bad is not None:
        good, bad = _bisect(good, bad, rtol, lambda mid: s.evaluate(p, t1, t2, mid))
    return s.result("largest_box", good[1], None if bad is None else bad[1], True)
