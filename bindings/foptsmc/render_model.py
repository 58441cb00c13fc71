"""The MuJoCo model a video draws a run with, and where each joint of the run goes in it.

Where the model comes from (:func:`for_run`), first that applies:

* ``model=``: an MJCF or URDF file, or a compiled ``mujoco.MjModel``;
* the run's MuJoCo plant (``run.options["mujoco"]["file"]``);
* a shipped robot by the run's name: its URDF (``foptsmc.robots``); the PUMA 560, which
  ships no file, from :data:`PUMA560_MJCF` (its link lengths, Armstrong, Khatib & Burdick
  1986: 0.4318 m upper arm and forearm; for the picture only).

A model with visual geometry (Menagerie arms with meshes) is drawn as it is.  One without
(the shipped dynamics-only MJCFs, every URDF here) gets a plain geometric rendering: a
capsule from each body's frame to each child's, a sphere at each joint.  Mesh references
of a URDF are dropped (their files are rarely beside it); a floor and a light are added
when the model has none.
"""
from __future__ import annotations

import pathlib
import xml.etree.ElementTree as ET

import numpy as np

from .errors import InvalidInputError

#: The PUMA 560's first three joints for the picture: waist (z), shoulder and elbow (y),
#: upper arm horizontal and forearm vertical at q = 0 (the AKB model's gravity terms).
PUMA560_MJCF = """<mujoco model="puma560">
  <worldbody>
    <geom type="cylinder" size="0.12 0.33" pos="0 0 0.33" rgba="0.35 0.35 0.4 1"/>
    <body name="link1" pos="0 0 0.6604">
      <joint name="joint1" axis="0 0 1"/>
      <geom type="cylinder" size="0.1 0.08" rgba="0.8 0.55 0.2 1"/>
      <body name="link2" pos="0 -0.2435 0">
        <joint name="joint2" axis="0 1 0"/>
        <geom type="capsule" fromto="0 0 0 0.4318 0 0" size="0.07" rgba="0.8 0.55 0.2 1"/>
        <body name="link3" pos="0.4318 0.0934 0">
          <joint name="joint3" axis="0 1 0"/>
          <geom type="capsule" fromto="0 0 0 0 0 0.4318" size="0.05" rgba="0.8 0.55 0.2 1"/>
          <geom type="sphere" pos="0 0 0.4318" size="0.055" rgba="0.3 0.3 0.3 1"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"""
#: Colour of the plain rendering (the arm as logged).
ARM_RGBA = (0.85, 0.55, 0.2, 1.0)
JOINT_RGBA = (0.25, 0.25, 0.3, 1.0)
#: Geom groups MuJoCo shows by default (mjvOption.geomgroup): 0, 1, 2.
VISIBLE_GROUPS = (0, 1, 2)


class ViewModel:
    """A compiled model for drawing and the qpos address of each of the run's joints."""

    def __init__(self, model, qpos: np.ndarray, source: str, plain: bool):
        self.model = model
        self.qpos = qpos
        self.source = source
        self.plain = plain   # True: the plain geometric rendering was added

    def __repr__(self) -> str:
        kind = "plain geometry" if self.plain else "its own geometry"
        return f"ViewModel({self.source}, {kind})"


def _spec_from_file(path: pathlib.Path):
    import mujoco

    if path.suffix.lower() == ".urdf":
        root = ET.fromstring(path.read_text())
        for link in root.iter("link"):  # the meshes' files are rarely beside the URDF
            for tag in ("visual", "collision"):
                for el in link.findall(tag):
                    if el.find("geometry/mesh") is not None:
                        link.remove(el)
        return mujoco.MjSpec.from_string(ET.tostring(root, encoding="unicode"))
    return mujoco.MjSpec.from_file(str(path))


def _visible(model) -> bool:
    groups = np.asarray(model.geom_group)
    bodies = np.asarray(model.geom_bodyid)
    return bool(np.any(np.isin(groups, VISIBLE_GROUPS) & (bodies > 0)))


def _add_plain_geometry(spec) -> None:
    """Capsules between body frames, spheres at the joints (no mass: drawing only)."""
    import mujoco

    bodies = [b for b in spec.bodies if b.name != "world" and b.parent is not None]
    length = sum(float(np.linalg.norm(b.pos)) for b in bodies) or 1.0
    radius = float(np.clip(0.035 * length, 0.01, 0.06))
    for body in bodies:
        for child in body.bodies:
            to = np.asarray(child.pos, dtype=float)
            if np.linalg.norm(to) > 1e-6:
                _drawing_geom(body, mujoco.mjtGeom.mjGEOM_CAPSULE, radius, ARM_RGBA,
                              fromto=[0, 0, 0, *to])
        if body.joints:
            _drawing_geom(body, mujoco.mjtGeom.mjGEOM_SPHERE, 1.3 * radius, JOINT_RGBA)
        if not body.bodies:  # the flange
            _drawing_geom(body, mujoco.mjtGeom.mjGEOM_SPHERE, 0.8 * radius, ARM_RGBA)


def _drawing_geom(body, kind, radius: float, rgba, **extra) -> None:
    """A geom for drawing only: no mass, no contacts, no material (a body's childclass may
    name a material the dynamics-only file no longer has)."""
    body.add_geom(type=kind, size=[radius, 0, 0], rgba=rgba, contype=0, conaffinity=0,
                  mass=0, group=0, material="", **extra)


