"""The loop core's plant interface (fop_plant_ops; issue 19, item 3): the library's own RK4
plant behind the interface gives the same run, bit for bit, as fop_loop_run with it, and
the interface's failures are reported by name."""
from __future__ import annotations

import numpy as np
import pytest

import foptsmc
from foptsmc._ffi import as_ptr, ffi, lib
from foptsmc.controller import create_c_controller
from foptsmc.simulate import create_c_plant

N = 1001  # samples (0.1 s at 10 kHz)


def _config():
    cfg = ffi.new("fop_loop_config *")
    lib.fop_loop_config_default(cfg)  # the paper's start and trajectory (PUMA 560)
    cfg.t_final = (N - 1) * 1e-4
    return cfg


def _log():
    arrays = {k: np.zeros((N, 3)) for k in ("q", "qd", "tau", "sigma")}
    log = ffi.new("fop_log *")
    log.capacity = N
    for k, v in arrays.items():
        setattr(log, k, as_ptr(v))
    return log, arrays


def _ops(plant, fail_at=None):
    """fop_plant_ops over a C plant, written in Python (cffi callbacks)."""
    state = {"calls": 0}

    @ffi.callback("int(void *, const double *, const double *)")
    def reset(ctx, q0, qd0):
        lib.fop_plant_set_time(plant, 0.0)
        return 0

    @ffi.callback("int(void *, double, double, const double *, double *, double *)")
    def advance(ctx, t, dt, tau, q, qd):
        state["calls"] += 1
        if fail_at is not None and state["calls"] == fail_at:
            return int(lib.FOP_ERR_NUMERIC)
        lib.fop_plant_set_time(plant, t)
        return lib.fop_plant_step(plant, q, qd, tau, dt, 1)

    @ffi.callback("const char *(void *)")
    def error(ctx):
        return message

    message = ffi.new("char[]", b"the test plant gave up")
    ops = ffi.new("fop_plant_ops *")
    ops.nq, ops.reset, ops.advance, ops.error = 3, reset, advance, error
    return ops, (reset, advance, error, message, state)


def test_own_plant_behind_the_interface_is_bit_identical():
    robot = foptsmc.Robot.puma560()
    ctl, _ = create_c_controller("foptsmc", None, 1e-4, None, robot)
    cfg = _config()
    log_a, a = _log()
    assert lib.fop_loop_run(ctl, create_c_plant(robot), cfg, log_a, ffi.NULL) == 0
    plant = create_c_plant(robot)
    ops, keep = _ops(plant)
    log_b, b = _log()
    assert lib.fop_loop_run_ops(ctl, ops, cfg, log_b, ffi.NULL) == 0
    assert keep[-1]["calls"] == N - 1
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])


def test_interface_errors_are_named():
    robot = foptsmc.Robot.puma560()
    ctl, _ = create_c_controller("foptsmc", None, 1e-4, None, robot)
    cfg = _config()
    plant = create_c_plant(robot)
    ops, keep = _ops(plant, fail_at=10)
    assert lib.fop_loop_run_ops(ctl, ops, cfg, ffi.NULL, ffi.NULL) == lib.FOP_ERR_NUMERIC
    assert "the test plant gave up" in ffi.string(lib.fop_last_error()).decode()
    ops.nq = 2
    assert lib.fop_loop_run_ops(ctl, ops, cfg, ffi.NULL, ffi.NULL) == lib.FOP_ERR_ROBOT
    assert "external plant has 2" in ffi.string(lib.fop_last_error()).decode()
    ops.nq = 3
    cfg.substeps = 2
    assert lib.fop_loop_run_ops(ctl, ops, cfg, ffi.NULL, ffi.NULL) == lib.FOP_ERR_CONFIG
    cfg.substeps = 1
    ops.advance = ffi.NULL
    assert lib.fop_loop_run_ops(ctl, ops, cfg, ffi.NULL, ffi.NULL) == lib.FOP_ERR_NULL
