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

Joint terms
-----------
A real arm's joints add three terms to the rigid bodies of eq. (3), per joint i
(:func:`with_joint_terms`; sources: URDF ``<dynamics damping friction>``, MJCF ``armature
damping frictionloss``, explicit overrides):

* armature a_i (kg m^2, the rotor inertia reflected through the gearbox, I_rotor N^2):
  added to M's diagonal, ``M(q) = M_rigid(q) + diag(a)``;
* viscous damping d_i (N m s/rad): the torque ``d_i qd_i`` added to h;
* Coulomb friction of magnitude f_i (N m): added to h as the smooth
  ``f_i tanh(qd_i / v_s)`` with ``v_s`` = :attr:`RobotModel.friction_velocity`
  (default :data:`FRICTION_VELOCITY` rad/s).

So ``M(q) qdd + h(q, qd) = tau`` with ``h = C qd + G + d qd + f tanh(qd / v_s)``.  The law
(eq. 10) and the plant (eq. 3) both read M and h from the model, so both see the terms
(one source of truth).  The friction is the same regularised model in both, chosen for the
plant: the loop integrates with RK4 over a zero-order-held torque, which is fourth-order
only for a smooth right-hand side; a stick-slip (switching) friction makes it
discontinuous at qd = 0, where RK4 drops to first order and its stages chatter across the
switch.  Near rest the model applies less than the full f (0.76 f at qd = v_s), where a
real joint sticks: a controller that compensates it with this model leaves that part to
its robust term.  MuJoCo's ``frictionloss`` is a stick-slip-aware constraint, which is why
an MJCF arm's friction on the MuJoCo plant differs from this model at low speed.

