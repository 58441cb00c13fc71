"""Inverse dynamics M(q) a + h(q, qd) of a URDF arm by the recursive Newton-Euler algorithm.

The law (eq. 10) needs the torque ``h + M bracket`` and nothing else of the model: the
bracket plays the part of a joint acceleration, so the torque is the inverse dynamics
ID(q, qd, a) = M(q) a + C(q, qd) qd + G(q) at a = bracket.  Forming M(q) (the composite
rigid-body algorithm, O(n^2) entries) and multiplying it by a costs far more than one
Newton-Euler pass, O(n): for the Panda (7 joints) the generated expression has 2.4x fewer
operations than M a + h (``tests/test_urdf.py`` asserts at least 2x).  Same numbers up to
rounding (checked against Pinocchio's RNEA and against adam's M a + h).

The model is adam-robotics' (the pinned 0.5.0): its tree of links and joints, fixed joints
and side branches included (``RBDAlgorithms``' cached tree), each joint's origin, axis and
type and each link's mass, centre of mass and inertia, with the origins' rotations as adam
computes them (and :mod:`symbolic.urdf` makes exact at right angles) -- so the URDF is
interpreted in one place.  The algorithm is written here, on 3-vectors in each link's frame
(Luh, Walker & Paul 1980; Craig, *Introduction to Robotics*, 6.5), rather than on adam's
6x6 spatial matrices: a joint's rotation is then a handful of terms in cos q and sin q,
where a dense 6x6 transform multiplies zeros it cannot see (17 % fewer operations for the
Panda).  Fixed base, as in :mod:`symbolic.urdf`: the root link is the world frame, at rest,
and gravity enters as the root's acceleration -g.

For a node i (link i and the joint from its parent p), with ``R`` the rotation of frame i
in frame p (joint origin, then the joint's rotation by q_j about its axis z_i), ``r`` the
origin of frame i in frame p, ``c`` link i's centre of mass, ``m`` its mass and ``I`` its
inertia about c, all in frame i (qd_j = qdd_j = 0 for a fixed joint)::

    w_i   = R^T w_p + z_i qd_j
    dw_i  = R^T dw_p + z_i a_j + (R^T w_p) x (z_i qd_j)
    dv_i  = R^T (dv_p + dw_p x r + w_p x (w_p x r))
    F_i   = m (dv_i + dw_i x c + w_i x (w_i x c))
    f_i   = F_i + sum over children k of R_k f_k
    n_i   = I dw_i + w_i x (I w_i) + c x F_i + sum over children k of (R_k n_k + r_k x R_k f_k)
    tau_j = z_i . n_i

Joint terms (armature a, damping d, friction f; :mod:`symbolic.robot`) act on each joint
alone, so the model's torque is this pass plus ``a_j qdd_j + d_j qd_j + f_j tanh(qd_j /
v_s)``, added once for every model source by :func:`symbolic.robot.with_joint_terms`
(this function stays the rigid bodies' Newton-Euler pass).
"""
from __future__ import annotations

import casadi as ca
import numpy as np


def _const(value) -> np.ndarray:
    """A constant of adam's model (an SX or numpy value, possibly wrapped) as floats."""
    value = getattr(value, "array", value)
    if isinstance(value, (ca.SX, ca.MX, ca.DM)):
        value = ca.evalf(value)
    return np.array(value, dtype=float)


def _cross(a, b) -> ca.SX:
    return ca.vertcat(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                      a[0] * b[1] - a[1] * b[0])


def _joint_rotation(axis: np.ndarray, q: ca.SX, sincos=None) -> ca.SX:
    """Rotation by q about the unit ``axis``: exact terms (c, +-s) for a coordinate axis,
    Rodrigues' formula I + s K + (1 - c) K^2 (adam's) otherwise.  ``sincos`` (q -> (sin q,
    cos q); default CasADi's sin and cos) e.g. :func:`symbolic.trig.sincos`."""
    if sincos is None:
        c, s = ca.cos(q), ca.sin(q)
    else:
        s, c = sincos(q)
    nonzero = np.flatnonzero(axis)
    if nonzero.size == 1 and abs(axis[nonzero[0]]) == 1.0:
        k = int(nonzero[0])
        sign = float(axis[k])
        u, v = ((1, 2), (2, 0), (0, 1))[k]
        rot = ca.SX.eye(3)
        rot[u, u] = c
        rot[v, v] = c
        rot[u, v] = -sign * s
        rot[v, u] = sign * s
        return rot
    skew = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]],
                     [-axis[1], axis[0], 0.0]])
    return ca.SX.eye(3) + s * ca.SX(skew) + (1 - c) * ca.SX(skew @ skew)


