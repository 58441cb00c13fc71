"""The FoPtSMC law: sliding surface (paper eq. 6) and control law (eq. 10, corrected).

Notation (elementwise on R^n, n joints of any :class:`~symbolic.robot.RobotModel`)::

    e = x - x_d,  edot = xd - xd_d,  sig(z)^p = |z|^p sign(z)

Sliding surface, eq. (6), as printed::

    sigma = a1 sig(e)^(1+eta/2) + a2 sig(e)^(1-eta/2) + a3 D^alpha sign(e) + edot

Control law, eq. (10) with the corrections of ``foptsmc-notes.md`` (``a2 (1 - eta/2)`` in
the fourth row, and ``C xd + G`` outside the M bracket), which gives the closed loop of
eq. (12)::

    v = h + M ( xdd_d - a1 (1+eta/2) |e|^(eta/2) edot - a2 (1-eta/2) |e|^(-eta/2) edot
                       - a3 D^(alpha+1) sign(e) - rho sign(sigma)
                       - b1 sig(sigma)^(1+mu/2) - b2 sig(sigma)^(1-mu/2) )
    rho = phi1 + phi2 ||x|| + phi3 ||xd||^2,   h = C(x, xd) xd + G(x)

The fractional terms D^alpha sign(e) and D^(alpha+1) sign(e) are *inputs*: they carry the
memory of the whole run and are computed by the fractional-derivative engine (``csrc/``
in C, ``foptsmc.reference`` in Python) from ``sign(e)``, which :func:`switching_signal`
provides.  The gains are a runtime parameter vector laid out as :data:`PARAM_NAMES`.

The singular term ``|e|^(-eta/2) edot`` (paper: "= 0 if e = 0") is controlled by the
parameter ``e_min``: ``e_min = 0`` is the paper's rule (0 at e = 0 exactly, |e|^(-eta/2)
otherwise); ``e_min > 0`` floors |e| at e_min, so the factor never exceeds e_min^(-eta/2).

Boundary layers (options beyond the paper; 0, the default, is the paper's law bit for bit),
with sat(y) = min(1, max(-1, y)):

* ``boundary_layer = phi > 0`` replaces sign(sigma) in the robust term rho sign(sigma) of
  eq. (10) by sat(sigma / phi);
* ``error_layer = eps > 0`` replaces sign(e), the input of the fractional terms
  D^alpha sign(e) (eq. 6) and D^(1+alpha) sign(e) (eq. 10), by sat(e / eps).

What they cost in theory: the finite- and predefined-time arguments of Section 3 (eq. 12-28)
use sign() -- the reaching argument needs rho sign(sigma) to dominate the disturbance for
every sigma != 0, and D^(1+alpha) sign(e) is the impulse train that makes the sliding
motion exact.  Inside a layer the corrective action is proportional, so sigma (and then e)
converges in predefined time only to a band of the order of the layer, not to 0; outside
the layer the law is the paper's.  What they buy (chattering: total variation and
high-frequency content of tau) is measured, not proved: ``foptsmc reproduce``'s practice
section and the README.
"""
from __future__ import annotations

import casadi as ca

from .bounds import gains_for_settling_time  # noqa: F401  (casadi-free, re-exported)
from .robot import RobotModel

#: Order of the runtime parameter vector ``p`` of the generated law.
PARAM_NAMES = ("a1", "a2", "a3", "b1", "b2", "eta", "mu", "phi1", "phi2", "phi3", "e_min",
               "boundary_layer", "error_layer")


def param_symbols() -> tuple[ca.SX, dict[str, ca.SX]]:
    """The parameter vector and a name -> element mapping."""
    p = ca.SX.sym("p", len(PARAM_NAMES))
    return p, {name: p[i] for i, name in enumerate(PARAM_NAMES)}


def sig(z: ca.SX, power) -> ca.SX:
    """sig(z)^p = |z|^p sign(z), elementwise (0 at z = 0 for p > 0)."""
    return ca.fabs(z) ** power * ca.sign(z)


def power(x: ca.SX, p) -> ca.SX:
    """x^p for x >= 0 and p > 0 as exp(p log x) (0 at x = 0; NaN and inf propagate), the
    form the law's fractional powers are generated in: glibc's exp and log together cost
    about 20 % less than its pow (measured in the README, "Speed near the floor") and give
    the same value to a relative error of about |p log x| 1.1e-16: ~2e-15 for the law's
    bases (1e-12 ... 1e2), < 1e-14 for 1e-39 < x < 1e39, at most ~1e-13 for any double
    (5.5e-14 measured at x = 2e-277, p = 0.49).  x = 0 takes a branch of its own, so that no branch evaluates log(0)
    (no divide-by-zero flag for a loop that traps floating-point exceptions)."""
    zero = x == 0
    safe = ca.if_else(zero, 1, x)
    return ca.if_else(zero, 0, ca.exp(p * ca.log(safe)))


