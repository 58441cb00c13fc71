"""Symbolic core of foptsmc: the one place where the equations are written.

Every equation of the product lives in this package, as CasADi SX expressions:

* :mod:`.puma560`     -- PUMA 560 three-joint dynamics of Armstrong, Khatib & Burdick (1986),
                         the robot model of the paper's eq. (3);
* :mod:`.scenario`    -- the paper's Section 4: desired trajectory x_d(t), uncertainty v_u and
                         disturbance v_d;
* :mod:`.foptsmc_law` -- sliding surface (eq. 6) and the corrected control law (eq. 10);
* :mod:`.functions`   -- the named :class:`casadi.Function` objects built from the above, which
                         both the code generator and the Python reference simulation use;
* :mod:`.codegen`     -- writes ``generated/`` from those functions (``--check`` for drift).

The package is installed as ``foptsmc.symbolic`` and is importable from a source tree as
``symbolic``.
"""
