"""The constant inertia M_bar of time-delay estimation (TDE): which ones are admissible.

Time-delay estimation (Youcef-Toumi & Ito 1990; Hsia & Gao 1990; for sliding-mode robot
control Jin, Lee, Chang & Choi, IEEE TIE 55(1) 2008) writes the arm as

    M_bar qdd + H = tau,   H = (M(q) - M_bar) qdd + h(q, qd) + friction + ...,

and estimates H from the previous sample, H_hat(k) = tau(k-1) - M_bar qdd_hat(k-1).  The
estimation error contracts from one sample to the next when

    || I - M(q)^-1 M_bar || < 1                                                      (TDE)

over the states the arm visits (the standard sufficient condition).  M_bar is a constant
diagonal; this module searches the family M_bar = k D (D: a diagonal the user gives, by
default diag(M(q_home)) of the controller's model) over a box of positions and reports:

* ``spectral``: the k for which (TDE) holds in the induced 2-norm at every sampled q (an
  interval, since q -> ||I - k B(q)|| is convex in k; it can be empty when M(q) is far from
  diagonal), and the k minimising the worst case;
* ``weighted``: the same condition in the M(q)-weighted norm, ||I - M^-1/2 M_bar M^-1/2||,
  which holds exactly when 0 < M_bar < 2 M(q) in the matrix order: with the eigenvalues
  lambda of D^1/2 M(q)^-1 D^1/2 over the box in [lam_min, lam_max], the admissible k are
  (0, 2 / lam_max) and k = 2 / (lam_min + lam_max) minimises the worst case, at
  (lam_max - lam_min) / (lam_max + lam_min) < 1.  The 2-norm condition implies it (the
  spectral radius bounds the norm from below), so its upper end bounds both;
* ``recommended``: the weighted optimum -- the M_bar to use, with the worst-case
  contraction factor it gives, and whether the 2-norm condition holds there too.  Why the
  weighted one: for a frozen M the estimation error obeys e(k) = (I - M^-1 M_bar) e(k-1) +
  ..., which contracts when the spectral radius of I - M^-1 M_bar is below 1, and that
  radius is the weighted norm; the 2-norm is a stricter, uniform bound (often empty for
  7-joint arms whose D spans orders of magnitude).  Measured on MuJoCo's Menagerie Panda
  with 1 N m dry friction and an unknown 1 kg payload (docs/unknown-dynamics.md): the
  weighted optimum over home +- 0.5 rad settled to 2e-6 rad, diag(M(home)) (k = 1)
  saturated and missed by 0.18 rad.

The check samples positions only (M does not depend on qd); armature is part of M when the
model holds it.  It uses the robot's generated M(q) (C), so it costs milliseconds.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .arrays import integer, real_array
from .errors import InvalidInputError
from .robot import resolve as resolve_robot

#: Largest number of sampled positions (each costs one M(q) in C and two n x n solves).
MAX_SAMPLES = 200_000


@dataclasses.dataclass(frozen=True)
class MbarReport:
    """Admissible M_bar = k D for TDE over a position box (see the module docstring).

    ``d``: the diagonal D; ``samples``: positions checked (the box's centre, its corners
    up to 2^10, random ones); ``spectral_interval``: (k_lo, k_hi) with max ||I - k M^-1 D||_2
    < 1, or None; ``spectral_best``: (k, worst norm); ``weighted_max``: 2 / lam_max, the
    upper end of the weighted (and every) admissible range; ``weighted_best``: (k, worst
    factor); ``recommended``: (k, worst factor, "spectral" | "weighted")."""

    robot: str
    d: np.ndarray
    samples: int
    lam_min: float
    lam_max: float
    spectral_interval: tuple[float, float] | None
    spectral_best: tuple[float, float]
    weighted_max: float
    weighted_best: tuple[float, float]
    recommended: tuple[float, float, str]

    @property
    def m_bar(self) -> np.ndarray:
        """The recommended M_bar's diagonal, k D."""
        return self.recommended[0] * self.d

    def admits(self, k: float) -> dict:
        """Whether M_bar = k D satisfies each form of the condition on the sampled box."""
        spectral = (self.spectral_interval is not None
                    and self.spectral_interval[0] < k < self.spectral_interval[1])
        return {"spectral": bool(spectral), "weighted": bool(0 < k < self.weighted_max)}

    def summary(self) -> str:
        """A few lines for people."""
        lines = [f"TDE inertia M_bar = k D for {self.robot}, D = diag "
                 + np.array2string(self.d, precision=4, separator=", ")
                 + f" ({self.samples} positions checked)"]
        if self.spectral_interval is None:
            lines.append(f"  ||I - M^-1 M_bar||_2 < 1: no k (best k = "
                         f"{self.spectral_best[0]:.4g} gives {self.spectral_best[1]:.4g})")
        else:
            lo, hi = self.spectral_interval
            lines.append(f"  ||I - M^-1 M_bar||_2 < 1 for k in ({lo:.4g}, {hi:.4g}); best "
                         f"k = {self.spectral_best[0]:.4g} (worst {self.spectral_best[1]:.4g})")
        lines.append(f"  M-weighted (0 < M_bar < 2 M): k in (0, {self.weighted_max:.4g}); "
                     f"best k = {self.weighted_best[0]:.4g} (worst "
                     f"{self.weighted_best[1]:.4g})")
        k, factor, which = self.recommended
        lines.append(f"  recommended: k = {k:.4g} ({which}, worst contraction {factor:.4g}), "
                     "M_bar = " + np.array2string(k * self.d, precision=4, separator=", "))
        return "\n".join(lines)

    def to_dict(self) -> dict:
        return {"robot": self.robot, "d": self.d.tolist(), "samples": self.samples,
                "lam_min": self.lam_min, "lam_max": self.lam_max,
                "spectral_interval": None if self.spectral_interval is None
                else list(self.spectral_interval),
                "spectral_best": list(self.spectral_best), "weighted_max": self.weighted_max,
                "weighted_best": list(self.weighted_best),
                "recommended": list(self.recommended), "m_bar": self.m_bar.tolist()}


