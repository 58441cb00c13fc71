"""The constant inertia M_bar of time-delay estimation (TDE): which ones are admissible.

Time-delay estimation (Youcef-Toumi & Ito 1990; Hsia & Gao 1990; for sliding-mode robot
control Jin, Lee, Chang & Choi, IEEE TIE 55(1) 2008) writes the arm as

    M_bar qdd + H = tau,   H = (M(q) - M_bar) qdd + h(q, qd) + friction + ...,

and estimates H from the previous sample, H_hat(k) = tau(k-1) - M_bar qdd_hat(k-1).  The
estimation error contracts from one sample to the next when

    || I - M(q)^-1 M_bar || < 1                                                      (TDE)

over the states the arm visits (the standard sufficient condition).  M_bar is a constant
diagonal, chosen from a nominal model before the run (TDE itself uses no model at run
time).  This module searches M_bar per joint (below, "Per joint"), and the family
M_bar = k D (D: a diagonal the user gives, by default diag(M(q_home)) of the controller's
model), over a box of positions, and reports:

* ``spectral``: the k for which (TDE) holds in the induced 2-norm at every sampled q (an
  interval, since q -> ||I - k B(q)|| is convex in k; it can be empty when M(q) is far from
  diagonal), and the k minimising the worst case;
* ``weighted``: the same condition in the M(q)-weighted norm, ||I - M^-1/2 M_bar M^-1/2||,
  which holds exactly when 0 < M_bar < 2 M(q) in the matrix order: with the eigenvalues
  lambda of D^1/2 M(q)^-1 D^1/2 over the box in [lam_min, lam_max], the admissible k are
  (0, 2 / lam_max) and k = 2 / (lam_min + lam_max) minimises the worst case, at
  (lam_max - lam_min) / (lam_max + lam_min) < 1.  The 2-norm condition implies it (the
  spectral radius bounds the norm from below), so its upper end bounds both;
* ``recommended``: the weighted optimum of the single k (kept from the first version; the
  per-joint M_bar below does at least as well) with the worst-case contraction factor it
  gives, and whether the 2-norm condition holds there too.  Why the
  weighted one: for a frozen M the estimation error obeys e(k) = (I - M^-1 M_bar) e(k-1) +
  ..., which contracts when the spectral radius of I - M^-1 M_bar is below 1, and that
  radius is the weighted norm; the 2-norm is a stricter, uniform bound (often empty for
  7-joint arms whose D spans orders of magnitude).  Measured on MuJoCo's Menagerie Panda
  with 1 N m dry friction and an unknown 1 kg payload (docs/unknown-dynamics.md): the
  weighted optimum over home +- 0.5 rad settled to 2e-6 rad, diag(M(home)) (k = 1)
  saturated and missed by 0.18 rad.

Per joint (the recommendation, and ``foptsmc_tde``'s default: :func:`default_mbar`).  One k
keeps the ratios m_i / m_j of diag(M(home)); on an arm with light wrist joints the joint
whose inertia varies most then forces a tiny k on every joint (Kinova Gen3 k = 0.013, xArm7
0.021).  :func:`per_joint_mbar` searches every diagonal M_bar = diag(m) = diag(k_i d_i):

    rho(q; m) = ||I - M(q)^-1/2 diag(m) M(q)^-1/2||_2 = max_i |1 - lambda_i(S(q; m))|,     (W)
    S(q; m) = diag(m)^1/2 M(q)^-1 diag(m)^1/2   (the eigenvalues of M(q)^-1 diag(m)),

    best scale along m: c = 2 / (Lambda_min + Lambda_max), rho = (Lambda_max - Lambda_min)
    / (Lambda_max + Lambda_min), Lambda_max / min = max / min over q of lambda(S(q; m)),   (W1)

    minimise F(m) = max(Lambda_max(m) - 1, 1 - Lambda_min(m)) over m > 0                    (W2)

(min F = min over m of the worst-case rho, by W1).  F is convex: lambda_max(S(q; m)) =
lambda_max(M^-1/2 diag(m) M^-1/2) is the largest eigenvalue of a matrix affine in m, hence
convex, lambda_min concave, and a maximum of convex functions is convex (W2 is the LMI
(1 - t) M(q) <= diag(m) <= (1 + t) M(q) for every q, minimise t).  No SDP solver is needed:
there are only n unknowns and a subgradient is at hand,

    d lambda / d m_i = lambda v_i^2 / m_i   for an eigenpair (lambda, v) of S, |v| = 1,       (W3)

so the central-cut ellipsoid method (Shor 1977, Yudin & Nemirovski 1976; Boyd, EE364b
"Ellipsoid method" notes) solves it: start from the ellipsoid around the box
0 < m_i < 2 min_q M_ii(q), which holds every admissible diagonal (0 < M_bar < 2 M implies
m_i < 2 M_ii(q)); cut with the subgradient at the centre, or with the box face where the
centre is outside; stop when the best F minus the lower bound

    F(m*) >= F(c) - sqrt(g^T P g)   (m* in the ellipsoid {x: (x - c)^T P^-1 (x - c) <= 1})    (W4)

is below 1e-6, so the reported contraction is certified optimal over diagonal M_bar on the
samples (``PerJointMbar.lower_bound``).  Each step uses a working set of positions (the
extreme ones at the start), grown by the worst sample of the whole set until the working
set's optimum holds on every sample (the exchange method of semi-infinite programming).
The start, reported too, is the Jacobi scaling m_i = 1 / mean_q (M(q)^-1)_ii, scaled by W1:
for one matrix it is within a factor n of the best diagonal scaling in condition number
(van der Sluis, Numer. Math. 14, 1969).  No randomness besides the sampled positions (fixed
seed): the same model gives the same M_bar bit for bit (same numpy and LAPACK).  The 2-norm
form of (TDE) is reported for it as well (``norm2``); for 6- and 7-joint arms it usually
fails for every diagonal, single k or not.

The check samples positions only (M does not depend on qd); armature is part of M when the
model holds it.  It uses the robot's generated M(q) (C), so it costs milliseconds; the
per-joint search about 0.1 s for a 7-joint arm on 2 000 positions.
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
#: Largest |bound| of a position box (rad or m): beyond it the sampled positions lose their
#: precision (and lo + u (hi - lo) overflows near 1e308); one turn covers a revolute joint.
MAX_BOX = 1e4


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
    per_joint: PerJointMbar | None = None
    box: tuple[tuple[float, ...], tuple[float, ...]] | None = None

    @property
    def m_bar(self) -> np.ndarray:
        """The recommended M_bar's diagonal, k D."""
        return self.recommended[0] * self.d

    @property
    def m_bar_per_joint(self) -> np.ndarray:
        """The per-joint M_bar = diag(k_i d_i) (:class:`PerJointMbar`): the TDE law's default."""
        return self.per_joint.m_bar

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
        lines.append(f"  single k: k = {k:.4g} ({which}, worst contraction {factor:.4g}), "
                     "M_bar = " + np.array2string(k * self.d, precision=4, separator=", "))
        pj = self.per_joint
        if pj is not None:
            lines.append("  per joint (recommended, the foptsmc_tde default): k_i = "
                         + np.array2string(pj.k, precision=4, separator=", "))
            lines.append("    M_bar = " + np.array2string(pj.m_bar, precision=4, separator=", ")
                         + f"; worst contraction {pj.contraction:.4g} (no diagonal M_bar "
                         f"below {pj.lower_bound:.4g} on these positions; Jacobi start "
                         f"{pj.jacobi[1]:.4g}); ||I - M^-1 M_bar||_2 <= {pj.norm2:.4g}"
                         + ("" if pj.norm2 < 1 else " (the 2-norm condition fails)"))
            if not pj.admissible:
                lines.append("    NOT admissible: no diagonal M_bar satisfies 0 < M_bar < 2 M(q)"
                             " on this box")
        return "\n".join(lines)

    def to_dict(self) -> dict:
        return {"robot": self.robot, "d": self.d.tolist(), "samples": self.samples,
                "lam_min": self.lam_min, "lam_max": self.lam_max,
                "spectral_interval": None if self.spectral_interval is None
                else list(self.spectral_interval),
                "spectral_best": list(self.spectral_best), "weighted_max": self.weighted_max,
                "weighted_best": list(self.weighted_best),
                "recommended": list(self.recommended), "m_bar": self.m_bar.tolist(),
                "per_joint": None if self.per_joint is None else self.per_joint.to_dict(),
                "box": None if self.box is None else [list(self.box[0]), list(self.box[1])]}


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
    lo = _per_joint(lo, "box lower", n)
    hi = _per_joint(hi, "box upper", n)
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
        raise InvalidInputError("box: the bounds must be finite")
    if np.any(np.abs(lo) > MAX_BOX) or np.any(np.abs(hi) > MAX_BOX):
        raise InvalidInputError(
            f"box: too large, every bound must be within +-{MAX_BOX:g} (rad or m), got "
            f"lower {lo.tolist()}, upper {hi.tolist()} (M(q) of a revolute joint repeats "
            "every 2 pi: a box one turn wide covers every position)")
    if np.any(lo > hi):
        raise InvalidInputError(f"box: lower {lo.tolist()} exceeds upper {hi.tolist()}")
    return lo, hi