Stability of the friction term (per joint, any dt)
--------------------------------------------------
Near qd = 0 the term is a damper of slope f_i / v_s; a sampled controller that feeds it
back on the measured qd (the laws of eq. 10), and an RK4 plant that integrates it, are
stable only while ``r_i = dt f_i / (m_i v_s) < 2.78`` (RK4's real-axis stability limit;
m_i the joint's smallest inertia), and a controller loop already misbehaves well before
(the zero-order-held compensation overshoots for r_i > 2).  A light wrist breaks it at the
old single v_s = 0.01 rad/s: the xArm7's joint 7 (m = 1.4e-4 kg m^2) has r = 71.5 at 10 kHz.
So v_s is **per joint**, chosen when the model is built (``friction_velocity="auto"``,
:func:`stable_friction_velocity`)::

    v_s,i = max(FRICTION_VELOCITY, FRICTION_DT f_i / (FRICTION_RATIO m_floor,i)),

with FRICTION_DT = 1e-3 s (the slowest loop in scope: 1 kHz torque interfaces), FRICTION_RATIO
= 1 (a margin of 2.78 to RK4's limit and 2 to the sampled loop's) and m_floor,i = a_i + the
inertia about joint i's axis of the link it moves (:attr:`RobotModel.inertia_floor`: a
lower bound of M_ii(q) for every q, since the links beyond only add to it).  Every dt <=
1 ms then satisfies r_i <= 1.  A joint heavy enough keeps 0.01 rad/s (every built-in arm:
their models are unchanged).  :func:`friction_ratio` gives r_i for a dt;
``foptsmc.Controller`` and ``simulate`` check ``r_i < FRICTION_RATIO_MAX`` at create and
refuse a dt or a user's ``friction_velocity`` that breaks it, naming the joint and the fix.
"""
from __future__ import annotations

import dataclasses
import math
import re
from typing import Callable, Optional, Sequence, Union

import casadi as ca

#: Largest number of joints the C runtime accepts (FOP_MAX_JOINTS in foptsmc.h).
MAX_JOINTS = 32

#: The rule for every name that becomes part of a C or CasADi identifier (robot, law and
#: parameter names): lower-case words of letters and digits joined by single underscores,
#: starting with a letter -- no leading, trailing or doubled '_' (CasADi refuses a function
#: name with '__', and names are joined with '_'), no other character, no trailing newline
#: (checked with re.fullmatch).
IDENTIFIER_RULE = ("lower-case letters and digits in words joined by single '_', starting "
                   "with a letter (no leading, trailing or doubled '_')")
_IDENT = re.compile(r"[a-z][a-z0-9]*(?:_[a-z0-9]+)*")


def is_identifier(name, max_len: int) -> bool:
    """``name`` follows :data:`IDENTIFIER_RULE` and has at most ``max_len`` characters."""
    return isinstance(name, str) and len(name) <= max_len and _IDENT.fullmatch(name) is not None



#: Default v_s (rad/s) of the smooth Coulomb friction f tanh(qd / v_s) (module docstring).
FRICTION_VELOCITY = 0.01
#: The controller period (s) ``friction_velocity="auto"`` makes the friction term stable
#: for (and every shorter one): 1 kHz, the rate of real torque interfaces.
FRICTION_DT = 1e-3
#: The ratio dt f / (m v_s) that "auto" aims at (module docstring).
FRICTION_RATIO = 1.0
#: The largest ratio accepted at create: RK4's real-axis limit is 2.785; a sampled loop
#: feeding the term back overshoots past 2.
FRICTION_RATIO_MAX = 2.0

#: The joint terms, in the order of :func:`with_joint_terms`'s arguments.
JOINT_TERMS = ("armature", "damping", "friction")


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
    armature, damping, friction:
        Per-joint joint terms (kg m^2, N m s/rad, N m; >= 0) or None (none): see the module
        docstring.  :attr:`mass`, :attr:`bias_terms` and :attr:`recursive_inverse_dynamics`
        already include them (made so by :func:`with_joint_terms`, the one way to set them).
    friction_velocity:
        v_s (rad/s) of the smooth friction f tanh(qd / v_s): one number, or one per joint
        (module docstring: "Stability of the friction term").
    inertia_floor:
        Per joint, a lower bound of the rigid M_ii(q) over every q (kg m^2: the inertia of
        the link the joint moves about its axis), or None when the source does not give it.
    rigid:
        The same model without joint terms (its rigid bodies only), or None when the model
        has no joint terms.  Variants that change the joint terms start from it.
    recursive_inverse_dynamics:
        ``(q, qd, a) -> M(q) a + h(q, qd)`` by a recursive algorithm (URDF models: the
        Newton-Euler pass of :mod:`symbolic.rnea`, O(n)), or None: then
        :meth:`inverse_dynamics` forms M(q) a + h from :attr:`mass` and :attr:`bias_terms`
        (the PUMA's closed forms, where that is the cheap way).  It must describe the same
        arm as :attr:`mass` and :attr:`bias_terms`: a copy that changes those (e.g.
        ``dataclasses.replace``) must change or clear this too, as
        :func:`symbolic.variants.plant_variant` does.
    forward_dynamics:
        ``(q, qd, tau, armature=None) -> qdd`` with (M(q) + diag(armature)) qdd + h(q, qd)
        = tau by a recursive algorithm (URDF models: the articulated-body pass of
        :mod:`symbolic.aba`, O(n)), or None: then the plant gives M and the force and its
        caller solves (the PUMA's closed forms).  Like :attr:`recursive_inverse_dynamics`,
        it must describe the same arm (:func:`with_joint_terms` adds the joint terms).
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
    forward_dynamics: Optional[Callable[..., ca.SX]] = None
    armature: Optional[tuple[float, ...]] = None
    damping: Optional[tuple[float, ...]] = None
    friction: Optional[tuple[float, ...]] = None
    friction_velocity: float = FRICTION_VELOCITY
    inertia_floor: Optional[tuple[float, ...]] = None
    rigid: Optional["RobotModel"] = dataclasses.field(default=None, repr=False, compare=False)

    def __post_init__(self):
        if not is_identifier(self.name, 40):
            raise ValueError(f"robot name {self.name!r} must be a lower-case C identifier: "
                             f"{IDENTIFIER_RULE}, at most 40 characters")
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
        for field in JOINT_TERMS:
            value = getattr(self, field)
            if value is not None:
                joint_term_values(value, self.n, field)  # raises ValueError if invalid
        friction_velocities(self.friction_velocity, self.n)  # raises ValueError if invalid

    def has_joint_terms(self) -> bool:
        """Whether any joint has a nonzero armature, damping or friction."""
        return any(v is not None and any(x != 0.0 for x in v)
                   for v in (self.armature, self.damping, self.friction))

    def joint_torque(self, qd: ca.SX) -> ca.SX:
        """d qd + f tanh(qd / v_s): the joint terms' part of h (zero where there are none)."""
        return _joint_torque(self.n, self.damping, self.friction, self.friction_velocity, qd)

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


