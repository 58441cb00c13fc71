"""``foptsmc bench``: latency and throughput, measured in one run on one machine.

What is measured (all medians and percentiles, after warm-up):

* C controller step and C plant step (RK4), each timed inside C with CLOCK_MONOTONIC over
  the closed loop of the paper's scenario (``fop_bench_loop``); their sum is the closed-loop
  step.  The timer's own cost is measured and reported, not subtracted;
* the whole 10 s paper scenario, one call into C (``fop_loop_run``);
* the same controller step called from Python through cffi (``Controller.step``), and a bare
  cffi call (``lib.fop_version()``, no arguments, no work) timed the same way in the same
  process: their ratio is the cost of the Python step in units of the cheapest possible
  call into C;
* the Python reference's controller step (CasADi functions + full-memory GL sum, measured
  with a short history) and the CasADi ``Function`` of the law alone, evaluated from Python
  (what a user of CasADi alone would do);
* ratios of the C step against each alternative (same run, so machine noise mostly cancels);
* per robot (``--robot``, repeatable): the same controller / plant / closed-loop step
  latencies on the robot's default trajectory (``bench_robot_steps``), side by side with the
  PUMA 560's, and the ratio of controller-step medians robot / puma560;
* the generated dynamics of the UR5 and the Panda side by side with Pinocchio's rnea,
  crba + nonLinearEffects and aba on the same states, and their ratios
  (:mod:`.bench_pinocchio`; skipped with a one-line message without the ``pin`` wheel);
* the fractional engine's cost per step against history length (``bench_fractional``);
* optionally the wall-clock real-time loop (``fop_rt_run``).

**Per law** (``run(law=...)``, ``foptsmc bench --law NAME``; default ``foptsmc``): the C
steps, the per-robot steps and their replayed parts (``fop_bench_breakdown`` takes any
controller), the 10 s scenario, the cffi and Python-reference steps and the CasADi
breakdown are the named law's.  The CasADi breakdown's stages are the law's own functions
(``symbolic/law.py``: ``signal`` when it has fractional channels, ``surface`` when it has a
sliding surface, ``torque``), each timed alone (:func:`law_stages`), not a per-kind list.
The builds' comparison (``builds``) and the real-time loop stay the paper's law: they
compare builds of the C library and the machine, not laws.
"""
from __future__ import annotations

import pathlib
import platform
import time

import numpy as np

from . import _extras, bench_fractional
from ._ffi import ffi, lib
from .errors import FoptsmcError
from .controller import Controller
from .params import FoPtSMCParams
from .simulate import simulate


PCTS = {"min": 0, "median": 50, "p90": 90, "p99": 99, "p99.9": 99.9, "max": 100}


def stats(ns) -> dict:
    arr = np.asarray(ns, dtype=np.float64)
    out = {k: float(np.percentile(arr, p)) for k, p in PCTS.items()}
    out["mean"] = float(arr.mean())
    out["n"] = int(arr.size)
    return out


def machine_info() -> dict:
    import cffi

    try:
        import casadi
    except ImportError:  # the codegen extra is not installed
        casadi = None

    info = bench_fractional.machine_info()
    info.update({
        "build": ffi.string(lib.fop_build_info()).decode(),
        "foptsmc": ffi.string(lib.fop_version()).decode(),
        "casadi": casadi.__version__ if casadi else None, "cffi": cffi.__version__,
        "platform": platform.platform(),
        "virtual_machine_note": "shared virtual machine, not a real-time kernel",
    })
    return info


def _new_c(dt: float):
    ctl = ffi.new("fop_controller **")
    plant = ffi.new("fop_plant **")
    if lib.fop_controller_create_foptsmc(FoPtSMCParams().to_c(), dt, ffi.NULL, ctl) \
            or lib.fop_plant_create(plant):
        raise FoptsmcError(ffi.string(lib.fop_last_error()).decode())
    return (ffi.gc(ctl[0], lib.fop_controller_destroy), ffi.gc(plant[0], lib.fop_plant_destroy))