def _per_joint(value, name: str, n: int) -> np.ndarray:
    """One number (for every joint) or n numbers, as a float64 array of shape (n,)."""
    arr = real_array(value, name)
    if arr.ndim == 0:
        return np.full(n, float(arr))
    if arr.shape != (n,):
        raise InvalidInputError(f"{name} must hold one number or {n} (one per joint of "
                                f"the robot), got shape {arr.shape}")
    return arr.astype(float)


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


@dataclasses.dataclass(frozen=True)
class PerJointMbar:
    """The per-joint M_bar = diag(k_i d_i) with the best worst-case contraction over the
    sampled box (see the module docstring, "per joint").

    ``m_bar``: the diagonal; ``k``: m_bar / d (one scale per joint); ``contraction``: max over
    the samples of rho(I - M(q)^-1 M_bar) = ||I - M^-1/2 M_bar M^-1/2||_2 (eq. W), < 1 when
    0 < M_bar < 2 M(q) there; ``lower_bound``: a certificate -- no diagonal M_bar does better
    than it on the same samples (from the ellipsoid method's cuts); ``norm2``: max over the
    samples of ||I - M(q)^-1 M_bar||_2 (eq. TDE in the 2-norm: < 1 is the stricter, uniform
    condition); ``jacobi``: (k, contraction) of the starting point, the Jacobi scaling
    d_i = 1 / mean_q (M(q)^-1)_ii optimally scaled; ``iterations``: ellipsoid steps (over
    every working-set round); ``active``: positions in the final working set."""

    m_bar: np.ndarray
    k: np.ndarray
    contraction: float
    lower_bound: float
    norm2: float
    jacobi: tuple[np.ndarray, float]
    iterations: int
    active: int

    @property
    def admissible(self) -> bool:
        """0 < M_bar < 2 M(q) at every sampled q (the weighted form of eq. TDE)."""
        return bool(self.contraction < 1)

    def to_dict(self) -> dict:
        return {"m_bar": self.m_bar.tolist(), "k": self.k.tolist(),
                "contraction": self.contraction, "lower_bound": self.lower_bound,
                "norm2": self.norm2, "jacobi_k": self.jacobi[0].tolist(),
                "jacobi_contraction": self.jacobi[1], "iterations": self.iterations,
                "active": self.active}


