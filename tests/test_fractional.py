"""The fractional-derivative engine (C) through foptsmc.FractionalDerivative.

Analytic Riemann-Liouville values (lower terminal 0), see docs/background.md.
Tolerances come from GL's own first-order error.  Write f = f(0) H + g with g(0) = 0 and
g smooth; then

    h^-q sum_k w_k f(t - k h) = D^q f(t) - (q h / 2) ( D^(q+1) g(t) + f(0) t^(-q-1) / Gamma(1-q) )
                                + O(h^2)

(the second term is the jump at t = 0; both terms were checked to give the measured error,
which halves with h).  Each case is checked against 3 times the magnitude of that leading
term (evaluated from the same analytic formulas one order higher), plus 1e-12 relative for
rounding.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import gamma, rgamma

import foptsmc
from foptsmc.reference import FullMemoryGL, gl_weights


def mittag_leffler(a: float, b: float, z: float, terms: int = 200) -> float:
    k = np.arange(terms)
    with np.errstate(over="ignore", invalid="ignore"):
        logs = k * np.log(abs(z)) if z != 0 else np.where(k == 0, 0.0, -np.inf)
        vals = np.sign(z) ** k * np.exp(logs) * rgamma(a * k + b) if z != 0 else \
            np.where(k == 0, rgamma(b), 0.0)
    return float(np.nansum(vals))


def rl(kind: str, q: float, t: float) -> float:
    """D^q f(t) for the test functions (valid for q in (0, 3) by analytic continuation)."""
    if kind == "step":
        return t ** -q * rgamma(1 - q)
    if kind == "t":
        return gamma(2) * rgamma(2 - q) * t ** (1 - q)
    if kind == "t2":
        return gamma(3) * rgamma(3 - q) * t ** (2 - q)
    if kind == "exp":
        return t ** -q * mittag_leffler(1, 1 - q, t)
    if kind == "sin":
        return t ** (1 - q) * mittag_leffler(2, 2 - q, -t * t)
    raise KeyError(kind)


FUNCS = {"step": lambda t: np.ones_like(t), "t": lambda t: t, "t2": lambda t: t * t,
         "exp": np.exp, "sin": np.sin}


def test_reference_examples():
    assert rl("step", 0.01, 1.0) == pytest.approx(0.9941622992, abs=1e-10)
    assert rl("t2", 1.01, 1.0) == pytest.approx(2.0084086853, abs=1e-10)


@pytest.mark.parametrize("order", [0.01, 0.3, 0.5, 0.9, 1.01, 1.5])
@pytest.mark.parametrize("kind", sorted(FUNCS))
def test_analytic_values(order, kind):
    h = 1e-3
    times = [0.25, 0.5, 1.0]
    n = int(round(times[-1] / h))
    samples = FUNCS[kind](np.arange(n + 1) * h)
    d = foptsmc.FractionalDerivative(order, h)
    out = np.array([d.step(x)[0] for x in samples])
    for t in times:
        k = int(round(t / h))
        exact = rl(kind, order, t)
        f0 = float(FUNCS[kind](np.array(0.0)))
        smooth = rl(kind, order + 1, t) - f0 * rl("step", order + 1, t)
        jump = f0 * t ** (-order - 1) * rgamma(1 - order)
        leading = order * h / 2 * (abs(smooth) + abs(jump))
        tol = 3 * leading + 1e-12 * max(1.0, abs(exact))
        assert abs(out[k] - exact) <= tol, (kind, order, t, out[k], exact, tol)


def _chattering_sign(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    x = np.where(rng.random(n) < 0.5, -1.0, 1.0)
    x[n // 5: n // 2] = 1.0          # a long constant stretch (a reaching phase)
    x[3 * n // 4: 3 * n // 4 + 2000] = -1.0
    return x


@pytest.mark.parametrize("alpha", [0.01, 0.5])
def test_soe_matches_direct_full_memory_sum(alpha):
    """Default design (tolerance 1e-10): max |error| of D^alpha below 1e-8 over 60 000
    samples (the kernel error, ~1e-10 relative, times sum |w_k| <= 2, times dt^-alpha)."""
    n, dt = 60000, 1e-4
    x = _chattering_sign(n, 1)
    soe = foptsmc.FractionalDerivative(alpha, dt)
    ref = FullMemoryGL(alpha, dt, 1, n)
    err = 0.0
    for k in range(n):
        err = max(err, abs(soe.step(x[k])[0] - ref.step(x[k : k + 1])[0][0]))
    assert err < 1e-8


def _trapezoid_only_terms(alpha, dt=1e-4, horizon=3600.0, tol=1e-10, window=64):
    """K of the earlier design (trapezoid rule in ln s alone, margin 3, window 64)."""
    n_max = math.ceil(horizon / dt) + window
    lt = math.log(1 / tol) + 3.0
    s_min = tol ** (1 / (1 + alpha)) / (3 * n_max)
    return math.ceil((math.log(lt / window) - math.log(s_min)) / (math.pi ** 2 / lt)) + 1


@pytest.mark.parametrize("alpha", [0.01, 0.05, 0.2, 0.5, 0.8, 0.95, 0.99])
def test_soe_design_rule_kernel(alpha):
    """The design rule for orders across (0, 1): the engine's response to a unit impulse is
    dt^-alpha times its kernel, so it must equal the exact GL weights -- to rounding inside
    the exact window, to 3 x the design tolerance (1e-10) beyond it (measured: 1.8e-11 at
    alpha = 0.01 ... 2.5e-10 at 0.99) -- with fewer terms than the trapezoid rule alone
    (at most 60 % of its 108 for the controller's alpha = 0.01)."""
    n, dt = 300_000, 1e-4
    d = foptsmc.FractionalDerivative(alpha, dt)
    x = np.zeros(n)
    x[0] = 1.0
    kernel = d.run(x)[:, 0] * dt ** alpha
    rel = np.abs(kernel / gl_weights(alpha, n) - 1.0)
    assert rel[: d.window].max() < 1e-14
    assert rel[d.window:].max() < 3e-10
    assert d.terms < _trapezoid_only_terms(alpha)
    if alpha == 0.01:
        assert d.terms <= 0.6 * _trapezoid_only_terms(alpha) and d.terms <= 64


def test_differencing_identity():
    """Order 1 + alpha from the engine equals GL of order 1 + alpha with full memory:
    to 1e-12 relative, plus the worst-case rounding of summing k + 1 terms of magnitude
    dt^-(1+alpha) |w_j| (about (k+1) eps sum |w_j| dt^-(1+alpha), twice: both sides), which
    is what is left where the value itself is near zero."""
    n, dt, alpha = 4000, 1e-4, 0.01
    x = _chattering_sign(n, 2)
    eng = foptsmc.FractionalDerivative(1 + alpha, dt, method="gl", memory=n)
    w = gl_weights(1 + alpha, n)
    abs_w = np.cumsum(np.abs(w))
    eps = np.finfo(float).eps
    for k in range(n):
        y = eng.step(x[k])[0]
        direct = dt ** -(1 + alpha) * np.dot(w[: k + 1], x[k::-1])
        rounding = 2 * (k + 1) * eps * abs_w[k] * dt ** -(1 + alpha)
        assert abs(y - direct) <= 1e-12 * abs(direct) + rounding, (k, y, direct)


def test_sign_flip_impulse():
    """fractional.md: a flip of sign from -1 to +1 gives 2 h^-(1+alpha) = 21 929.6."""
    d = foptsmc.FractionalDerivative(1.01, 1e-4, method="gl", memory=100000)
    for _ in range(5000):
        d.step(-1.0)
    y = d.step(1.0)[0]
    before = d.step(1.0)[0]
    assert y == pytest.approx(2 * 1e-4 ** -1.01, rel=2e-3)
    assert before == pytest.approx(-219.3, rel=5e-3)


def test_repeatable_and_reset():
    x = _chattering_sign(3000, 3)
    a = foptsmc.FractionalDerivative(0.3, 1e-3, channels=1)
    first = np.array([a.step(v)[0] for v in x])
    a.reset()
    again = np.array([a.step(v)[0] for v in x])
    np.testing.assert_array_equal(first, again)
    b = foptsmc.FractionalDerivative(0.3, 1e-3)
    np.testing.assert_array_equal(first, [b.step(v)[0] for v in x])


def test_multichannel_equals_single():
    x = np.stack([_chattering_sign(2000, s) for s in (4, 5, 6)], axis=1)
    multi = foptsmc.FractionalDerivative(0.5, 1e-3, channels=3)
    singles = [foptsmc.FractionalDerivative(0.5, 1e-3) for _ in range(3)]
    for row in x:
        m = multi.step(row)
        np.testing.assert_array_equal(m, [s.step(v)[0] for s, v in zip(singles, row, strict=True)])


@pytest.mark.parametrize("kwargs,match", [
    (dict(order=1.0, dt=1e-3), "order"),
    (dict(order=0.0, dt=1e-3), "order"),
    (dict(order=2.5, dt=1e-3), "order"),
    (dict(order=float("nan"), dt=1e-3), "order"),
    (dict(order=0.5, dt=0.0), "dt"),
    (dict(order=0.5, dt=-1e-3), "dt"),
    (dict(order=0.5, dt=1e-3, channels=0), "channels"),
    (dict(order=0.5, dt=1e-3, channels=2.5), "channels"),
    (dict(order=0.5, dt=1e-3, method="fft"), "method"),
    (dict(order=0.5, dt=1e-3, method="gl", memory=0), "memory"),
    (dict(order=0.5, dt=1e-3, memory=-5), "memory"),
    (dict(order=0.5, dt=1e-3, horizon=-1.0), "horizon"),
    (dict(order=0.5, dt=1e-3, tolerance=1.0), "tolerance"),
])
def test_invalid_configuration(kwargs, match):
    with pytest.raises(ValueError, match=match):
        foptsmc.FractionalDerivative(**kwargs)


def test_invalid_samples_leave_state_unchanged():
    d = foptsmc.FractionalDerivative(0.5, 1e-3, channels=2)
    d.step([1.0, -1.0])
    with pytest.raises(ValueError, match="NaN or Inf"):
        d.step([np.nan, 1.0])
    with pytest.raises(ValueError, match="shape"):
        d.step([1.0, 2.0, 3.0])
    assert d.samples == 1
    ref = foptsmc.FractionalDerivative(0.5, 1e-3, channels=2)
    ref.step([1.0, -1.0])
    np.testing.assert_array_equal(d.step([0.5, 0.5]), ref.step([0.5, 0.5]))