def joint_term_values(value, n: int, name: str) -> tuple[float, ...]:
    """``value`` (a number for every joint, or n numbers) as n floats >= 0; ValueError
    naming ``name`` otherwise."""
    if isinstance(value, (bool, str, bytes)):
        raise ValueError(f"{name} = {value!r} must be a number or {n} numbers")
    try:
        values = [float(value)] * n
    except OverflowError:
        raise ValueError(f"{name} = an integer of {int(value).bit_length()} bits is too large "
                         "for a float64") from None
    except TypeError:
        try:
            values = [float(v) if not isinstance(v, (bool, str, bytes)) else None
                      for v in value]
        except OverflowError:
            raise ValueError(f"{name}: a value is too large for a float64") from None
        except (TypeError, ValueError):
            raise ValueError(f"{name} = {value!r} must be a number or {n} numbers") from None
        if None in values:
            raise ValueError(f"{name} = {value!r} must be a number or {n} numbers")
    except ValueError:
        raise ValueError(f"{name} = {value!r} must be a number or {n} numbers") from None
    if len(values) != n:
        raise ValueError(f"{name} has {len(values)} values for {n} joints")
    bad = [i for i, v in enumerate(values) if not (math.isfinite(v) and v >= 0.0)]
    if bad:
        raise ValueError(f"{name} of joint {bad[0]} is {values[bad[0]]!r}: joint terms must "
                         "be finite and >= 0")
    return tuple(values)


def friction_velocities(value, n: int) -> tuple[float, ...]:
    """v_s per joint from one positive number or n of them; ValueError otherwise."""
    values = [value] * n if isinstance(value, (int, float)) else list(value) \
        if isinstance(value, (tuple, list)) else None
    if values is None or len(values) != n or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            and v > 0 for v in values):
        raise ValueError(f"friction_velocity = {value!r} must be a positive number (rad/s) "
                         f"or {n} of them")
    return tuple(float(v) for v in values)


def stable_friction_velocity(friction, armature, inertia_floor, n: int,
                             dt: float = FRICTION_DT) -> tuple[float, ...]:
    """v_s,i = max(FRICTION_VELOCITY, dt f_i / (FRICTION_RATIO (a_i + m_floor,i))) (module
    docstring); FRICTION_VELOCITY where the model has no friction or no inertia floor."""
    out = []
    for i in range(n):
        f = 0.0 if friction is None else float(friction[i])
        m = None if inertia_floor is None else float(inertia_floor[i]) + (
            0.0 if armature is None else float(armature[i]))
        v = FRICTION_VELOCITY
        if f > 0.0 and m is not None and m > 0.0:
            v = max(v, dt * f / (FRICTION_RATIO * m))
        out.append(v)
    return tuple(out)


def friction_ratio(model: "RobotModel", dt: float) -> Optional[tuple[float, ...]]:
    """Per joint r_i = dt f_i / (m_floor,i v_s,i) (module docstring), or None when the model
    has no friction; m_floor from :attr:`RobotModel.inertia_floor` plus the armature."""
    if model.friction is None or not any(f > 0 for f in model.friction):
        return None
    if model.inertia_floor is None:
        return None
    v_s = friction_velocities(model.friction_velocity, model.n)
    arm = model.armature or (0.0,) * model.n
    out = []
    for f, v, m, a in zip(model.friction, v_s, model.inertia_floor, arm):
        mass = m + a
        out.append(math.inf if mass <= 0 and f > 0 else (dt * f / (mass * v) if f else 0.0))
    return tuple(out)


