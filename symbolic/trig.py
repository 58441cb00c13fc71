"""sin q and cos q of a joint angle as straight-line arithmetic (no libm call).

A joint's rotation (the transforms of :mod:`symbolic.rnea` and :mod:`symbolic.aba`) needs
only cos q_j and sin q_j.  Generated as ``sin(q)`` and ``cos(q)``, each pair is one call of
the C library's ``sincos`` (the compiler merges them): for the Panda's articulated-body
plant, six calls took about a quarter of an evaluation (measured in
``docs/dynamics-vs-pinocchio.md``), partly because every call makes the compiler save the
expression's live values around it.  :func:`sincos` writes the same function as
arithmetic the compiler schedules with the rest of the pass: the classic argument
reduction and kernels of fdlibm (Sun Microsystems, 1993; the algorithms of FreeBSD's
``e_rem_pio2.c``, ``k_sin.c`` and ``k_cos.c``), branch-free:

* reduction: k = nearest integer to q 2/pi (by adding and subtracting 1.5 * 2^52, exact for
  |q 2/pi| < 2^51), r = q - k pi/2 carried as a head y0 and a tail y1 with pi/2 split into
  33-bit parts (118 bits: k times a part is exact for |k| < 2^20, so |q| < 1.6e6 rad keeps
  the full accuracy; beyond, the error stays below about ulp(q), the input's own
  uncertainty);
* kernels: the minimax polynomials of degree 13 (sin) and 14 (cos) on [-pi/4, pi/4];
* quadrant: m = k - 4 round(k / 4) in {-2, ..., 2}, then with v = |m|: cos(k pi/2) = 1 - v
  and sin(k pi/2) = m (2 - v) (exact small integers), and
  sin q = cos(k pi/2) sin r + sin(k pi/2) cos r,  cos q = cos(k pi/2) cos r - sin(k pi/2) sin r,
  where one product of each is an exact zero, so each result is the kernel's value exactly.

Accuracy (``tests/test_trig.py``): within 1 ulp of the C library's sin and cos (measured
against numpy's over dense grids, near the multiples of pi/2, and to |q| = 1e5).  The C
code and the Python reference evaluate the same operations, so they agree bit for bit.
CasADi folds (x + c) - c to x, so the rounding constant is added and then its negative
added (not folded).
"""
from __future__ import annotations

import casadi as ca

#: 1.5 * 2^52: x + ROUND - ROUND is x rounded to the nearest integer (ties to even)
ROUND = 6755399441055744.0
TWO_OVER_PI = 6.36619772367581382433e-01
# pi/2 = PIO2_1 + PIO2_2 + PIO2_2T (PIO2_1, PIO2_2: 33 significant bits)
PIO2_1 = 1.57079632673412561417e+00
PIO2_2 = 6.07710050630396597660e-11
PIO2_2T = 2.02226624879595063154e-21
# fdlibm's kernel coefficients (k_sin.c, k_cos.c)
S = (-1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04,
     2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10)
C = (4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05,
     -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11)


def _nearest(x):
    """x rounded to the nearest integer (|x| < 2^51), written so that CasADi keeps it."""
    return (x + ROUND) + (-ROUND)


def sincos(q):
    """(sin q, cos q) of a scalar SX (or any CasADi scalar), as arithmetic only."""
    k = _nearest(q * TWO_OVER_PI)
    # r = q - k pi/2 = y0 + y1 (fdlibm's __ieee754_rem_pio2, two rounds, no branches)
    t = q - k * PIO2_1  # exact (k PIO2_1 is, and Sterbenz)
    w = k * PIO2_2
    r = t - w
    w = k * PIO2_2T - ((t - r) - w)
    y0 = r - w
    y1 = (r - y0) - w
    z = y0 * y0
    # __kernel_sin(y0, y1, 1)
    v = z * y0
    rs = S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5])))
    sin_r = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * S[0])
    # __kernel_cos(y0, y1) (FreeBSD's branch-free form)
    hz = 0.5 * z
    w = 1.0 - hz
    rc = z * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5])))))
    cos_r = w + (((1.0 - w) - hz) + (z * rc - y0 * y1))
    # the quadrant: k mod 4 as m in {-2, ..., 2}
    m = k - 4.0 * _nearest(0.25 * k)
    va = ca.fabs(m)
    cq = 1.0 - va        # cos(k pi/2)
    sq = m * (2.0 - va)  # sin(k pi/2)
    return cq * sin_r + sq * cos_r, cq * cos_r - sq * sin_r
