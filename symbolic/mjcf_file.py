"""What a MuJoCo file says about its arm, read once for the model and for the plant.

:func:`read_arm` compiles an MJCF (or URDF) with MuJoCo and sorts what the file holds into
what the project's model and MuJoCo-as-the-plant do with it.  Both
:func:`symbolic.mjcf.to_urdf` (the controller's model, ``Robot.from_mjcf``) and
``foptsmc.MujocoPlant`` (the plant) read it from here, so the two treat every element the
same way:

* **The chain**: hinge joints, root to tip (default: the hinges of the arm's serial part,
  from the world to where the tree first branches into several jointed subtrees, e.g. a
  gripper's fingers).
* **Joints outside the chain** (a gripper's finger slides, any other joint): welded at
  their reference position (``qpos0``) in both -- the model locks them (a fixed URDF joint),
  the plant deletes them with ``MjSpec`` (the body then sits at its frame, the same pose).
  Actuators, tendons, equality constraints and sensors on welded joints go with them.
  :attr:`ArmFile.welded` names them; a run prints them.
* **Actuators on chain joints** (joint transmission only):

  - *motor*: fixed gain, no bias, no activation dynamics (``<motor>``, or a ``<general>``
    of that form): the plant drives it, ctrl = tau / (gear gain), so MuJoCo's own force
    and control ranges clamp the torque as the drive would;
  - *servo*: anything with a bias or dynamics (``<position>``, ``<velocity>``, a
    ``<general>`` with ``biastype="affine"``, ...): a servo at ctrl = 0 would add a hidden
    PD on top of the controller's torque, so the plant switches it off (deletes it) and
    applies the torque as ``qfrc_applied``; :attr:`ArmFile.servos_off` names them.
  - refused: another transmission (tendon, site, slider-crank) on a chain joint, two
    motors on one joint.

* **Effort limits** per chain joint, the tightest of: the joint's ``actuatorfrcrange``;
  each actuator's ``forcerange`` x |gear|; a motor's ``ctrlrange`` x |gain gear|.
  Asymmetric ranges give the smaller side.  :attr:`ArmFile.limit_source` says where each
  came from.
* **gravcomp** (per body, 0..1): a passive force cancelling that share of the body's
  weight (MuJoCo's ``qfrc_gravcomp``); the model holds it exactly (:mod:`symbolic.urdf`'s
  ``gravcomp``).  ``actuatorgravcomp`` (the same force routed through the actuator, inside
  its force range) is refused.
* **Refused** with the element and the remedy: a free joint, a body with more
  than one joint, a chain joint with a reference angle or a spring (``stiffness``,
  nonlinear damping or stiffness), a tendon or equality constraint coupling chain joints,
  gravity other than (0, 0, -9.81), a non-finite or non-positive timestep, and NaN or
  infinite numbers in the file's attributes (MuJoCo would turn NaN into 0 with only a
  warning on stderr).

This module needs MuJoCo and numpy only (no CasADi): the plant uses it without the
symbolic core's other dependencies.
"""
from __future__ import annotations

import dataclasses
import math
import pathlib
import re
import xml.etree.ElementTree as ET
from typing import Optional, Sequence, Union

import numpy as np

#: The gravity of the project's models (symbolic.urdf.GRAVITY).
GRAVITY = (0.0, 0.0, -9.81)

_NONFINITE = re.compile(r"(?<![A-Za-z_])[-+]?(nan|inf|infinity)(?![A-Za-z_])", re.IGNORECASE)
#: Attributes whose values are text, not numbers (never scanned for NaN / Inf).
_TEXT_ATTRIBUTES = {"name", "class", "childclass", "file", "model", "joint", "joint1",
                    "joint2", "body", "body1", "body2", "site", "tendon", "mesh", "material",
                    "texture", "actuator", "target", "objname", "objtype", "meshdir",
                    "texturedir", "assetdir", "prefix", "content_type", "plugin",
                    "instance", "key", "geom", "geom1", "geom2", "hfield", "camera",
                    "light", "reftype", "refname", "mode", "type", "builtin", "mark",
                    "gridlayout", "fileright", "fileleft", "fileup", "filedown",
                    "filefront", "fileback", "cranksite", "slidersite", "jointinparent",
                    "fitaxis"}


