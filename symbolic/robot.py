"""The robot model interface: what the law (eq. 10) and the plant (eq. 3) need of an arm.

The paper writes its manipulator as ``M(x) xdd + C(x, xd) xd + G(x) = v`` (eq. 3) for n
joints; the law and the plant only ever use M(q), the bias h(q, qd) = C(q, qd) qd + G(q)
and, for the plant's uncertainty, terms that depend on the scenario.  A
:class:`RobotModel` provides exactly those as CasADi SX expressions, from any source:

* :func:`symbolic.puma560.model` -- the hand-written AKB PUMA 560 of the paper;
* :func:`symbolic.urdf.load` -- any fixed-base serial chain of revolute joints from a
  URDF, through adam-robotics.

Everything downstream (the law of :mod:`.foptsmc_law`, the comparison law, the plant of
:mod:`.functions`, the code generator) is written once over this interface.
"""
from __future__ import annotations

import dataclasses
import re
from typing import Callable, Optional, Sequence

import casadi as ca

#: Largest number of joints the C runtime accepts (FOP_MAX_JOINTS in foptsmc.h).
MAX_JOINTS = 32

_C_IDENT = re.compile(r"^[a-z][a-z0-9_]{0,39}$")


@dataclasses.dataclass(frozen=True)
class RobotModel:
    """One arm's rigid-body dynamics as CasADi SX functions of q (and qd).

    Attributes
    ----------
    name:
        Short identifier, lower-case C identifier (it prefixes the generated symbols).
    n:
        Number of joints.
    joint_names:
        One name per joint, in the order of q.
    mass:
        ``q -> M(q)``, n x n symmetric positive definite.
    bias_terms:
        ``(q, qd) -> [t_1, ..., t_k]`` whose sum is h(q, qd) = C(q, qd) qd + G(q).  Kept as
        separate terms so that a model that has them apart (the PUMA's ``C qd`` and ``G``)
        generates the same arithmetic, term by term, as when it was written out by hand.
    gravity:
        ``q -> G(q)``.
    uncertainty_terms:
        ``(q, qd) -> [u_1, ...]``, the plant-only terms added to the torque
        (the paper's v_d and v_u for the PUMA, Section 4); empty: the plant is the model.
    coriolis:
        ``(q, qd) -> C(q, qd)`` when the source has the matrix (the PUMA's Christoffel
        form), else None: URDF models provide h directly, which is far cheaper at n = 7.
    torque_limit, position_lower, position_upper, velocity_limit:
        Per joint, or None when the source does not give them.
    home:
        A pose inside the position limits, the centre of the default trajectory.
    source:
        Where the model came from (for messages and the generated manifest).
    disturbance:
        ``(t, q, qd) -> d`` (n-vector), a plant-only generalised force that replaces
        :attr:`uncertainty_terms` in the plant (a user's disturbance or model error), or
        None.  See :func:`symbolic.variants.plant_variant`.
    recursive_inverse_dynamics:
        ``(q, qd, a) -> M(q) a + h(q, qd)`` by a recursive algorithm (URDF models: the
        Newton-Euler pass of :mod:`symbolic.rnea`, O(n)), or None: then
        :meth:`inverse_dynamics` forms M(q) a + h from :attr:`mass` and :attr:`bias_terms`
        (the PUMA's closed forms, where that is the cheap way).  It must describe the same
        arm as :attr:`mass` and :attr:`bias_terms`: a copy that changes those (e.g.
        ``dataclasses.replace``) must change or clear this too, as
        :func:`symbolic.variants.plant_variant` does.
    forward_dynamics:
        ``(q, qd, tau) -> qdd`` with M(q) qdd + h(q, qd) = tau by a recursive algorithm
        (URDF models: the articulated-body pass of :mod:`symbolic.aba`, O(n)), or None:
        then the plant gives M and the force and its caller solves (the PUMA's closed forms).
        Like :attr:`recursive_inverse_dynamics`, it must describe the same arm.
    """

    name: str
    n: int
    joint_names: tuple[str, ...]
    mass: Callable[[ca.SX], ca.SX]
    bias_terms: Callable[[ca.SX, ca.SX], Sequence[ca.SX]]
    gravity: Callable[[ca.SX], ca.SX]
    uncertainty_terms: Callable[[ca.SX, ca.SX], Sequence[ca.SX]] = lambda q, qd: ()
    coriolis: Optional[Callable[[ca.SX, ca.SX], ca.SX]] = None
    torque_limit: Optional[tuple[float, ...]] = None
    position_lower: Optional[tuple[float, ...]] = None
    position_upper: Optional[tuple[float, ...]] = None
    velocity_limit: Optional[tuple[float, ...]] = None
    home: Optional[tuple[float, ...]] = None
    source: str = ""
    disturbance: Optional[Callable[[ca.SX, ca.SX, ca.SX], ca.SX]] = None
    recursive_inverse_dynamics: Optional[Callable[[ca.SX, ca.SX, ca.SX], ca.SX]] = None
    forward_dynamics: Optional[Callable[[ca.SX, ca.SX, ca.SX], ca.SX]] = None

    def __post_init__(self):
        if not _C_IDENT.match(self.name):
            raise ValueError(f"robot name {self.name!r} must be a lower-case C identifier "
                             "(letters, digits, '_', starting with a letter, <= 40 chars)")
        if not 1 <= self.n <= MAX_JOINTS:
            raise ValueError(f"a robot must have 1 to {MAX_JOINTS} joints, got {self.n}")
        if len(self.joint_names) != self.n:
            raise ValueError(f"{len(self.joint_names)} joint names for {self.n} joints")
        for field in ("torque_limit", "position_lower", "position_upper", "velocity_limit",
                      "home"):
            value = getattr(self, field)
            if value is not None and len(value) != self.n:
                raise ValueError(f"{field} has {len(value)} values for {self.n} joints")
        if self.torque_limit is not None and not all(v > 0 for v in self.torque_limit):
            raise ValueError(f"torque limits must be positive, got {self.torque_limit}")

    def plant_uncertainty(self, t: ca.SX, q: ca.SX, qd: ca.SX) -> Sequence[ca.SX]:
        """The plant-only terms at (t, q, qd): [disturbance] if given, else
        :attr:`uncertainty_terms`."""
        if self.disturbance is not None:
            return (self.disturbance(t, q, qd),)
        return tuple(self.uncertainty_terms(q, qd))

    def bias(self, q: ca.SX, qd: ca.SX) -> ca.SX:
        """h(q, qd) = C(q, qd) qd + G(q): the sum of :attr:`bias_terms`, left to right."""
        total = None
        for term in self.bias_terms(q, qd):
            total = term if total is None else total + term
        return total

    def inverse_dynamics(self, q: ca.SX, qd: ca.SX, a: ca.SX) -> ca.SX:
        """M(q) a + h(q, qd): the torque the laws apply (eq. 10 with a = the bracket).
        :attr:`recursive_inverse_dynamics` if the model has it, else h + M a from the
        matrix (the arithmetic the PUMA's law has always had)."""
        if self.recursive_inverse_dynamics is not None:
            return self.recursive_inverse_dynamics(q, qd, a)
        return self.bias(q, qd) + ca.mtimes(self.mass(q), a)

    def home_pose(self) -> tuple[float, ...]:
        """:attr:`home`, or the middle of finite position limits (0 where there are none)."""
        if self.home is not None:
            return self.home
        lo, hi = self.position_lower, self.position_upper
        if lo is None or hi is None:
            return (0.0,) * self.n
        return tuple(0.5 * (a + b) if abs(b - a) < 1e3 else 0.0 for a, b in zip(lo, hi))
