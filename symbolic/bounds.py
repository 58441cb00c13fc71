"""Gains for chosen predefined-time bounds: eq. (20) and (28) inverted, on plain floats.

No CasADi here, so that ``foptsmc.gains_for_settling_time`` works without loading it; the
symbolic bounds themselves (for code generation) are
:func:`symbolic.foptsmc_law.predefined_time_bound`, which re-exports this function.
"""
from __future__ import annotations

import math


def gains_for_settling_time(t1, t2, eta, mu, n=3) -> tuple[float, float]:
    """(a, b) with a1 = a2 = a and b1 = b2 = b whose bounds (eq. 20, 28) are (t1, t2):
    a = pi / (eta t1 n^(-eta/8)),  b = pi / (mu t2 n^(-mu/8))."""
    a = math.pi / (eta * t1 * n ** (-eta / 8))
    b = math.pi / (mu * t2 * n ** (-mu / 8))
    return a, b