def _box(robot, box) -> tuple[np.ndarray, np.ndarray]:
    n = robot.n
    if box is None:
        home = np.asarray(robot.home if robot.home is not None else np.zeros(n), float)
        lo = np.asarray(robot.position_lower, float) if robot.position_lower is not None \
            else np.full(n, -np.inf)
        hi = np.asarray(robot.position_upper, float) if robot.position_upper is not None \
            else np.full(n, np.inf)
        # Unlimited joints: one turn around home (M is periodic in a revolute joint).
        lo = np.where(np.isfinite(lo), lo, home - math.pi)
        hi = np.where(np.isfinite(hi), hi, home + math.pi)
        return lo, hi
    try:
        lo, hi = box
    except (TypeError, ValueError):
        raise InvalidInputError("box must be a pair (lower, upper) of positions") from None
    lo = np.broadcast_to(real_array(lo, "box lower"), (n,)).astype(float)
    hi = np.broadcast_to(real_array(hi, "box upper"), (n,)).astype(float)
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
        raise InvalidInputError("box: the bounds must be finite")
    if np.any(lo > hi):
        raise InvalidInputError(f"box: lower {lo.tolist()} exceeds upper {hi.tolist()}")
    return lo, hi


def _positions(lo, hi, samples, seed) -> np.ndarray:
    n = lo.size
    rows = [(lo + hi) / 2]
    if n <= 10:  # every corner of the box
        corners = np.array(np.meshgrid(*[[0, 1]] * n, indexing="ij")).reshape(n, -1).T
        rows.extend(lo + c * (hi - lo) for c in corners)
    rng = np.random.default_rng(seed)
    rows.extend(lo + rng.random((samples, n)) * (hi - lo))
    return np.array(rows)


