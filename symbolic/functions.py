"""Named CasADi functions built from the symbolic core.

These are the only objects that leave ``symbolic/``: the code generator emits them as C
and the Python reference simulation calls them directly.  Their names are the C symbols of
the generated code.

Two groups:

* :func:`robot_functions` -- everything that depends on the arm, for any
  :class:`~symbolic.robot.RobotModel`: its model terms (M, h, G), the plant of eq. (3) and
  both control laws (eq. 6 and 10; the comparison controller).  The C runtime reaches them
  through a robot descriptor (``fop_robot_desc`` in ``foptsmc.h``);
* :func:`shared_functions` -- what does not: the paper's trajectory (Section 4), the
  sinusoid trajectory per joint and the predefined-time bounds (eq. 20, 28).

The built-in library holds the shared functions and the PUMA 560's robot functions under
the prefix ``fopgen_``; a generated robot package holds one robot's under
``fopgen_<name>_``.
"""
from __future__ import annotations

import functools

import casadi as ca

from . import baseline_law, foptsmc_law, puma560, scenario, trajectories
from .robot import RobotModel

N = puma560.N_JOINTS

#: Runtime parameter vector of the generated plant.
PLANT_PARAM_NAMES = ("disturbance_scale",)

#: Robot functions in descriptor order: short name -> (input names, output names).
ROBOT_SIGNATURES = {
    "mass": (("q",), ("M",)),
    "bias": (("q", "qd"), ("h",)),
    "gravity": (("q",), ("G",)),
    "coriolis": (("q", "qd"), ("C",)),
    "plant": (("t", "q", "qd", "tau", "p"), ("M", "force")),
    "foptsmc_switch": (("q", "q_des", "p"), ("sign_e",)),
    "foptsmc_law": (("q", "qd", "q_des", "qd_des", "qdd_des", "d_alpha_sign_e",
                     "d_1alpha_sign_e", "p"), ("tau", "sigma")),
    "baseline_switch": (("q", "qd", "q_des", "qd_des", "p"), ("sign_s",)),
    "baseline_law": (("q", "qd", "q_des", "qd_des", "qdd_des", "d_alpha_sign_s", "khat", "p"),
                     ("tau", "s", "khat_dot")),
    # foptsmc_law in two halves, what the C controller calls (see
    # foptsmc_law.surface_and_powers); descriptor ABI 3.
    "foptsmc_surface": (("q", "qd", "q_des", "qd_des", "d_alpha_sign_e", "p"),
                        ("sigma", "powers")),
    "foptsmc_torque": (("q", "qd", "q_des", "qd_des", "qdd_des", "d_1alpha_sign_e", "sigma",
                        "powers", "p"), ("tau",)),
}


def plant_force(robot: RobotModel, t, q, qd, tau, p) -> ca.SX:
    """Right-hand side of eq. (3) solved for M qdd:
    ``M qdd = tau + s (v_1 + ...) - h``, with the robot's uncertainty terms v_i (the paper's
    v_d, v_u for the PUMA, or a user's disturbance d(t, q, qd), see
    :meth:`RobotModel.plant_uncertainty`) scaled by the runtime disturbance scale s = p[0].

    The n x n solve is done by the caller (Cholesky in C, LAPACK in the Python reference),
    which also detects an inertia matrix that is not positive definite.  ``t`` is an input
    so that time-varying terms are generated into the plant.
    """
    scale = p[0]
    force = tau
    for term in robot.plant_uncertainty(t, q, qd):
        force = force + scale * term
    for term in robot.bias_terms(q, qd):
        force = force - term
    return force