def _extremes(p: np.ndarray, m: np.ndarray):
    """Eigen-decomposition of D^1/2 P D^1/2 (D = diag(m)) for a stack P of M(q)^-1: its
    eigenvalues are those of M(q)^-1 M_bar.  Returns (w, v): eigenvalues ascending per q and
    eigenvectors."""
    s = np.sqrt(m)
    return np.linalg.eigh(s[None, :, None] * p * s[None, None, :])


def _spread(p: np.ndarray, m: np.ndarray) -> tuple[float, float]:
    """(Lambda_min, Lambda_max): the extreme eigenvalues of M(q)^-1 diag(m) over the stack."""
    w = np.linalg.eigvalsh(np.sqrt(m)[None, :, None] * p * np.sqrt(m)[None, None, :])
    return float(w[:, 0].min()), float(w[:, -1].max())


def _scaled(p: np.ndarray, m: np.ndarray) -> tuple[np.ndarray, float]:
    """m times the scalar that minimises the worst contraction in its direction,
    2 / (Lambda_min + Lambda_max), and that contraction (eq. W1)."""
    lo, hi = _spread(p, m)
    return m * (2.0 / (lo + hi)), (hi - lo) / (hi + lo)


def _ellipsoid(p: np.ndarray, upper: np.ndarray, tol: float, max_iter: int):
    """Minimise F(m) = max(Lambda_max(m) - 1, 1 - Lambda_min(m)) over 0 < m < upper by the
    central-cut ellipsoid method (eq. W2-W4).  Returns (best m, F(best), lower bound on
    min F, iterations)."""
    n = upper.size
    centre = upper / 2
    shape = np.diag(n * (upper / 2) ** 2)  # contains the box (0, upper): semi-axes sqrt(n) u_i / 2
    best_m, best_f, lower = None, math.inf, -math.inf
    a, b = n * n / (n * n - 1.0), 2.0 / (n + 1)
    it = 0
    for it in range(1, max_iter + 1):
        outside = np.flatnonzero((centre <= 0) | (centre >= upper))
        if outside.size:  # a feasibility cut on the first coordinate out of the box
            j = outside[0]
            g = np.zeros(n)
            g[j] = -1.0 if centre[j] <= 0 else 1.0
        else:
            w, v = _extremes(p, centre)
            qa, qb = int(np.argmax(w[:, -1])), int(np.argmin(w[:, 0]))
            hi, lo = w[qa, -1], w[qb, 0]
            f = max(hi - 1.0, 1.0 - lo)
            if hi - 1.0 >= 1.0 - lo:  # d lambda / d m_i = lambda v_i^2 / m_i (eq. W3)
                g = hi * v[qa, :, -1] ** 2 / centre
            else:
                g = -lo * v[qb, :, 0] ** 2 / centre
            if f < best_f:
                best_m, best_f = centre.copy(), f
        ag = shape @ g
        gag = float(g @ ag)
        if gag <= 0:  # g = 0: the centre is optimal
            lower = best_f
            break
        if not outside.size:
            lower = max(lower, f - math.sqrt(gag))  # F(m*) >= F(c) + g (m* - c), m* in E
            if best_f - lower <= tol:
                break
        gt = ag / math.sqrt(gag)
        centre = centre - gt / (n + 1)
        shape = a * (shape - b * np.outer(gt, gt))
        shape = (shape + shape.T) / 2
    return best_m, best_f, lower, it