class MJCFError(ValueError):
    """The MJCF cannot be compiled, or its arm cannot be modelled."""


def mujoco_module():
    try:
        import mujoco
    except ImportError:
        raise MJCFError("reading an MJCF needs the mujoco package: "
                        "pip install 'foptsmc[mujoco]'") from None
    return mujoco


def _is_text(mjcf) -> bool:
    return isinstance(mjcf, bytes) or (isinstance(mjcf, str) and mjcf.lstrip().startswith("<"))


def check_numbers(mjcf) -> None:
    """MJCFError naming the element and attribute of a NaN or infinite number in the file
    (and the files it includes): MuJoCo would read NaN as 0 with only a warning."""
    seen: set = set()

    def scan(root: ET.Element, where: str, folder: Optional[pathlib.Path]) -> None:
        for el in root.iter():
            for attr, value in el.attrib.items():
                if attr in _TEXT_ATTRIBUTES:
                    continue
                if _NONFINITE.search(value):
                    label = el.get("name")
                    label = f"<{el.tag} name={label!r}>" if label else f"<{el.tag}>"
                    raise MJCFError(f"{where}: {label} {attr}={value!r} is not a finite "
                                    "number (MuJoCo would read NaN as 0): give a finite "
                                    "value")
            if el.tag == "include" and folder is not None and el.get("file"):
                sub = (folder / el.get("file")).resolve()
                if sub in seen or not sub.is_file():
                    continue  # MuJoCo reports a missing include itself
                seen.add(sub)
                try:
                    scan(ET.parse(str(sub)).getroot(), sub.name, sub.parent)
                except ET.ParseError:
                    continue  # MuJoCo's compiler names the parse error

    try:
        if _is_text(mjcf):
            text = mjcf.decode() if isinstance(mjcf, bytes) else mjcf
            scan(ET.fromstring(text), "the MJCF", None)
        else:
            path = pathlib.Path(mjcf)
            if path.is_file():  # compile_model checked the path first
                scan(ET.parse(str(path)).getroot(), path.name, path.resolve().parent)
    except ET.ParseError:
        return  # MuJoCo's compiler names the parse error


def compile_model(mjcf: Union[str, bytes, pathlib.Path]):
    """The compiled ``mujoco.MjModel`` of a path or of MJCF XML text (numbers checked
    first, :func:`check_numbers`)."""
    mujoco = mujoco_module()
    if not isinstance(mjcf, (str, bytes, pathlib.Path)):
        raise MJCFError(f"mjcf must be a path or MJCF XML text, got {type(mjcf).__name__}")
    if not _is_text(mjcf):
        try:
            found = pathlib.Path(mjcf).is_file()
        except (OSError, ValueError) as exc:  # a name beyond NAME_MAX, a NUL
            raise MJCFError(f"cannot read MJCF file {str(mjcf)[:200]!r}: "
                            f"{getattr(exc, 'strerror', None) or exc}") from None
        if not found:
            raise MJCFError(f"MJCF file {str(mjcf)[:200]!r} does not exist")
    check_numbers(mjcf)
    try:
        if isinstance(mjcf, bytes):
            return mujoco.MjModel.from_xml_string(mjcf.decode())
        if _is_text(mjcf):
            return mujoco.MjModel.from_xml_string(mjcf)
        return mujoco.MjModel.from_xml_path(str(mjcf))
    except Exception as exc:  # mujoco's compiler error names the element
        raise MJCFError(f"MuJoCo could not compile the MJCF: {str(exc).strip()}") from None


def name_of(model, kind, index: int, fallback: str) -> str:
    value = mujoco_module().mj_id2name(model, kind, index)
    return value if value else fallback


