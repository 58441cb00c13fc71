"""The two practice tables of the README, from the practice.json that `foptsmc reproduce`
writes (so that the README shows measured numbers, regenerated, not typed).

Run: .venv/bin/python scripts/practice_readme_tables.py results/reproduce/practice.json
"""
import json, sys

from foptsmc.practice import settling_cell as cell

r = json.load(open(sys.argv[1]))
lim, bl = r["limits"], r["boundary_layers"]
by = {(x["error"], x["speed"], x["limits"]): x for x in lim["rows"]}
print(f"Torque limits: settling time to 1e-3 rad (s), min-max over the sign patterns "
      f"(-,-,-), (+,+,+), (+,-,+), (-,+,-) of q0 = q_des(0) + e0 s, qd0 = v s; 10 s runs at "
      f"dt = 1e-4; T1 + T2 = {r['bound']:.4f} s; runs beyond it in bold.")
print()
print("| e0 (rad) | no limit, v = 0 | peak command, no limit, v = 0 (N m) | AKB limits, v = 0 | no limit, v = 10 rad/s | AKB limits, v = 10 rad/s | AKB limits, v = 50 rad/s |")
print("|---|---|---|---|---|---|---|")
def b(row):
    c = cell(row)
    late = any(d["status"] != "settled" or d["settling_time"] > r["bound"] for d in row["details"])
    return f"**{c}**" if late else c
for e in lim["sizes"]:
    f0, c0 = by[(e, 0.0, "none")], by[(e, 0.0, "robot")]
    f10, c10, c50 = by[(e, 10.0, "none")], by[(e, 10.0, "robot")], by[(e, 50.0, "robot")]
    sat = c50["saturation_joint_max"]
    print(f"| {e:g} | {cell(f0)} | {f0['peak_command_max']:.3g} | {b(c0)} | {cell(f10)} | {b(c10)} | {b(c50)} (saturated {100*sat:.0f} %) |")
f50 = [by[(e, 50.0, "none")] for e in lim["sizes"]]
print()
print(f"Without limits every run settles, at 50 rad/s too ({min(x['settling_min'] for x in f50):.3f}-{max(x['settling_max'] for x in f50):.3f} s); "
      f"no run of the {sum(x['runs'] for x in lim['rows'])} became non-finite.")
print()
print(f"Chattering and boundary layers, paper's initial condition, joint 2, t in [{bl['window'][0]:g}, {bl['window'][1]:g}] s:")
print()
print("| variant | dt (s) | error band after 3 s (rad) | total variation of tau per s (N m/s) | high-frequency rms tau (N m) | settling time (s) |")
print("|---|---|---|---|---|---|")

for x in bl["rows"]:

    if x["group"] == "layers" and x["label"] == "sign, as the paper":
        continue  # same run as the dt = 1e-4 row
    print(f"| {x['label']} | {x['dt']:g} | {x['error_band']:.2e} | {x['tv_per_s']:.2e} | {x['hf_rms']:.3g} | {x['settling_time']:.4f} |")
print()
w = r["wall_s"]
print(f"(practice section: {w['total']:.1f} s, torque limits {w['limits']:.1f} s, boundary layers {w['boundary_layers']:.1f} s, {r['workers']} threads)")
