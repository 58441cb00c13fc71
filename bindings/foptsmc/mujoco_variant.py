"""MuJoCo plants that differ from their file: dry friction and a payload the controller does
not know (for the unknown-dynamics studies).  Edited with MuJoCo's own model editor
(``mujoco.MjSpec``) and written as a new MJCF beside nothing of the user's: the original
file is never changed."""
from __future__ import annotations

import hashlib
import pathlib

import numpy as np

from .arrays import real_array
from .errors import FoptsmcError, InvalidInputError


def _mujoco():
    try:
        import mujoco
    except ImportError:
        raise FoptsmcError("MuJoCo plants need the mujoco package: "
                           "pip install 'foptsmc[mujoco]'") from None
    return mujoco


def write_variant(path, out_dir, *, frictionloss=None, payload: float = 0.0,
                  payload_pos=(0.0, 0.0, 0.0), payload_body: str | None = None,
                  joint_names=None) -> pathlib.Path:
    """An MJCF like ``path`` with ``frictionloss`` (N m; a number or one per joint) added to
    every joint's own (the file's friction plus this: a plant with more friction than the
    file says) and a point-like ``payload`` (kg, inertia 1e-4 kg m^2 about its centre) fixed
    to ``payload_body`` (default: the last link of the arm's chain, the body of the file's
    last hinge joint -- not a finger) at ``payload_pos`` in its frame; written to
    ``out_dir`` under a name made from the inputs' hash.  Mesh and texture paths are made
    absolute, so the variant compiles wherever it is written.  ``joint_names``: new names for the
    file's joints in their order (e.g. a URDF's names for the same arm, so that the plant
    accepts a controller built from that URDF; the correspondence is the caller's claim).
    Returns the new file's path."""
    mujoco = _mujoco()
    path = pathlib.Path(path)
    if not path.is_file():
        raise InvalidInputError(f"MuJoCo model file {str(path)!r} does not exist")
    spec = mujoco.MjSpec.from_file(str(path))
    joints = list(spec.joints)
    if frictionloss is not None:
        f = np.broadcast_to(real_array(frictionloss, "frictionloss"), (len(joints),))
        if not np.all(np.isfinite(f)) or np.any(f < 0):
            raise InvalidInputError(f"frictionloss must be finite and >= 0, got {f.tolist()}")
        for j, v in zip(joints, f):
            j.frictionloss = float(j.frictionloss) + float(v)
    if joint_names is not None:
        names = list(joint_names)
        if len(names) != len(joints) or not all(isinstance(x, str) and x for x in names):
            raise InvalidInputError(f"joint_names must be {len(joints)} non-empty names (the "
                                    f"file's joints: {', '.join(j.name for j in joints)})")
        for j, new in zip(joints, names):
            j.name = new
    payload = float(real_array(payload, "payload"))
    if not (np.isfinite(payload) and payload >= 0):
        raise InvalidInputError(f"payload = {payload!r} kg must be finite and >= 0")
    pos = np.broadcast_to(real_array(payload_pos, "payload_pos"), (3,)).astype(float)
    if not np.all(np.isfinite(pos)):
        raise InvalidInputError("payload_pos must be finite")
    if payload > 0:
        bodies = [b for b in spec.bodies if b.name != "world"]
        if payload_body is None:
            hinges = [j for j in joints if j.type == mujoco.mjtJoint.mjJNT_HINGE]
            parent = hinges[-1].parent if hinges else bodies[-1]
        else:
            named = [b for b in bodies if b.name == payload_body]
            if not named:
                raise InvalidInputError(f"no body {payload_body!r} in {path.name}; bodies: "
                                        + ", ".join(b.name for b in bodies))
            parent = named[0]
        body = parent.add_body(name="foptsmc_payload", pos=pos.tolist())
        body.mass = payload
        body.inertia = [1e-4, 1e-4, 1e-4]
        # The inertial's frame must be set: a new body's ipos is NaN, and MjSpec.to_xml
        # then leaves the whole <inertial> out -- the payload silently massless.
        body.ipos = [0.0, 0.0, 0.0]
        body.iquat = [1.0, 0.0, 0.0, 0.0]
        body.explicitinertial = True
    folder = path.resolve().parent
    for attr in ("meshdir", "texturedir"):
        value = getattr(spec, attr, "") or ""
        setattr(spec, attr, str((folder / value).resolve()) + "/")
    text = spec.to_xml()
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    digest = hashlib.sha256(text.encode()).hexdigest()[:12]
    out = out_dir / f"{path.stem}-variant-{digest}.xml"
    out.write_text(text)
    if payload > 0:  # what is written is what was asked (see above)
        written = mujoco.MjModel.from_xml_path(str(out))
        got = float(written.body_mass[mujoco.mj_name2id(written, mujoco.mjtObj.mjOBJ_BODY,
                                                         "foptsmc_payload")])
        if got != payload:
            raise FoptsmcError(f"the variant of {path.name} was written with a payload of "
                               f"{got!r} kg, not {payload!r} kg (MuJoCo "
                               f"{mujoco.__version__}'s MjSpec.to_xml)")
    return out