def bench_c_steps(n: int, dt: float = 1e-4, law: str = "foptsmc") -> dict:
    """The paper's PUMA 560 loop (:func:`bench_robot_steps`) of ``law`` and the timer pair's
    cost."""
    r = bench_robot_steps("puma560", n, dt, controller=law)
    return {"controller_step_ns": r["controller_step_ns"],
            "plant_rk4_step_ns": r["plant_rk4_step_ns"],
            "closed_loop_step_ns": r["closed_loop_step_ns"],
            "timer_overhead_ns": lib.fop_bench_timer_overhead(100000)}


def bench_robot_steps(robot, n: int, dt: float = 1e-4, controller: str = "foptsmc",
                      warm: int | None = None, breakdown: bool = False) -> dict:
    """Controller, plant and closed-loop step latencies (ns) of ``fop_bench_loop`` for
    ``robot`` (a :class:`Robot` or a built-in name) on its default trajectory, from the
    default initial state (the trajectory's start - 0.2 rad; the paper's for the PUMA 560);
    with ``breakdown``, also :func:`bench_breakdown`'s parts for this robot."""
    from .controller import create_c_controller
    from .errors import check_create
    from .robot import resolve
    from .simulate import initial_state

    robot = resolve(robot)
    traj = robot.default_trajectory()
    q0, qd0 = initial_state(robot, traj, None, None)
    ctl, _ = create_c_controller(controller, None, dt, None, robot)
    out = ffi.new("fop_plant **")
    check_create(lib.fop_plant_create_for(robot._ptr, out))
    plant = ffi.gc(out[0], lib.fop_plant_destroy)
    cfg = ffi.new("fop_loop_config *")
    lib.fop_loop_config_default(cfg)
    for i in range(robot.n):
        cfg.q0[i], cfg.qd0[i] = q0[i], qd0[i]
    cfg.trajectory = traj._ptr
    warm = min(n, 20000) if warm is None else warm
    if warm:
        w = np.zeros(warm, dtype=np.int64)
        lib.fop_bench_loop(ctl, plant, cfg, w.size, ffi.cast("long long *", w.ctypes.data),
                           ffi.NULL)
    c_ns = np.zeros(n, dtype=np.int64)
    p_ns = np.zeros(n, dtype=np.int64)
    status = lib.fop_bench_loop(ctl, plant, cfg, n, ffi.cast("long long *", c_ns.ctypes.data),
                                ffi.cast("long long *", p_ns.ctypes.data))
    if status:
        raise FoptsmcError(ffi.string(lib.fop_last_error()).decode())
    out = {"robot": robot.name, "n": robot.n, "joint_names": list(robot.joint_names),
           "trajectory": traj.kind, "controller": controller, "cycles": int(n),
           "controller_step_ns": stats(c_ns), "plant_rk4_step_ns": stats(p_ns),
           "closed_loop_step_ns": stats(c_ns + p_ns)}
    if breakdown:
        out["breakdown"] = _breakdown(lib, ctl, plant, cfg, 50_000, 7)
    return out


def bench_laws(robots=("puma560", "panda"), laws=None, n: int = 50_000,
               rounds: int = 5) -> dict:
    """Controller step latency (ns) of each law on each robot (``fop_bench_loop`` on the
    robot's default trajectory), the laws alternated over ``rounds`` rounds in one run;
    per law the median over rounds of each round's median, and its ratio to ``foptsmc``'s
    on the same robot (the comparison the issue asks for: a law's cost in one run)."""
    from .laws import laws as _laws

    names = tuple(laws) if laws else tuple(_laws())
    out = {}
    for robot in robots:
        medians = {name: [] for name in names}
        for _ in range(rounds):
            for name in names:
                r = bench_robot_steps(robot, n, controller=name, warm=5000)
                medians[name].append(r["controller_step_ns"]["median"])
        rows = {name: float(np.median(v)) for name, v in medians.items()}
        ref = rows.get("foptsmc")
        out[str(robot)] = {name: {"controller_step_ns_median": v, "rounds": medians[name],
                                  "ratio_to_foptsmc": (v / ref) if ref else None}
                           for name, v in rows.items()}
    return out


