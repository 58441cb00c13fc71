"""A :class:`~symbolic.robot.RobotModel` from a URDF: fixed-base serial chains of revolute joints.

:func:`load` reads the URDF itself (``xml.etree.ElementTree``), checks the kinematic tree
and the chosen chain, and hands a cleaned copy of the file to adam-robotics
(``adam.casadi.KinDynComputations``), which writes M(q), h(q, qd) = C(q, qd) qd + G(q) and
G(q) as CasADi SX expressions; the laws' torque M(q) a + h(q, qd) is one Newton-Euler pass
over adam's tree (:mod:`symbolic.rnea`).  Conventions:

* The base is fixed: the root link of the URDF's tree is the world frame, gravity is
  (0, 0, -9.81) m/s^2 in it.  adam's floating-base quantities are evaluated at base pose
  H = I and base velocity 0, and their joint blocks are kept (``[6:, 6:]``, ``[6:]``);
  these are the fixed-base dynamics (checked against Pinocchio in ``tests/test_urdf.py``).
* Only revolute and continuous joints can be in the chain.  Every other movable joint of
  the file (a gripper's prismatic fingers, a second arm, ...) is made ``fixed``, locked at
  q = 0, so the masses it carries stay in the model.  This also sidesteps adam 0.5.0's
  prismatic-joint bug, which breaks any file containing a prismatic joint, used or not.
* Joint terms (:mod:`symbolic.robot`): each chain joint's ``<dynamics damping friction>``
  (URDF's viscous damping, N m s/rad, and Coulomb friction, N m; default 0) enter the
  model, as does an ``armature`` (URDF has none), and ``load``'s ``armature``,
  ``damping``, ``friction`` arguments replace the file's (a number or one per joint).
* A revolute joint without a position range (no ``lower``/``upper``, or lower = upper)
  is taken as unlimited, like a continuous one (URDF's default range is [0, 0]).
* Inertia tensors that are not positive semi-definite are an error on the links the chain
  moves and a :class:`URDFWarning` elsewhere (a fixed base: those links add nothing to the
  dynamics).  A mimic joint in the chain is refused; one outside the chain that follows a
  chain joint is locked at 0, with a warning.
* A link without ``<inertial>`` has zero mass (as in adam and Pinocchio), which is fine
  for frames such as ``world`` or ``tool0``; if the joints' loads leave M(q) singular,
  :func:`load` says which joint moves no inertia.

Errors in the file or in the choice of chain raise :class:`URDFError` naming the offending
link or joint.
"""
from __future__ import annotations

import math
import pathlib
import re
import warnings
import xml.etree.ElementTree as ET
from typing import Optional, Sequence, Union

import casadi as ca
import numpy as np

from . import aba, rnea, urdf_checks
from .robot import RobotModel, with_joint_terms

#: Gravity in the root frame of the URDF, as Pinocchio's default.
GRAVITY = (0.0, 0.0, -9.81)

_MOVABLE = ("revolute", "continuous", "prismatic", "floating", "planar")
_SUPPORTED = ("revolute", "continuous")
_JOINT_TYPES = _MOVABLE + ("fixed",)


class URDFError(ValueError):
    """The URDF cannot be read, or the chosen chain cannot be modelled."""


class URDFWarning(UserWarning):
    """Something of the URDF the model leaves out (named in the message)."""