class Powers:
    """|z|^p, |z|^(-p), |z|^(1+p) and |z|^(1-p) (0 < p < 1) of one base from a single
    :func:`power` and one division: |z|^(1+p) = |z| |z|^p, |z|^(1-p) = |z| |z|^(-p), and
    |z|^(-p) = 1 / |z|^p, taken as 0 at z = 0 (so |z|^(1-p) is 0 there), elementwise.  The
    law needs these of e (p = eta/2) and of sigma (p = mu/2): two powers per joint instead
    of six; the results differ from separate pow calls by rounding only."""

    def __init__(self, z: ca.SX, p):
        self.abs = ca.fabs(z)
        self.sign = ca.sign(z)
        self.p = power(self.abs, p)
        self.up = self.abs * self.p
        positive = self.p > 0
        safe = ca.if_else(positive, self.p, 1)  # no 1/0 in the branch not taken
        self.inv = ca.if_else(positive, 1 / safe, 0)
        self.down = self.abs * self.inv

    def sig_up(self) -> ca.SX:
        """sig(z)^(1+p)."""
        return self.up * self.sign

    def sig_down(self) -> ca.SX:
        """sig(z)^(1-p)."""
        return self.down * self.sign


def singular_factor(e_powers: Powers, eta, e_min) -> ca.SX:
    """|e|^(-eta/2) with the behaviour at e = 0 made explicit (see module docstring):
    max(|e|, e_min)^(-eta/2) = 1 / max(|e|^(eta/2), e_min^(eta/2)) (pow is increasing),
    0 where both are 0 -- that is |e|^(-eta/2) of :class:`Powers` where |e|^(eta/2) is the
    larger, else 1 / e_min^(eta/2), one division per call shared by the joints."""
    floor = power(e_min, eta / 2)
    # Guard the base so that no branch evaluates 1 / 0 = inf.
    inv_floor = ca.if_else(floor > 0, 1 / ca.if_else(floor > 0, floor, 1), 0)
    return ca.if_else(e_powers.p >= floor, e_powers.inv, inv_floor)


def sat(y: ca.SX) -> ca.SX:
    """sat(y) = min(1, max(-1, y)), elementwise (NaN stays NaN), as comparisons and selects,
    which the C compiler keeps inline (CasADi's fmin/fmax are calls into libm)."""
    return ca.if_else(y > 1, 1, ca.if_else(y < -1, -1, y))


def layered_sign(z: ca.SX, layer) -> ca.SX:
    """sign(z) for ``layer = 0`` (the paper's law, bit for bit: the other branch adds an
    exact 0), sat(z / layer) for ``layer > 0`` (a boundary layer of half-width ``layer``)."""
    safe = ca.if_else(layer > 0, layer, 1)  # no 0/0 in the branch that is not taken
    return ca.if_else(layer > 0, sat(z / safe), ca.sign(z))


def switching_signal(q: ca.SX, q_des: ca.SX, k=None) -> ca.SX:
    """sign(e), e = x - x_d: the signal whose fractional derivatives the law needs
    (D^alpha sign(e) in eq. 6, D^(1+alpha) sign(e) in eq. 10); with the option
    ``error_layer = eps > 0``, sat(e / eps) instead (see the module docstring)."""
    e = q - q_des
    if k is None:
        return ca.sign(e)
    return layered_sign(e, k["error_layer"])


def sliding_surface(e, edot, d_alpha_sign_e, k, e_powers: Powers | None = None) -> ca.SX:
    """sigma(t) of eq. (6) (``e_powers``: :class:`Powers` of e with p = eta/2, if the caller
    has them)."""
    pw = e_powers if e_powers is not None else Powers(e, k["eta"] / 2)
    return (k["a1"] * pw.sig_up() + k["a2"] * pw.sig_down()
            + k["a3"] * d_alpha_sign_e + edot)


def robust_gain(q, qd, k) -> ca.SX:
    """rho = phi1 + phi2 ||x|| + phi3 ||xd||^2, the bound on M^-1 (v_u + v_d) (after eq. 9)."""
    return k["phi1"] + k["phi2"] * ca.norm_2(q) + k["phi3"] * ca.sumsqr(qd)


#: Stacked in the ``powers`` vector of :func:`surface_and_powers` (n entries each).
POWER_NAMES = ("e_pow", "e_singular", "sigma_up", "sigma_down")