def robot_functions(robot: RobotModel, prefix: str) -> dict[str, ca.Function]:
    """The robot's generated functions (see :data:`ROBOT_SIGNATURES`), named
    ``prefix + short name``.  ``coriolis`` only if the model has C(q, qd)."""
    n = robot.n
    q, qd, tau = (ca.SX.sym(s, n) for s in ("q", "qd", "tau"))
    q_des, qd_des, qdd_des = (ca.SX.sym(s, n) for s in ("q_des", "qd_des", "qdd_des"))
    da, d1a = ca.SX.sym("d_alpha_sign_e", n), ca.SX.sym("d_1alpha_sign_e", n)
    ds, khat = ca.SX.sym("d_alpha_sign_s", n), ca.SX.sym("khat", n)
    sigma_in = ca.SX.sym("sigma", n)
    powers_in = ca.SX.sym("powers", len(foptsmc_law.POWER_NAMES) * n)
    t = ca.SX.sym("t")
    pp = ca.SX.sym("p", len(PLANT_PARAM_NAMES))
    p, k = foptsmc_law.param_symbols()
    pb, kb = baseline_law.param_symbols()

    # densify: the C side reads every output as a dense, column-major array.
    m = ca.densify(robot.mass(q))
    expr = {
        "mass": ([q], [m]),
        "bias": ([q, qd], [ca.densify(robot.bias(q, qd))]),
        "gravity": ([q], [ca.densify(robot.gravity(q))]),
        "plant": ([t, q, qd, tau, pp], [m, ca.densify(plant_force(robot, t, q, qd, tau, pp))]),
        "foptsmc_switch": ([q, q_des, p],
                           [ca.densify(foptsmc_law.switching_signal(q, q_des, k))]),
        "foptsmc_law": ([q, qd, q_des, qd_des, qdd_des, da, d1a, p],
                        [ca.densify(v) for v in foptsmc_law.control_law(
                            robot, q, qd, q_des, qd_des, qdd_des, da, d1a, k)]),
        "baseline_switch": ([q, qd, q_des, qd_des, pb],
                            [ca.densify(baseline_law.switching_signal(
                                q, qd, q_des, qd_des, kb))]),
        "baseline_law": ([q, qd, q_des, qd_des, qdd_des, ds, khat, pb],
                         [ca.densify(v) for v in baseline_law.control_law(
                             robot, q, qd, q_des, qd_des, qdd_des, ds, khat, kb)]),
    }
    surface = foptsmc_law.surface_and_powers(q, qd, q_des, qd_des, da, k)
    expr["foptsmc_surface"] = ([q, qd, q_des, qd_des, da, p], [ca.densify(v) for v in surface])
    expr["foptsmc_torque"] = ([q, qd, q_des, qd_des, qdd_des, d1a, sigma_in, powers_in, p],
                              [ca.densify(foptsmc_law.torque(robot, q, qd, q_des, qd_des,
                                                             qdd_des, d1a, sigma_in,
                                                             powers_in, k))])
    if robot.coriolis is not None:
        expr["coriolis"] = ([q, qd], [ca.densify(robot.coriolis(q, qd))])
    out = {}
    for short, (names_in, names_out) in ROBOT_SIGNATURES.items():
        if short not in expr:
            continue
        args, res = expr[short]
        # Common subexpressions (M and h share a chain's kinematics; the trajectory-free law
        # repeats sin/cos of q) are evaluated once: the same operations on the same values,
        # so the same results, bit for bit, with less work.
        res = ca.cse(res)
        out[short] = ca.Function(prefix + short, args, res, list(names_in), list(names_out))
    return out


def shared_functions() -> list[ca.Function]:
    """Robot-independent functions of the built-in library."""
    t = ca.SX.sym("t")
    n_joints = ca.SX.sym("n")
    p, k = foptsmc_law.param_symbols()
    xd, xd_dot, xd_ddot = (ca.densify(v) for v in scenario.desired_trajectory(t))
    c, a, w, ph = (ca.SX.sym(s) for s in ("center", "amplitude", "omega", "phase"))
    sq, sqd, sqdd = trajectories.sinusoid(t, c, a, w, ph)
    dur, q0, qd0, tq, tqd, tqdd = (ca.SX.sym(s) for s in
                                   ("duration", "q0", "qd0", "task_q", "task_qd", "task_qdd"))
    bq, bqd, bqdd = trajectories.smooth_start(t, dur, q0, qd0, tq, tqd, tqdd)
    return [
        ca.Function("fopgen_paper_trajectory", [t], [xd, xd_dot, xd_ddot],
                    ["t"], ["q_des", "qd_des", "qdd_des"]),
        ca.Function("fopgen_sinusoid", [t, c, a, w, ph], [sq, sqd, sqdd],
                    ["t", "center", "amplitude", "omega", "phase"],
                    ["q_des", "qd_des", "qdd_des"]),
        ca.Function("fopgen_smooth_start", [t, dur, q0, qd0, tq, tqd, tqdd], [bq, bqd, bqdd],
                    ["t", "duration", "q0", "qd0", "task_q", "task_qd", "task_qdd"],
                    ["q_des", "qd_des", "qdd_des"]),
        ca.Function("fopgen_predefined_time_bound", [p, n_joints],
                    list(foptsmc_law.predefined_time_bound(k["a1"], k["a2"], k["b1"], k["b2"],
                                                           k["eta"], k["mu"], n_joints)),
                    ["p", "n"], ["T1", "T2"]),
    ]


@functools.lru_cache(maxsize=None)
def puma560_functions() -> dict[str, ca.Function]:
    """The PUMA 560's robot functions as built into the library (prefix ``fopgen_``)."""
    return robot_functions(puma560.model(), "fopgen_")


@functools.lru_cache(maxsize=None)
def all_functions() -> tuple[ca.Function, ...]:
    """Every function of the built-in library, in the order they appear in ``generated/``."""
    return tuple(puma560_functions().values()) + tuple(shared_functions())


def get(name: str) -> ca.Function:
    """The built-in function called ``name`` (with or without the ``fopgen_`` prefix)."""
    full = name if name.startswith("fopgen_") else "fopgen_" + name
    for f in all_functions():
        if f.name() == full:
            return f
    raise KeyError(f"no generated function named {full!r}")