class _Joint:
    __slots__ = ("name", "type", "parent", "child", "lower", "upper", "effort", "velocity",
                 "element", "damping", "friction")

    def __init__(self, element: ET.Element):
        self.element = element
        self.name = element.get("name")
        self.type = element.get("type")
        if not self.name:
            raise URDFError("a <joint> has no name")
        if self.type not in _JOINT_TYPES:
            raise URDFError(f"joint {self.name!r} has unknown type {self.type!r}")
        self.parent = _link_attr(element, "parent", self.name)
        self.child = _link_attr(element, "child", self.name)
        limit = element.find("limit")
        get = (lambda key: _float(limit, key, f"joint {self.name!r} <limit>")) \
            if limit is not None else (lambda key: None)
        self.lower, self.upper = get("lower"), get("upper")
        self.effort, self.velocity = get("effort"), get("velocity")
        dynamics = element.find("dynamics")
        where = f"joint {self.name!r} <dynamics>"
        self.damping = _float(dynamics, "damping", where) or 0.0
        self.friction = _float(dynamics, "friction", where) or 0.0
        for key in ("damping", "friction"):
            value = getattr(self, key)
            if not (math.isfinite(value) and value >= 0.0):
                raise URDFError(f"{where}: {key}={value!r} must be finite and >= 0")
        if self.type == "continuous":
            self.lower, self.upper = -math.inf, math.inf
        elif self.type == "revolute":
            if (self.lower is None and self.upper is None) or (
                    self.lower is not None and self.lower == self.upper):
                # No range (URDF's default is lower = upper = 0, which Pinocchio reads as
                # such): a revolute joint that cannot move is no joint to control, so the
                # model takes it as unlimited, like a continuous joint.
                self.lower, self.upper = -math.inf, math.inf
            if self.lower is None:
                self.lower = -math.inf
            if self.upper is None:
                self.upper = math.inf
            if self.lower > self.upper:
                raise URDFError(f"joint {self.name!r}: lower limit {self.lower} > upper "
                                f"limit {self.upper}")


def _link_attr(element: ET.Element, tag: str, joint: str) -> str:
    sub = element.find(tag)
    if sub is None or not sub.get("link"):
        raise URDFError(f"joint {joint!r} has no <{tag} link=...>")
    return sub.get("link")


def _float(element: Optional[ET.Element], key: str, where: str) -> Optional[float]:
    if element is None or element.get(key) is None:
        return None
    try:
        value = float(element.get(key))
    except ValueError:
        raise URDFError(f"{where}: {key}={element.get(key)!r} is not a number") from None
    if math.isnan(value):
        raise URDFError(f"{where}: {key} is NaN")
    return value


def _check_inertial(link: ET.Element, name: str) -> Optional[str]:
    """Negative mass or a malformed <inertial> is an error; an inertia tensor that is not
    positive semi-definite is returned as a message (an error only if the chain moves the
    link, see :func:`load`), else None."""
    inertial = link.find("inertial")
    if inertial is None:
        return
    mass = _float(inertial.find("mass"), "value", f"link {name!r} <mass>")
    if mass is None:
        raise URDFError(f"link {name!r}: <inertial> has no <mass value=...>")
    if not (mass >= 0.0 and math.isfinite(mass)):
        raise URDFError(f"link {name!r} has mass {mass}: it must be finite and >= 0")
    el = inertial.find("inertia")
    if el is None:
        if mass > 0:
            raise URDFError(f"link {name!r}: <inertial> has a mass but no <inertia>")
        return
    v = {k: _float(el, k, f"link {name!r} <inertia>") or 0.0
         for k in _INERTIA_KEYS}
    tensor = np.array([[v["ixx"], v["ixy"], v["ixz"]],
                       [v["ixy"], v["iyy"], v["iyz"]],
                       [v["ixz"], v["iyz"], v["izz"]]])
    if not np.all(np.isfinite(tensor)):
        raise URDFError(f"link {name!r}: inertia is not finite")
    eig = np.linalg.eigvalsh(tensor)
    if eig[0] < -1e-12 * max(1.0, abs(eig[-1])):
        return (f"link {name!r}: inertia tensor is not positive semi-definite "
                f"(eigenvalues {eig.tolist()})")
    return None


_INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def _rpy_matrix(rpy) -> np.ndarray:
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                              math.cos(y), math.sin(y))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _axis_inertia(link: ET.Element, axis) -> float:
    """The inertia (kg m^2) of ``link``'s own inertial about the axis ``axis`` through its
    frame's origin (its joint): a lower bound of that joint's M_ii(q) (the links beyond
    only add to it)."""
    inertial = link.find("inertial")
    if inertial is None or inertial.find("mass") is None:
        return 0.0
    origin = inertial.find("origin")
    xyz = [float(v) for v in (origin.get("xyz", "0 0 0") if origin is not None
                              else "0 0 0").split()]
    rpy = [float(v) for v in (origin.get("rpy", "0 0 0") if origin is not None
                              else "0 0 0").split()]
    mass = float(inertial.find("mass").get("value", "0"))
    el = inertial.find("inertia")
    get = (lambda k: float(el.get(k, "0"))) if el is not None else (lambda k: 0.0)
    inertia = np.array([[get("ixx"), get("ixy"), get("ixz")],
                        [get("ixy"), get("iyy"), get("iyz")],
                        [get("ixz"), get("iyz"), get("izz")]])
    a = np.asarray(axis, float)
    a = a / np.linalg.norm(a)
    rot = _rpy_matrix(rpy)
    c = np.asarray(xyz, float)
    return float(a @ rot @ inertia @ rot.T @ a + mass * (c @ c - (a @ c) ** 2))


def _default_origin(element: ET.Element) -> None:
    """Give ``element`` an explicit ``<origin xyz rpy>`` (URDF's default is the identity)."""
    origin = element.find("origin")
    if origin is None:
        origin = ET.SubElement(element, "origin")
    for key in ("xyz", "rpy"):
        if origin.get(key) is None:
            origin.set(key, "0 0 0")


def _read(urdf: Union[str, bytes, pathlib.Path]) -> tuple[ET.Element, str]:
    """(root element, source description) of a path or of URDF XML text."""
    if isinstance(urdf, bytes):
        text, source = urdf, "URDF text"
    elif isinstance(urdf, str) and urdf.lstrip().startswith("<"):
        text, source = urdf, "URDF text"
    elif isinstance(urdf, (str, pathlib.Path)):
        p = pathlib.Path(urdf)
        try:
            text = p.read_bytes()
        except OSError as exc:
            raise URDFError(f"cannot read URDF file {str(p)!r}: {exc.strerror or exc}") from None
        source = str(p)
    else:
        raise URDFError(f"urdf must be a path or URDF XML text, got {type(urdf).__name__}")
    urdf_checks.check_size(text, source, URDFError)
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise URDFError(f"malformed URDF XML ({source}): {exc}") from None
    if root.tag != "robot":
        raise URDFError(f"not a URDF ({source}): the root element is <{root.tag}>, "
                        "not <robot>")
    return root, source


def _attach_payload(tree: ET.Element, link: str, payload, taken: set) -> None:
    """Add a point mass on ``link``: a massless-inertia link with the mass at the offset,
    joined to ``link`` by a fixed joint."""
    try:
        mass, offset = payload
        mass = float(mass)
        offset = [float(v) for v in offset]
    except (TypeError, ValueError):
        raise URDFError(f"payload must be (mass, (x, y, z)), got {payload!r}") from None
    if not (math.isfinite(mass) and mass > 0) or len(offset) != 3 \
            or not all(math.isfinite(v) for v in offset):
        raise URDFError(f"payload mass must be > 0 (kg) and its offset three finite numbers "
                        f"(m), got {payload!r}")
    pname = "foptsmc_payload"
    while pname in taken:
        pname += "_"
    el = ET.SubElement(tree, "link", {"name": pname})
    inertial = ET.SubElement(el, "inertial")
    ET.SubElement(inertial, "origin", {"xyz": " ".join(repr(v) for v in offset),
                                       "rpy": "0 0 0"})
    ET.SubElement(inertial, "mass", {"value": repr(mass)})
    ET.SubElement(inertial, "inertia", {k: "0" for k in _INERTIA_KEYS})
    joint = ET.SubElement(tree, "joint", {"name": pname + "_joint", "type": "fixed"})
    ET.SubElement(joint, "parent", {"link": link})
    ET.SubElement(joint, "child", {"link": pname})
    ET.SubElement(joint, "origin", {"xyz": "0 0 0", "rpy": "0 0 0"})