@dataclasses.dataclass(frozen=True)
class Actuator:
    """One actuator on a chain joint: ``kind`` "motor" or "servo", ``scale`` = gain x gear
    (joint torque per unit ctrl; motors), ``limit`` (N m at the joint, or None) and what
    set it."""
    name: str
    index: int
    joint: str
    kind: str
    scale: float
    limit: Optional[float]
    limit_source: Optional[str]


@dataclasses.dataclass(frozen=True)
class ArmFile:
    """The arm of a MuJoCo file as the project reads it (module docstring)."""
    chain: tuple[str, ...]
    joint_ids: tuple[int, ...]
    welded: tuple[str, ...]
    actuators: tuple[Actuator, ...]        # on chain joints
    dropped_actuators: tuple[str, ...]     # on welded joints (go with them)
    dropped_equalities: tuple[str, ...]    # inside one rigid link once welded
    torque_limit: Optional[tuple[float, ...]]   # None unless every chain joint has one
    limits: tuple[Optional[float], ...]
    limit_source: tuple[Optional[str], ...]
    gravcomp: dict                          # body name -> fraction (nonzero only)
    timestep: float
    integrator: str

    @property
    def motors(self) -> dict:
        """chain joint index -> its motor Actuator."""
        idx = {jn: i for i, jn in enumerate(self.chain)}
        return {idx[a.joint]: a for a in self.actuators if a.kind == "motor"}

    @property
    def servos_off(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.actuators if a.kind == "servo")

    def summary(self) -> list[str]:
        """Lines naming what the run does with the file's elements (``foptsmc run``)."""
        out = []
        motors = [a.name for a in self.actuators if a.kind == "motor"]
        if motors:
            out.append(f"motor actuators carry the torque (ctrl = tau / gear): {', '.join(motors)}")
        if self.servos_off:
            out.append("servo actuators switched off (the torque goes to qfrc_applied): "
                       + ", ".join(self.servos_off))
        if self.welded:
            out.append("joints outside the chain welded at their reference position in the "
                       "model and the plant: " + ", ".join(self.welded))
        if self.dropped_actuators:
            out.append("actuators of welded joints removed: "
                       + ", ".join(self.dropped_actuators))
        if self.gravcomp:
            out.append("gravity compensation (gravcomp) modelled on "
                       + ", ".join(f"{b} ({v:g})" for b, v in self.gravcomp.items()))
        return out


def _actuator_kind(m, a: int) -> str:
    mujoco = mujoco_module()
    fixed = int(mujoco.mjtGain.mjGAIN_FIXED)
    none_bias = int(mujoco.mjtBias.mjBIAS_NONE)
    none_dyn = int(mujoco.mjtDyn.mjDYN_NONE)
    if (int(m.actuator_gaintype[a]) == fixed and int(m.actuator_biastype[a]) == none_bias
            and int(m.actuator_dyntype[a]) == none_dyn):
        return "motor"
    return "servo"


def _side(lo: float, hi: float) -> float:
    return min(-float(lo), float(hi))


