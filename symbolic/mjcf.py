"""A :class:`~symbolic.robot.RobotModel` from an MJCF (MuJoCo's XML), as MuJoCo compiles it.

MJCF is a rich format (defaults classes, includes, inertias from geoms, ``fullinertia``,
``euler``/``axisangle``/``quat`` frames, compiler options): rather than interpret it a second
time, :func:`to_urdf` lets MuJoCo (the ``mujoco`` package, optional extra ``mujoco``)
compile the file and reads the compiled ``mjModel``: each body's frame in its parent's
(``body_pos``, ``body_quat``), its mass, centre of mass and principal inertia
(``body_mass``, ``body_ipos``, ``body_iquat``, ``body_inertia``), each joint's position and
axis in its body's frame (``jnt_pos``, ``jnt_axis``), range and actuator force range, and
the joint terms per degree of freedom (``dof_armature``, ``dof_damping``,
``dof_frictionloss``).  From these it writes an equivalent URDF (numbers as exact decimal
doubles), which :func:`symbolic.urdf.load` turns into the model, with the same checks and
the same Newton-Euler torque as any URDF arm.  Verified against MuJoCo's own ``mj_fullM``
and ``qfrc_bias`` (tests/test_mjcf.py).

Frames: a URDF link's frame sits at its joint, a MuJoCo body's at the body origin with the
joint at ``jnt_pos`` in it; the URDF frame of body i is the body frame moved to the joint
(same orientation), so the joint origin is ``body_pos_i - jnt_pos_parent + R_i jnt_pos_i``
in the parent's URDF frame, and the centre of mass ``body_ipos_i - jnt_pos_i``.

Joint terms: armature and damping are MuJoCo's exactly (armature on M's diagonal, as in
``mj_fullM``; damping a passive force, ``qfrc_passive``).  ``frictionloss`` becomes the
model's smooth Coulomb friction f tanh(qd / v_s) (:mod:`symbolic.robot`); MuJoCo applies it
as a stick-slip-aware constraint force, so the two agree only away from rest.

What the file holds beside the bodies is read by :mod:`symbolic.mjcf_file`, the same module
the MuJoCo plant reads: effort limits from the joint's ``actuatorfrcrange`` and the
actuators' ``forcerange`` x gear (the tighter wins), ``gravcomp`` (modelled exactly: a
passive force in M's companion h, the inverse and the forward dynamics), joints outside the
chain welded at their reference position (as the plant welds them), and what is refused
(free joints, springs, reference angles, tendons or equality constraints on the chain,
other gravity, NaN in the file), each naming the element and the remedy.
"""
from __future__ import annotations

import math
import pathlib
import xml.etree.ElementTree as ET
from typing import Optional, Sequence, Union

import numpy as np

from . import urdf as _urdf
from .mjcf_file import MJCFError, compile_model, mujoco_module, read_arm
from .robot import RobotModel


def _mujoco():
    return mujoco_module()