#: A constant rotation entry this close to 0 or +-1 is taken as exactly that.
RIGHT_ANGLE_SNAP = 1e-15


def _exact_right_angles(kin_dyn) -> None:
    """Make the constant rotations of joint and inertial origins exact where they are right
    angles.  URDF files write a right angle as the double nearest pi/2, whose cosine is
    6.1e-17, not 0: carried through adam's spatial algebra, every such entry is a nonzero
    coefficient the generated code multiplies by (the Panda's frames are all +-pi/2 about
    x).  Entries within :data:`RIGHT_ANGLE_SNAP` of 0, 1 or -1 become exactly that: the
    model moves by ~1e-16 relative (rounding level; checked against Pinocchio, which keeps
    the 6.1e-17, in tests/test_urdf.py) and the Panda's M and h need 36 % fewer operations,
    its inverse dynamics 20 % fewer.  Done on this instance's math object only (all of
    adam's joints and links share it), before the tree's spatial inertias are computed
    again with it."""
    math = kin_dyn.rbdalgos.math
    base = type(math)

    class _RightAngleMath(base):
        def R_from_RPY(self, rpy):
            rot = super().R_from_RPY(rpy)
            value = rot.array
            if isinstance(value, ca.SX) and not value.is_constant():
                return rot  # a rotation that depends on q: not a constant to snap
            entries = np.array(ca.DM(value), dtype=float)
            for exact in (0.0, 1.0, -1.0):
                entries[np.abs(entries - exact) < RIGHT_ANGLE_SNAP] = exact
            return self.factory.asarray(ca.SX(ca.DM(entries)))

    math.__class__ = _RightAngleMath
    kin_dyn.rbdalgos._prepare_tree_cache()


def _sanitise(name: str) -> str:
    ident = re.sub(r"[^a-z0-9_]+", "_", name.lower()).strip("_")
    ident = re.sub(r"_+", "_", ident)
    if not ident:
        ident = "robot"
    if not ident[0].isalpha():
        ident = "r_" + ident
    return ident[:40].rstrip("_")