def read_arm(mjcf, joints: Optional[Sequence[str]] = None, model=None) -> tuple:
    """``(mjModel, ArmFile)`` of a path or MJCF text (``model``: an already compiled one);
    MJCFError naming the element and the remedy for what cannot be modelled."""
    mujoco = mujoco_module()
    m = compile_model(mjcf) if model is None else model
    gravity = tuple(float(v) for v in m.opt.gravity)
    if gravity != GRAVITY:
        raise MJCFError(f"gravity {gravity} is not {GRAVITY}: the project's models use that "
                        "gravity (set <option gravity=\"0 0 -9.81\">)")
    ts = float(m.opt.timestep)
    if not (math.isfinite(ts) and ts > 0):
        raise MJCFError(f"<option timestep={ts!r}> must be a positive finite time (s)")
    body_t, joint_t = mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_JOINT
    bodies = [name_of(m, body_t, i, f"body_{i}") for i in range(m.nbody)]
    names = [name_of(m, joint_t, j, f"joint_{j}") for j in range(m.njnt)]
    if len(set(names)) != len(names):
        raise MJCFError("two joints have the same name")
    hinge = int(mujoco.mjtJoint.mjJNT_HINGE)
    free = int(mujoco.mjtJoint.mjJNT_FREE)
    joint_of_body: dict[int, int] = {}
    for j in range(m.njnt):
        b = int(m.jnt_bodyid[j])
        if int(m.jnt_type[j]) == free:
            raise MJCFError(f"joint {names[j]!r} is a free joint: only fixed-base arms can be "
                            "modelled (remove it, or weld the base to the world)")
        if b in joint_of_body:
            raise MJCFError(f"body {bodies[b]!r} has more than one joint "
                            f"({names[joint_of_body[b]]!r}, {names[j]!r}): one joint per "
                            "body is supported (split the body)")
        joint_of_body[b] = j

    if joints is None:
        chain = [names[j] for j in _serial_hinges(m, joint_of_body, hinge)]
        if not chain:
            raise MJCFError("the MJCF has no hinge joint")
    else:
        chain = [joints] if isinstance(joints, str) else list(joints)
    index = {jn: j for j, jn in enumerate(names)}
    for jn in chain:
        if jn not in index:
            raise MJCFError(f"joint {jn!r} is not in the MJCF (joints: {names})")
        j = index[jn]
        if int(m.jnt_type[j]) != hinge:
            raise MJCFError(f"joint {jn!r} is not a hinge: only hinge joints can be in the "
                            "chain (choose the chain with joints=)")
        adr = int(m.jnt_qposadr[j])
        if float(m.qpos0[adr]) != 0.0:
            raise MJCFError(f"joint {jn!r} has a reference angle ref = {m.qpos0[adr]}: not "
                            "supported (the model's q is MuJoCo's qpos; remove ref)")
        if float(m.jnt_stiffness[j]) != 0.0:
            raise MJCFError(f"joint {jn!r} has a spring (stiffness {m.jnt_stiffness[j]}, "
                            f"springref {m.qpos_spring[adr]}): not modelled (remove "
                            "stiffness, or add the spring torque as a disturbance)")
        for attr in ("dof_dampingpoly", "jnt_stiffnesspoly"):
            value = getattr(m, attr, None)
            row = (m.jnt_dofadr[j] if attr.startswith("dof") else j)
            if value is not None and np.any(np.asarray(value)[row] != 0.0):
                raise MJCFError(f"joint {jn!r} has nonlinear {attr[4:]}: not modelled "
                                "(remove it)")
        if bool(getattr(m, "jnt_actgravcomp", np.zeros(m.njnt))[j]):
            raise MJCFError(f"joint {jn!r} has actuatorgravcomp=\"true\": gravity "
                            "compensation through the actuator (inside its force range) is "
                            "not modelled (remove actuatorgravcomp: the passive gravcomp is)")
    chain_ids = [index[jn] for jn in chain]
    in_chain = set(chain_ids)
    welded = tuple(names[j] for j in range(m.njnt) if j not in in_chain)
    welded_ids = {j for j in range(m.njnt) if j not in in_chain}

    # -- tendons and equality constraints on chain joints: the model cannot hold them -----
    wrap_joint = int(mujoco.mjtWrap.mjWRAP_JOINT)
    carrier = _carriers(m, in_chain)
    tendon_joints: dict[int, set] = {}
    for t in range(m.ntendon):
        adr, num = int(m.tendon_adr[t]), int(m.tendon_num[t])
        tendon_joints[t] = {int(m.wrap_objid[w]) for w in range(adr, adr + num)
                            if int(m.wrap_type[w]) == wrap_joint}
        tname = name_of(m, mujoco.mjtObj.mjOBJ_TENDON, t, f"tendon_{t}")
        spatial = any(int(m.wrap_type[w]) != wrap_joint for w in range(adr, adr + num))
        if tendon_joints[t] & in_chain or (spatial and _tendon_spans_links(m, t, carrier)):
            raise MJCFError(f"tendon {tname!r} couples chain joints: not modelled (remove "
                            "it, or leave those joints out of the chain)")
    eq_joint, eq_tendon = int(mujoco.mjtEq.mjEQ_JOINT), int(mujoco.mjtEq.mjEQ_TENDON)
    body_eq = {int(mujoco.mjtEq.mjEQ_CONNECT), int(mujoco.mjtEq.mjEQ_WELD)}
    dropped_eq: list[str] = []
    for e in range(m.neq):
        ename = name_of(m, mujoco.mjtObj.mjOBJ_EQUALITY, e, f"equality_{e}")
        kind = int(m.eq_type[e])
        objs = [int(m.eq_obj1id[e]), int(m.eq_obj2id[e])]
        if kind == eq_joint:
            coupled = {o for o in objs if o >= 0} & in_chain
        elif kind == eq_tendon:
            coupled = set().union(*(tendon_joints.get(t, set()) for t in objs if t >= 0)) \
                & in_chain
        elif kind in body_eq:
            # inside one rigid link once the joints outside the chain are welded: an
            # internal force, nothing for the arm (a gripper's linkage); else it couples
            coupled = set() if carrier[objs[0]] == carrier[max(objs[1], 0)] else {ename}
        else:
            coupled = {ename}
        if coupled:
            raise MJCFError(f"equality constraint {ename!r} constrains the arm's joints: not "
                            "modelled (remove it, or leave those joints out of the chain)")
        dropped_eq.append(ename)

    # -- actuators --------------------------------------------------------------------
    trn_joint = int(mujoco.mjtTrn.mjTRN_JOINT)
    act_t = mujoco.mjtObj.mjOBJ_ACTUATOR
    on_chain: list[Actuator] = []
    dropped: list[str] = []
    for a in range(m.nu):
        aname = name_of(m, act_t, a, f"actuator_{a}")
        trn = int(m.actuator_trntype[a])
        target = int(m.actuator_trnid[a][0])
        if trn == trn_joint and target in welded_ids:
            dropped.append(aname)
            continue
        if trn != trn_joint:
            moves = (tendon_joints.get(target, set()) if trn == int(mujoco.mjtTrn.mjTRN_TENDON)
                     else None)
            if moves is not None and not (moves & in_chain):
                dropped.append(aname)  # a tendon of welded joints (a gripper's)
                continue
            raise MJCFError(f"actuator {aname!r} acts through a "
                            f"{mujoco.mjtTrn(trn).name[7:].lower()} transmission on the arm: "
                            "only joint actuators are supported (remove it)")
        gear = float(m.actuator_gear[a][0])
        kind = _actuator_kind(m, a)
        limit, source = None, None
        if m.actuator_forcelimited[a]:
            lo, hi = m.actuator_forcerange[a]
            limit, source = _side(lo, hi) * abs(gear), f"actuator {aname} forcerange x gear"
        scale = float(m.actuator_gainprm[a][0]) * gear if kind == "motor" else 0.0
        if kind == "motor":
            if scale == 0.0:
                raise MJCFError(f"actuator {aname!r} has zero gain or gear: it cannot carry "
                                "a torque (fix gear / gainprm)")
            if m.actuator_ctrllimited[a]:
                lo, hi = m.actuator_ctrlrange[a]
                c = _side(lo, hi) * abs(scale)
                if limit is None or c < limit:
                    limit, source = c, f"actuator {aname} ctrlrange x gain x gear"
        on_chain.append(Actuator(aname, a, names[target], kind, scale, limit, source))
    per_joint: dict[str, list[Actuator]] = {}
    for act in on_chain:
        per_joint.setdefault(act.joint, []).append(act)
    for jn, acts in per_joint.items():
        motors = [a.name for a in acts if a.kind == "motor"]
        if len(motors) > 1:
            raise MJCFError(f"joint {jn!r} is driven by {len(motors)} motor actuators "
                            f"({', '.join(motors)}): keep one")

    limits, sources = [], []
    for jn, j in zip(chain, chain_ids):
        limit, source = None, None
        if m.jnt_actfrclimited[j]:
            lo, hi = m.jnt_actfrcrange[j]
            limit, source = _side(lo, hi), f"joint {jn} actuatorfrcrange"
        for act in per_joint.get(jn, ()):
            if act.limit is not None and (limit is None or act.limit < limit):
                limit, source = act.limit, act.limit_source
        if limit is not None and not (math.isfinite(limit) and limit > 0):
            raise MJCFError(f"the effort limit of joint {jn!r} ({source}) is {limit!r}: it "
                            "must be positive (fix the range)")
        limits.append(limit)
        sources.append(source)
    gravcomp = {bodies[b]: float(m.body_gravcomp[b]) for b in range(1, m.nbody)
                if float(m.body_gravcomp[b]) != 0.0}
    for b, v in gravcomp.items():
        if not math.isfinite(v):
            raise MJCFError(f"body {b!r} has gravcomp = {v!r}: it must be finite")
    arm = ArmFile(
        chain=tuple(chain), joint_ids=tuple(chain_ids), welded=welded,
        actuators=tuple(on_chain), dropped_actuators=tuple(dropped),
        dropped_equalities=tuple(dropped_eq),
        torque_limit=(tuple(limits) if all(v is not None for v in limits) else None),
        limits=tuple(limits), limit_source=tuple(sources), gravcomp=gravcomp,
        timestep=ts, integrator=mujoco.mjtIntegrator(int(m.opt.integrator)).name)
    return m, arm


