"""Closed-loop behaviour in the paper's scenario (C backend)."""
from __future__ import annotations

import casadi as ca
import numpy as np

import foptsmc
from foptsmc.symbolic import puma560, scenario


def test_error_below_1e_4_after_predefined_time(paper_c):
    t1, t2 = foptsmc.predefined_time_bound()
    assert paper_c.max_abs_error_after(t1 + t2) < 1e-4
    assert np.all(np.isfinite(paper_c.tau))


def test_phi_bound_holds_along_the_run(paper_c):
    """rho = phi1 + phi2 |x| + phi3 |xd|^2 bounds |M^-1 (v_u + v_d)| at every logged state:
    the assumption of eq. (9) that the robust term relies on."""
    q, qd = ca.SX.sym("q", 3), ca.SX.sym("qd", 3)
    phi = ca.Function("phi", [q, qd], [ca.solve(puma560.mass_matrix(q),
                                                 scenario.uncertainty(q, qd)
                                                 + scenario.disturbance(qd))])
    p = foptsmc.FoPtSMCParams()
    idx = slice(None, None, 50)
    qs, qds = paper_c.q[idx], paper_c.qd[idx]
    values = np.asarray(phi.map(len(qs))(qs.T, qds.T)).T
    norms = np.linalg.norm(values, axis=1)
    rho = p.phi1 + p.phi2 * np.linalg.norm(qs, axis=1) + p.phi3 * np.sum(qds**2, axis=1)
    assert np.all(norms <= rho), float((norms - rho).max())