def bench_robots(names, n: int, puma_c: dict | None = None, progress: bool = True,
                 law: str = "foptsmc") -> dict:
    """``{name: bench_robot_steps(...)}`` of ``law`` for each robot, the PUMA 560 always
    included (from ``puma_c``, the ``"c"`` section of the same law, if given), each with
    ``controller_step_ratio``: its controller-step median over the PUMA 560's."""
    say = print if progress else (lambda *a, **k: None)
    names = list(dict.fromkeys(["puma560", *names]))  # names, or Robot objects (--urdf)
    out = {}
    for name in names:
        if not isinstance(name, str):
            say(f"  {name.name}: C controller and plant steps over {n:,} closed-loop "
                "cycles ...")
            out[name.name] = bench_robot_steps(name, n, controller=law, breakdown=True)
            continue
        if name == "puma560" and puma_c is not None:
            out[name] = {"robot": "puma560", "n": 3, "trajectory": "paper",
                         "controller": law, "cycles": puma_c["controller_step_ns"]["n"],
                         **{k: puma_c[k] for k in ("controller_step_ns", "plant_rk4_step_ns",
                                                   "closed_loop_step_ns")},
                         "breakdown": bench_breakdown() if law == "foptsmc" else
                         bench_robot_steps("puma560", 1, controller=law, warm=0,
                                           breakdown=True)["breakdown"]}
            continue
        say(f"  {name}: C controller and plant steps over {n:,} closed-loop cycles ...")
        out[name] = bench_robot_steps(name, n, controller=law, breakdown=True)
    ref = out["puma560"]["controller_step_ns"]["median"]
    for entry in out.values():
        entry["controller_step_ratio"] = entry["controller_step_ns"]["median"] / ref
    return out


BREAKDOWN_PARTS = ("switch", "engine", "law", "controller", "plant_terms", "plant_solve",
                   "plant_step")


def _lib_puma_objects(clib, dt: float = 1e-4):
    """A FoPtSMC controller (Table 1) and a plant of the built-in PUMA 560 from the library
    ``clib`` (the package's, or another build loaded with :func:`load_library`)."""
    ctl = ffi.new("fop_controller **")
    plant = ffi.new("fop_plant **")
    if clib.fop_controller_create_foptsmc(FoPtSMCParams().to_c(), dt, ffi.NULL, ctl) \
            or clib.fop_plant_create(plant):
        raise FoptsmcError(ffi.string(clib.fop_last_error()).decode())
    return (ffi.gc(ctl[0], clib.fop_controller_destroy),
            ffi.gc(plant[0], clib.fop_plant_destroy))


def bench_breakdown(clib=lib, n: int = 50_000, passes: int = 7) -> dict:
    """Where the PUMA 560's controller and plant steps spend their time
    (``fop_bench_breakdown``): each part replayed alone over n recorded closed-loop cycles,
    median over ``passes`` of the mean ns per cycle.  ``controller - switch - engine - law``
    is the step's own checks and copies; ``plant_step - plant_terms - plant_solve`` the
    RK4 arithmetic."""
    ctl, plant = _lib_puma_objects(clib)
    cfg = ffi.new("fop_loop_config *")
    clib.fop_loop_config_default(cfg)
    return _breakdown(clib, ctl, plant, cfg, n, passes)


def _breakdown(clib, ctl, plant, cfg, n: int, passes: int) -> dict:
    """fop_bench_breakdown of these objects (see :func:`bench_breakdown`)."""
    out = ffi.new("double[]", len(BREAKDOWN_PARTS))
    if clib.fop_bench_breakdown(ctl, plant, cfg, n, passes, out):
        raise FoptsmcError(ffi.string(clib.fop_last_error()).decode())
    parts = {k: float(out[i]) for i, k in enumerate(BREAKDOWN_PARTS)}
    parts["controller_rest"] = parts["controller"] - parts["switch"] - parts["engine"] \
        - parts["law"]
    parts["plant_rest"] = parts["plant_step"] - parts["plant_terms"] - parts["plant_solve"]
    return {"cycles": n, "passes": passes, "mean_ns_per_cycle": parts}


def load_library(path):
    """Another build of libfoptsmc.so (e.g. ``cmake -DFOPTSMC_NATIVE=ON``), loaded beside
    the package's with the same declarations; only the PUMA 560 built into it is used."""
    path = pathlib.Path(path).resolve()
    if not path.is_file():
        raise FileNotFoundError(f"no library at {path}")
    return ffi.dlopen(str(path))


