"""fop_loop_run on the PUMA 560 for N samples with the guarantee monitor off or on: the
instruction-count A/B of docs/real-arms.md (run under valgrind --tool=callgrind).

Usage: python scripts/monitor_instructions.py {off,on} N"""
import sys, foptsmc
from foptsmc._ffi import ffi, lib
from foptsmc.controller import create_c_controller
from foptsmc.simulate import create_c_plant
from foptsmc import guarantee
mode, n = sys.argv[1], int(sys.argv[2])
robot = foptsmc.Robot.puma560()
ctl, params = create_c_controller("foptsmc", None, 1e-4, None, robot)
plant = create_c_plant(robot)
cfg = ffi.new("fop_loop_config *"); lib.fop_loop_config_default(cfg); cfg.t_final = (n - 1) * 1e-4
log = ffi.new("fop_log *")
monitor = guarantee.new_monitor(params, robot, 1e-4)  # kept alive: log.monitor borrows it
if mode == "on":
    log.monitor = monitor
if n > 1:
    assert lib.fop_loop_run(ctl, plant, cfg, log, ffi.NULL) == 0