def _serial_hinges(m, joint_of_body: dict, hinge: int) -> list:
    """The default chain: the hinge joints from the world down the arm's serial part, which
    ends where the tree branches into more than one jointed subtree (a gripper's fingers)
    or at the last jointed body.  Joints below the branch, and non-hinge joints on the way,
    are outside the chain (welded)."""
    children: dict[int, list[int]] = {}
    for b in range(1, m.nbody):
        children.setdefault(int(m.body_parentid[b]), []).append(b)
    jointed: dict[int, bool] = {}
    for b in range(m.nbody - 1, -1, -1):  # children come after their parents
        jointed[b] = b in joint_of_body or any(jointed[c] for c in children.get(b, ()))
    out, body = [], 0
    while True:
        if body in joint_of_body and int(m.jnt_type[joint_of_body[body]]) == hinge:
            out.append(joint_of_body[body])
        nxt = [c for c in children.get(body, ()) if jointed[c]]
        if len(nxt) != 1:
            return out
        body = nxt[0]


def _carriers(m, in_chain: set) -> list:
    """Per body: the chain joint that moves it last (its own or an ancestor's), -1 for the
    world and bodies no chain joint moves."""
    joint_of = {int(m.jnt_bodyid[j]): j for j in range(m.njnt) if j in in_chain}
    out = [-1] * m.nbody
    for b in range(1, m.nbody):  # parents come before children in MuJoCo's body order
        out[b] = joint_of.get(b, out[int(m.body_parentid[b])])
    return out


def _tendon_spans_links(m, t: int, carrier: list) -> bool:
    """Whether a spatial tendon's path (its sites and wrapping geoms) lies on bodies that
    different chain joints move: then its length changes with q and its force acts on the
    arm.  A tendon inside one rigid link once the joints outside the chain are welded (a
    gripper's) has a constant length: nothing for the arm."""
    mujoco = mujoco_module()
    adr, num = int(m.tendon_adr[t]), int(m.tendon_num[t])
    kinds = {int(mujoco.mjtWrap.mjWRAP_SITE): m.site_bodyid,
             int(mujoco.mjtWrap.mjWRAP_SPHERE): m.geom_bodyid,
             int(mujoco.mjtWrap.mjWRAP_CYLINDER): m.geom_bodyid}
    links = {carrier[int(kinds[int(m.wrap_type[w])][int(m.wrap_objid[w])])]
             for w in range(adr, adr + num) if int(m.wrap_type[w]) in kinds}
    return len(links) > 1


__all__ = ["Actuator", "ArmFile", "GRAVITY", "MJCFError", "check_numbers", "compile_model",
           "read_arm"]