def bench_build(clib=lib, n: int = 200_000, scenario_repeats: int = 5) -> dict:
    """One build's figures for the PUMA 560: fop_bench_loop step latencies (n cycles after
    20 000 warm-up), the whole 10 s scenario (fop_loop_run, median of repeats, logging t, e
    and tau), and :func:`bench_breakdown`."""
    ctl, plant = _lib_puma_objects(clib)
    cfg = ffi.new("fop_loop_config *")
    clib.fop_loop_config_default(cfg)
    w = np.zeros(20_000, dtype=np.int64)
    clib.fop_bench_loop(ctl, plant, cfg, w.size, ffi.cast("long long *", w.ctypes.data),
                        ffi.NULL)
    c_ns = np.zeros(n, dtype=np.int64)
    p_ns = np.zeros(n, dtype=np.int64)
    if clib.fop_bench_loop(ctl, plant, cfg, n, ffi.cast("long long *", c_ns.ctypes.data),
                           ffi.cast("long long *", p_ns.ctypes.data)):
        raise FoptsmcError(ffi.string(clib.fop_last_error()).decode())
    samples = clib.fop_loop_samples(cfg, 1e-4)
    t = np.zeros(samples)
    e = np.zeros((samples, 3))
    tau = np.zeros((samples, 3))
    log = ffi.new("fop_log *")
    log.capacity = samples
    log.t, log.e, log.tau = (ffi.cast("double *", a.ctypes.data) for a in (t, e, tau))
    written = ffi.new("long long *")
    walls = []
    for _ in range(scenario_repeats):
        t0 = time.perf_counter()
        if clib.fop_loop_run(ctl, plant, cfg, log, written):
            raise FoptsmcError(ffi.string(clib.fop_last_error()).decode())
        walls.append(time.perf_counter() - t0)
    return {"build": ffi.string(clib.fop_build_info()).decode(),
            "controller_step_ns": stats(c_ns), "plant_rk4_step_ns": stats(p_ns),
            "closed_loop_step_ns": stats(c_ns + p_ns),
            "scenario_10s_fop_loop_run_s": stats(walls),
            "breakdown": bench_breakdown(clib)}


def bench_builds(native_lib=None, n: int = 200_000) -> dict:
    """:func:`bench_build` of the package's library (portable, -O3) and, if given, of a
    -march=native build (``FOPTSMC_NATIVE=ON``), measured alternately in this process."""
    out = {"portable": bench_build(lib, n)}
    if native_lib is not None:
        other = load_library(native_lib)
        out["native"] = bench_build(other, n)
        again = bench_build(lib, n)  # the portable build once more, after the native one
        for key in ("controller_step_ns", "plant_rk4_step_ns", "closed_loop_step_ns"):
            out["portable"][key + "_repeat"] = again[key]
        out["native_library"] = str(pathlib.Path(native_lib).resolve())
    return out


def bench_scenario(repeats: int = 5, law: str = "foptsmc") -> dict:
    simulate(controller=law, t_final=1.0)  # warm-up
    walls = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        simulate(controller=law, t_final=10.0)
        walls.append(time.perf_counter() - t0)
    return {"wall_s": stats(walls), "law": law,
            "what": f"foptsmc.simulate(controller={law!r}, t_final=10): 100 001 samples, "
                    "one fop_loop_run call, including array allocation"}


def _time_calls(fn, n: int, warm: int = 500) -> list[int]:
    for k in range(warm):
        fn(k % n)
    out = []
    for k in range(n):
        t0 = time.perf_counter_ns()
        fn(k)
        out.append(time.perf_counter_ns() - t0)
    return out


def reference_law(name: str):
    from .controller import resolve_law
    return resolve_law(name)


#: The stages of a law's step, in the order the C controller calls them (symbolic/law.py).
STAGES = ("signal", "surface", "torque")