def load(urdf: Union[str, bytes, pathlib.Path], joints: Optional[Sequence[str]] = None,
         root: Optional[str] = None, tip: Optional[str] = None,
         name: Optional[str] = None,
         home: Optional[Sequence[float]] = None,
         payload: Optional[tuple[float, Sequence[float]]] = None,
         armature=None, damping=None, friction=None,
         gravcomp: Optional[dict] = None, friction_velocity="auto") -> RobotModel:
    """The fixed-base dynamics of a serial chain of a URDF, as a :class:`RobotModel`.

    Parameters
    ----------
    urdf:
        A path (``str`` or :class:`pathlib.Path`) or the URDF XML text (``str`` starting
        with ``<``, or ``bytes``).
    joints:
        The chain's joint names, **in root-to-tip order** (the order of q).  They must lie
        on one path from the tree's root; movable joints between or beyond them are locked
        at 0.
    root, tip:
        Alternatively, links: the chain is every movable joint on the path from ``root``
        (default: the tree's root) to ``tip``.  Not together with ``joints``.
    name:
        The model's name (a lower-case C identifier); default: the ``<robot name>``,
        sanitised.
    home:
        Optional home pose, inside the position limits.
    payload:
        Optional ``(mass, (x, y, z))``: a point mass (kg) rigidly attached to the link the
        chain's last joint moves, at (x, y, z) in that link's frame (m) -- a fixed link
        added to the tree before adam computes the dynamics, so M, h and G include it
        exactly.  For a plant that differs from the controller's model.
    armature, damping, friction:
        Joint terms (kg m^2, N m s/rad, N m): a number for every joint or one per joint,
        replacing the file's (``<dynamics damping friction>``; armature: 0).  None: the
        file's.

    Without ``joints``, ``root`` or ``tip``, the chain is all movable joints of the file,
    which must form one serial chain.  Raises :class:`URDFError` on any problem.
    """
    tree, source = _read(urdf)
    urdf_checks.check_counts(tree, URDFError)
    urdf_checks.check_numbers(tree, URDFError)

    # -- links and joints --------------------------------------------------------------
    links: dict[str, ET.Element] = {}
    for el in tree.findall("link"):
        lname = el.get("name")
        if not lname:
            raise URDFError("a <link> has no name")
        if lname in links:
            raise URDFError(f"link {lname!r} is defined twice")
        links[lname] = el
    if not links:
        raise URDFError(f"URDF has no <link> ({source})")
    jlist = [_Joint(el) for el in tree.findall("joint")]
    jmap: dict[str, _Joint] = {}
    parent_of: dict[str, _Joint] = {}  # child link -> joint above it
    for j in jlist:
        if j.name in jmap:
            raise URDFError(f"joint {j.name!r} is defined twice")
        jmap[j.name] = j
        for role, lname in (("parent", j.parent), ("child", j.child)):
            if lname not in links:
                raise URDFError(f"joint {j.name!r}: {role} link {lname!r} is not defined")
        if j.child in parent_of:
            raise URDFError(f"link {j.child!r} has two parents: joints "
                            f"{parent_of[j.child].name!r} and {j.name!r}")
        parent_of[j.child] = j

    roots = [l for l in links if l not in parent_of]
    if not roots:
        raise URDFError("the joints form a loop: no link is without a parent")
    if len(roots) > 1:
        raise URDFError(f"the URDF has several root links {roots}: it must be one tree")
    base = roots[0]
    children: dict[str, list[_Joint]] = {l: [] for l in links}
    for j in jlist:
        children[j.parent].append(j)
    depth = {base: 0}
    stack = [base]
    while stack:
        lname = stack.pop()
        for j in children[lname]:
            depth[j.child] = depth[lname] + 1
            stack.append(j.child)
    unreached = [l for l in links if l not in depth]
    if unreached:
        raise URDFError(f"links {unreached} are not connected to the root {base!r}: "
                        "the joints form a loop")
    bad_inertia = {}
    for lname, el in links.items():
        problem = _check_inertial(el, lname)
        if problem:
            bad_inertia[lname] = problem

    def path_joints(link: str, stop: str) -> list[_Joint]:
        """Joints from ``stop`` (an ancestor) down to ``link``, root first."""
        out = []
        while link != stop:
            if link not in parent_of:
                return None
            j = parent_of[link]
            out.append(j)
            link = j.parent
        return out[::-1]

    def check_type(j: _Joint) -> None:
        if j.type == "fixed":
            raise URDFError(f"joint {j.name!r} is fixed: it cannot be a joint of the chain")
        if j.type not in _SUPPORTED:
            raise URDFError(f"joint {j.name!r} is {j.type}: only revolute and continuous "
                            "joints are supported in the chain; choose a chain without it "
                            "with joints= or tip= (command line: --joints, --tip)")

    # -- the chain ---------------------------------------------------------------------
    if joints is not None:
        if root is not None or tip is not None:
            raise URDFError("give either joints or root/tip, not both")
        if isinstance(joints, str):
            joints = [joints]
        chain = []
        for jn in joints:
            if jn not in jmap:
                raise URDFError(f"joint {jn!r} is not in the URDF")
            if jmap[jn] in chain:
                raise URDFError(f"joint {jn!r} is listed twice")
            check_type(jmap[jn])
            chain.append(jmap[jn])
        if not chain:
            raise URDFError("joints is empty")
        for a, b in zip(chain, chain[1:]):
            if path_joints(b.parent, a.child) is None:
                if path_joints(a.parent, b.child) is not None:
                    raise URDFError(f"joints must be listed root to tip: {b.name!r} comes "
                                    f"before {a.name!r} in the tree")
                raise URDFError(f"joints {a.name!r} and {b.name!r} are not one serial "
                                "chain (they are on different branches of the tree)")
    elif root is not None or tip is not None:
        start = base if root is None else root
        for role, lname in (("root", start), ("tip", tip)):
            if lname is not None and lname not in links:
                raise URDFError(f"{role} link {lname!r} is not in the URDF")
        if tip is None:
            raise URDFError("give the tip link as well as the root link")
        on_path = path_joints(tip, start)
        if on_path is None:
            raise URDFError(f"tip link {tip!r} is not below root link {start!r}")
        chain = [j for j in on_path if j.type != "fixed"]
        for j in chain:
            check_type(j)
        if not chain:
            raise URDFError(f"there is no movable joint between {start!r} and {tip!r}")
    else:
        chain = sorted((j for j in jlist if j.type != "fixed"), key=lambda j: depth[j.child])
        if not chain:
            raise URDFError("the URDF has no movable joint")
        for a, b in zip(chain, chain[1:]):
            if path_joints(b.parent, a.child) is None:
                raise URDFError(f"the movable joints are not one serial chain ({a.name!r} "
                                f"and {b.name!r} are on different branches): choose the chain with "
                                "joints= or root=/tip= (command line: --joints, --root/--tip)")
        for j in chain:
            check_type(j)

    # -- what the chain moves: inertia problems there are errors, elsewhere warnings ----
    in_chain = {j.name for j in chain}
    carried = set()
    stack = [j.child for j in chain]
    while stack:
        lname = stack.pop()
        if lname not in carried:
            carried.add(lname)
            stack.extend(j.child for j in children[lname])
    for lname, problem in bad_inertia.items():
        if lname in carried:
            raise URDFError(problem)
        # A fixed base: links no chain joint moves add nothing to M(q) or h(q, qd).
        warnings.warn(f"URDF: {problem}; ignored: no joint of the chain moves it",
                      URDFWarning, stacklevel=3)
        inertial = links[lname].find("inertial")
        links[lname].remove(inertial)
    for j in chain:
        mimic = j.element.find("mimic")
        if mimic is not None:
            raise URDFError(f"joint {j.name!r} mimics joint {mimic.get('joint')!r}: a mimic "
                            "joint moves with its leader and cannot be an independent joint of "
                            "the chain; choose a chain without it (joints=, tip=; command "
                            "line: --joints, --tip)")
    for j in jlist:
        mimic = j.element.find("mimic")
        if j.name not in in_chain and j.type != "fixed" and mimic is not None \
                and mimic.get("joint") in in_chain and j.child in carried:
            warnings.warn(f"URDF: joint {j.name!r} mimics chain joint {mimic.get('joint')!r} "
                          "but is not in the chain: the model locks it at 0 (its motion with "
                          "the leader is not modelled)", URDFWarning, stacklevel=3)

    # -- cleaned URDF for adam: other movable joints fixed at 0, no geometry ---------------
    for j in jlist:
        if j.type != "fixed" and j.name not in in_chain:
            j.element.set("type", "fixed")
            for tag in ("mimic", "limit", "axis"):
                for sub in j.element.findall(tag):
                    j.element.remove(sub)
    # keep only what the dynamics need (urdf_parser_py warns about non-standard extras)
    for el in links.values():
        for sub in list(el):
            if sub.tag != "inertial":
                el.remove(sub)
        inertial = el.find("inertial")
        if inertial is not None:
            _default_origin(inertial)
            if inertial.find("inertia") is None:
                ET.SubElement(inertial, "inertia", {k: "0" for k in _INERTIA_KEYS})
    for j in jlist:
        for sub in list(j.element):
            if sub.tag not in ("parent", "child", "origin", "axis", "limit"):
                j.element.remove(sub)
        # URDF defaults that urdf_parser_py leaves as None and adam then trips over
        _default_origin(j.element)
        if j.name in in_chain and j.element.find("axis") is None:
            ET.SubElement(j.element, "axis", {"xyz": "1 0 0"})
        elif j.name in in_chain:
            try:
                axis = [float(v) for v in j.element.find("axis").get("xyz", "1 0 0").split()]
            except ValueError:
                axis = []
            if len(axis) != 3 or not all(math.isfinite(v) for v in axis) \
                    or math.hypot(*axis) == 0.0:
                raise URDFError(f"joint {j.name!r} has an invalid axis "
                                f"{j.element.find('axis').get('xyz')!r}: need three numbers, "
                                "not all zero")
            length = math.sqrt(sum(v * v for v in axis))
            if length != 1.0:  # a unit axis, as Pinocchio reads it (adam takes it as given)
                j.element.find("axis").set("xyz", " ".join(repr(v / length) for v in axis))
    for el in list(tree):
        if el.tag not in ("link", "joint"):
            tree.remove(el)
    if payload is not None:
        _attach_payload(tree, chain[-1].child, payload, set(links))
    clean = ET.tostring(tree, encoding="unicode")
    clean_gc = None
    if gravcomp:
        unknown = sorted(set(gravcomp) - set(links))
        if unknown:
            raise URDFError(f"gravcomp names links that are not in the URDF: {unknown}")
        for lname, c in gravcomp.items():
            if not (isinstance(c, (int, float)) and math.isfinite(c)):
                raise URDFError(f"gravcomp of link {lname!r} is {c!r}: it must be finite")
        gc_tree = ET.fromstring(clean)
        for el in gc_tree.findall("link"):
            inertial = el.find("inertial")
            c = float(gravcomp.get(el.get("name"), 0.0))
            if inertial is None:
                continue
            if c == 0.0 or el.get("name") not in links:  # the payload: no gravcomp
                el.remove(inertial)
                continue
            mass = inertial.find("mass")
            mass.set("value", repr(float(mass.get("value")) * c))
            inertia = inertial.find("inertia")
            for k in _INERTIA_KEYS:
                inertia.set(k, repr(float(inertia.get(k, "0")) * c))
        clean_gc = ET.tostring(gc_tree, encoding="unicode")

    names = [j.name for j in chain]
    n = len(names)
    floor = tuple(_axis_inertia(links[j.child],
                                [float(v) for v in j.element.find("axis").get("xyz").split()])
                  for j in chain)
    try:
        import adam.casadi
        kd = adam.casadi.KinDynComputations(clean, names,
                                            gravity=np.array([*GRAVITY, 0.0, 0.0, 0.0]))
        _exact_right_angles(kd)
        q, qd = ca.SX.sym("q", n), ca.SX.sym("qd", n)
        H = ca.SX.eye(4)
        m_expr = kd.mass_matrix(H, q)[6:, 6:]
        h_expr = kd.bias_force(H, q, ca.SX.zeros(6), qd)[6:]
        g_expr = kd.gravity_term(H, q)[6:]
        qdd = ca.SX.sym("qdd", n)
        id_expr = rnea.inverse_dynamics(kd, kd.g, q, qd, qdd)
        tau_sym = ca.SX.sym("tau", n)
        fd_expr = aba.forward_dynamics(kd, kd.g, q, qd, tau_sym)
        gc_expr = None
        if clean_gc is not None:
            kd_gc = adam.casadi.KinDynComputations(
                clean_gc, names, gravity=np.array([*GRAVITY, 0.0, 0.0, 0.0]))
            _exact_right_angles(kd_gc)
            gc_expr = kd_gc.gravity_term(H, q)[6:]
    except URDFError:
        raise
    except Exception as exc:  # adam / urdf_parser_py: report, don't dump their internals
        raise URDFError(f"adam-robotics could not build the dynamics of {source}: "
                        f"{type(exc).__name__}: {exc}") from exc
    f_mass = ca.Function("urdf_M", [q], [m_expr])
    f_bias = ca.Function("urdf_h", [q, qd], [h_expr])
    f_grav = ca.Function("urdf_G", [q], [g_expr])
    f_id = ca.Function("urdf_ID", [q, qd, qdd], [id_expr])
    f_fd = ca.Function("urdf_FD", [q, qd, tau_sym], [fd_expr])
    f_gc = None if gc_expr is None else ca.Function("urdf_Gc", [q], [gc_expr])

    # -- M must be positive definite: a joint that moves no inertia makes it singular ----
    lower = tuple(float(j.lower) for j in chain)
    upper = tuple(float(j.upper) for j in chain)
    rng = np.random.default_rng(0)
    q0 = np.array([rng.uniform(max(lo, -math.pi), min(hi, math.pi)) if lo < hi else lo
                   for lo, hi in zip(lower, upper)])
    m0 = np.array(f_mass(q0))
    eig, vec = np.linalg.eigh(m0)
    if not (np.all(np.isfinite(m0)) and eig[0] > 1e-10 * max(eig[-1], 1e-300)):
        diag = np.diag(m0)
        idle = [names[i] for i in range(n) if diag[i] <= 1e-10 * max(diag.max(), 1e-300)]
        culprit = idle[0] if idle else names[int(np.argmax(np.abs(vec[:, 0])))]
        raise URDFError(f"the mass matrix is singular: joint {culprit!r} moves no mass or "
                        "inertia (check the <inertial> of the links it carries)")

    if name is None:
        name = _sanitise(tree.get("name") or "robot")
    efforts = [j.effort for j in chain]
    velocities = [j.velocity for j in chain]
    if home is not None:
        home = tuple(float(v) for v in home)
        if len(home) != n:
            raise URDFError(f"home has {len(home)} values for {n} joints")
        for jn, v, lo, hi in zip(names, home, lower, upper):
            if not lo <= v <= hi:
                raise URDFError(f"home {v} of joint {jn!r} is outside [{lo}, {hi}]")
    def forward_dynamics(q, qd, tau, armature=None):
        """qdd of the rigid arm (symbolic/aba.py); with ``armature`` on M's diagonal."""
        if f_gc is not None:  # the passive gravcomp force acts with the joint torque
            tau = tau + f_gc(q)
        if armature is None or not any(a != 0.0 for a in armature):
            return f_fd(q, qd, tau)
        return aba.forward_dynamics(kd, kd.g, q, qd, tau, armature=armature)

    if f_gc is None:
        bias_terms = lambda q, qd: (f_bias(q, qd),)  # noqa: E731
        gravity = lambda q: f_grav(q)  # noqa: E731
        inverse = lambda q, qd, a: f_id(q, qd, a)  # noqa: E731
    else:
        bias_terms = lambda q, qd: (f_bias(q, qd), -f_gc(q))  # noqa: E731
        gravity = lambda q: f_grav(q) - f_gc(q)  # noqa: E731
        inverse = lambda q, qd, a: f_id(q, qd, a) - f_gc(q)  # noqa: E731

    try:
        rigid = RobotModel(
            name=name, n=n, joint_names=tuple(names),
            mass=lambda q: f_mass(q),
            bias_terms=bias_terms,
            gravity=gravity,
            recursive_inverse_dynamics=inverse,
            forward_dynamics=forward_dynamics,
            torque_limit=(tuple(efforts) if all(e is not None and e > 0 for e in efforts)
                          else None),
            position_lower=lower, position_upper=upper,
            velocity_limit=(tuple(velocities) if all(v is not None and v > 0
                                                     for v in velocities) else None),
            home=home,
            source=source,
            inertia_floor=floor,
        )
        file_terms = {"damping": tuple(j.damping for j in chain),
                      "friction": tuple(j.friction for j in chain)}
        return with_joint_terms(
            rigid, armature=armature,
            damping=file_terms["damping"] if damping is None else damping,
            friction=file_terms["friction"] if friction is None else friction,
            friction_velocity=friction_velocity)
    except ValueError as exc:
        raise URDFError(str(exc)) from None


__all__ = ["GRAVITY", "URDFError", "URDFWarning", "load"]