def per_joint_mbar(p: np.ndarray, d: np.ndarray, mass_diag_min: np.ndarray, *,
                   tol: float = 1e-6, max_iter: int | None = None) -> PerJointMbar:
    """The per-joint M_bar over a stack ``p`` of M(q)^-1 (N x n x n), see the module
    docstring: the Jacobi start, then the ellipsoid method on a working set of positions,
    grown by the worst sample of the whole stack until the working set's optimum holds on it
    (exchange method).  ``mass_diag_min``: min over the samples of M_ii(q) (0 < M_bar < 2 M
    implies m_i < 2 M_ii(q), the box the optimum lies in).  Deterministic: no randomness,
    the same stack gives the same M_bar bit for bit."""
    n = d.size
    jac_dir = 1.0 / p[:, np.arange(n), np.arange(n)].mean(axis=0)
    jac_m, jac_f = _scaled(p, jac_dir)
    if n == 1:  # one joint: the single k is the optimum
        return PerJointMbar(m_bar=jac_m, k=jac_m / d, contraction=jac_f, lower_bound=jac_f,
                            norm2=jac_f, jacobi=(jac_m / d, jac_f), iterations=0, active=len(p))
    max_iter = max_iter or 400 * n * n  # ellipsoid steps over every round (default 400 n^2)
    w = np.linalg.eigvalsh(np.sqrt(jac_m)[None, :, None] * p * np.sqrt(jac_m)[None, None, :])
    # The working set: the positions with the largest and smallest eigenvalues at the start.
    active = sorted(set(np.argsort(-w[:, -1], kind="stable")[:4].tolist())
                    | set(np.argsort(w[:, 0], kind="stable")[:4].tolist()))
    upper = 2.0 * mass_diag_min
    total, lower = 0, -math.inf
    m = jac_m
    for _ in range(50):
        if total >= max_iter:  # the budget of ellipsoid steps over all rounds
            break
        m_w, f_w, lower_w, its = _ellipsoid(p[active], upper, tol, max_iter - total)
        total += its
        lower = max(lower, lower_w)  # a subset's optimum bounds the whole stack's below
        if m_w is None:
            break
        m = m_w
        w = np.linalg.eigvalsh(np.sqrt(m)[None, :, None] * p * np.sqrt(m)[None, None, :])
        f_all = max(w[:, -1].max() - 1.0, 1.0 - w[:, 0].min())
        if f_all <= f_w + tol:
            break
        new = {int(np.argmax(w[:, -1])), int(np.argmin(w[:, 0]))} - set(active)
        if not new:
            break
        active = sorted(set(active) | new)
    m, f = _scaled(p, m)
    if f > jac_f:  # never worse than the start
        m, f = jac_m, jac_f
    eye = np.eye(n)
    norm2 = float(np.max(np.linalg.norm(eye - p @ np.diag(m), 2, axis=(1, 2))))
    return PerJointMbar(m_bar=m, k=m / d, contraction=float(f), lower_bound=float(min(lower, f)),
                        norm2=norm2, jacobi=(jac_m / d, float(jac_f)), iterations=total,
                        active=len(active))