def law_stages(law, law_fns, run, qdd, n: int) -> dict:
    """ns per call of each of the law's CasADi stage functions (:data:`STAGES` the law has),
    from Python with numpy inputs, on the first ``n`` samples of ``run`` (the PUMA 560),
    and of the step's law part as the C step calls it (``surface`` then ``torque``, or
    ``torque`` alone): ``{"stages": {name: stats}, "law": stats}``."""
    from .controller import checked_params, param_vector
    from .robot import Robot
    spec = law.spec
    nq = 3
    p = np.asarray(param_vector(checked_params(law, None), Robot.puma560()), dtype=float)
    x = np.full(spec.state * nq, float(spec.state_init))
    ch = spec.channels(nq) if spec.order is not None else 0
    da = np.ones(ch)
    have = [k for k in STAGES if law_fns.get(k) is not None]

    def base(k):
        return (run.q[k], run.qd[k], run.q_des[k], run.qd_des[k], qdd[k])

    def stage(k):
        return base(k) + (da, da, x, p, 1e-4)

    surface = law_fns.get("surface")
    sigma0, aux0 = surface(*stage(0)) if surface is not None else (np.zeros(nq), np.zeros(0))
    calls = {
        "signal": lambda k: law_fns["signal"](*base(k), x, p),
        "surface": lambda k: surface(*stage(k)),
        "torque": lambda k: law_fns["torque"](*stage(k), sigma0, aux0),
    }

    def whole(k):  # the law part of the step, as the C step calls it
        if surface is None:
            return law_fns["torque"](*stage(k), np.zeros(nq), np.zeros(0))
        sigma, aux = surface(*stage(k))
        return law_fns["torque"](*stage(k), sigma, aux)
    return {"stages": {k: stats(_time_calls(calls[k], n)) for k in have},
            "law": stats(_time_calls(whole, n))}


def bench_python_paths(n: int, law: str = "foptsmc") -> dict:
    """The Python-side paths of ``law`` on the PUMA 560 (module docstring)."""
    from . import reference  # the Python reference and CasADi: the codegen extra
    from .controller import checked_params, param_vector
    from .robot import Robot
    _functions = _extras.symbolic("functions", "foptsmc bench (the Python paths)")
    run = simulate(controller=law, t_final=n * 1e-4)
    qdd = np.array([_functions.get("paper_trajectory")(t)[2] for t in run.t[:n]]).reshape(n, 3)

    ctl = Controller(law=law)
    cffi_ns = _time_calls(lambda k: ctl.step(run.t[k], run.q[k], run.qd[k], run.q_des[k],
                                             run.qd_des[k], qdd[k]), n)
    own = Controller(law=law)  # the controller's own trajectory: fop_controller_step_traj
    own_ns = _time_calls(lambda k: own.step(run.t[k], run.q[k], run.qd[k]), n)
    version = lib.fop_version
    bare_ns = _time_calls(lambda k: version(), n)

    the_law = reference_law(law)
    spec, law_fns = reference.law_functions(the_law, None)
    vec = param_vector(checked_params(the_law, None), Robot.puma560())
    ref_ctl = reference.LawReference(spec, vec, 1e-4, n + 600, law_fns, 3)
    ref_ns = _time_calls(lambda k: ref_ctl.step(run.q[k], run.qd[k], run.q_des[k],
                                                run.qd_des[k], qdd[k]), n)
    parts = law_stages(the_law, law_fns, run, qdd, n)
    return {
        "law": law,
        "cffi_controller_step_ns": stats(cffi_ns),
        "bare_cffi_call_ns": stats(bare_ns),
        "own_trajectory_step_ns": stats(own_ns),
        "python_reference_step_ns": stats(ref_ns),
        "casadi_function_law_ns": parts["law"],
        "casadi_stage_ns": parts["stages"],
        "notes": {
            "cffi_controller_step_ns": "foptsmc.Controller.step from Python (C step + cffi "
                                       "call + numpy conversions)",
            "own_trajectory_step_ns": "foptsmc.Controller.step(t, q, qd): the desired "
                                      "values from the controller's trajectory, evaluated "
                                      "in C inside the step (fop_controller_step_traj)",
            "bare_cffi_call_ns": "lib.fop_version() from Python: a cffi call with no "
                                 "arguments and no work, timed like the step (includes "
                                 "the lambda and timer overhead, as the step does)",
            "python_reference_step_ns": f"reference.LawReference.step with a history of "
                                        f"<= {n + 500} samples (its full-memory sum grows "
                                        "with the run)",
            "casadi_function_law_ns": "the law's casadi.Functions (surface then torque, or "
                                      "torque alone) called from Python with numpy inputs "
                                      "(fractional terms given)",
            "casadi_stage_ns": "each of the law's stage functions alone (signal, surface, "
                               "torque: those the law has), from Python",
        },
    }