def _add_floor_and_light(spec, model) -> None:
    """A checkered floor, a sky gradient and a light, where the model has none."""
    import mujoco

    types = np.asarray(model.geom_type)
    if not np.any(types == int(mujoco.mjtGeom.mjGEOM_PLANE)):
        spec.add_texture(name="fop_floor", type=mujoco.mjtTexture.mjTEXTURE_2D,
                         builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER, width=256, height=256,
                         rgb1=[0.78, 0.80, 0.83], rgb2=[0.66, 0.68, 0.72])
        mat = spec.add_material(name="fop_floor", texrepeat=[8, 8])
        mat.textures[int(mujoco.mjtTextureRole.mjTEXROLE_RGB)] = "fop_floor"
        spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[2, 2, 0.05],
                                material="fop_floor", contype=0, conaffinity=0, group=0)
    if model.ntex == 0 or not np.any(np.asarray(model.tex_type)
                                     == int(mujoco.mjtTexture.mjTEXTURE_SKYBOX)):
        spec.add_texture(name="fop_sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
                         builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT, width=64, height=64,
                         rgb1=[0.93, 0.95, 0.98], rgb2=[0.62, 0.70, 0.80])
    if model.nlight == 0:
        spec.worldbody.add_light(pos=[0.5, -0.5, 3.0], dir=[-0.15, 0.15, -1.0])
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]
    spec.visual.headlight.diffuse = [0.55, 0.55, 0.55]


def _compile(spec, source: str):
    try:
        return spec.compile()
    except Exception as exc:
        raise InvalidInputError(f"MuJoCo cannot compile {source} for drawing: "
                                f"{str(exc).splitlines()[0]}") from None


def load(path_or_model, source: str | None = None) -> tuple:
    """(compiled model, plain?) of an MJCF / URDF file or an MjModel, ready to draw."""
    import mujoco

    if isinstance(path_or_model, mujoco.MjModel):
        return path_or_model, False
    if isinstance(path_or_model, str) and path_or_model.lstrip().startswith("<"):
        spec = mujoco.MjSpec.from_string(path_or_model)
    else:
        path = pathlib.Path(path_or_model)
        if not path.is_file():
            raise InvalidInputError(f"model file {str(path)!r} for the video does not exist")
        try:
            spec = _spec_from_file(path)
        except Exception as exc:
            raise InvalidInputError(f"MuJoCo cannot read {str(path)!r}: "
                                    f"{str(exc).splitlines()[0]}") from None
    source = source or str(path_or_model)[:80]
    spec.compiler.discardvisual = False  # URDF's default would drop the added geometry
    model = _compile(spec, source)
    plain = not _visible(model)
    if plain:
        _add_plain_geometry(spec)
    _add_floor_and_light(spec, model)
    return _compile(spec, source), plain


def _default_source(run):
    mj = (getattr(run, "options", None) or {}).get("mujoco")
    if isinstance(mj, dict) and mj.get("file") and pathlib.Path(mj["file"]).is_file():
        return mj["file"]
    name = getattr(run, "robot", None)
    if name == "puma560":
        return PUMA560_MJCF
    from . import robots
    if name in robots.BUILTIN:
        return robots.path(name)
    raise InvalidInputError(
        f"no model to draw robot {name!r} with: pass model='arm.xml' (MJCF) or "
        "'arm.urdf'")


def joint_names(run) -> tuple | None:
    """The run's joint names, where the run says them (a saved run, the monitor)."""
    for obj in (run, getattr(run, "guarantee", None)):
        names = getattr(obj, "joint_names", None)
        if names is not None and len(names):
            return tuple(str(n) for n in names)
    return None


def qpos_map(model, names, n: int) -> np.ndarray:
    """The qpos address of each of the run's n joints: by name when the model has them
    all, else by order over the model's hinge and slide joints."""
    import mujoco

    one_dof = [j for j in range(model.njnt)
               if int(model.jnt_type[j]) in (int(mujoco.mjtJoint.mjJNT_HINGE),
                                             int(mujoco.mjtJoint.mjJNT_SLIDE))]
    by_name = {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j): j for j in one_dof}
    if names is not None and len(names) == n and all(nm in by_name for nm in names):
        return np.array([model.jnt_qposadr[by_name[nm]] for nm in names], dtype=int)
    if len(one_dof) < n:
        raise InvalidInputError(f"the drawing model has {len(one_dof)} hinge or slide "
                                f"joints, the run {n}")
    return np.array([model.jnt_qposadr[j] for j in one_dof[:n]], dtype=int)


def for_run(run, model=None) -> ViewModel:
    """The :class:`ViewModel` of ``run`` (see the module docstring)."""
    source = model if model is not None else _default_source(run)
    label = "the PUMA 560 sketch" if source is PUMA560_MJCF else str(source)
    compiled, plain = load(source, label)
    qpos = qpos_map(compiled, joint_names(run), np.asarray(run.q).shape[1])
    return ViewModel(compiled, qpos, label, plain)


__all__ = ["PUMA560_MJCF", "ViewModel", "for_run", "joint_names", "load", "qpos_map"]
