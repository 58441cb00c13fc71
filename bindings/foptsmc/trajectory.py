"""Desired trajectories q_d(t), with qd_d and qdd_d, evaluated in C (``fop_trajectory``).

* :meth:`Trajectory.paper` -- the paper's x_d(t) (Section 4), 3 joints (generated);
* :meth:`Trajectory.sinusoid` -- q_d,i = c_i + a_i sin(omega_i t + phase_i) per joint, exact
  derivatives (generated from ``symbolic/trajectories.py``); :meth:`Trajectory.around` picks
  one around a robot's home pose;
* :meth:`Trajectory.from_samples` -- a user's sampled trajectory (see its docstring for how
  missing derivatives are computed);
* :meth:`Trajectory.smooth_start` -- any of them, entered from the arm's own start over a
  chosen time (a quintic blend, generated from ``symbolic/trajectories.py``), so that a run
  does not begin with the paper's 0.2 rad step in the error.

The Python reference simulation evaluates each kind independently of ``csrc/``
(:meth:`Trajectory.reference_evaluator`).
"""
from __future__ import annotations

import math

import numpy as np

from ._ffi import as_ptr, ffi, lib
from .arrays import check_memory, real_array, real_scalar
from .errors import InvalidInputError, check_create, raise_for_status


def _functions():
    """symbolic.functions, imported on first use (it loads CasADi)."""
    from . import _extras
    return _extras.symbolic("functions", "Trajectory.reference_evaluator (CasADi)")