def _rot(quat) -> np.ndarray:
    w, x, y, z = (float(v) for v in quat)
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / norm, x / norm, y / norm, z / norm
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def _rpy(rot: np.ndarray) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation matrix."""
    s = -rot[2, 0]
    if abs(s) >= 1.0 - 1e-12:  # pitch +-pi/2: roll and yaw share one axis; put it in yaw
        pitch = math.copysign(math.pi / 2, s)
        return 0.0, pitch, math.atan2(-rot[0, 1], rot[1, 1])
    return (math.atan2(rot[2, 1], rot[2, 2]), math.asin(max(-1.0, min(1.0, s))),
            math.atan2(rot[1, 0], rot[0, 0]))


def _text(values) -> str:
    return " ".join(repr(float(v)) for v in values)


def _name(model, kind, index: int, fallback: str) -> str:
    mujoco = _mujoco()
    value = mujoco.mj_id2name(model, kind, index)
    return value if value else fallback


def to_urdf(mjcf, joints: Optional[Sequence[str]] = None) -> dict:
    """The arm of an MJCF as URDF text and what the URDF cannot say.

    Returns a dict: ``urdf`` (the text), ``joints`` (the chain, root to tip: ``joints`` if
    given, else every hinge joint of the file), ``armature``, ``damping``, ``friction``
    (per chain joint, from ``dof_armature``, ``dof_damping``, ``dof_frictionloss``),
    ``home`` (the chain's angles in a keyframe named ``home``, or None), ``name`` (the
    ``<mujoco model>``), ``timestep`` and ``integrator`` (the file's options),
    ``gravcomp`` (body -> fraction, the URDF's links of the same names) and ``arm`` (the
    :class:`~symbolic.mjcf_file.ArmFile`: welded joints, actuators, where each effort limit
    came from)."""
    mujoco = _mujoco()
    m, arm = read_arm(mjcf, joints)
    body_t, joint_t = mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_JOINT
    bodies = [_name(m, body_t, i, f"body_{i}") for i in range(m.nbody)]
    if len(set(bodies)) != len(bodies):
        raise MJCFError("two bodies have the same name")
    hinge, slide = int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)
    joint_names = [_name(m, joint_t, j, f"joint_{j}") for j in range(m.njnt)]
    joint_of_body = {int(m.jnt_bodyid[j]): j for j in range(m.njnt)}
    chain = list(arm.chain)
    index = {jn: j for j, jn in enumerate(joint_names)}
    limit_of = dict(zip(arm.chain, arm.limits))

    robot = ET.Element("robot", {"name": _model_name(mjcf) or "mjcf"})
    offset = {0: np.zeros(3)}  # the joint's position in its body's frame (URDF frame origin)
    for b in range(m.nbody):
        j = joint_of_body.get(b)
        offset[b] = np.array(m.jnt_pos[j], float) if j is not None else np.zeros(3)
        link = ET.SubElement(robot, "link", {"name": bodies[b]})
        mass = float(m.body_mass[b])
        if b == 0 or mass == 0.0:
            continue
        inertial = ET.SubElement(link, "inertial")
        ET.SubElement(inertial, "origin", {
            "xyz": _text(np.array(m.body_ipos[b], float) - offset[b]),
            "rpy": _text(_rpy(_rot(m.body_iquat[b])))})
        ET.SubElement(inertial, "mass", {"value": repr(mass)})
        inertia = [float(v) for v in m.body_inertia[b]]
        ET.SubElement(inertial, "inertia", {
            "ixx": repr(inertia[0]), "iyy": repr(inertia[1]), "izz": repr(inertia[2]),
            "ixy": "0", "ixz": "0", "iyz": "0"})
    taken = set(joint_names)
    for b in range(1, m.nbody):
        p = int(m.body_parentid[b])
        rot = _rot(m.body_quat[b])
        xyz = np.array(m.body_pos[b], float) - offset[p] + rot @ offset[b]
        j = joint_of_body.get(b)
        if j is None:
            jname = f"{bodies[b]}_weld"
            while jname in taken:
                jname += "_"
            taken.add(jname)
            jtype = "fixed"
        else:
            jname = joint_names[j]
            kind = int(m.jnt_type[j])
            if kind == hinge:
                jtype = "revolute" if m.jnt_limited[j] else "continuous"
            elif kind == slide:
                jtype = "prismatic"
            else:  # ball: no URDF equivalent; locked like any joint outside the chain
                jtype = "floating"
        el = ET.SubElement(robot, "joint", {"name": jname, "type": jtype})
        ET.SubElement(el, "parent", {"link": bodies[p]})
        ET.SubElement(el, "child", {"link": bodies[b]})
        ET.SubElement(el, "origin", {"xyz": _text(xyz), "rpy": _text(_rpy(rot))})
        if j is not None and jtype in ("revolute", "continuous", "prismatic"):
            ET.SubElement(el, "axis", {"xyz": _text(m.jnt_axis[j])})
            limit = {"effort": "0", "velocity": "0"}  # URDF needs both; 0: not given
            if jtype != "continuous":
                limit.update(lower=repr(float(m.jnt_range[j][0])),
                             upper=repr(float(m.jnt_range[j][1])))
            if limit_of.get(jname) is not None:  # the tighter of joint and actuators
                limit["effort"] = repr(float(limit_of[jname]))
            ET.SubElement(el, "limit", limit)
    dofs = [int(m.jnt_dofadr[index[jn]]) for jn in chain]
    home = None
    for k in range(m.nkey):
        if _name(m, mujoco.mjtObj.mjOBJ_KEY, k, "") == "home":
            home = tuple(float(m.key_qpos[k][m.jnt_qposadr[index[jn]]]) for jn in chain)
    return {
        "urdf": ET.tostring(robot, encoding="unicode"),
        "joints": tuple(chain),
        "armature": tuple(float(m.dof_armature[d]) for d in dofs),
        "damping": tuple(float(m.dof_damping[d]) for d in dofs),
        "friction": tuple(float(m.dof_frictionloss[d]) for d in dofs),
        "home": home,
        "name": _model_name(mjcf),
        "timestep": float(m.opt.timestep),
        "integrator": mujoco.mjtIntegrator(int(m.opt.integrator)).name,
        "gravcomp": dict(arm.gravcomp),
        "arm": arm,
    }


def _model_name(mjcf) -> Optional[str]:
    """The ``<mujoco model=...>`` attribute (top-level file only), or None."""
    try:
        if isinstance(mjcf, bytes) or (isinstance(mjcf, str) and mjcf.lstrip().startswith("<")):
            root = ET.fromstring(mjcf)
        else:
            root = ET.parse(str(mjcf)).getroot()
    except (ET.ParseError, OSError):
        return None
    return root.get("model")


def load(mjcf, joints: Optional[Sequence[str]] = None, name: Optional[str] = None,
         home: Optional[Sequence[float]] = None, armature=None, damping=None,
         friction=None) -> RobotModel:
    """The fixed-base dynamics of an MJCF's arm (see the module docstring) as a
    :class:`RobotModel`.  ``joints``: the chain's hinge joints, root to tip (default: every
    hinge joint); ``armature``, ``damping``, ``friction``: replace the file's joint terms
    (a number or one per joint); ``home``: default the keyframe ``home``, if any."""
    spec = to_urdf(mjcf, joints)
    try:
        return _urdf.load(spec["urdf"], joints=spec["joints"],
                          name=name or _urdf._sanitise(spec["name"] or "mjcf"),
                          home=spec["home"] if home is None else home,
                          armature=spec["armature"] if armature is None else armature,
                          damping=spec["damping"] if damping is None else damping,
                          friction=spec["friction"] if friction is None else friction,
                          gravcomp=spec["gravcomp"] or None)
    except _urdf.URDFError as exc:
        raise MJCFError(str(exc)) from None


__all__ = ["MJCFError", "compile_model", "load", "to_urdf"]