def bench_realtime(seconds: float) -> dict:
    ctl, plant = _new_c(1e-4)
    cfg = ffi.new("fop_rt_config *")
    lib.fop_rt_config_default(cfg)
    cfg.cycles = max(1, int(round(seconds / cfg.period)))
    wake = np.zeros(cfg.cycles, dtype=np.int64)
    comp = np.zeros(cfg.cycles, dtype=np.int64)
    res = ffi.new("fop_rt_result *")
    status = lib.fop_rt_run(ctl, plant, cfg, res, ffi.cast("long long *", wake.ctypes.data),
                            ffi.cast("long long *", comp.ctypes.data))
    n = res.cycles_run
    out = {"seconds": seconds, "period_s": cfg.period, "cycles": int(n),
           "missed_deadlines": int(res.missed_deadlines),
           "sched_fifo": bool(res.fifo_active), "mlockall": bool(res.mlock_active),
           "note": ffi.string(res.note).decode(),
           "wake_latency_ns": stats(wake[:n]) if n else None,
           "compute_ns": stats(comp[:n]) if n else None,
           "status": ffi.string(lib.fop_status_string(status)).decode(),
           "caveat": "virtual machine without a real-time kernel: these are this machine's "
                     "figures; nothing here is asserted"}
    return out


def run(quick: bool = False, realtime: float | None = None, progress: bool = True,
        robots=("puma560",), native_lib=None, pinocchio: bool | None = None,
        law: str = "foptsmc") -> dict:
    _extras.require("casadi", "foptsmc bench (its Python paths)")  # before any timing
    n_c = 100_000 if quick else 1_000_000
    n_py = 2_000 if quick else 20_000
    say = print if progress else (lambda *a, **k: None)
    from .controller import resolve_law
    law = resolve_law(law).name  # an unknown name is refused before any timing
    say(f"C controller ({law}) and plant steps over {n_c:,} closed-loop cycles ...")
    c = bench_c_steps(n_c, law=law)
    robots_r = bench_robots(robots, n_c, puma_c=c, progress=progress, law=law)
    say("whole 10 s scenario ...")
    scen = bench_scenario(2 if quick else 5, law=law)
    say("builds: step breakdown" + (" and the -march=native build" if native_lib else "")
        + " ...")
    builds = bench_builds(native_lib, 20_000 if quick else 200_000)
    say(f"Python-side paths over {n_py:,} calls each ...")
    py = bench_python_paths(n_py, law=law)
    med = c["controller_step_ns"]["median"]
    ratios = {
        "cffi_call_over_c_step": py["cffi_controller_step_ns"]["median"] / med,
        "python_reference_over_c_step": py["python_reference_step_ns"]["median"] / med,
        "casadi_function_over_c_step": py["casadi_function_law_ns"]["median"] / med,
        "cffi_controller_step_over_bare_cffi_call":
            py["cffi_controller_step_ns"]["median"] / py["bare_cffi_call_ns"]["median"],
        "own_trajectory_step_over_bare_cffi_call":
            py["own_trajectory_step_ns"]["median"] / py["bare_cffi_call_ns"]["median"],
    }
    say("fractional engine against history length ...")
    frac = bench_fractional.run(n_steps=100_000 if quick else 1_000_000, progress=progress)
    if pinocchio is None:  # the first build of the C++ side takes minutes: not in --quick
        pinocchio = not quick
    pin = (bench_pinocchio_section(progress) if pinocchio else
           {"skipped": "not run in --quick runs (its first build takes minutes)"})
    if not pinocchio:
        say(f"Pinocchio side by side: skipped ({pin['skipped']})")
    report = {"benchmark": "foptsmc", "law": law, "machine": machine_info(), "quick": quick,
              "c": c, "scenario_10s": scen, "python": py, "ratios_median": ratios,
              "fractional": frac, "robots": robots_r, "builds": builds,
              "ratios_robot_over_puma560_controller_step_median":
                  {k: v["controller_step_ratio"] for k, v in robots_r.items()},
              "pinocchio": pin}
    if realtime:
        say(f"real-time loop for {realtime:g} s ...")
        report["realtime"] = bench_realtime(realtime)
    return report


