"""Named CasADi functions built from the symbolic core.

These are the only objects that leave ``symbolic/``: the code generator emits them as C
and the Python reference simulation calls them directly.  Their names are the C symbols of
the generated code.

Two groups:

* :func:`robot_functions` -- everything that depends on the arm, for any
  :class:`~symbolic.robot.RobotModel`: its model terms (M, h, G, M a + h) and the plant of
  eq. (3).  The C runtime reaches them through a robot descriptor (``fop_robot_desc`` in
  ``foptsmc.h``); the control laws are not in it: each law (``symbolic/laws/``) has its
  functions (:func:`law_functions`) and its own descriptor per robot (``fop_law_desc``);
* :func:`shared_functions` -- what does not: the paper's trajectory (Section 4), the
  sinusoid trajectory per joint and the predefined-time bounds (eq. 20, 28).

The built-in library holds the shared functions and the PUMA 560's robot functions under
the prefix ``fopgen_``; a generated robot package holds one robot's under
``fopgen_<name>_``.
"""
from __future__ import annotations

import functools

import casadi as ca

from . import foptsmc_law, law, laws, puma560, scenario, trajectories
from .robot import RobotModel

N = puma560.N_JOINTS

#: Runtime parameter vector of the generated plant.
PLANT_PARAM_NAMES = ("disturbance_scale",)

#: Robot functions in descriptor order: short name -> (input names, output names).  The
#: robot descriptor (ABI 4) is the arm only; each law has its own descriptor
#: (:mod:`.law_descriptor`, functions from :func:`.law.functions`).
ROBOT_SIGNATURES = {
    "mass": (("q",), ("M",)),
    "bias": (("q", "qd"), ("h",)),
    "gravity": (("q",), ("G",)),
    "coriolis": (("q", "qd"), ("C",)),
    "plant": (("t", "q", "qd", "tau", "p"), ("M", "force")),
    "inverse_dynamics": (("q", "qd", "a"), ("tau",)),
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
    q, qd, tau, acc = (ca.SX.sym(s, n) for s in ("q", "qd", "tau", "a"))
    t = ca.SX.sym("t")
    pp = ca.SX.sym("p", len(PLANT_PARAM_NAMES))

    # densify: the C side reads every output as a dense, column-major array.
    m = ca.densify(robot.mass(q))
    expr = {
        "mass": ([q], [m]),
        "bias": ([q, qd], [ca.densify(robot.bias(q, qd))]),
        "gravity": ([q], [ca.densify(robot.gravity(q))]),
        "plant": ([t, q, qd, tau, pp], [m, ca.densify(plant_force(robot, t, q, qd, tau, pp))]),
        "inverse_dynamics": ([q, qd, acc], [ca.densify(robot.inverse_dynamics(q, qd, acc))]),
    }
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
    """Every function of the built-in library's ``fopgen.c`` (the PUMA 560's robot functions
    and the shared ones), in the order they appear in ``generated/``."""
    return tuple(puma560_functions().values()) + tuple(shared_functions())


def law_functions(law_or_name, robot: RobotModel, prefix: str) -> dict[str, ca.Function]:
    """A law's generated functions for ``robot`` (:func:`symbolic.law.functions`); the law
    by name (built in) or a :class:`~symbolic.law.Law`."""
    spec = laws.get(law_or_name) if isinstance(law_or_name, str) else law_or_name
    return law.functions(spec, robot, prefix)


@functools.lru_cache(maxsize=None)
def puma560_law_functions(name: str) -> dict[str, ca.Function]:
    """The PUMA 560's functions of built-in law ``name`` (prefix ``fopgen_``):
    ``fopgen_<law>_signal``, ``_surface``, ``_torque`` as the law has them."""
    return law_functions(name, puma560.model(), "fopgen_")


def get(name: str) -> ca.Function:
    """The built-in function called ``name`` (with or without the ``fopgen_`` prefix): a
    robot or shared function, or a PUMA 560 law function ``<law>_<role>``."""
    full = name if name.startswith("fopgen_") else "fopgen_" + name
    for f in all_functions():
        if f.name() == full:
            return f
    for law_name in laws.names():
        for f in puma560_law_functions(law_name).values():
            if f.name() == full:
                return f
    raise KeyError(f"no generated function named {full!r}")