def admissible_mbar(robot, *, box=None, d=None, samples: int = 2000,
                    seed: int = 0, per_joint: bool = True) -> MbarReport:
    """Check the TDE condition ||I - M(q)^-1 M_bar|| < 1 for M_bar = k D over a position
    box and report the admissible k (see the module docstring).

    ``robot``: a :class:`foptsmc.Robot` or a built-in name (the controller's model);
    ``box``: (lower, upper) positions (default: the robot's position limits, one turn
    about home where a joint has none); ``d``: the diagonal D (default diag(M(home)));
    ``samples``: random positions besides the centre and the corners; ``seed``: their
    generator's seed (the report is deterministic for a given seed); ``per_joint``: also
    search the per-joint M_bar (:class:`PerJointMbar`, eq. W-W4; ``report.per_joint``)."""
    per_joint_search = bool(per_joint)
    robot = resolve_robot(robot)
    samples = integer(samples, "samples", 1, MAX_SAMPLES)
    seed = integer(seed, "seed", 0, 2**63 - 1)
    lo, hi = _box(robot, box)
    n = robot.n
    home = np.asarray(robot.home if robot.home is not None else (lo + hi) / 2, float)
    if d is None:
        d = np.diag(robot.mass_matrix(home)).copy()
    else:
        d = _per_joint(d, "d", n)
    if not (np.all(np.isfinite(d)) and np.all(d > 0)):
        raise InvalidInputError(f"d must hold {n} positive, finite inertias, got {d.tolist()}")
    qs = _positions(lo, hi, samples, seed)
    bs, masses, lam_min, lam_max = [], [], math.inf, 0.0
    sqrt_d = np.sqrt(d)
    for q in qs:
        m = robot.mass_matrix(q)
        masses.append(m)
        bs.append(np.linalg.solve(m, np.diag(d)))  # M^-1 D
        sym = sqrt_d[:, None] * np.linalg.inv(m) * sqrt_d[None, :]  # D^1/2 M^-1 D^1/2
        eig = np.linalg.eigvalsh((sym + sym.T) / 2)
        if eig[0] <= 0:
            raise InvalidInputError(f"M(q) is not positive definite at q = {q.tolist()}")
        lam_min, lam_max = min(lam_min, float(eig[0])), max(lam_max, float(eig[-1]))
    bs = np.array(bs)
    per_joint = None
    if per_joint_search:
        masses = np.array(masses)
        per_joint = per_joint_mbar(np.linalg.inv(masses), d,
                                   masses[:, np.arange(n), np.arange(n)].min(axis=0))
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
                      recommended=recommended, per_joint=per_joint,
                      box=(tuple(lo.tolist()), tuple(hi.tolist())))


# --- The TDE law's default M_bar ------------------------------------------------------

#: Samples and seed of :func:`default_mbar` (fixed: the default is the same bit for bit for
#: the same model, numpy and LAPACK).
DEFAULT_SAMPLES = 2000
DEFAULT_SEED = 0
_DEFAULTS: dict = {}


@dataclasses.dataclass(frozen=True)
class MbarDefault:
    """The M_bar that ``foptsmc_tde`` uses when it is given none (see :func:`default_mbar`).

    ``m_bar``: the per-joint diagonal; ``per_joint``: its :class:`PerJointMbar` (k_i,
    worst-case contraction, the 2-norm condition, the certificate); ``single_k``: (k,
    contraction) of the best single k D on the same samples, D = diag(M(q_home)), for
    comparison; ``box``, ``samples``, ``seed``: where it was checked."""

    robot: str
    d: np.ndarray
    m_bar: np.ndarray
    per_joint: PerJointMbar
    single_k: tuple[float, float]
    box: tuple[tuple[float, ...], tuple[float, ...]]
    samples: int
    seed: int

    @property
    def why(self) -> str:
        pj = self.per_joint
        return (f"no m_bar or m_bar_scale given: per-joint M_bar of foptsmc.mbar.default_mbar "
                f"(best worst-case contraction of 0 < M_bar < 2 M(q) over the model's "
                f"position limits, {self.samples} positions, seed {self.seed}): "
                f"{pj.contraction:.4g}" + ("" if pj.admissible else " -- NOT admissible")
                + f"; one k for all joints: {self.single_k[1]:.4g}")

    def to_dict(self) -> dict:
        return {"source": "foptsmc.mbar.default_mbar", "why": self.why, "robot": self.robot,
                "m_bar": self.m_bar.tolist(), "k": self.per_joint.k.tolist(),
                "d": self.d.tolist(), "contraction": self.per_joint.contraction,
                "norm2": self.per_joint.norm2, "lower_bound": self.per_joint.lower_bound,
                "single_k": list(self.single_k),
                "box": [list(self.box[0]), list(self.box[1])], "samples": self.samples,
                "seed": self.seed}