def bench_pinocchio_section(progress: bool = True) -> dict:
    """:func:`bench_pinocchio.run` for the UR5 and the Panda; a skip is said in one line."""
    from . import bench_pinocchio

    out = bench_pinocchio.run(progress=progress)
    if "skipped" in out and progress:
        print(f"Pinocchio side by side: skipped ({out['skipped']})")
    return out


def _row(name: str, s: dict, unit: str = "ns") -> str:
    keys = ("min", "median", "p90", "p99", "p99.9", "max")
    return f"| {name} | " + " | ".join(f"{s[k]:,.0f}" if unit == "ns" else f"{s[k]:.4f}"
                                       for k in keys) + " |"


def to_markdown(r: dict) -> str:
    m = r["machine"]
    lines = [f"foptsmc {m['foptsmc']} benchmark, {m['date']}; {m['cpu']}, {m['cores']} cores, "
             f"kernel {m['kernel']}; {m['build']}; Python {m['python']}, CasADi {m['casadi']}, "
             f"numpy {m['numpy']}, cffi {m['cffi']}. {m['virtual_machine_note']}.", "",
             "| per step (ns) | min | median | p90 | p99 | p99.9 | max |",
             "|---|---|---|---|---|---|---|",
             _row("C controller step", r["c"]["controller_step_ns"]),
             _row("C plant step (RK4, 4 model evaluations)", r["c"]["plant_rk4_step_ns"]),
             _row("C closed-loop step (controller + plant)", r["c"]["closed_loop_step_ns"]),
             _row("controller step via cffi from Python", r["python"]["cffi_controller_step_ns"]),
             *([_row("controller step via cffi, own trajectory (t, q, qd)",
                     r["python"]["own_trajectory_step_ns"])]
               if "own_trajectory_step_ns" in r["python"] else []),
             *([_row("bare cffi call (fop_version) from Python",
                     r["python"]["bare_cffi_call_ns"])] if "bare_cffi_call_ns" in r["python"]
               else []),
             _row("Python reference controller step", r["python"]["python_reference_step_ns"]),
             _row("CasADi Function of the law, from Python",
                  r["python"]["casadi_function_law_ns"]),
             *[_row(f"CasADi stage {k}, from Python", v)
               for k, v in r["python"].get("casadi_stage_ns", {}).items()],
             "",
             f"Law: {r.get('law', 'foptsmc')} (the C, cffi, reference and CasADi rows, the "
             "scenario and the per-robot steps; the builds' comparison is the paper's law).",
             "",
             f"Timer overhead (one clock_gettime pair, included above): "
             f"{r['c']['timer_overhead_ns']:.0f} ns. Samples: "
             f"{r['c']['controller_step_ns']['n']:,} C steps, "
             f"{r['python']['cffi_controller_step_ns']['n']:,} Python calls.",
             "",
             "| whole 10 s scenario in C (s) | min | median | p90 | p99 | p99.9 | max |",
             "|---|---|---|---|---|---|---|",
             _row("simulate(t_final=10)", r["scenario_10s"]["wall_s"], unit="s"),
             "",
             "| ratio of medians (same run) | value |", "|---|---|"]
    for k, v in r["ratios_median"].items():
        lines.append(f"| {k.replace('_', ' ')} | {v:,.1f} |")
    if "robots" in r:
        lines += ["", "| robot | n | controller step median (ns) | p99 | plant step (RK4) "
                  "median (ns) | p99 | closed-loop median (ns) | controller step / puma560 |",
                  "|---|---|---|---|---|---|---|---|"]
        for name, e in r["robots"].items():
            c, p, cl = (e["controller_step_ns"], e["plant_rk4_step_ns"],
                        e["closed_loop_step_ns"])
            lines.append(f"| {name} | {e['n']} | {c['median']:,.0f} | {c['p99']:,.0f} | "
                         f"{p['median']:,.0f} | {p['p99']:,.0f} | {cl['median']:,.0f} | "
                         f"{e['controller_step_ratio']:.2f} |")
        lines += ["", "Per robot: fop_bench_loop on the robot's default trajectory (the "
                  "paper's for the PUMA 560, sinusoids around home otherwise), "
                  f"{next(iter(r['robots'].values()))['cycles']:,} cycles each."]
        parts = [("switch", "switching signal"), ("engine", "engine"), ("law", "law"),
                 ("controller_rest", "rest (checks, copies)"), ("controller", "controller"),
                 ("plant_terms", "plant terms x 4"), ("plant_solve", "solves x 4"),
                 ("plant_rest", "rest (RK4)"), ("plant_step", "plant step")]
        if all("breakdown" in e for e in r["robots"].values()):
            lines += ["", "| replayed parts (ns) | " + " | ".join(t for _, t in parts) + " |",
                      "|---|" + "---|" * len(parts)]
            for name, e in r["robots"].items():
                b = e["breakdown"]["mean_ns_per_cycle"]
                lines.append(f"| {name} | " + " | ".join(f"{b[k]:,.0f}" for k, _ in parts)
                             + " |")
            lines += ["", "Replayed parts: fop_bench_breakdown on each robot's recorded "
                      "closed loop (each part alone, caches warm; the steps above interleave "
                      "controller and plant, whose code then competes for the caches). The "
                      "rest columns are the whole step minus its parts (timed apart, so they "
                      "can be negative)."]
    if "pinocchio" in r:
        from . import bench_pinocchio
        lines += ["", *bench_pinocchio.to_markdown(r["pinocchio"])]
    if "builds" in r:
        lines += ["", *builds_markdown(r["builds"])]
    lines += ["", bench_fractional.to_markdown(r["fractional"])]
    if "realtime" in r:
        rt = r["realtime"]
        lines += [f"Real-time loop: {rt['cycles']:,} cycles at {1 / rt['period_s']:.0f} Hz "
                  f"({rt['note']}); missed deadlines: {rt['missed_deadlines']:,}. "
                  f"{rt['caveat']}.", "",
                  "| real-time loop (ns) | min | median | p90 | p99 | p99.9 | max |",
                  "|---|---|---|---|---|---|---|",
                  _row("wake-up latency", rt["wake_latency_ns"]),
                  _row("compute per cycle", rt["compute_ns"]), ""]
    return "\n".join(lines) + "\n"


