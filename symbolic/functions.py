"""Named CasADi functions built from the symbolic core.

These are the only objects that leave ``symbolic/``: the code generator emits them as C
(``generated/``) and the Python reference simulation calls them directly.  Their names
are the C symbols of the generated code.
"""
from __future__ import annotations

import functools

import casadi as ca

from . import baseline_law, foptsmc_law, puma560, scenario

N = puma560.N_JOINTS


def _vec(name: str, n: int = N) -> ca.SX:
    return ca.SX.sym(name, n)


@functools.lru_cache(maxsize=None)
def all_functions() -> tuple[ca.Function, ...]:
    """Every generated function, in the order they appear in ``generated/``."""
    q, qd, tau = _vec("q"), _vec("qd"), _vec("tau")
    q_des, qd_des, qdd_des = _vec("q_des"), _vec("qd_des"), _vec("qdd_des")
    da, d1a = _vec("d_alpha_sign_e"), _vec("d_1alpha_sign_e")
    t = ca.SX.sym("t")
    n_joints = ca.SX.sym("n")
    p, k = foptsmc_law.param_symbols()
    pb, kb = baseline_law.param_symbols()
    ds, khat = _vec("d_alpha_sign_s"), _vec("khat")

    # densify: the C side reads every output as a dense, column-major array.
    m = ca.densify(puma560.mass_matrix(q))
    c = ca.densify(puma560.coriolis_matrix(q, qd))
    g = ca.densify(puma560.gravity(q))
    # Plant of eq. (3): M qdd = tau + v_d + v_u - C qd - G.  The 3x3 solve is done by the
    # caller (Eigen's LLT in C, LAPACK in the Python reference), which also detects an
    # inertia matrix that is not positive definite.
    force = tau + scenario.disturbance(qd) + scenario.uncertainty(q, qd) - ca.mtimes(c, qd) - g
    xd, xd_dot, xd_ddot = (ca.densify(v) for v in scenario.desired_trajectory(t))
    law_tau, law_sigma = (ca.densify(v) for v in foptsmc_law.control_law(
        q, qd, q_des, qd_des, qdd_des, da, d1a, k))
    base_tau, base_s, base_khat_dot = (ca.densify(v) for v in baseline_law.control_law(
        q, qd, q_des, qd_des, qdd_des, ds, khat, kb))

    return (
        ca.Function("fopgen_mass", [q], [m], ["q"], ["M"]),
        ca.Function("fopgen_coriolis", [q, qd], [c], ["q", "qd"], ["C"]),
        ca.Function("fopgen_gravity", [q], [g], ["q"], ["G"]),
        ca.Function("fopgen_plant", [q, qd, tau], [m, ca.densify(force)],
                    ["q", "qd", "tau"], ["M", "force"]),
        ca.Function("fopgen_paper_trajectory", [t], [xd, xd_dot, xd_ddot],
                    ["t"], ["q_des", "qd_des", "qdd_des"]),
        ca.Function("fopgen_foptsmc_switch", [q, q_des],
                    [ca.densify(foptsmc_law.switching_signal(q, q_des))], ["q", "q_des"], ["sign_e"]),
        ca.Function("fopgen_foptsmc_law", [q, qd, q_des, qd_des, qdd_des, da, d1a, p],
                    [law_tau, law_sigma],
                    ["q", "qd", "q_des", "qd_des", "qdd_des",
                     "d_alpha_sign_e", "d_1alpha_sign_e", "p"],
                    ["tau", "sigma"]),
        ca.Function("fopgen_predefined_time_bound", [p, n_joints],
                    list(foptsmc_law.predefined_time_bound(k["a1"], k["a2"], k["b1"], k["b2"],
                                                           k["eta"], k["mu"], n_joints)),
                    ["p", "n"], ["T1", "T2"]),
        ca.Function("fopgen_baseline_switch", [q, qd, q_des, qd_des, pb],
                    [ca.densify(baseline_law.switching_signal(q, qd, q_des, qd_des, kb))],
                    ["q", "qd", "q_des", "qd_des", "p"], ["sign_s"]),
        ca.Function("fopgen_baseline_law", [q, qd, q_des, qd_des, qdd_des, ds, khat, pb],
                    [base_tau, base_s, base_khat_dot],
                    ["q", "qd", "q_des", "qd_des", "qdd_des", "d_alpha_sign_s", "khat", "p"],
                    ["tau", "s", "khat_dot"]),
    )


def get(name: str) -> ca.Function:
    """The function called ``name`` (with or without the ``fopgen_`` prefix)."""
    full = name if name.startswith("fopgen_") else "fopgen_" + name
    for f in all_functions():
        if f.name() == full:
            return f
    raise KeyError(f"no generated function named {name!r}")