def default_mbar(robot, *, box=None, samples: int = DEFAULT_SAMPLES,
                 seed: int = DEFAULT_SEED) -> MbarDefault:
    """The per-joint M_bar of ``foptsmc_tde`` when none is given: the ellipsoid-method
    optimum of eq. (W2) (:func:`per_joint_mbar`) on the robot's own M(q) over ``box``
    (default: its position limits, one turn about home where a joint has none) at the
    centre, the corners (n <= 10) and ``samples`` random positions of ``seed``.  The same
    robot model gives the same M_bar bit for bit (the result is also kept for the process:
    a second call costs nothing).  What ``Controller`` and ``simulate`` use for
    ``foptsmc_tde`` with ``m_bar`` = 0 and ``m_bar_scale`` = 0 (its defaults); C programs
    call nothing: print it with ``foptsmc mbar`` and pass it in the ``m_bar`` row."""
    robot = resolve_robot(robot)
    samples = integer(samples, "samples", 1, MAX_SAMPLES)
    seed = integer(seed, "seed", 0, 2**63 - 1)
    lo, hi = _box(robot, box)
    key = (robot.content_hash, robot.name, robot.n, lo.tobytes(), hi.tobytes(), samples, seed)
    if key in _DEFAULTS:
        return _DEFAULTS[key]
    n = robot.n
    home = np.asarray(robot.home if robot.home is not None else (lo + hi) / 2, float)
    d = np.diag(robot.mass_matrix(home)).copy()
    qs = _positions(lo, hi, samples, seed)
    masses = np.array([robot.mass_matrix(q) for q in qs])
    p = np.linalg.inv(masses)
    w = np.linalg.eigvalsh(np.sqrt(d)[None, :, None] * p * np.sqrt(d)[None, None, :])
    if w[:, 0].min() <= 0:
        bad = qs[int(np.argmin(w[:, 0]))]
        raise InvalidInputError(f"M(q) is not positive definite at q = {bad.tolist()}")
    lam_lo, lam_hi = float(w[:, 0].min()), float(w[:, -1].max())
    single = (2.0 / (lam_lo + lam_hi), (lam_hi - lam_lo) / (lam_hi + lam_lo))
    pj = per_joint_mbar(p, d, masses[:, np.arange(n), np.arange(n)].min(axis=0))
    out = MbarDefault(robot=robot.name, d=d, m_bar=pj.m_bar, per_joint=pj, single_k=single,
                      box=(tuple(lo.tolist()), tuple(hi.tolist())), samples=len(qs),
                      seed=seed)
    _DEFAULTS[key] = out
    return out


def fill_default(law, vec: list[float], robot) -> tuple[list[float], MbarDefault | None]:
    """The parameter vector of ``law`` for ``robot`` with the default M_bar filled in: where
    the law has the rows ``m_bar`` (per joint) and ``m_bar_scale``, ``m_bar_scale`` is 0 and
    some ``m_bar`` entries are 0, those entries take :func:`default_mbar`'s (the law's own
    rule is elementwise too).  Returns (vector, the default used or None)."""
    rows = {r.name: r for r in law.table(robot)} if hasattr(law, "table") else {}
    mb, sc = rows.get("m_bar"), rows.get("m_bar_scale")
    if mb is None or sc is None or mb.size != robot.n or vec[sc.offset] != 0:
        return vec, None
    given = np.array(vec[mb.offset:mb.offset + mb.size], float)
    if np.all(given > 0):
        return vec, None
    default = default_mbar(robot)
    out = list(vec)
    out[mb.offset:mb.offset + mb.size] = np.where(given > 0, given, default.m_bar).tolist()
    return out, default