def builds_markdown(b: dict) -> list[str]:
    """The PUMA 560's steps and their breakdown per build, side by side."""
    names = [k for k in ("portable", "native") if k in b]
    def flags(build: str) -> str:  # "GNU 12.2.0, Release (-O3 -DNDEBUG); Eigen ..." -> flags
        return build.split("(", 1)[-1].split(")", 1)[0]

    head = "| PUMA 560, per step (ns, medians) | " + " | ".join(
        f"{k}: `{flags(b[k]['build'])}`" for k in names) + " |"
    lines = [head, "|---|" + "---|" * len(names)]
    rows = [("controller step (fop_bench_loop)", lambda e: e["controller_step_ns"]["median"]),
            ("plant step, RK4 (fop_bench_loop)", lambda e: e["plant_rk4_step_ns"]["median"]),
            ("closed-loop step", lambda e: e["closed_loop_step_ns"]["median"])]
    labels = {"switch": "controller: switching signal", "engine": "controller: fractional "
              "engine (3 channels)", "law": "controller: generated law",
              "controller_rest": "controller: checks and copies",
              "controller": "controller step (replayed)",
              "plant_terms": "plant: generated terms (4 evaluations)",
              "plant_solve": "plant: SPD solves (4)", "plant_rest": "plant: RK4 arithmetic",
              "plant_step": "plant step (replayed)"}
    for key in ("switch", "engine", "law", "controller_rest", "controller", "plant_terms",
                "plant_solve", "plant_rest", "plant_step"):
        rows.append((labels[key],
                     lambda e, key=key: e["breakdown"]["mean_ns_per_cycle"][key]))
    for label, get in rows:
        lines.append(f"| {label} | " + " | ".join(f"{get(b[k]):,.0f}" for k in names) + " |")
    lines.append("| whole 10 s scenario, fop_loop_run (ms) | " + " | ".join(
        f"{1e3 * b[k]['scenario_10s_fop_loop_run_s']['median']:.1f}" for k in names) + " |")
    lines += ["", "Breakdown: each part replayed alone over recorded closed-loop cycles "
              "(fop_bench_breakdown): median over groups of 16 cycles of the group's time / "
              "16. The rest rows are differences (whole step minus its parts)."]
    return lines


def write(report: dict, out: pathlib.Path) -> list[pathlib.Path]:
    return bench_fractional.write_report(report, out, "bench", to_markdown)
