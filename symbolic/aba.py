"""Forward dynamics qdd = M(q)^-1 (tau - h(q, qd)) of a URDF arm by the articulated-body algorithm.

The plant (eq. 3) needs the joint accelerations the torque produces.  Forming M(q) (n^2
entries) and h, then solving the n x n system in C, is what the plant did for every arm;
for the Panda (7 joints) that is about 1 000 ns per evaluation, four per RK4 step.
Featherstone's articulated-body algorithm (ABA; *Rigid Body Dynamics Algorithms*, 2008,
ch. 7) gives qdd in three passes over the tree, O(n), without M and without a dense
solve: one division per joint.  Same numbers up to rounding (checked against Pinocchio's
``aba`` and against M^-1 (tau - h) in ``tests/test_aba.py``).

The model is the one :mod:`symbolic.rnea` walks: adam-robotics' tree of links and joints
(fixed joints and side branches included), each node's constants read by
:func:`symbolic.rnea.node_constants`, fixed base with gravity entering as the root's
acceleration -g.  Spatial vectors are [angular; linear] in each link's frame; a 6 x 6
articulated inertia is kept as its blocks [[A, B], [B^T, C]] (A, C symmetric 3 x 3), and the
transforms are written with the joint's 3 x 3 rotation R and offset r, so that the zeros of
a joint's rotation (a handful of terms in cos q, sin q) and of the constant offsets are
folded away, where a dense 6 x 6 transform would multiply them.

Links welded by fixed joints are merged, as constants, into the body of their moving parent
(:func:`_bodies`).  For body i (the joint j from its parent body p, S = [z; 0] for its
revolute axis z; ``X`` the motion transform from p to i)::

    pass 1 (root to tips)   v_i = X v_p + S qd_j,   c_i = v_i x S qd_j,
                            I^A_i = I_i,            p^A_i = v_i x* I_i v_i
    pass 2 (tips to root)   U = I^A_i S,  D = S^T U + armature_j,  u = tau_j - S^T p^A_i,
                            I^a = I^A_i - U U^T / D,  p^a = p^A_i + I^a c_i + U u / D,
                            I^A_p += X^T I^a X,       p^A_p += X^T p^a
    pass 3 (root to tips)   a_i = X a_p + c_i,  qdd_j = (u - U^T a_i) / D,  a_i += S qdd_j

with a_root = [0; -g].  Joint terms: a joint's armature (rotor inertia reflected through
the gear) adds to D, a joint torque that depends on (q, qd) only (viscous damping,
friction) adds to tau_j -- the ``armature`` and ``joint_torque`` arguments.

The joints' sin q and cos q are :func:`symbolic.trig.sincos` (arithmetic within 1 ulp of
the C library's, no call; docs/dynamics-vs-pinocchio.md has the measurements).
"""
from __future__ import annotations

from typing import Optional, Sequence

import casadi as ca
import numpy as np

from . import trig
from .rnea import _const, _cross, _joint_rotation, node_constants


def _mat(value) -> ca.SX:
    return ca.SX(np.asarray(value, dtype=float))


