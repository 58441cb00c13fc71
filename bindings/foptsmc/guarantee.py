"""Did the predefined-time guarantee hold, and if not, what failed?  ``run.guarantee``.

The predefined-time argument of the paper (eq. 20 and 28) holds when the lumped uncertainty
stays inside the robust term rho sign(sigma): then sigma reaches zero within the
reaching-phase bound T2 (eq. 28) and the error follows within the sliding-phase bound T1
(eq. 20).  On a plant the controller's model does not describe (joint terms it does not
know, MuJoCo, a payload) nothing in the law says so; the monitor measures it.  Every C loop
(``fop_loop_*``, the MuJoCo loop through the same loop core, ``fop_rt_run``) feeds a
``fop_monitor`` (``csrc/monitor.cpp``) at every processed sample, logged or not, with what
the controller measured (with measurement noise on: the noisy values), the desired values,
sigma, the command and the torque the plant received.  A user's own loop calls the same
object (:class:`Monitor`, or ``fop_monitor_update`` in C: ``examples/own_loop_monitor.c``).
docs/monitor.md has the semantics; in short, with t0 the task's start (the end of a smooth
start's blend, ``Trajectory.smooth_start``; 0 without one), per joint:

* ``sigma late``: |sigma_i| <= layer at no sample in [t0, t0 + T2] (layer: the boundary
  layer phi when one is set, else :data:`SIGN_LAYER_PERIODS` x phi1 x dt, the size of
  sign(sigma)'s chattering).  A joint already inside at t0 (a smooth start: e = sigma = 0)
  is "on the surface from t0" (``on_surface_from_t0``), not a crossing;
* ``left layer``: |sigma_i| > :data:`LAYER_TOLERANCE` x layer at some t >= t0 + T2 (the
  reached layer must be kept, with a hysteresis of 2 so that chattering at its edge is not a
  departure); ``max_abs_sigma_after`` is reported;
* ``band missed``: |e_i| >= band (default :data:`BAND`) at some t >= t0 + T1 + T2;
* ``saturated``: at some t >= t0 the command exceeded the loop's torque limit (or the
  applied torque was not the command), beyond rounding (:data:`SATURATION_RTOL`): any such
  sample makes the run not held; the counts
  (``saturated_samples``; ``saturated_total`` over the whole run, the blend included) and
  ``peak_command_over_limit`` are reported;
* ``diverged``: max |e_i| over t >= t0 + T1 + T2 exceeds both |e_i(t0)| and
  :data:`DIVERGED_BANDS` x band (the loop did not contract from where the task started, and
  the error is far outside the guarantee's scale: with a smooth start e(t0) = 0, so a small
  residual is "band missed", not "diverged"), or a non-finite sample, or the run failed;

and ``too short`` for a run that ended before t0 + T1 + T2.  ``held`` = none of these;
``failed`` lists the labels that fired, :meth:`Guarantee.lines` prints them per joint.
Velocity and position limits (``speed_ok``, ``position_ok``) and the robot's declared
torque limits (``torque_ok``) are reported beside the verdict, not in it.

For the paper's scenario (no smooth start, t0 = 0, no torque limit) the verdict is the one
of the monitor before the window and these checks were added: held.

**Which laws** (:data:`MONITORED`, :func:`monitored`, :func:`reason_none`): the laws that
declare the FoPtSMC bound (``fop_law_declared_bound`` in C):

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

:func:`from_log` computes the same verdict offline from a fully logged run (log_every = 1):
equal to the C monitor's field for field when the controller measured the exact state (no
noise or quantisation: the log holds the plant's state, the monitor what was measured).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from ._ffi import as_ptr, ffi, lib
from .errors import InvalidInputError

#: Default error band (rad) after T1 + T2 (tests/test_c_vs_python.py's behaviour bound).
BAND = 1e-4
#: sign(sigma)'s layer, in controller periods times phi1 (the chattering size rho dt).
SIGN_LAYER_PERIODS = 10.0
#: After t0 + T2, |sigma| must stay within this many layers (a hysteresis over the
#: reaching test; measured: sliding runs stay within 0.24-1.03 layers, docs/monitor.md).
LAYER_TOLERANCE = 2.0
#: "diverged": the error after T1 + T2 above |e(t0)| and this many bands.
DIVERGED_BANDS = 100.0
#: A command within this relative distance of its limit is at it, not beyond (a law that
#: commands its limit exactly lands 1-2 ulp either side by rounding).
SATURATION_RTOL = 1e-12

#: The checks, in the order they are reported: (FOP_MONITOR_* flag, label).
CHECKS = ((int(lib.FOP_MONITOR_SIGMA_LATE), "sigma late"),
          (int(lib.FOP_MONITOR_LEFT_LAYER), "left layer"),
          (int(lib.FOP_MONITOR_BAND_MISSED), "band missed"),
          (int(lib.FOP_MONITOR_SATURATED), "saturated"),
          (int(lib.FOP_MONITOR_DIVERGED), "diverged"))
TOO_SHORT = (int(lib.FOP_MONITOR_TOO_SHORT), "too short")


def labels(flags: int) -> tuple:
    """The labels of FOP_MONITOR_* ``flags``, in report order."""
    return tuple(name for bit, name in CHECKS + (TOO_SHORT,) if flags & bit)


@dataclasses.dataclass
class Guarantee:
    """The monitor's verdict of one run (see the module docstring); per-joint tuples.

    Times are absolute: ``t_sigma`` = t0 + T2, ``t_band`` = t0 + T1 + T2.  A per-joint
    figure is None where its window held no sample (the run ended first)."""
    held: bool
    t_band: float
    t_sigma: float
    sigma_layer: float
    band: float
    joint_names: tuple
    sigma_reached_at: tuple      # s, or None: never (first t >= t0 inside the layer)
    sigma_reached: tuple         # reached by t_sigma
    max_abs_e_after: tuple       # rad over t >= t_band, or None
    band_held: tuple
    max_abs_e: tuple             # rad over t >= t0
    diverged: tuple
    peak_speed: tuple            # over the whole run
    velocity_limit: tuple | None
    speed_ok: tuple | None
    q_min: tuple
    q_max: tuple
    position_ok: tuple | None
    t0: float = 0.0              # the task's start
    t1: float = math.nan         # eq. (20)
    t2: float = math.nan         # eq. (28)
    layer_tolerance: float = LAYER_TOLERANCE
    diverged_bands: float = DIVERGED_BANDS
    on_surface_from_t0: tuple = ()
    max_abs_sigma_after: tuple = ()  # over t >= t_sigma, or None
    sigma_stayed: tuple = ()
    abs_e_t0: tuple = ()
    torque_limit: tuple | None = None  # the limits the command was checked against
    peak_command: tuple = ()           # max |tau_command| over t >= t0, or None
    peak_command_over_limit: tuple | None = None
    saturated_samples: tuple = ()      # over t >= t0
    saturated_total: tuple = ()        # over the whole run
    torque_ok: tuple | None = None     # peak command within the robot's declared limits
    joint_failed: tuple = ()           # per joint: its labels
    failed: tuple = ()                 # the run's labels (too short included)
    reasons: int = 0                   # FOP_MONITOR_* flags of the run

    @property
    def message(self) -> str:
        """"held", or "not held: " and each failed check with its joints (the C
        monitor's ``fop_monitor_message``)."""
        if self.held:
            return "held"
        parts = []
        for _bit, name in CHECKS:
            joints = [jn for jn, f in zip(self.joint_names, self.joint_failed) if name in f]
            if joints:
                parts.append(f"{name} ({', '.join(joints)})")
        if TOO_SHORT[1] in self.failed:
            parts.append(TOO_SHORT[1])
        return "not held: " + "; ".join(parts)

    def lines(self) -> list[str]:
        """A short human-readable report (``foptsmc run`` prints it)."""
        verdict = "HELD" if self.held else "NOT HELD (" + ", ".join(self.failed) + ")"
        start = "" if self.t0 == 0 else f"from the task's start t0 = {self.t0:g} s, "
        out = [f"guarantee ({start}sigma within {self.sigma_layer:.3g} by t0 + T2 = "
               f"{self.t_sigma:.4f} s and within {self.layer_tolerance:g} layers after, "
               f"|e| < {self.band:g} rad after t0 + T1 + T2 = {self.t_band:.4f} s"
               + ("" if self.torque_limit is None else ", no saturation after t0")
               + f"): {verdict}"]
        for i, jn in enumerate(self.joint_names):
            at = self.sigma_reached_at[i]
            if self.on_surface_from_t0 and self.on_surface_from_t0[i]:
                reach = "sigma on the surface from t0"
            else:
                reach = f"sigma {'at ' + format(at, '.4f') + ' s' if at is not None else 'never'}"
            s_after = self.max_abs_sigma_after[i] if self.max_abs_sigma_after else None
            after = self.max_abs_e_after[i]
            bits = [reach,
                    "max |sigma| after T2 " + ("n/a" if s_after is None else
                                                f"{s_after / self.sigma_layer:.2g} layers"),
                    "max |e| after " + ("n/a" if after is None else f"{after:.2e}"),
                    f"peak speed {self.peak_speed[i]:.3g}"
                    + ("" if self.velocity_limit is None else
                       f"/{self.velocity_limit[i]:.3g} rad/s")]
            if self.torque_limit is not None and self.peak_command_over_limit is not None:
                bits.append(f"peak command {self.peak_command_over_limit[i]:.3g}x limit, "
                            f"{self.saturated_samples[i]} saturated")
            flags = list(self.joint_failed[i]) if self.joint_failed else []
            if self.speed_ok is not None and not self.speed_ok[i]:
                flags.append("over velocity limit")
            if self.position_ok is not None and not self.position_ok[i]:
                flags.append("outside position limits")
            if self.torque_ok is not None and not self.torque_ok[i]:
                flags.append("over declared torque limit")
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


def declares_bound(name: str) -> bool:
    """Whether the built-in law ``name`` declares a predefined-time bound, asked of C
    (``fop_law_declared_bound`` on the PUMA 560's law of that name): the one list of the
    monitored laws; :data:`MONITORED` restates it."""
    desc = lib.fop_law_builtin(name.encode()) if isinstance(name, str) else ffi.NULL
    if desc == ffi.NULL:
        return False
    return lib.fop_law_declared_bound(desc, ffi.NULL, 0, int(desc.nq), 1e-4, ffi.NULL,
                                      ffi.NULL, ffi.NULL) == lib.FOP_OK


def monitored(controller) -> bool:
    """Whether runs of ``controller`` (a built-in name or a foptsmc.Law) get a monitor:
    a built-in law that declares its bound (:func:`declares_bound`)."""
    name, builtin = _law_name(controller)
    return bool(builtin and name and declares_bound(name))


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


def settings(params, robot, dt: float, band: float = BAND, t0: float = 0.0
             ) -> tuple[float, float, float, float]:
    """(t_band, t_sigma, sigma_layer, band) of a FoPtSMC run (or a TDE law's: the same
    surface and gains, :func:`surface_params`) whose task starts at ``t0``: t_band =
    t0 + T1 + T2 (eq. 20, 28), t_sigma = t0 + T2."""
    from .params import predefined_time_bound
    params = surface_params(params)
    t1, t2 = predefined_time_bound(params, n=robot.n)
    layer = params.boundary_layer if params.boundary_layer > 0 else \
        SIGN_LAYER_PERIODS * params.phi1 * dt
    return t0 + t1 + t2, t0 + t2, layer, band


def task_start(trajectory) -> float:
    """The task's start of a :class:`foptsmc.Trajectory`: a smooth start's blend duration
    (``fop_monitor_task_start``), 0 for the other kinds."""
    if trajectory is None:
        return 0.0
    return float(lib.fop_monitor_task_start(trajectory._ptr))


def _config(t0: float, band: float, torque_limit, n: int, keep: list):
    cfg = ffi.new("fop_monitor_config *")
    lib.fop_monitor_config_default(cfg)
    cfg.t0 = float(t0)
    cfg.band = float(band)
    if torque_limit is not None:
        lim = np.ascontiguousarray(np.broadcast_to(np.asarray(torque_limit, dtype=float), (n,)))
        keep.append(lim)
        cfg.torque_limit = as_ptr(lim)
    return cfg


def new_monitor(params=None, robot=None, dt: float = 1e-4, *, controller=None,
                t0: float = 0.0, torque_limit=None, band: float = BAND):
    """A fop_monitor (cdata, owned by the GC) for a run of a monitored law
    (:data:`MONITORED`): from ``controller`` (a cdata ``fop_controller *``: its robot, law,
    parameters and dt), or else from ``params`` (the surface's rows, :func:`surface_params`)
    on ``robot`` at ``dt``.  ``t0``: the task's start (:func:`task_start`);
    ``torque_limit``: the loop's limits (None: none).  A ``fop_log.monitor`` or
    ``fop_rt_config.monitor`` only borrows it: keep the returned object alive meanwhile."""
    from .errors import check_create
    out = ffi.new("fop_monitor **")
    keep: list = []
    if controller is not None:
        n = int(lib.fop_robot_nq(lib.fop_controller_robot(controller)))
        cfg = _config(t0, band, torque_limit, n, keep)
        check_create(lib.fop_monitor_create_for(controller, cfg, out))
    else:
        from .controller import param_vector
        from .laws import Law
        from .params import FoPtSMCParams
        from .robot import resolve as resolve_robot
        robot = resolve_robot(robot)
        p = FoPtSMCParams() if params is None else surface_params(params)
        law = Law.builtin("foptsmc")
        vec = param_vector(p, robot)
        cfg = _config(t0, band, torque_limit, robot.n, keep)
        check_create(lib.fop_monitor_create(robot._ptr, law.descriptor(robot),
                                            ffi.new("double[]", list(vec)), len(vec),
                                            float(dt), cfg, out))
    return ffi.gc(out[0], lib.fop_monitor_destroy)


def _limit_ok(values, limits, test):
    if limits is None:
        return None
    return tuple(bool(test(v, lim)) for v, lim in zip(values, limits))


def _none(v: float):
    return None if v < 0 else float(v)


def from_monitor(monitor, robot, t_end: float | None = None, failed: bool = False
                 ) -> Guarantee:
    """The verdict of a filled fop_monitor (``t_end``, ``failed``: unused, kept for old
    callers; the monitor knows its last sample and whether the run failed)."""
    n = robot.n
    summary = ffi.new("fop_monitor_summary *")
    lib.fop_monitor_get_summary(monitor, summary)
    joints = []
    j = ffi.new("fop_monitor_joint *")
    for i in range(n):
        lib.fop_monitor_get_joint(monitor, i, j)
        joints.append({f: getattr(j, f) for f in (
            "sigma_reached_at", "on_surface_from_t0", "max_abs_sigma_after",
            "max_abs_e_after", "max_abs_e", "abs_e_t0", "peak_command", "torque_limit",
            "peak_command_over_limit", "saturated", "saturated_total", "peak_speed", "q_min",
            "q_max", "reasons")})
    col = lambda name: tuple(d[name] for d in joints)  # noqa: E731
    limit = col("torque_limit") if summary.limited else None
    return _build(robot, summary.t0, summary.t1, summary.t2, summary.t_sigma,
                  summary.t_band, summary.sigma_layer, summary.layer_tolerance, summary.band,
                  summary.diverged_bands,
                  reached_at=tuple(_none(v) for v in col("sigma_reached_at")),
                  on_surface=tuple(bool(v) for v in col("on_surface_from_t0")),
                  sigma_after=tuple(_none(v) for v in col("max_abs_sigma_after")),
                  after=tuple(_none(v) for v in col("max_abs_e_after")),
                  max_e=tuple(_none(v) for v in col("max_abs_e")),
                  e_t0=tuple(_none(v) for v in col("abs_e_t0")),
                  peak_cmd=tuple(_none(v) for v in col("peak_command")),
                  limit=limit,
                  ratio=None if limit is None else tuple(float(v) for v in
                                                         col("peak_command_over_limit")),
                  sat=tuple(int(v) for v in col("saturated")),
                  sat_total=tuple(int(v) for v in col("saturated_total")),
                  speed=tuple(float(v) for v in col("peak_speed")),
                  q_min=tuple(float(v) for v in col("q_min")),
                  q_max=tuple(float(v) for v in col("q_max")),
                  joint_flags=tuple(int(v) for v in col("reasons")),
                  flags=int(summary.reasons))


def from_log(run, robot, params, band: float = BAND, t0: float | None = None,
             torque_limit=dataclasses.MISSING) -> Guarantee:
    """The same verdict from a run's logged samples, computed in numpy (with ``log_every``
    > 1 it sees the logged samples only).  ``t0``: default ``run.task_start`` (0 without);
    ``torque_limit``: default the run's (``run.options["torque_limit"]``)."""
    if t0 is None:
        t0 = float(getattr(run, "task_start", 0.0) or 0.0)
    if torque_limit is dataclasses.MISSING:
        torque_limit = (getattr(run, "options", None) or {}).get("torque_limit")
    n = robot.n
    p = surface_params(params)
    from .params import predefined_time_bound
    t1, t2 = predefined_time_bound(p, n=n)
    t_band, t_sigma, layer, band = settings(params, robot, run.dt, band, t0)
    tol, db = LAYER_TOLERANCE, DIVERGED_BANDS
    t = np.asarray(run.t)
    e = np.abs(np.asarray(run.q) - np.asarray(run.q_des))
    sigma = np.abs(np.asarray(run.sigma))
    cmd = np.asarray(run.tau_command)
    applied = np.asarray(run.tau)
    limit = None if torque_limit is None else tuple(
        float(v) for v in np.broadcast_to(np.asarray(torque_limit, dtype=float), (n,)))
    lim = np.full(n, np.inf) if limit is None else np.array(limit)
    saturated = (np.abs(cmd) > lim * (1.0 + SATURATION_RTOL)) | (
        np.abs(applied - cmd) > SATURATION_RTOL * np.abs(cmd))
    nonfinite = not (np.isfinite(t).all() and np.isfinite(run.q).all()
                     and np.isfinite(run.qd).all() and np.isfinite(run.q_des).all()
                     and np.isfinite(run.sigma).all() and np.isfinite(cmd).all())
    win = t >= t0
    first = int(np.argmax(win)) if win.any() else None
    after_s = t >= t_sigma
    after_e = t >= t_band
    top = lambda x, mask: tuple(float(v) for v in x[mask].max(axis=0)) if mask.any() \
        else (None,) * n  # noqa: E731
    reached, on_surface = [], []
    for i in range(n):
        hit = np.flatnonzero(win & (sigma[:, i] <= layer))
        reached.append(float(t[hit[0]]) if hit.size else None)
        on_surface.append(bool(hit.size and hit[0] == first))
    peak_cmd = top(np.abs(cmd), win)
    ratio = None
    if limit is not None:
        ratio = tuple(0.0 if pc is None or not lim[i] < np.inf else float(pc / lim[i])
                      for i, pc in enumerate(peak_cmd))
    t_last = float(t[-1]) if t.size else -1.0
    after = top(e, after_e)
    sigma_after = top(sigma, after_s)
    e_t0 = (None,) * n if first is None else tuple(float(v) for v in e[first])
    sat = tuple(int(v) for v in saturated[win].sum(axis=0))
    joint_flags = []
    for i in range(n):
        f = 0
        at = reached[i]
        if (at is None and t_last >= t_sigma) or (at is not None and at > t_sigma):
            f |= lib.FOP_MONITOR_SIGMA_LATE
        if sigma_after[i] is not None and sigma_after[i] > tol * layer:
            f |= lib.FOP_MONITOR_LEFT_LAYER
        if after[i] is not None and after[i] >= band:
            f |= lib.FOP_MONITOR_BAND_MISSED
        if sat[i] > 0:
            f |= lib.FOP_MONITOR_SATURATED
        ref = db * band
        if e_t0[i] is not None and e_t0[i] > ref:
            ref = e_t0[i]
        if nonfinite or (after[i] is not None and after[i] > ref):
            f |= lib.FOP_MONITOR_DIVERGED
        joint_flags.append(int(f))
    flags = 0 if t_last >= t_band else int(lib.FOP_MONITOR_TOO_SHORT)
    for f in joint_flags:
        flags |= f
    return _build(robot, float(t0), t1, t2, t_sigma, t_band, layer, tol, band, db,
                  reached_at=tuple(reached), on_surface=tuple(on_surface),
                  sigma_after=sigma_after, after=after, max_e=top(e, win), e_t0=e_t0,
                  peak_cmd=peak_cmd, limit=limit, ratio=ratio, sat=sat,
                  sat_total=tuple(int(v) for v in saturated.sum(axis=0)),
                  speed=tuple(float(v) for v in np.abs(run.qd).max(axis=0)),
                  q_min=tuple(float(v) for v in np.asarray(run.q).min(axis=0)),
                  q_max=tuple(float(v) for v in np.asarray(run.q).max(axis=0)),
                  joint_flags=tuple(joint_flags), flags=flags)


def _build(robot, t0, t1, t2, t_sigma, t_band, layer, tol, band, db, *, reached_at,
           on_surface, sigma_after, after, max_e, e_t0, peak_cmd, limit, ratio, sat,
           sat_total, speed, q_min, q_max, joint_flags, flags) -> Guarantee:
    n = robot.n
    bit = lambda f, name: tuple(bool(j & getattr(lib, name)) for j in f)  # noqa: E731
    speed_ok = _limit_ok(speed, robot.velocity_limit, lambda v, lim: v <= lim)
    lo, hi = robot.position_lower, robot.position_upper
    position_ok = None if lo is None or hi is None else tuple(
        bool(lo[i] <= q_min[i] and q_max[i] <= hi[i]) for i in range(n))
    declared = getattr(robot, "torque_limit", None)
    torque_ok = None if declared is None else tuple(
        bool(pc is None or pc <= lim) for pc, lim in zip(peak_cmd, declared))
    return Guarantee(
        held=flags == 0, t_band=float(t_band), t_sigma=float(t_sigma),
        sigma_layer=float(layer), band=float(band), joint_names=tuple(robot.joint_names),
        sigma_reached_at=reached_at,
        sigma_reached=tuple(at is not None and at <= t_sigma for at in reached_at),
        max_abs_e_after=after,
        band_held=tuple(a is not None and a < band for a in after),
        max_abs_e=max_e, diverged=bit(joint_flags, "FOP_MONITOR_DIVERGED"),
        peak_speed=speed, velocity_limit=robot.velocity_limit, speed_ok=speed_ok,
        q_min=q_min, q_max=q_max, position_ok=position_ok, t0=float(t0), t1=float(t1),
        t2=float(t2), layer_tolerance=float(tol), diverged_bands=float(db),
        on_surface_from_t0=on_surface, max_abs_sigma_after=sigma_after,
        sigma_stayed=tuple(not b for b in bit(joint_flags, "FOP_MONITOR_LEFT_LAYER")),
        abs_e_t0=e_t0, torque_limit=limit, peak_command=peak_cmd,
        peak_command_over_limit=ratio, saturated_samples=sat, saturated_total=sat_total,
        torque_ok=torque_ok, joint_failed=tuple(labels(f) for f in joint_flags),
        failed=labels(flags), reasons=int(flags))


class Monitor:
    """The C monitor for a user's own loop: ``update`` once per sample, ``guarantee()`` and
    ``message()`` at any time (see the module docstring).  ``controller``: a :class:`foptsmc.Controller` (its
    robot, law, parameters, dt); ``t0``: the task's start (default: its trajectory's,
    :func:`task_start`); ``torque_limit``: the actuators' limits (None: none)."""

    def __init__(self, controller, t0: float | None = None, torque_limit=None,
                 band: float = BAND):
        if not monitored(controller.law):
            raise InvalidInputError(reason_none(controller.law))
        self.robot = controller.robot
        if t0 is None:
            t0 = task_start(controller.trajectory)
        self._ptr = new_monitor(controller=controller._ptr, t0=t0, torque_limit=torque_limit,
                                band=band)
        n = self.robot.n
        self._buf = [np.empty(n) for _ in range(7)]

    def update(self, t, q, qd, q_des, qd_des, sigma, tau_command, tau_applied=None) -> None:
        """One sample (``fop_monitor_update``): the measured state, the desired values,
        sigma, the command and the torque applied (None: the command)."""
        from .errors import raise_for_status
        ptrs = []
        for buf, v in zip(self._buf, (q, qd, q_des, qd_des, sigma, tau_command, tau_applied)):
            if v is None:
                ptrs.append(ffi.NULL)
                continue
            buf[:] = v
            ptrs.append(as_ptr(buf))
        status = lib.fop_monitor_update(self._ptr, float(t), *ptrs)
        if status not in (lib.FOP_OK, lib.FOP_ERR_NONFINITE):
            raise_for_status(status, "fop_monitor_update: a required array is missing")

    def message(self) -> str:
        """The verdict in one line (``fop_monitor_message``): "held" or "not held: ..."."""
        return ffi.string(lib.fop_monitor_message(self._ptr)).decode()

    def guarantee(self) -> Guarantee:
        """The verdict over the samples so far (:class:`Guarantee`)."""
        return from_monitor(self._ptr, self.robot)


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
        raise InvalidInputError("realised_uncertainty needs every sample (log_every = 1)")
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


__all__ = ["BAND", "CHECKS", "DIVERGED_BANDS", "Guarantee", "LAYER_TOLERANCE", "MONITORED",
           "Monitor", "from_log", "from_monitor", "labels", "monitored",
           "realised_uncertainty", "reason_none", "surface_params", "task_start"]