def surface_and_powers(q, qd, q_des, qd_des, d_alpha_sign_e, k) -> tuple[ca.SX, ca.SX]:
    """The first half of eq. (10): sigma of eq. (6) and every fractional power the bracket
    needs, stacked as :data:`POWER_NAMES`: |e|^(eta/2), the singular factor |e|^(-eta/2)
    (:func:`singular_factor`), |sigma|^(1+mu/2) and |sigma|^(1-mu/2).  All of the law's
    exp/log calls are here.  The C controller evaluates this and :func:`torque` as two
    generated functions: with the calls apart from the model's terms, few values are live
    across each libm call (the x86-64 ABI saves no floating-point register across a call),
    and the two halves cost about 20 % less than the fused law (README, "Speed near the
    floor"); :func:`control_law` composes them, the same operations on the same values."""
    e = q - q_des
    edot = qd - qd_des
    eta, mu = k["eta"], k["mu"]
    pe = Powers(e, eta / 2)  # |e|^(eta/2) and the powers of e derived from it
    sigma = sliding_surface(e, edot, d_alpha_sign_e, k, pe)
    ps = Powers(sigma, mu / 2)
    return sigma, ca.vertcat(pe.p, singular_factor(pe, eta, k["e_min"]), ps.up, ps.down)


def bracket(n: int, q, qd, q_des, qd_des, qdd_des, d_1alpha_sign_e, sigma, powers,
            k) -> tuple[ca.SX, ca.SX]:
    """The M bracket of eq. (10) from sigma and the ``powers`` of
    :func:`surface_and_powers`, as (nominal, full): ``nominal`` is the sliding-phase part
    (xdd_d and the terms of e, edot and D^(1+alpha) sign e that keep sigma at 0), ``full``
    adds the reaching and robust terms (rho sign(sigma), b1, b2).  ``full`` is summed in
    the order eq. (10) is written, so it is bit for bit the bracket of :func:`torque`; laws
    that bound their reaching phase (``symbolic/actuator_limits.py``) scale the difference."""
    e_pow, e_singular, sigma_up, sigma_down = (powers[i * n:(i + 1) * n] for i in range(4))
    edot = qd - qd_des
    eta = k["eta"]
    sign_sigma = ca.sign(sigma)
    rho = robust_gain(q, qd, k)
    nominal = (
        qdd_des
        - k["a1"] * (1 + eta / 2) * e_pow * edot
        - k["a2"] * (1 - eta / 2) * e_singular * edot
        - k["a3"] * d_1alpha_sign_e
    )
    full = (
        nominal
        - rho * layered_sign(sigma, k["boundary_layer"])
        - k["b1"] * (sigma_up * sign_sigma)
        - k["b2"] * (sigma_down * sign_sigma)
    )
    return nominal, full


def torque(robot: RobotModel, q, qd, q_des, qd_des, qdd_des, d_1alpha_sign_e, sigma,
           powers, k) -> ca.SX:
    """The second half of eq. (10): tau = h + M bracket (``robot.inverse_dynamics``) from
    sigma and the ``powers`` of :func:`surface_and_powers` (the bracket: :func:`bracket`)."""
    _, full = bracket(robot.n, q, qd, q_des, qd_des, qdd_des, d_1alpha_sign_e, sigma,
                      powers, k)
    return robot.inverse_dynamics(q, qd, full)


def control_law(robot: RobotModel, q, qd, q_des, qd_des, qdd_des, d_alpha_sign_e,
                d_1alpha_sign_e, k):
    """(tau, sigma) of eq. (10) corrected, with sigma from eq. (6), for ``robot``'s M(q)
    and h(q, qd) = C(q, qd) qd + G(q): :func:`surface_and_powers` then :func:`torque`."""
    sigma, powers = surface_and_powers(q, qd, q_des, qd_des, d_alpha_sign_e, k)
    tau = torque(robot, q, qd, q_des, qd_des, qdd_des, d_1alpha_sign_e, sigma, powers, k)
    return tau, sigma


def predefined_time_bound(a1, a2, b1, b2, eta, mu, n=3):
    """(T1, T2): sliding-phase bound of eq. (20) and reaching-phase bound of eq. (28).

    T1 = pi / (eta sqrt(a1 a2 n^(-eta/4))),  T2 = pi / (mu sqrt(b1 b2 n^(-mu/4))).
    Works on floats (returns floats) and on CasADi symbols (for code generation).
    """
    t1 = ca.pi / (eta * ca.sqrt(a1 * a2 * n ** (-eta / 4)))
    t2 = ca.pi / (mu * ca.sqrt(b1 * b2 * n ** (-mu / 4)))
    return t1, t2