def _row(value, name, n=None) -> np.ndarray:
    arr = np.atleast_1d(real_array(value, name))
    if arr.ndim != 1 or (n is not None and arr.shape != (n,)):
        want = f"({n},)" if n is not None else "(n,)"
        raise InvalidInputError(f"{name} must have shape {want}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InvalidInputError(f"{name} contains NaN or Inf: {arr.tolist()}")
    return np.ascontiguousarray(arr)


class Trajectory:
    """A desired trajectory for ``n`` joints; ``evaluate(t)`` gives (q_d, qd_d, qdd_d)."""

    def __init__(self, kind: str, n: int, ptr, data: dict):
        self.kind = kind
        self.n = n
        self._ptr = ptr
        self._data = data

    @classmethod
    def paper(cls) -> "Trajectory":
        """The paper's x_d(t) of Section 4 (3 joints): the PUMA 560's default."""
        return cls("paper", 3, lib.fop_trajectory_paper(), {})

    @classmethod
    def sinusoid(cls, center, amplitude, omega, phase=None) -> "Trajectory":
        """q_d,i(t) = center_i + amplitude_i sin(omega_i t + phase_i); omega in rad/s.
        Scalars broadcast to the length of ``center``."""
        center = _row(center, "center")
        n = center.size

        def per_joint(value, name):
            arr = real_array(value, name)
            if arr.shape not in ((), (1,), (n,)):
                raise InvalidInputError(f"{name} must be a number or {n} numbers (one per "
                                        f"joint of center), got shape {arr.shape}")
            return _row(np.broadcast_to(arr, (n,)).copy(), name, n)
        amplitude, omega = per_joint(amplitude, "amplitude"), per_joint(omega, "omega")
        phase = np.zeros(n) if phase is None else per_joint(phase, "phase")
        out = ffi.new("fop_trajectory **")
        check_create(lib.fop_trajectory_create_sinusoid(
            n, as_ptr(center), as_ptr(amplitude), as_ptr(omega), as_ptr(phase), out))
        return cls("sinusoid", n, ffi.gc(out[0], lib.fop_trajectory_destroy),
                   {"center": center, "amplitude": amplitude, "omega": omega, "phase": phase})

    @classmethod
    def around(cls, robot, amplitude: float = 0.3) -> "Trajectory":
        """Sinusoids around ``robot.home``: amplitude ``amplitude`` rad (less where a
        position limit is nearer than 2.5 amplitudes), omega = pi/3 and pi/5 rad/s on
        alternate joints (the paper's two frequencies)."""
        from .robot import Robot
        if not isinstance(robot, Robot):
            raise InvalidInputError(f"robot must be a foptsmc.Robot, got {type(robot).__name__}")
        amplitude = real_scalar(amplitude, "amplitude")  # bool, str refused (issue 21)
        if amplitude < 0:
            raise InvalidInputError(f"amplitude = {amplitude!r} must be >= 0 (rad)")
        home = np.array(robot.home if robot.home is not None else np.zeros(robot.n))
        amp = np.full(robot.n, amplitude)
        if robot.position_lower is not None and robot.position_upper is not None:
            room = np.minimum(home - np.array(robot.position_lower),
                              np.array(robot.position_upper) - home)
            amp = np.minimum(amp, np.maximum(room, 0.0) / 2.5)
        omega = np.where(np.arange(robot.n) % 2 == 0, math.pi / 3, math.pi / 5)
        return cls.sinusoid(home, amp, omega)

    @classmethod
    def from_samples(cls, t, q, qd=None, qdd=None) -> "Trajectory":
        """A sampled trajectory: ``t`` (N,) strictly increasing, ``q`` (N, n) or (N,).

        Method: missing derivatives come from a cubic spline through the samples (scipy's
        ``CubicSpline``, not-a-knot ends): qd from the spline of q, qdd from the spline of
        qd (given or computed).  Samples not on a uniform grid are first resampled by those
        splines onto the uniform grid from t_0 to t_N-1 whose spacing h is the
        largest not above the smallest one.  In C, a time within 1e-9 h of
        a grid point gets that sample; values between grid points are cubic Hermite
        interpolations (q from q and qd, qd from qd and qdd; qdd
        linear), and outside [t_0, t_N-1] the first / last pose is held at rest (qd = qdd = 0)."""
        t = _row(t, "t")
        if t.size < 2:
            raise InvalidInputError("from_samples needs at least 2 samples")
        with np.errstate(over="ignore"):
            steps = np.diff(t)
        if not np.all(steps > 0):
            raise InvalidInputError("t must be strictly increasing")
        if not np.all(np.isfinite(steps)):
            raise InvalidInputError(f"t spans {t[0]!r} .. {t[-1]!r}: the spacing is not a "
                                    "finite number")
        q = real_array(q, "q")
        if q.ndim == 1:
            q = q[:, None]
        if q.ndim != 2 or q.shape[0] != t.size:
            raise InvalidInputError(f"q must have shape ({t.size}, n), got {q.shape}")
        n = q.shape[1]
        derivs = []
        for value, name in ((qd, "qd"), (qdd, "qdd")):
            if value is None:
                derivs.append(None)
                continue
            arr = real_array(value, name)
            arr = arr[:, None] if arr.ndim == 1 else arr
            if arr.shape != q.shape:
                raise InvalidInputError(f"{name} must have the shape of q {q.shape}, got "
                                        f"{arr.shape}")
            derivs.append(arr)
        for arr, name in ((q, "q"), (derivs[0], "qd"), (derivs[1], "qdd")):
            if arr is not None and not np.all(np.isfinite(arr)):
                raise InvalidInputError(f"{name} contains NaN or Inf")
        from . import _extras
        CubicSpline = _extras.require("scipy.interpolate",
                                      "Trajectory.from_samples").CubicSpline

        h = float(steps.min())
        uniform = np.allclose(steps, h, rtol=1e-9, atol=0)
        if uniform:
            h = float((t[-1] - t[0]) / (t.size - 1))
        if uniform:
            grid = t
        else:
            with np.errstate(over="ignore"):
                ratio = float((t[-1] - t[0]) / h)
            # Refuse a resampled grid too large to hold before allocating it.
            if not math.isfinite(ratio) or ratio >= 2**62:
                raise InvalidInputError(
                    f"t: resampling onto the smallest spacing h = {h:g} s needs "
                    f"{ratio:g} grid points, too many")
            # The grid ends exactly at the last sample, spacing <= the smallest one.
            intervals = max(1, int(math.ceil(ratio - 1e-9)))
            count = intervals + 1
            check_memory(count * n * 8.0 * 6, f"from_samples: a grid of {count} samples "
                         f"(smallest spacing h = {h:g} s) for {n} joints")
            h = float((t[-1] - t[0]) / intervals)
            grid = t[0] + h * np.arange(count)
            grid[-1] = t[-1]
        try:  # samples too close together give derivatives beyond float64
            with np.errstate(all="ignore"):
                q_spline = CubicSpline(t, q, axis=0, bc_type="not-a-knot")
                qd_t = derivs[0]
                qd_spline = CubicSpline(t, qd_t, axis=0) if qd_t is not None \
                    else q_spline.derivative(1)
                qdd_t = derivs[1]
                qdd_spline = CubicSpline(t, qdd_t, axis=0) if qdd_t is not None else \
                    (qd_spline.derivative(1) if qd_t is not None else q_spline.derivative(2))
                if uniform:
                    qg = q
                    qdg = qd_t if qd_t is not None else qd_spline(grid)
                    qddg = qdd_t if qdd_t is not None else qdd_spline(grid)
                else:
                    qg, qdg, qddg = q_spline(grid), qd_spline(grid), qdd_spline(grid)
        except ValueError as exc:
            raise InvalidInputError(f"from_samples: the spline through the samples failed "
                                    f"({exc}); are samples too close together?") from None
        arrays = [np.ascontiguousarray(a, dtype=np.float64) for a in (qg, qdg, qddg)]
        for arr, name in zip(arrays, ("q", "qd", "qdd")):
            if not np.all(np.isfinite(arr)):
                raise InvalidInputError(f"from_samples: the spline's {name} is not finite "
                                        "(samples too close together, or too large?)")
        out = ffi.new("fop_trajectory **")
        check_create(lib.fop_trajectory_create_samples(
            n, len(grid), float(grid[0]), h, *(as_ptr(a) for a in arrays), out))
        return cls("samples", n, ffi.gc(out[0], lib.fop_trajectory_destroy),
                   {"t0": float(grid[0]), "h": h, "q": arrays[0], "qd": arrays[1],
                    "qdd": arrays[2]})

    def smooth_start(self, q0, duration: float, qd0=None) -> "Trajectory":
        """This trajectory entered from the arm's start (``q0``, ``qd0``; default at rest)
        over ``duration`` seconds:

            q_ref(t) = (1 - s) (q0 + qd0 t) + s q_task(t),  s = 10 x^3 - 15 x^4 + 6 x^5,
            x = t / duration clipped to [0, 1],

        continuous to the acceleration, so a loop started at (q0, qd0) has e(0) = 0 and
        edot(0) = 0 (and the paper's sigma of eq. 6 starts at 0); from ``duration`` on the
        reference is this trajectory exactly.  The paper's scenario does not use it (its
        start, 0.2 rad off at rest, stays the default)."""
        duration = real_scalar(duration, "duration")
        if not (math.isfinite(duration) and duration > 0):
            raise InvalidInputError(f"duration must be a positive, finite number of seconds, "
                                    f"got {duration!r}")
        q0 = _row(q0, "q0", self.n)
        qd0 = np.zeros(self.n) if qd0 is None else _row(qd0, "qd0", self.n)
        out = ffi.new("fop_trajectory **")
        check_create(lib.fop_trajectory_create_smooth_start(
            self._ptr, as_ptr(q0), as_ptr(qd0), duration, out))
        # The task is kept alive by the new trajectory (C keeps a pointer to it).
        return Trajectory("smooth_start", self.n, ffi.gc(out[0], lib.fop_trajectory_destroy),
                          {"task": self, "q0": q0, "qd0": qd0, "duration": duration})

    def evaluate(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q_d, qd_d, qdd_d) at time t, from C."""
        t = real_scalar(t, "t")
        outs = [np.empty(self.n) for _ in range(3)]
        status = lib.fop_trajectory_eval(self._ptr, t, *(as_ptr(o) for o in outs))
        raise_for_status(status, "the trajectory is not finite at t = %g" % t)
        return outs[0], outs[1], outs[2]

    def reference_evaluator(self):
        """``f(t) -> (q, qd, qdd)`` computed without csrc/ (the Python reference's)."""
        if self.kind == "paper":
            fn = _functions().get("paper_trajectory")
            return lambda t: tuple(np.asarray(v).ravel() for v in fn(t))
        if self.kind == "sinusoid":
            fn = _functions().get("sinusoid")
            d = self._data

            def sinusoid(t):
                rows = [fn(t, d["center"][i], d["amplitude"][i], d["omega"][i], d["phase"][i])
                        for i in range(self.n)]
                return tuple(np.array([float(r[j]) for r in rows]) for j in range(3))
            return sinusoid
        d = self._data
        if self.kind == "smooth_start":
            fn = _functions().get("smooth_start")
            task = d["task"].reference_evaluator()

            def smooth_start(t):
                tq, tqd, tqdd = task(t)
                rows = [fn(t, d["duration"], d["q0"][i], d["qd0"][i], tq[i], tqd[i], tqdd[i])
                        for i in range(self.n)]
                return tuple(np.array([float(r[j]) for r in rows]) for j in range(3))
            return smooth_start

        def samples(t):
            x = (t - d["t0"]) / d["h"]
            last = d["q"].shape[0] - 1
            if x < -1e-9 or x > last + 1e-9:  # the end pose held at rest, as in C
                end = 0 if x < 0 else last
                return d["q"][end].copy(), np.zeros(self.n), np.zeros(self.n)
            if x <= 0:
                return d["q"][0].copy(), d["qd"][0].copy(), d["qdd"][0].copy()
            if x >= last:
                return d["q"][last].copy(), d["qd"][last].copy(), d["qdd"][last].copy()
            k = int(round(x))
            if abs(x - k) < 1e-9:  # on a grid point, as in C
                return d["q"][k].copy(), d["qd"][k].copy(), d["qdd"][k].copy()
            k = int(math.floor(x))
            s = x - k
            if s == 0:
                return d["q"][k].copy(), d["qd"][k].copy(), d["qdd"][k].copy()
            from . import _extras
            CubicHermiteSpline = _extras.require(
                "scipy.interpolate", "a sampled trajectory's reference").CubicHermiteSpline
            ts = [0.0, 1.0]
            q = CubicHermiteSpline(ts, d["q"][k:k + 2], d["h"] * d["qd"][k:k + 2])(s)
            qd = CubicHermiteSpline(ts, d["qd"][k:k + 2], d["h"] * d["qdd"][k:k + 2])(s)
            qdd = (1 - s) * d["qdd"][k] + s * d["qdd"][k + 1]
            return q, qd, qdd
        return samples

    def __repr__(self) -> str:
        return f"Trajectory({self.kind!r}, n={self.n})"