def _skew(r: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def _symmetric(m: ca.SX) -> ca.SX:
    """m with its upper triangle replaced by its lower one: a symmetric result whose
    duplicate entries are never computed (CasADi drops the unused expressions)."""
    out = ca.SX(3, 3)
    for i in range(3):
        for k in range(i + 1):
            out[i, k] = m[i, k]
            out[k, i] = m[i, k]
    return out


def _inverse(d: ca.SX) -> ca.SX:
    """1 / d as a value to multiply by.  Written 2 / (2 d), which rounds exactly as 1 / d
    (scaling by 2 is exact): CasADi rewrites x * (1 / d) as x / d, which would turn the
    one division per joint into one per use (77 for the Panda instead of 7)."""
    return 2.0 / (2.0 * d)


def _coordinate_axis(axis: np.ndarray) -> Optional[int]:
    """k if ``axis`` is +-e_k (the common joint axis), else None."""
    nonzero = np.flatnonzero(axis)
    if nonzero.size == 1 and abs(axis[nonzero[0]]) == 1.0:
        return int(nonzero[0])
    return None


class _Turn:
    """R = O G: the rotation of a body's frame in its parent's, O the joint origin's
    (constant) and G the joint's rotation by q about its axis.  ``congruence(x)`` is
    R x R^T of a 3 x 3 block.  For an axis +-e_k (every joint of the shipped arms), G only
    turns the plane (u, v) of the other two axes, and R x R^T is written out: the plane's
    2 x 2 block by the double angle (cos 2q, sin 2q: a symmetric block's three entries in 12
    operations, where the product G x G^T takes 21), the column and row k as 2-vectors turned
    by q, entry kk unchanged; then O x' O^T, which for the right-angle origins of a URDF
    (signed permutations, made exact by :mod:`symbolic.urdf`) is only a relabelling.  Other
    axes: the dense product."""

    def __init__(self, origin: np.ndarray, axis: np.ndarray, cos_q, sin_q):
        self.origin = origin
        self.matrix = ca.mtimes(_mat(origin), _joint_rotation(axis, None, lambda _: (sin_q, cos_q)))
        self.k = _coordinate_axis(axis)
        if self.k is not None:
            self.c = cos_q
            self.s = float(axis[self.k]) * sin_q  # s' = sign sin q: G[v, u]
            self.c2 = self.c * self.c - self.s * self.s
            self.s2 = 2.0 * (self.c * self.s)

    def congruence(self, x: ca.SX, symmetric: bool) -> ca.SX:
        if self.k is None:
            out = ca.mtimes(ca.mtimes(self.matrix, x), self.matrix.T)
            return _symmetric(out) if symmetric else out
        k, c, s, c2, s2 = self.k, self.c, self.s, self.c2, self.s2
        u, v = ((1, 2), (2, 0), (0, 1))[k]
        out = ca.SX(x)
        if symmetric:
            m = x[u, v]
            anti = None
        else:
            m, anti = 0.5 * (x[u, v] + x[v, u]), 0.5 * (x[u, v] - x[v, u])
        mean, half = 0.5 * (x[u, u] + x[v, v]), 0.5 * (x[u, u] - x[v, v])
        t = half * c2 - m * s2
        out[u, u], out[v, v] = mean + t, mean - t
        uv = half * s2 + m * c2
        out[u, v], out[v, u] = (uv, uv) if symmetric else (uv + anti, uv - anti)
        out[u, k], out[v, k] = c * x[u, k] - s * x[v, k], s * x[u, k] + c * x[v, k]
        if symmetric:
            out[k, u], out[k, v] = out[u, k], out[v, k]
        else:
            out[k, u], out[k, v] = c * x[k, u] - s * x[k, v], s * x[k, u] + c * x[k, v]
        o = _mat(self.origin)
        out = ca.mtimes(ca.mtimes(o, out), o.T)
        return _symmetric(out) if symmetric else out


def _to_parent(turn: _Turn, r: np.ndarray, a: ca.SX, b: ca.SX, c: ca.SX):
    """X^T [[a, b], [b^T, c]] X: an articulated inertia of frame i in its parent's frame
    (X: the motion transform from the parent, rotation R = ``turn`` of frame i in the
    parent, offset ``r`` of its origin).  Rotated first, A' = R a R^T, B' = R b R^T,
    C' = R c R^T, then moved to the parent's origin: A' - B' r^ - (B' r^)^T - r^ C' r^,
    B' + r^ C', C'."""
    a1 = turn.congruence(a, True)
    b1 = turn.congruence(b, False)
    c1 = turn.congruence(c, True)
    if not np.any(r):
        return a1, b1, c1
    rx = _mat(_skew(r))
    rx_c = ca.mtimes(rx, c1)
    b_rx = ca.mtimes(b1, rx)
    a2 = _symmetric(a1 - b_rx - b_rx.T - ca.mtimes(rx_c, rx))
    return a2, b1 + rx_c, c1


class _Body:
    """A moving joint's link with every link fixed to it (or the root): ``parent`` body,
    ``joint`` index, joint origin ``origin`` (rotation) and ``offset`` in the parent body's
    frame, unit ``axis``, and the rigid inertia about the body frame's origin: ``mass``,
    first moment ``h`` = m c and rotational inertia ``ibar``."""

    __slots__ = ("parent", "joint", "origin", "offset", "axis", "mass", "h", "ibar")


def _bodies(kin_dyn) -> list[_Body]:
    """The tree of :func:`symbolic.rnea.node_constants` with its fixed joints merged: each
    fixed-joint link's inertia added (as constants) to the body it is welded to, a moving
    joint below it attached to that body through the composed constant transform.  The
    root comes first, parents before children.  Fixed links then cost no velocity, bias or
    inertia transform at run time (the Panda's hand: three links)."""
    nodes = node_constants(kin_dyn)
    body_of, pose, out = [None] * len(nodes), [None] * len(nodes), []
    for i, node in enumerate(nodes):
        if node.parent is None or node.joint is not None:
            b = _Body()
            b.parent = None if node.parent is None else body_of[node.parent]
            if node.parent is not None:
                rot_p, off_p = pose[node.parent]
                b.joint, b.axis = node.joint, node.axis
                b.origin, b.offset = rot_p @ node.origin, off_p + rot_p @ node.offset
            else:
                b.joint = b.axis = b.origin = b.offset = None
            b.mass, b.h, b.ibar = 0.0, np.zeros(3), np.zeros((3, 3))
            body_of[i], pose[i] = len(out), (np.eye(3), np.zeros(3))
            out.append(b)
        else:  # welded to its parent's body
            rot_p, off_p = pose[node.parent]
            body_of[i] = body_of[node.parent]
            pose[i] = (rot_p @ node.origin, off_p + rot_p @ node.offset)
        rot, off = pose[i]
        b = out[body_of[i]]
        c = rot @ node.com + off  # the link's centre of mass in its body's frame
        b.mass += node.mass
        b.h = b.h + node.mass * c
        b.ibar = b.ibar + rot @ node.inertia @ rot.T + node.mass * (
            float(c @ c) * np.eye(3) - np.outer(c, c))
    return out


def forward_dynamics(kin_dyn, gravity, q: ca.SX, qd: ca.SX, tau: ca.SX,
                     armature: Optional[Sequence[float]] = None,
                     joint_torque: Optional[ca.SX] = None) -> ca.SX:
    """qdd (n-vector) with M(q) qdd + h(q, qd) = tau for ``kin_dyn``, an
    ``adam.casadi.KinDynComputations`` of the arm, and ``gravity`` its 6-vector ([linear;
    angular], the one given to adam), as :func:`symbolic.rnea.inverse_dynamics` reads them.

    ``armature`` (n floats, >= 0) adds to M's diagonal, ``joint_torque`` (an n-vector
    expression of q, qd, e.g. -damping qd) to tau: then (M + diag(armature)) qdd + h = tau +
    joint_torque."""
    bodies = _bodies(kin_dyn)
    n = kin_dyn.rbdalgos.NDoF
    count = len(bodies)
    zero = ca.SX.zeros(3)
    rot, turn = [None] * count, [None] * count
    w, v, cw, cv = ([None] * count for _ in range(4))
    ia, ib, ic, pw, pv = ([None] * count for _ in range(5))
    g_lin = _const(gravity).ravel()[:3]
    tau_total = tau if joint_torque is None else tau + joint_torque

    # pass 1: velocities, velocity-product accelerations, rigid-body inertias and biases
    for i, body in enumerate(bodies):
        if body.parent is None:
            w[i] = v[i] = cw[i] = cv[i] = zero
            continue
        p = body.parent
        sin_q, cos_q = trig.sincos(q[body.joint])
        turn[i] = _Turn(body.origin, body.axis, cos_q, sin_q)
        rot[i] = turn[i].matrix
        rt = rot[i].T
        w_in = ca.mtimes(rt, w[p])
        v_in = ca.mtimes(rt, v[p] + _cross(w[p], _mat(body.offset)))
        z_qd = _mat(body.axis) * qd[body.joint]
        w[i], v[i] = w_in + z_qd, v_in
        cw[i], cv[i] = _cross(w_in, z_qd), _cross(v_in, z_qd)
        ia[i], ib[i], ic[i] = _mat(body.ibar), _mat(_skew(body.h)), _mat(body.mass * np.eye(3))
        # v x* I v about the centre of mass c (I_c: the inertia about it), by the Jacobi
        # identity: f = m (v + w x c), p = [w x I_c w + c x (w x f); w x f]
        com = body.h / body.mass if body.mass > 0 else np.zeros(3)
        i_c = body.ibar - body.mass * (float(com @ com) * np.eye(3) - np.outer(com, com))
        f_lin = body.mass * (v[i] + _cross(w[i], _mat(com)))
        pv[i] = _cross(w[i], f_lin)
        pw[i] = _cross(w[i], ca.mtimes(_mat(i_c), w[i])) + _cross(_mat(com), pv[i])

    # pass 2: articulated inertias and biases, tips to root
    ua, ul, inv_d, u = ([None] * count for _ in range(4))
    for i in reversed(range(count)):
        body = bodies[i]
        if body.parent is None:
            continue
        j = body.joint
        z = _mat(body.axis)
        a_, b_, c_ = ia[i], ib[i], ic[i]
        ua[i] = ca.mtimes(a_, z)
        ul[i] = ca.mtimes(b_.T, z)
        d = ca.dot(z, ua[i])
        reflected = 0.0 if armature is None else float(armature[j])
        if reflected != 0.0:
            d = d + reflected
        inv_d[i] = _inverse(d)
        u[i] = tau_total[j] - ca.dot(z, pw[i])
        p = body.parent
        if bodies[p].parent is None:
            continue  # the root's articulated inertia is never used
        ua_d, ul_d = ua[i] * inv_d[i], ul[i] * inv_d[i]  # U / D
        a_ = _symmetric(a_ - ca.mtimes(ua_d, ua[i].T))
        b_ = b_ - ca.mtimes(ua_d, ul[i].T)
        c_ = _symmetric(c_ - ca.mtimes(ul_d, ul[i].T))
        gain = u[i] * inv_d[i]
        pa_w = pw[i] + ca.mtimes(a_, cw[i]) + ca.mtimes(b_, cv[i]) + ua[i] * gain
        pa_v = pv[i] + ca.mtimes(b_.T, cw[i]) + ca.mtimes(c_, cv[i]) + ul[i] * gain
        k = _coordinate_axis(body.axis)
        if k is not None and reflected == 0.0:
            # I^a S = 0 and S^T p^a = tau_j exactly (without armature: D = S^T U): for
            # S = +-e_k, row and column k of A and row k of B vanish (written as zeros,
            # they fold away downstream), and component k of p^a_w is +-tau_j
            for m_ in range(3):
                a_[k, m_] = a_[m_, k] = b_[k, m_] = 0.0
            pa_w[k] = float(body.axis[k]) * tau_total[j]
        a_p, b_p, c_p = _to_parent(turn[i], body.offset, a_, b_, c_)
        f_up = ca.mtimes(rot[i], pa_v)
        n_up = ca.mtimes(rot[i], pa_w) + _cross(_mat(body.offset), f_up)
        ia[p], ib[p], ic[p] = ia[p] + a_p, ib[p] + b_p, ic[p] + c_p
        pw[p], pv[p] = pw[p] + n_up, pv[p] + f_up

    # pass 3: accelerations, root to tips
    aw, av = [None] * count, [None] * count
    qdd = [None] * n
    for i, body in enumerate(bodies):
        if body.parent is None:
            aw[i], av[i] = zero, _mat(-g_lin)
            continue
        p = body.parent
        rt = rot[i].T
        aw_i = ca.mtimes(rt, aw[p]) + cw[i]
        av_i = ca.mtimes(rt, av[p] + _cross(aw[p], _mat(body.offset))) + cv[i]
        j = body.joint
        qdd[j] = (u[i] - ca.dot(ua[i], aw_i) - ca.dot(ul[i], av_i)) * inv_d[i]
        aw[i] = aw_i + _mat(body.axis) * qdd[j]
        av[i] = av_i
    missing = [k for k in range(n) if qdd[k] is None]
    if missing:  # every joint of the chain is on the tree (adam built it from the names)
        raise ValueError(f"joints {missing} are not in adam's tree")
    return ca.vertcat(*qdd)
