"""The README's Python example (tests/test_readme.py runs it and checks the README shows it)."""
import numpy as np
import foptsmc

run = foptsmc.simulate(t_final=5.0)               # the paper's PUMA 560 scenario, in C
T1, T2 = foptsmc.predefined_time_bound()          # eq. (20) and (28)
print(f"max |e| after T1 + T2 = {T1 + T2:.3f} s: {run.max_abs_error_after(T1 + T2):.2e} rad")

ctl = foptsmc.Controller()                        # or: step it yourself, once per dt
q, qd = np.array([-0.2, -0.2, -0.2]), np.zeros(3)
tau = ctl.step(0.0, q, qd)                        # desired values: its own trajectory
print("tau(0) =", np.round(tau, 2), "N m")
