"""How the controller meets the arm in a simulated loop: torque limits on what it commands,
Gaussian noise and encoder quantisation on what it measures (``fop_loop_io`` in
``foptsmc.h``; all off by default, the paper's loop).

:class:`LoopIO` checks the options once; the C loop receives them as ``fop_loop_io`` and
the Python reference (:mod:`foptsmc.reference`) applies them with its own code:
:class:`SplitMix64` restates the C generator (splitmix64, Box-Muller) so that a seeded
noisy run is the same, bit for bit, in both.
"""
from __future__ import annotations

import dataclasses
import math
import secrets

import numpy as np

from .arrays import real_array, show
from .errors import InvalidInputError

_MASK = (1 << 64) - 1
#: Smallest encoder resolution (rad) the loops accept (q / Q must stay finite).
MIN_QUANTUM = 1e-12
_TWO_PI = 6.283185307179586


class SplitMix64:
    """The C loop's noise source: splitmix64 -> uniforms ((x >> 11) + 1) 2^-53 in (0, 1] ->
    standard normals sqrt(-2 ln u1) cos(2 pi u2) (libm's log and cos, as in C)."""

    def __init__(self, seed: int):
        self.state = seed & _MASK

    def next(self) -> int:
        self.state = (self.state + 0x9E3779B97F4A7C15) & _MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
        return z ^ (z >> 31)

    def uniform(self) -> float:
        return ((self.next() >> 11) + 1) * 2.0 ** -53

    def normal(self) -> float:
        u1 = self.uniform()
        u2 = self.uniform()
        return math.sqrt(-2.0 * math.log(u1)) * math.cos(_TWO_PI * u2)

    def normals(self, n: int) -> np.ndarray:
        return np.array([self.normal() for _ in range(n)])


def _per_joint(value, name: str, n: int, *, positive: bool) -> np.ndarray:
    """A scalar (every joint) or an array of n, real; >= 0 (or > 0 with ``positive``)."""
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]  # a 0-d array is a number
    arr = real_array(value, name)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        hint = (" (a pair (std_q, std_qd) must be given as a tuple)"
                if name.startswith("noise_std") and arr.shape == (2,) else "")
        raise InvalidInputError(f"{name} must be a number or have shape ({n},), got shape "
                                f"{arr.shape}{hint}")
    if positive:
        if np.any(np.isnan(arr)) or np.any(arr <= 0):
            raise InvalidInputError(f"{name} must be > 0 for every joint (N m; inf for an "
                                    f"unlimited joint), got {arr.tolist()}")
    elif not np.all(np.isfinite(arr)) or np.any(arr < 0):
        raise InvalidInputError(f"{name} must be finite and >= 0 for every joint, got "
                                f"{arr.tolist()}")
    return np.ascontiguousarray(arr)


@dataclasses.dataclass(frozen=True)
class LoopIO:
    """Checked loop options for an n-joint robot.

    ``torque_limit``: None (unlimited, the paper) or limits L_i > 0 (N m): the plant receives
    clip(tau, -L, L).  ``noise_std``: std of the Gaussian noise added to the measured q and
    qd -- a number or an array of n for both, or a pair ``(std_q, std_qd)`` of those.
    ``quantization``: None or the encoder resolution of q (rad; number or array of n; 0 or
    >= 1e-12 rad per joint).  ``seed``: the noise seed (0 <= seed < 2^64), kept as given;
    None draws one when there is noise (kept in :attr:`seed`, so the run can be repeated)
    and stays None without noise.
    """

    n: int
    torque_limit: np.ndarray | None = None
    noise_std_q: np.ndarray | None = None
    noise_std_qd: np.ndarray | None = None
    quantum_q: np.ndarray | None = None
    seed: int | None = None

    @classmethod
    def from_options(cls, n: int, torque_limit=None, noise_std=0.0, quantization=None,
                     seed=None) -> "LoopIO":
        limit = None if torque_limit is None else _per_joint(torque_limit, "torque_limit", n,
                                                             positive=True)
        if isinstance(noise_std, tuple) and len(noise_std) == 2:
            std_q, std_qd = noise_std
        else:
            std_q = std_qd = noise_std
        std_q = _per_joint(std_q, "noise_std (q)", n, positive=False)
        std_qd = _per_joint(std_qd, "noise_std (qd)", n, positive=False)
        quantum = None if quantization is None else _per_joint(quantization, "quantization",
                                                               n, positive=False)
        if quantum is not None and np.any((quantum != 0) & (quantum < MIN_QUANTUM)):
            raise InvalidInputError(f"quantization must be 0 or >= {MIN_QUANTUM:g} rad for "
                                    f"every joint, got {quantum.tolist()}")
        noisy = bool(np.any(std_q != 0) or np.any(std_qd != 0))
        if seed is not None:
            if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)) \
                    or not 0 <= int(seed) <= _MASK:
                raise InvalidInputError(f"seed = {show(seed)} must be an integer in "
                                        "[0, 2^64)")
            seed = int(seed)
        elif noisy:
            seed = secrets.randbits(64)
        return cls(n=n, torque_limit=limit, noise_std_q=std_q if noisy else None,
                   noise_std_qd=std_qd if noisy else None,
                   quantum_q=quantum if quantum is not None and np.any(quantum != 0) else None,
                   seed=seed)

    @property
    def noisy(self) -> bool:
        return self.noise_std_q is not None

    def fill_c(self, io, keep: list) -> None:
        """Write the options into a cdata ``fop_loop_io`` (``keep`` holds the buffers the
        struct points to for as long as the loop runs)."""
        from ._ffi import as_ptr

        if self.torque_limit is not None:
            keep.append(self.torque_limit)
            io.torque_limit = as_ptr(self.torque_limit)
        for i in range(self.n):
            if self.noisy:
                io.noise_std_q[i] = float(self.noise_std_q[i])
                io.noise_std_qd[i] = float(self.noise_std_qd[i])
            if self.quantum_q is not None:
                io.quantum_q[i] = float(self.quantum_q[i])
        io.seed = 0 if self.seed is None else self.seed

    # --- the reference's own implementation of the same model -------------------------
    def source(self) -> SplitMix64 | None:
        return SplitMix64(self.seed) if self.noisy else None

    def measure(self, q, qd, rng: SplitMix64 | None):
        """(q, qd) as the controller sees them (the C order: n normals for q, then n for qd)."""
        if rng is not None:
            q = q + self.noise_std_q * rng.normals(self.n)
            qd = qd + self.noise_std_qd * rng.normals(self.n)
        if self.quantum_q is not None:
            quantum = self.quantum_q
            safe = np.where(quantum != 0, quantum, 1.0)
            q = np.where(quantum != 0, quantum * np.floor(q / safe + 0.5), q)
        return q, qd

    def apply_limit(self, tau_command):
        """(applied torque, saturated flags)."""
        if self.torque_limit is None:
            return tau_command, np.zeros(self.n, dtype=bool)
        lim = self.torque_limit
        return np.clip(tau_command, -lim, lim), np.abs(tau_command) > lim
