"""The table "A real arm's scenario" of the README: one 10 s run per option (C loop).

Run: .venv/bin/python scripts/scenario_table.py   (about a minute on a 2-core VM)
"""
import numpy as np, foptsmc, time
from foptsmc.metrics import settling_time
L = np.array(foptsmc.Robot.puma560().torque_limit)
def hf(run, j=1, t0=3.0):
    m = run.t >= t0; tau = run.tau[m, j]; w = int(round(0.01 / run.dt))
    mean = np.convolve(tau, np.ones(w) / w, mode="same"); return float(np.sqrt(np.mean((tau - mean)[w:-w] ** 2)))
def tv(run, j=1, t0=3.0):
    m = run.t >= t0; return float(np.abs(np.diff(run.tau[m, j])).sum() / (run.t[m][-1] - run.t[m][0]))
def _st(run):
    s = settling_time(run.t, run.e, 1e-3)
    return "never" if s is None else f"{s:.4f}"
def row(name, run):
    print(f"| {name} | {_st(run)} | {run.max_abs_error_after(3.0):.2e} | {tv(run):.3g} | {hf(run):.3g} | {' / '.join(f'{s:.4f}' for s in run.saturation)} |")
print("| variant | settling to 1e-3 rad (s) | max abs e, t >= 3 s (rad) | TV of tau_2 per s | HF rms tau_2 (N m) | saturated fraction (joints 1/2/3) |")
print("|---|---|---|---|---|---|")
row("paper (defaults)", foptsmc.simulate())
row("AKB torque limits", foptsmc.simulate(torque_limit=L))
P = foptsmc.FoPtSMCParams
row("boundary_layer 1e-2", foptsmc.simulate(params=P(boundary_layer=1e-2)))
row("boundary_layer 1e-2, error_layer 1e-4", foptsmc.simulate(params=P(boundary_layer=1e-2, error_layer=1e-4)))
row("limits + both layers", foptsmc.simulate(torque_limit=L, params=P(boundary_layer=1e-2, error_layer=1e-4)))
for s in (2.0, 5.0, 10.0, 20.0):
    row(f"disturbance_scale {s:g}", foptsmc.simulate(disturbance_scale=s))
row("noise_std (1e-5 rad, 1e-3 rad/s), seed 1", foptsmc.simulate(noise_std=(1e-5, 1e-3), seed=1))
row("quantization 2 pi / 2^20 (20-bit encoder)", foptsmc.simulate(quantization=2*np.pi/2**20))
row("noise + 20-bit encoder + limits + layers", foptsmc.simulate(noise_std=(1e-5, 1e-3), seed=1, quantization=2*np.pi/2**20, torque_limit=L, params=P(boundary_layer=1e-2, error_layer=1e-4)))
heavy = foptsmc.Robot.puma560().variant(mass_scale=1.2)
row("plant 20 % heavier (variant mass_scale 1.2)", foptsmc.simulate(plant=heavy))
t0 = time.perf_counter(); loop = foptsmc.Loop(t_final=1000.0, log_every=1000, torque_limit=L)
mx = 0
while not loop.done:
    c = loop.advance(1_000_000)
    if c.t.size: mx = max(mx, float(np.abs(c.e[c.t >= 3.0]).max()) if (c.t >= 3).any() else 0)
print(f"1000 s in chunks: {time.perf_counter()-t0:.1f} s wall, max |e| after 3 s {mx:.2e}")