def inverse_dynamics(kin_dyn, gravity, q: ca.SX, qd: ca.SX, qdd: ca.SX) -> ca.SX:
    """tau = M(q) qdd + h(q, qd) (n-vector) for ``kin_dyn``, an
    ``adam.casadi.KinDynComputations`` of the arm, and ``gravity`` its 6-vector
    ([linear; angular], the one given to adam)."""
    algo = kin_dyn.rbdalgos
    math = algo.math
    n = algo.NDoF
    nodes = list(algo.model.tree)
    count = len(nodes)
    root = algo._root_index
    parents = algo._parent_indices
    joint_of = algo._joint_indices_per_node

    rot = [None] * count      # R of node i in its parent's frame (SX 3x3)
    offset = [None] * count   # r: the origin of frame i in the parent's frame
    axis = [None] * count     # z_i for a moving joint
    w = [None] * count
    dw = [None] * count
    dv = [None] * count
    force = [None] * count
    moment = [None] * count
    zero = ca.SX.zeros(3)
    for i, node in enumerate(nodes):
        link, joint, _ = node.get_elements()
        if i == root:
            w[i], dw[i] = zero, zero
            dv[i] = ca.SX(-_const(gravity)[:3])
        else:
            p, j = parents[i], joint_of[i]
            origin = ca.SX(_const(math.R_from_RPY(joint.origin.rpy)))
            r = _const(joint.origin.xyz).ravel()
            r_sx = ca.SX(r)
            if j is not None:
                z = _const(joint.axis).ravel()
                axis[i] = z
                rot[i] = ca.mtimes(origin, _joint_rotation(z, q[j]))
            else:
                rot[i] = origin
            offset[i] = r_sx
            rt = rot[i].T
            w_in = ca.mtimes(rt, w[p])
            dv[i] = ca.mtimes(rt, dv[p] + _cross(dw[p], r_sx) + _cross(w[p], _cross(w[p], r_sx)))
            if j is not None:
                z_qd = ca.SX(axis[i]) * qd[j]
                w[i] = w_in + z_qd
                dw[i] = ca.mtimes(rt, dw[p]) + ca.SX(axis[i]) * qdd[j] + _cross(w_in, z_qd)
            else:
                w[i] = w_in
                dw[i] = ca.mtimes(rt, dw[p])
        inertial = link.inertial
        mass = float(_const(inertial.mass).ravel()[0])
        com = ca.SX(_const(inertial.origin.xyz).ravel())
        turn = _const(math.R_from_RPY(inertial.origin.rpy))
        inertia = ca.SX(turn @ _const(inertial.inertia.get_matrix()) @ turn.T)
        f = mass * (dv[i] + _cross(dw[i], com) + _cross(w[i], _cross(w[i], com)))
        force[i] = f
        moment[i] = (ca.mtimes(inertia, dw[i]) + _cross(w[i], ca.mtimes(inertia, w[i]))
                     + _cross(com, f))

    tau = [None] * n
    for i in reversed(range(count)):
        if i == root:
            continue
        j, p = joint_of[i], parents[i]
        if j is not None:
            tau[j] = ca.dot(ca.SX(axis[i]), moment[i])
        f_up = ca.mtimes(rot[i], force[i])
        force[p] = force[p] + f_up
        moment[p] = moment[p] + ca.mtimes(rot[i], moment[i]) + _cross(offset[i], f_up)
    missing = [k for k in range(n) if tau[k] is None]
    if missing:  # every joint of the chain is on the tree (adam built it from the names)
        raise ValueError(f"joints {missing} are not in adam's tree")
    return ca.vertcat(*tau)


class Node:
    """One node of adam's tree as constants: link i and the joint from its parent.

    ``parent`` (index, None for the root), ``joint`` (index into q, None for a fixed joint
    or the root), ``origin`` (3 x 3 rotation of the joint's origin in the parent's frame)
    and ``offset`` (its position), ``axis`` (unit joint axis in frame i, None if fixed), the
    link's ``mass``, ``com`` and ``inertia`` (about the centre of mass, in frame i)."""

    __slots__ = ("parent", "joint", "origin", "offset", "axis", "mass", "com", "inertia")

    def __init__(self, **kw):
        for key in self.__slots__:
            setattr(self, key, kw[key])


def node_constants(kin_dyn) -> list[Node]:
    """The constants of every node of ``kin_dyn``'s tree (an
    ``adam.casadi.KinDynComputations``), in adam's order (parents before children), read
    as :func:`inverse_dynamics` reads them: a reusable helper (the articulated-body pass of
    :mod:`symbolic.aba` walks the same tree)."""
    algo = kin_dyn.rbdalgos
    math = algo.math
    out = []
    for i, node in enumerate(algo.model.tree):
        link, joint, _ = node.get_elements()
        inertial = link.inertial
        turn = _const(math.R_from_RPY(inertial.origin.rpy))
        const = {"mass": float(_const(inertial.mass).ravel()[0]),
                 "com": _const(inertial.origin.xyz).ravel(),
                 "inertia": turn @ _const(inertial.inertia.get_matrix()) @ turn.T}
        if i == algo._root_index:
            out.append(Node(parent=None, joint=None, origin=None, offset=None, axis=None,
                            **const))
            continue
        j = algo._joint_indices_per_node[i]
        out.append(Node(parent=algo._parent_indices[i], joint=j,
                        origin=_const(math.R_from_RPY(joint.origin.rpy)),
                        offset=_const(joint.origin.xyz).ravel(),
                        axis=_const(joint.axis).ravel() if j is not None else None, **const))
    return out