def _joint_torque(n, damping, friction, v_s, qd) -> ca.SX:
    v_s = friction_velocities(v_s, n)
    out = []
    for i in range(n):
        term = ca.SX(0.0)
        if damping is not None and damping[i] != 0.0:
            term = damping[i] * qd[i]
        if friction is not None and friction[i] != 0.0:
            fr = friction[i] * ca.tanh(qd[i] / v_s[i])
            term = fr if term.is_zero() else term + fr
        out.append(term)
    return ca.vertcat(*out)


def with_joint_terms(model: RobotModel, armature=None, damping=None, friction=None,
                     friction_velocity: Optional[float] = None) -> RobotModel:
    """``model``'s rigid bodies with these joint terms (module docstring): armature on M's
    diagonal, ``d qd + f tanh(qd / v_s)`` added to h and to the recursive inverse dynamics
    (``+ a * qdd + d qd + f tanh(qd / v_s)``: the joint terms act on each joint alone, so
    adding them to the Newton-Euler torque is exact).

    Each of ``armature``, ``damping``, ``friction`` is a number for every joint, n numbers,
    or None: none.  ``friction_velocity``: v_s, one number or n; ``"auto"``: chosen per joint
    for stability (:func:`stable_friction_velocity`); None: the model's.  The terms replace any the model had (they are applied to
    :attr:`RobotModel.rigid`).  A model with no nonzero term is returned as its rigid
    model, unchanged (the PUMA 560's generated code stays as it was)."""
    base = model.rigid if model.rigid is not None else model
    n = base.n
    terms = {name: (None if value is None else joint_term_values(value, n, name))
             for name, value in zip(JOINT_TERMS, (armature, damping, friction))}
    v_s = base.friction_velocity if friction_velocity is None else friction_velocity
    if isinstance(v_s, str) and v_s == "auto":
        v_s = stable_friction_velocity(terms["friction"], terms["armature"],
                                       base.inertia_floor, n)
    v_s = friction_velocities(v_s, n)
    if len(set(v_s)) == 1:
        v_s = v_s[0]  # one number: the model as it always was
    if not any(v is not None and any(x != 0.0 for x in v) for v in terms.values()):
        return dataclasses.replace(base, friction_velocity=v_s, **terms)
    arm, damp, fric = terms["armature"], terms["damping"], terms["friction"]

    def mass(q):
        m = base.mass(q)
        if arm is None:
            return m
        m = ca.SX(m)
        for i in range(n):
            if arm[i] != 0.0:
                m[i, i] = m[i, i] + arm[i]
        return m

    def joint_torque(qd):
        return _joint_torque(n, damp, fric, v_s, qd)

    def bias_terms(q, qd):
        return (*base.bias_terms(q, qd), joint_torque(qd))

    rid = None
    if base.recursive_inverse_dynamics is not None:
        def rid(q, qd, a):
            tau = base.recursive_inverse_dynamics(q, qd, a) + joint_torque(qd)
            if arm is not None:
                tau = tau + ca.vertcat(*[arm[i] * a[i] for i in range(n)])
            return tau

    fd = None
    if base.forward_dynamics is not None:
        def fd(q, qd, tau, armature=None):
            # (M + diag(a)) qdd + h + d qd + f tanh(qd / v_s) = tau: the armature goes into
            # each joint's articulated inertia, the joint torque to the joint's torque
            # (symbolic/aba.py)
            if armature is not None:
                raise ValueError("forward_dynamics of a model with joint terms takes no "
                                 "further armature")
            return base.forward_dynamics(q, qd, tau - joint_torque(qd), armature=arm)

    return dataclasses.replace(base, mass=mass, bias_terms=bias_terms,
                               recursive_inverse_dynamics=rid, forward_dynamics=fd,
                               friction_velocity=v_s, rigid=base, **terms)