def _worst_norm(bs: np.ndarray, k: float) -> float:
    """max over the stacked M^-1 D of ||I - k M^-1 D||_2 (one batched SVD)."""
    return float(np.max(np.linalg.norm(np.eye(bs.shape[1]) - k * bs, 2, axis=(1, 2))))


def _golden_min(f, a: float, b: float, iters: int = 80) -> tuple[float, float]:
    g = (math.sqrt(5) - 1) / 2
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(iters):
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = f(d)
    return (c, fc) if fc < fd else (d, fd)


def _edge(f, inside: float, outside: float, iters: int = 60) -> float:
    """The boundary of {f < 1} between an inside and an outside point (bisection)."""
    for _ in range(iters):
        mid = (inside + outside) / 2
        if f(mid) < 1:
            inside = mid
        else:
            outside = mid
    return inside


def admissible_mbar(robot, *, box=None, d=None, samples: int = 2000,
                    seed: int = 0) -> MbarReport:
    """Check the TDE condition ||I - M(q)^-1 M_bar|| < 1 for M_bar = k D over a position
    box and report the admissible k (see the module docstring).

    ``robot``: a :class:`foptsmc.Robot` or a built-in name (the controller's model);
    ``box``: (lower, upper) positions (default: the robot's position limits, one turn
    about home where a joint has none); ``d``: the diagonal D (default diag(M(home)));
    ``samples``: random positions besides the centre and the corners; ``seed``: their
    generator's seed (the report is deterministic for a given seed)."""
    robot = resolve_robot(robot)
    samples = integer(samples, "samples", 1, MAX_SAMPLES)
    seed = integer(seed, "seed", 0, 2**63 - 1)
    lo, hi = _box(robot, box)
    n = robot.n
    home = np.asarray(robot.home if robot.home is not None else (lo + hi) / 2, float)
    if d is None:
        d = np.diag(robot.mass_matrix(home)).copy()
    else:
        d = np.broadcast_to(real_array(d, "d"), (n,)).astype(float)
    if not (np.all(np.isfinite(d)) and np.all(d > 0)):
        raise InvalidInputError(f"d must hold {n} positive, finite inertias, got {d.tolist()}")
    qs = _positions(lo, hi, samples, seed)
    bs, lam_min, lam_max = [], math.inf, 0.0
    sqrt_d = np.sqrt(d)
    for q in qs:
        m = robot.mass_matrix(q)
        bs.append(np.linalg.solve(m, np.diag(d)))  # M^-1 D
        sym = sqrt_d[:, None] * np.linalg.inv(m) * sqrt_d[None, :]  # D^1/2 M^-1 D^1/2
        eig = np.linalg.eigvalsh((sym + sym.T) / 2)
        if eig[0] <= 0:
            raise InvalidInputError(f"M(q) is not positive definite at q = {q.tolist()}")
        lam_min, lam_max = min(lam_min, float(eig[0])), max(lam_max, float(eig[-1]))
    bs = np.array(bs)
    weighted_max = 2.0 / lam_max
    k_w = 2.0 / (lam_min + lam_max)
    weighted_best = (k_w, (lam_max - lam_min) / (lam_max + lam_min))
    f = lambda k: _worst_norm(bs, k)  # noqa: E731 -- convex in k
    k_s, f_s = _golden_min(f, 0.0, weighted_max)
    spectral_best = (k_s, f_s)
    interval = None
    if f_s < 1:
        # f(0) = 1 exactly: every k in (0, k_s] is admissible (convexity), so the interval
        # starts at 0.
        interval = (0.0, _edge(f, k_s, weighted_max))
    both = interval is not None and interval[0] < k_w < interval[1]
    recommended = (k_w, weighted_best[1], "weighted+spectral" if both else "weighted")
    return MbarReport(robot=robot.name, d=d, samples=len(qs), lam_min=lam_min,
                      lam_max=lam_max, spectral_interval=interval, spectral_best=spectral_best,
                      weighted_max=weighted_max, weighted_best=weighted_best,
                      recommended=recommended)
