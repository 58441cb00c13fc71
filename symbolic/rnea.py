"""Inverse dynamics M(q) a + h(q, qd) of a URDF arm by the recursive Newton-Euler algorithm.

The law (eq. 10) needs the torque ``h + M bracket`` and nothing else of the model: the
bracket plays the part of a joint acceleration, so the torque is the inverse dynamics
ID(q, qd, a) = M(q) a + C(q, qd) qd + G(q) at a = bracket.  Forming M(q) (the composite
rigid-body algorithm, O(n^2) entries) and multiplying it by a costs far more than one
Newton-Euler pass, O(n): for the Panda (7 joints) the generated expression has about 2.5x
fewer operations (measured in ``tests/test_urdf.py``).  Same numbers up to rounding.

The pass is adam-robotics' own (``adam.core.rbd_algorithms.RBDAlgorithms.rnea``, which
has no joint accelerations) with the accelerations added, over adam's kinematic tree: the
model -- joint transforms, motion subspaces, spatial inertias, the tree of links with the
fixed joints in it -- is adam's, read from the pinned version (0.5.0; the attributes used
are its cached tree), so the URDF is still interpreted in one place.  Fixed base, as in
:mod:`symbolic.urdf`: the root link is the world frame, zero velocity, and gravity enters
as the root's acceleration -g (Featherstone's trick, as adam does).

Spatial vectors are adam's: [linear; angular].  Forward pass, for each node i with parent
p(i), joint transform X_i, motion subspace S_i and joint j(i) (none for a fixed joint)::

    v_i = X_i v_p + S_i qd_j
    a_i = X_i a_p + S_i a_j + v_i x (S_i qd_j)
    f_i = I_i a_i + v_i x* (I_i v_i)

backward pass: tau_j = S_i^T f_i, f_p += X_i^T f_i.
"""
from __future__ import annotations

import casadi as ca
import numpy as np


def inverse_dynamics(kin_dyn, gravity, q: ca.SX, qd: ca.SX, qdd: ca.SX) -> ca.SX:
    """tau = M(q) qdd + h(q, qd) (n-vector) for ``kin_dyn``, an
    ``adam.casadi.KinDynComputations`` of the arm, and ``gravity`` its 6-vector
    ([linear; angular], the one given to adam)."""
    algo = kin_dyn.rbdalgos
    math = algo.math
    n = algo.NDoF
    q, qd, qdd = algo._convert_to_arraylike(q, qd, qdd)
    minus_g = algo._convert_to_arraylike(-np.asarray(gravity, dtype=float))
    zero = math.zeros_like(q[..., 0])
    nodes = algo._node_indices
    root = algo._root_index
    parents = algo._parent_indices
    joint_of = algo._joint_indices_per_node
    subspace = algo._motion_subspaces
    inertia = algo._spatial_inertias

    xup = [None] * algo._node_count
    vel = [None] * algo._node_count  # None: at rest (the root, and what is fixed to it)
    acc = [None] * algo._node_count
    force = [None] * algo._node_count
    for i in nodes:
        if i == root:
            xup[i] = algo._root_spatial_transform
            acc[i] = math.mxv(xup[i], minus_g)
        else:
            j, p = joint_of[i], parents[i]
            x = algo._joints_per_node[i].spatial_transform(q=q[..., j] if j is not None
                                                           else zero)
            xup[i] = x
            v = None if vel[p] is None else math.mxv(x, vel[p])
            a = math.mxv(x, acc[p])
            if j is not None:
                s_qd = math.vxs(subspace[i], qd[..., j])
                a = a + math.vxs(subspace[i], qdd[..., j])
                v = s_qd if v is None else v + s_qd
                a = a + math.mxv(math.spatial_skew(v), s_qd)
            vel[i], acc[i] = v, a
        f = math.mxv(inertia[i], acc[i])
        if vel[i] is not None:
            f = f + math.mxv(math.spatial_skew_star(vel[i]), math.mxv(inertia[i], vel[i]))
        force[i] = f

    tau = [None] * n
    for i in algo._rev_node_indices:
        if i == root:
            continue
        j = joint_of[i]
        if j is not None:
            tau[j] = math.mxv(math.swapaxes(subspace[i], -2, -1), force[i])
        p = parents[i]
        force[p] = force[p] + math.mxv(math.swapaxes(xup[i], -2, -1), force[i])
    missing = [k for k in range(n) if tau[k] is None]
    if missing:  # every joint of the chain is on the tree (adam built it from the names)
        raise ValueError(f"joints {missing} are not in adam's tree")
    return ca.vertcat(*[t.array for t in tau])
