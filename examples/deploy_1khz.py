"""A 1 kHz torque loop of your own, as on a real torque interface, with MuJoCo as the arm.

What a deployment on a torque-controlled arm (Franka's FCI runs at 1 kHz and stops the arm
after 20 missed 1 ms packets) has that ``simulate`` hides, written out in the user's loop:

* the arm's file as downloaded (a Menagerie FR3: its position servos are switched off, the
  torque interface drives the joints; ``foptsmc.mujoco_plant.plant_model``), here with the
  file's friction + 1 N m and an unknown 1 kg payload;
* the controller: ``Robot.from_mjcf`` of the file, ``foptsmc_tde_hybrid`` at its defaults
  (the model plus a time-delay estimate of what it misses: docs/zoo.md's 1 kHz numbers);
* the **measured** state: encoder counts (20 bits per turn) and the velocity by
  differencing them, plus noise (``VEL_FILTER`` > 0 low-passes it; measured on this arm at
  1 kHz, a 2 ms filter's delay costs more than its smoothing gains: 1.1e-3 rad with it,
  9e-5 without; 19-bit counts: 1.6e-4 -- the time-delay estimate differentiates qd once
  more, so 1 kHz wants a clean velocity);
* the **applied** torque: the drive clamps at its limits and reports what it applied, which
  the law is told (``set_applied_torque``) and the monitor sees;
* **deadlines**: the step's compute time against the 1 ms period, a missed packet holding
  the last torque, counted (and the arm stopped after 20 in a row, as the FCI does);
* the **guarantee monitor** (``Controller.monitor()``, ``fop_monitor`` in C) fed each
  sample, read at the end: did the predefined-time bound hold on this run?

What it shows (measured 2026-12-25, 2-core VM, ``python examples/deploy_1khz.py 0.2``): |e|
3e-5 to 6e-5 rad after 1 s + T1 + T2 on every joint, no deadline miss (the worst step
57 us), and the monitor's verdict **not held (saturated)**: joint 2's command crosses its
87 N m limit on 70 samples (1.23x), the measurement noise amplified by the time-delay
estimate's differentiation; the bounded-reaching option (``tau_max``) does not remove it
(it bounds the reaching terms, not the estimate).  On clean measurements the same law holds
on this arm at 1 kHz (docs/zoo.md: 3.3e-6 rad with foptsmc_tde, held).  Knowing that a
limit was crossed, on which joint and how often, is what the monitor is for on hardware.

``python examples/deploy_1khz.py [seconds]``; needs the ``mujoco`` and ``codegen`` extras.
"""
import sys
import time

import numpy as np

import mujoco

import foptsmc
from foptsmc import zoo
from foptsmc.mujoco_plant import plant_model
from foptsmc.mujoco_variant import write_variant

DT = 1e-3                  # the torque interface's period
SUBSTEPS = 10              # MuJoCo steps per period (1e-4 s)
COUNTS = 2 ** 20           # encoder counts per turn
VEL_FILTER = 0.0           # s, first-order filter on the differentiated position (0: none)
NOISE_QD = 1e-4            # rad/s, white noise on the velocity
MAX_MISSED_IN_A_ROW = 20   # Franka's FCI stops the arm after 20 missed packets


def main(extra_time: float = 0.5, folder: str = "/tmp", seed: int = 0,
         budget: float = DT) -> dict:
    """Run the loop for 1 s of smooth start + T1 + T2 + ``extra_time``; ``budget``: the
    compute time a step may take before its packet counts as missed (the period)."""
    rng = np.random.default_rng(seed)
    arm_file = zoo.arms()["fr3"]
    robot = foptsmc.Robot.from_mjcf(arm_file)                 # the controller's model
    limit = np.asarray(robot.torque_limit)                    # the file's effort limits
    truth = write_variant(arm_file, folder, frictionloss=1.0, payload=1.0)
    model, arm, _, _ = plant_model(truth)                     # the arm: servos off
    model.opt.timestep = DT / SUBSTEPS
    data = mujoco.MjData(model)

    task = foptsmc.Trajectory.around(robot)
    q0 = np.asarray(task.evaluate(0.0)[0]) - 0.2
    trajectory = task.smooth_start(q0, 1.0)
    ctl = foptsmc.Controller(robot=robot, dt=DT, law="foptsmc_tde_hybrid",
                             trajectory=trajectory)
    monitor = ctl.monitor(torque_limit=limit)
    t1, t2 = foptsmc.predefined_time_bound(n=robot.n)
    t_final = 1.0 + t1 + t2 + extra_time

    data.qpos[:] = q0
    mujoco.mj_forward(model, data)
    quantum = 2 * np.pi / COUNTS
    q_prev = np.round(data.qpos / quantum) * quantum
    qd_filt = np.zeros(robot.n)
    tau_applied = np.zeros(robot.n)
    missed, missed_in_a_row, worst_ns = 0, 0, 0
    steps = int(round(t_final / DT))
    for k in range(steps + 1):
        t = k * DT
        q_meas = np.round(data.qpos / quantum) * quantum      # the encoders
        qd_raw = (q_meas - q_prev) / DT
        qd_filt = qd_raw if VEL_FILTER == 0 else \
            qd_filt + DT / (VEL_FILTER + DT) * (qd_raw - qd_filt)
        qd_meas = qd_filt + NOISE_QD * rng.standard_normal(robot.n)
        q_prev = q_meas
        q_des, qd_des, _ = trajectory.evaluate(t)

        start = time.perf_counter_ns()
        tau_cmd = ctl.step(t, q_meas, qd_meas)
        spent = time.perf_counter_ns() - start
        worst_ns = max(worst_ns, spent)
        if spent > budget * 1e9:                              # the packet came too late
            missed += 1
            missed_in_a_row += 1
            if missed_in_a_row >= MAX_MISSED_IN_A_ROW:
                raise RuntimeError(f"{MAX_MISSED_IN_A_ROW} packets missed in a row at "
                                   f"t = {t:.3f} s: the interface stops the arm")
        else:
            missed_in_a_row = 0
            tau_applied = np.clip(tau_cmd, -limit, limit)     # what the drive applies
        ctl.set_applied_torque(tau_applied)
        monitor.update(t, q_meas, qd_meas, q_des, qd_des, ctl.sigma, tau_cmd, tau_applied)
        data.qfrc_applied[:] = tau_applied
        for _ in range(SUBSTEPS):
            mujoco.mj_step(model, data)

    g = monitor.guarantee()
    out = {"held": bool(g.held), "message": monitor.message(), "missed": missed,
           "steps": steps + 1, "worst_step_us": worst_ns / 1e3,
           "max_abs_e_after": max(v for v in g.max_abs_e_after if v is not None)}
    print("FR3 (Menagerie, as downloaded) at 1 kHz, " + ("servos off, " if arm.servos_off
          else "") + "file friction + 1 N m, unknown 1 kg payload, measured state "
          f"({int(np.log2(COUNTS))}-bit encoders)")
    print(f"  {steps + 1} periods, {missed} deadline misses (worst step "
          f"{worst_ns / 1e3:.0f} us of {budget * 1e6:.0f} us)")
    for line in g.lines():
        print("  " + line)
    return out


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 0.5)
