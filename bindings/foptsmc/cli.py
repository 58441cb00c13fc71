"""Command line of foptsmc.

  foptsmc reproduce         the paper's Section 4: figures, data and metrics table (main job),
                            then the practice section (torque limits, boundary layers, dt)
  foptsmc montecarlo        the predefined-time bound from many initial conditions
  foptsmc sweep             a parameter sweep (TOML spec) fanned out with Dask
  foptsmc run               one scenario run with a short summary (any robot)
  foptsmc budget            gains for a torque budget: shortest predefined time, largest box
  foptsmc codegen           a robot's self-contained C project (CMake) from a URDF
  foptsmc bench             latency and throughput (C, cffi, Python, CasADi), real-time loop
  foptsmc bench-fractional  fractional engine only: cost per step and accuracy
"""
from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import shlex
import sys
import sysconfig
import time

import numpy as np

from . import robots as _shipped_robots


#: The built-in robots: the PUMA 560 (compiled in) and the shipped URDF arms.
ROBOTS = ("puma560",) + tuple(n for n in _shipped_robots.names() if n != "puma560")


class CLIError(Exception):
    """A user error: printed as one line, exit status 2."""


def _fmt(v: float | None, digits: int = 4) -> str:
    """A float with ``digits`` significant figures, no binary noise (0.5234, 1.2e-05);
    None as "n/a"."""
    return "n/a" if v is None else f"{v:.{digits}g}"


def _batches_done(folder: pathlib.Path) -> int:
    """Finished batches a sweep store (foptsmc.sweep.store) holds in ``folder``."""
    return len(list((folder / "batches").glob("batch-*.parquet")))


def _seconds(v: float | None) -> str:
    """A time in seconds with 4 decimals (``0.5234 s``); None as "n/a"."""
    return "n/a" if v is None else f"{v:.4f} s"


def _progress() -> bool:
    """Progress bars only for a person watching: stderr is a terminal."""
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):  # replaced or closed stream
        return False


# --- argument types: argparse reports "argument --x: ..." and exits 2 --------------------
def _number(text: str, kind, what: str):
    try:
        value = kind(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}") from None
    return value


def finite_float(text: str) -> float:
    value = _number(text, float, "a finite number")
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text!r}")
    return value


def positive_float(text: str) -> float:
    value = _number(text, float, "a positive number")
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text!r}")
    return value


def positive_int(text: str) -> int:
    value = _number(text, int, "a positive integer")
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}")
    return value


def nonnegative_float(text: str) -> float:
    value = _number(text, float, "a number >= 0")
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, got {text!r}")
    return value


def nonnegative_int(text: str) -> int:
    value = _number(text, int, "an integer >= 0")
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be an integer >= 0, got {text!r}")
    return value


def out_dir(text: str) -> str:
    """An output folder: absent (it is created) or an existing folder, not a file."""
    if not text:
        raise argparse.ArgumentTypeError("must be a folder, got an empty string")
    p = pathlib.Path(text)
    if p.exists() and not p.is_dir():
        raise argparse.ArgumentTypeError(f"{text!r} exists and is not a folder")
    return text


def _installed_dirs() -> list[pathlib.Path]:
    """Folders codegen must not write into: the foptsmc package and site-packages."""
    import foptsmc
    import site

    dirs = {os.path.dirname(os.path.abspath(foptsmc.__file__))}
    for key in ("purelib", "platlib"):
        try:
            dirs.add(sysconfig.get_paths()[key])
        except KeyError:  # pragma: no cover
            pass
    try:
        dirs.update(site.getsitepackages())
    except AttributeError:  # pragma: no cover - old virtualenv's site.py
        pass
    user = getattr(site, "getusersitepackages", None)
    if user is not None:
        dirs.add(user())
    # Most specific first: the package folder is named before site-packages.
    return sorted({pathlib.Path(d).resolve() for d in dirs if d},
                  key=lambda d: len(d.parts), reverse=True)


def _inside_installation(out: pathlib.Path) -> pathlib.Path | None:
    """The installed folder that ``out`` lies in (or None)."""
    target = out.resolve()
    for d in _installed_dirs():
        if target == d or d in target.parents:
            return d
    for d in (target, *target.parents):  # any other Python installation
        if d.name in ("site-packages", "dist-packages"):
            return d
    return None


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error (no usage block): ``foptsmc montecarlo: error:
    argument --n: must be a positive integer, got '0' (see: foptsmc montecarlo --help)``,
    exit status 2.  Subcommand parsers are of this class too."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see: {self.prog} --help)\n")


class _VersionAction(argparse.Action):
    """``--version``: foptsmc, the C library and the CasADi the generated code came from
    (computed when asked, so that a broken C library does not break ``--help``)."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS,
                 help="print the versions (foptsmc, C library, CasADi of the generated "
                      "code) and exit"):
        super().__init__(option_strings=option_strings, dest=dest, default=default, nargs=0,
                         help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        print(version_text())
        parser.exit(0)


def version_text() -> str:
    import foptsmc

    def c_string(name: str) -> str:
        try:
            from ._ffi import ffi, lib
            fn = getattr(lib, name)
            return ffi.string(fn()).decode()
        except Exception as exc:  # the C library missing or too old: say so
            return f"n/a ({type(exc).__name__})"

    return (f"foptsmc {foptsmc.__version__} (C library {c_string('fop_version')}, "
            f"generated code from CasADi {c_string('fop_generated_casadi_version')})")


def _add_robot_args(p, default_robot: str | None) -> None:
    p.add_argument("--robot", choices=ROBOTS, default=None,
                   help="a built-in robot" + (f" (default {default_robot})"
                                              if default_robot else ""))
    p.add_argument("--urdf", metavar="FILE", help="a URDF file (instead of --robot)")
    p.add_argument("--joints", nargs="+", metavar="JOINT",
                   help="with --urdf: the chain's joints, root to tip")
    p.add_argument("--root", metavar="LINK", help="with --urdf: the chain's first link")
    p.add_argument("--tip", metavar="LINK", help="with --urdf: the chain's last link")
    p.add_argument("--name", help="with --urdf: the robot's name (a C identifier)")


def _check_robot_args(args) -> None:
    if args.urdf is None:
        extra = [f"--{k}" for k in ("joints", "root", "tip", "name") if getattr(args, k)]
        if extra:
            raise CLIError(f"{', '.join(extra)}: only with --urdf")
    if args.urdf is not None and args.robot is not None:
        raise CLIError("give --urdf FILE or --robot NAME, not both")
    if args.root is not None and args.tip is None:
        raise CLIError("--root needs --tip (the chain's last link)")


def _robot(args):
    """The :class:`Robot` of --robot / --urdf (the PUMA 560 by default)."""
    import foptsmc

    _check_robot_args(args)
    if args.urdf is not None:
        return foptsmc.Robot.from_urdf(_urdf_file(args.urdf), joints=args.joints,
                                       root=args.root, tip=args.tip, name=args.name)
    return foptsmc.Robot.builtin(args.robot or "puma560")


def _urdf_file(path: str) -> pathlib.Path:
    p = pathlib.Path(path)
    if not p.is_file():
        raise CLIError(f"URDF file {path!r} does not exist")
    return p


def _run_robot_and_plant(args):
    """(robot, plant) of ``foptsmc run``: --mjcf FILE is the controller's model from an
    MJCF; --mujoco FILE makes MuJoCo the plant, with the controller's model from
    --urdf/--mjcf/--robot, by default the file's own (Robot.from_mjcf)."""
    import foptsmc

    given = [k for k in ("urdf", "robot", "mjcf") if getattr(args, k, None) is not None]
    if len(given) > 1:
        raise CLIError(f"give one of --urdf, --robot, --mjcf (got "
                       f"{' and '.join('--' + g for g in given)}: not both)")
    plant = None
    if args.mujoco is not None:
        path = pathlib.Path(args.mujoco)
        if not path.is_file():
            raise CLIError(f"MuJoCo model file {args.mujoco!r} does not exist")
        plant = foptsmc.MujocoPlant(path, timestep=args.mujoco_timestep)
    elif args.mujoco_timestep is not None:
        raise CLIError("--mujoco-timestep: only with --mujoco")
    mjcf = args.mjcf if args.mjcf is not None else (
        args.mujoco if plant is not None and not given else None)
    if mjcf is not None:
        if not pathlib.Path(mjcf).is_file():
            raise CLIError(f"MJCF file {mjcf!r} does not exist")
        extra = [f"--{k}" for k in ("root", "tip") if getattr(args, k)]
        if extra:
            raise CLIError(f"{', '.join(extra)}: not with an MJCF (use --joints)")
        robot = foptsmc.Robot.from_mjcf(pathlib.Path(mjcf), joints=args.joints,
                                        name=args.name)
    else:
        robot = _robot(args)
    return robot, plant


def _cmd_laws(args) -> int:
    """The built-in laws' tables (per-joint rows shown for the PUMA 560's 3 joints)."""
    from .laws import laws

    for name, info in laws().items():
        extra = (f"{info['channels']} fractional channels" if info["channels"]
                 else "no fractional channels") + (f", state of {info['state']}"
                                                   if info["state"] else "")
        print(f"{name}: {info['title']} ({extra})")
        for r in info["params"]:
            size = " per joint" if r.per_joint else ""
            cons = f", > {r.greater_than}" if r.greater_than else ""
            unit = f" {r.unit}" if r.unit else ""
            print(f"  {r.name:15s} {r.default:<10g} in {r.range_text()}{cons}{size}{unit}: {r.doc}")
    return 0


def _law_args(args):
    """(law, {name: value}) of --law / --controller and --param."""
    from .controller import resolve_law
    from .errors import InvalidInputError
    from .laws import Law

    name = args.controller
    try:
        law = Law.from_file(name) if name.endswith(".py") else resolve_law(name)
    except InvalidInputError as exc:
        raise CLIError(str(exc)) from None
    values = {}
    for item in args.param:
        key, sep, text = item.partition("=")
        if not sep or not key:
            raise CLIError(f"--param {item!r} must be NAME=VALUE")
        try:
            nums = [float(v) for v in text.split(",")]
        except ValueError:
            raise CLIError(f"--param {item!r}: VALUE must be numbers") from None
        if key in values:  # the last one used to win silently
            raise CLIError(f"--param {key} is given twice ({key}=... {item!r}): give each "
                           "parameter once (a per-joint row takes comma-separated values)")
        values[key] = nums[0] if len(nums) == 1 else nums
    return law, values


def _cmd_run(args) -> int:
    if not args.json:
        return _cmd_run_text(args)
    import contextlib
    import io

    with contextlib.redirect_stdout(io.StringIO()):  # the text summary, not shown
        rc = _cmd_run_text(args)
    print(json.dumps(args.summary))
    return rc


def _cmd_run_text(args) -> int:
    """``foptsmc run``: prints the text summary; leaves the same numbers in
    ``args.summary`` (what ``--json`` prints)."""
    import foptsmc
    from foptsmc import bench, metrics

    _check_view_args(args)
    robot, mujoco_plant = _run_robot_and_plant(args)
    paper = robot.key == "builtin"  # the PUMA 560 on the paper's trajectory
    params = foptsmc.FoPtSMCParams()
    scenario = _scenario_options(args, robot)
    law_obj, law_params = _law_args(args)
    if args.controller == "foptsmc" and (args.boundary_layer or args.error_layer):
        params = params.replace(boundary_layer=args.boundary_layer,
                                error_layer=args.error_layer)
    elif args.boundary_layer or args.error_layer:
        raise CLIError("--boundary-layer and --error-layer apply to --controller foptsmc")
    if args.controller == "foptsmc" and law_params:
        params = params.replace(**law_params)
    _mbar_option(args, law_obj, law_params, robot)
    t1, t2 = foptsmc.predefined_time_bound(params, n=robot.n)
    bound = t1 + t2
    t_final = args.t_final
    if t_final is None:
        t_final = 10.0 if paper else max(5.0, 1.5 * bound)
    trajectory = robot.default_trajectory()
    if args.smooth_start is not None:  # the reference starts where the arm is
        from .simulate import initial_state

        q_start, qd_start = initial_state(robot, trajectory, None, None)
        trajectory = trajectory.smooth_start(q_start, args.smooth_start, qd_start)
    options = foptsmc.LoopOptions(dt=args.dt, t_final=t_final, plant=mujoco_plant,
                                  **scenario)
    t0 = time.perf_counter()
    res = foptsmc.simulate(controller=law_obj, backend=args.backend, robot=robot,
                           trajectory=trajectory,
                           params=params if args.controller == "foptsmc" else (law_params or None),
                           progress=args.backend == "python" and _progress(), options=options)
    wall = time.perf_counter() - t0
    n_samples = len(res.t)
    if res.log_every > 1:  # the run's samples, of which n_samples were logged
        from .simulate import _samples

        n_run = _samples(t_final, args.dt)[0]
    else:
        n_run = n_samples
    e_after = res.max_abs_error_after(bound)
    peak = np.abs(res.tau).max(axis=0)
    band = 1e-3
    settle = metrics.settling_time(res.t, res.e, band)
    law = {"foptsmc": "FoPtSMC", "baseline": "baseline"}.get(law_obj.name, law_obj.name)
    if paper:
        print(f"{law}, PUMA 560 (3 joints), paper Section 4 / Table 1; backend: "
              f"{args.backend}")
    if args.smooth_start is not None:
        print(f"  smooth start: the reference starts at the arm's state and blends into "
              f"the task trajectory over {args.smooth_start:g} s (quintic; e(0) = 0)")
    else:
        print(f"{law}, robot {robot.name} ({robot.n} joints), trajectory: "
              f"{trajectory.kind} around home; backend: {args.backend}")
    print(f"  robot {robot.name}, n = {robot.n}: {_names(robot.joint_names)}")
    if "mujoco" in res.options:
        mj = res.options["mujoco"]
        print(f"  plant: MuJoCo {mj['version']} ({mj['file']}), integrator {mj['integrator']}, "
              f"timestep {mj['timestep']:g} s ({mj['steps_per_sample']} mj_step per sample)")
        for note in mj.get("notes", ()):  # what the plant did with the file's elements
            print(f"    {_names([note])}")
    elif robot.mjcf_options and robot.mjcf_options.get("arm") is not None:
        for note in robot.mjcf_options["arm"].summary():  # what the model did with them
            if not note.startswith(("motor actuators", "servo actuators")):
                print(f"    model: {_names([note])}")
    if getattr(robot, "torque_limit_source", None) and robot.torque_limit is not None:
        sources = sorted(set(robot.torque_limit_source) - {None})
        print(f"  effort limits {_names([f'{v:g}' for v in robot.torque_limit])} N m from "
              + "; ".join(_names([x]) for x in sources[:3])
              + (" ..." if len(sources) > 3 else ""))
    print(f"  {n_run} samples" + (f" ({n_samples} logged)" if n_run != n_samples else "")
          + f", dt = {args.dt:g} s, t_final = {t_final:g} s, wall time {wall:.3f} s")
    print(f"  predefined-time bound T1 + T2 = {t1:.4f} + {t2:.4f} = {bound:.4f} s"
          + ("" if robot.n == 3 else f" (n = {robot.n})"))
    if settle is None:
        verdict = "not settled by t_final"
        settle_txt = f"> {t_final:g} s"
    else:
        verdict = "within" if settle <= bound else "AFTER"
        verdict = f"{verdict} {'the FoPtSMC bound ' if law == 'baseline' else ''}" \
                  f"T1 + T2 = {bound:.4f} s"
        settle_txt = f"{settle:.4f} s"
    print(f"  settling time to {band:g} rad: {settle_txt} ({verdict})")
    args.summary = {
        "controller": args.controller, "backend": args.backend, "robot": robot.name,
        "n": robot.n, "joint_names": list(robot.joint_names), "trajectory": trajectory.kind,
        "dt": args.dt, "t_final": t_final, "smooth_start": args.smooth_start,
        "samples": n_run, "logged": n_samples,
        "wall_s": wall, "T1": t1, "T2": t2, "bound": bound, "band_rad": band,
        "settling_time": settle,
        "max_abs_error_after_bound": float(e_after) if res.t[-1] >= bound else None,
        "peak_abs_tau": [float(v) for v in peak]}
    _print_mbar(args, res, law_obj, law_params)
    if res.t[-1] >= bound:
        print(f"  max |e| for t >= T1 + T2: {e_after:.3e} rad")
    else:
        print(f"  max |e| for t >= T1 + T2: n/a (t_final < T1 + T2)")
    print("  peak |tau| (N m): " + "  ".join(f"{v:.1f}" for v in peak))
    _print_scenario(res, scenario, params)
    user_limit = res.options.get("torque_limit")
    limits = user_limit if user_limit is not None else robot.torque_limit
    for i, (jn, v) in enumerate(zip(robot.joint_names, peak)):
        lim = "" if limits is None else f"   (limit {_fmt(limits[i])}, {100 * v / limits[i]:.0f}%)"
        print(f"    {jn:24s} {v:10.2f}{lim}")
    if paper and args.smooth_start is None and not (getattr(params, "error_layer", 0.0)
                                                    or user_limit is not None):
        print("  (peaks come from the start-up transient and the D^(1+alpha) sign(e) "
              "impulses of the printed law; see README)")
    if res.log_every > 1:
        print(f"  (settling time, max |e| and peaks are of the logged samples: every "
              f"{res.log_every}th, a resolution of {res.log_every * args.dt:g} s)")
    where = "C run" if args.backend == "c" else "Python reference"
    print(f"  per-step cost ({where}, wall / samples): "
          f"{1e6 * wall / max(n_run, 1):.3f} us")
    if args.bench_cycles > 0:
        b = bench.bench_robot_steps(robot, args.bench_cycles, dt=args.dt,
                                    controller=law_obj,
                                    warm=min(args.bench_cycles, 2000))
        c, p = b["controller_step_ns"], b["plant_rk4_step_ns"]
        args.summary.update(bench_cycles=args.bench_cycles, controller_step_ns=c,
                            plant_rk4_step_ns=p)
        print(f"  C controller step (fop_bench_loop, {args.bench_cycles} cycles): median "
              f"{c['median'] / 1e3:.3f} us, p99 {c['p99'] / 1e3:.3f} us; plant step (RK4) "
              f"median {p['median'] / 1e3:.3f} us")
    if args.out:
        out = pathlib.Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        stem = "paper" if paper and args.controller == "foptsmc" and \
            args.smooth_start is None else f"{robot.name}_{law_obj.name}" + (
                "" if args.smooth_start is None else "_smooth_start")
        path = out / f"{stem}_{args.backend}.npz"
        from . import saved_run as _saved_run
        np.savez(path, t=res.t, q=res.q, qd=res.qd, q_des=res.q_des, qd_des=res.qd_des,
                 e=res.e, tau=res.tau, sigma=res.sigma, tau_command=res.tau_command,
                 saturation=res.saturation, joint_names=np.array(robot.joint_names),
                 scenario=json.dumps({"seed": res.seed, "log_every": res.log_every,
                                      "dt": res.dt, "plant": res.plant, **res.options}),
                 meta=_saved_run.meta(res))
        print(f"  data written to {path}")
    _write_video_and_report(args, res)
    if res.guarantee is not None:
        for line in res.guarantee.lines():
            print("  " + line)
        if res.t[-1] >= res.guarantee.t_band and not res.guarantee.held:
            print("  the predefined-time guarantee did not hold (exit status 1)")
            return 1
    return 0


def _video_size(text: str) -> tuple[int, int]:
    """--video-size WIDTHxHEIGHT."""
    w, sep, h = text.lower().partition("x")
    try:
        size = (int(w), int(h))
    except ValueError:
        size = None
    if not sep or size is None or min(size) < 16 or max(size) > 4096:
        raise argparse.ArgumentTypeError(f"{text!r}: give WIDTHxHEIGHT, e.g. 640x480 "
                                         "(16 ... 4096 pixels)")
    return size


def _add_view_args(p) -> None:
    """--video, --video-fps, --video-size, --video-model, --report (run and report)."""
    p.add_argument("--video", metavar="FILE.mp4",
                   help="write a video of the run (the arm from the log, the desired pose "
                        "as a ghost, time and the monitor's state; the 'video' extra)")
    p.add_argument("--video-fps", type=positive_float, default=30.0, metavar="FPS",
                   help="the video's frame rate, default 30")
    p.add_argument("--video-size", type=_video_size, default=(640, 480), metavar="WxH",
                   help="the video's size in pixels, default 640x480")
    p.add_argument("--video-model", metavar="FILE",
                   help="the MJCF or URDF to draw the arm with (default: the MuJoCo plant's "
                        "file, or the shipped robot's)")


def _check_view_args(args) -> None:
    """Before the run: the --video / --report files' names and folders, their extras."""
    from . import _extras

    for flag, suffixes, module, feature in (
            ("video", (".mp4",), "imageio_ffmpeg", "--video"),
            ("report", (".html", ".htm"), "plotly", "--report")):
        value = getattr(args, flag, None)
        if not value:
            continue
        path = pathlib.Path(value)
        if path.suffix.lower() not in suffixes:
            raise CLIError(f"--{flag} {value!r}: the file name must end in {suffixes[0]}")
        if not path.parent.is_dir():
            raise CLIError(f"--{flag} {value!r}: folder {str(path.parent)!r} does not exist")
        if flag == "video":  # an unusable MUJOCO_GL fails at `import mujoco`: first
            from . import render_gl
            render_gl.candidates()
            _extras.require("mujoco", feature)
        _extras.require(module, feature)
    if getattr(args, "video_model", None) and not getattr(args, "video", None):
        raise CLIError("--video-model: only with --video")


def _write_video_and_report(args, res) -> None:
    """--video and --report of run / report: the video first (the report embeds it)."""
    video = getattr(args, "video", None)
    if video:
        from . import video as _video

        t0 = time.perf_counter()
        _video.render(res, video, model=args.video_model, fps=args.video_fps,
                      width=args.video_size[0], height=args.video_size[1],
                      progress=_progress())
        print(f"  video written to {video} ({_video.count(res, args.video_fps)} frames at "
              f"{args.video_fps:g} fps, {args.video_size[0]}x{args.video_size[1]}, "
              f"{time.perf_counter() - t0:.1f} s)")
    report = getattr(args, "report", None)
    if report:
        from . import report as _report

        _report.write(res, report, video=video or None)
        print(f"  report written to {report}")


def _cmd_report(args) -> int:
    """``foptsmc report RUN.npz --out run.html``: the report of a saved run."""
    from . import saved_run

    args.report = args.out
    _check_view_args(args)
    res = saved_run.load(args.run)
    _write_video_and_report(args, res)
    return 0


def _mbar_option(args, law, law_params: dict, robot) -> None:
    """--mbar auto | scale:K | v1,v2,...: the TDE inertia M_bar, into ``law_params``."""
    text = getattr(args, "mbar", None)
    if text is None:
        return
    rows = {r.name for r in law.table(robot)} if law.is_builtin or hasattr(law, "table") \
        else set()
    if not {"m_bar", "m_bar_scale"} <= rows:
        raise CLIError(f"--mbar: law {law.name} has no M_bar (foptsmc_tde has)")
    if {"m_bar", "m_bar_scale"} & set(law_params):
        raise CLIError("--mbar: not with --param m_bar / m_bar_scale")
    if text == "auto":  # the default: foptsmc.mbar.default_mbar at create
        law_params.update(m_bar=0.0, m_bar_scale=0.0)
        return
    try:
        if text.startswith("about:"):  # per joint over home +- R instead of the limits
            r = float(text[len("about:"):])
            if not (np.isfinite(r) and r > 0):
                raise ValueError
            from . import mbar
            home = np.asarray(robot.home, float)
            law_params["m_bar"] = mbar.default_mbar(robot, box=(home - r, home + r)) \
                .m_bar.tolist()
            args.mbar_why = (f"--mbar about:{r:g}: per joint, foptsmc.mbar.default_mbar over "
                             f"home +- {r:g} rad")
            return
        if text.startswith("scale:"):
            k = float(text[len("scale:"):])
            if not (np.isfinite(k) and k > 0):
                raise ValueError
            law_params["m_bar_scale"] = k
            return
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise CLIError(f"--mbar {text!r}: give auto, about:R (R > 0 rad), scale:K (K > 0: "
                       f"K diag(M(home))) or "
                       f"{robot.n} positive numbers v1,...,v{robot.n} (kg m^2)") from None
    if len(values) != robot.n or not all(np.isfinite(v) and v > 0 for v in values):
        raise CLIError(f"--mbar {text!r}: give {robot.n} positive, finite numbers (one per "
                       f"joint of {robot.name}, kg m^2), auto, about:R or scale:K")
    law_params["m_bar"] = values


def _print_mbar(args, res, law, law_params: dict) -> None:
    """The M_bar a TDE run used, and why (also into ``args.summary["m_bar"]``)."""
    used = res.options.get("m_bar")
    if used is not None:
        line = "M_bar = [" + ", ".join(f"{v:.4g}" for v in used["m_bar"]) + "] (" + \
            used["why"] + ")"
        args.summary["m_bar"] = {"m_bar": used["m_bar"], "why": used["why"]}
    elif "m_bar" in law_params and law_params["m_bar"] != 0.0:
        why = getattr(args, "mbar_why", "given")
        line = "M_bar = [" + ", ".join(f"{v:.4g}" for v in np.atleast_1d(
            law_params["m_bar"])) + f"] ({why})"
        args.summary["m_bar"] = {"m_bar": law_params["m_bar"], "why": why}
    elif law_params.get("m_bar_scale"):
        k = law_params["m_bar_scale"]
        line = f"M_bar = {k:g} diag(M(q_home)) (given: m_bar_scale)"
        args.summary["m_bar"] = {"m_bar_scale": k, "why": "given: m_bar_scale"}
    else:
        return
    print("  " + line)


def _cmd_mbar(args) -> int:
    """``foptsmc mbar``: the TDE inertia M_bar for an arm, per joint and as one k."""
    from . import mbar

    if args.mjcf is not None:
        import foptsmc
        if args.urdf is not None or args.robot is not None:
            raise CLIError("give one of --urdf, --robot, --mjcf")
        if not pathlib.Path(args.mjcf).is_file():
            raise CLIError(f"MJCF file {args.mjcf!r} does not exist")
        robot = foptsmc.Robot.from_mjcf(pathlib.Path(args.mjcf), joints=args.joints,
                                        name=args.name)
    else:
        robot = _robot(args)
    box = None
    if args.about is not None:
        home = np.asarray(robot.home, float)
        box = (home - args.about, home + args.about)
    rep = mbar.admissible_mbar(robot, box=box, samples=args.samples, seed=args.seed)
    if args.json:
        print(json.dumps(rep.to_dict()))
    else:
        where = (f"home +- {args.about:g}" if box is not None
                 else "the position limits (one turn about home where none)")
        print(f"box: {where}")
        print(rep.summary())
        if box is None and args.samples == mbar.DEFAULT_SAMPLES \
                and args.seed == mbar.DEFAULT_SEED:
            print("  (the per-joint M_bar above is foptsmc_tde's default in Python, "
                  "foptsmc.mbar.default_mbar)")
    if args.c:
        pj = rep.per_joint
        print(f"double m_bar[{robot.n}] = {{" + ", ".join(f"{v!r}" for v in
                                                      pj.m_bar.tolist()) + "};  "
              f"/* foptsmc mbar, {robot.name}: the foptsmc_tde row m_bar */")
    return 0 if rep.per_joint.admissible else 3


def _torque_limit(values, robot, keep_robot: bool = False):
    """--torque-limit: None, 'robot' (the robot's URDF / AKB limits; kept as the word with
    ``keep_robot``, for :class:`foptsmc.LoopOptions` to resolve) or 1 or n numbers."""
    if values is None:
        return None
    if len(values) == 1 and values[0].lower() == "robot":
        if keep_robot:  # resolved by LoopOptions, once
            return "robot"
        if robot.torque_limit is None:
            raise CLIError(f"--torque-limit robot: robot {robot.name} has no torque limits")
        return np.array(robot.torque_limit, dtype=float)
    try:
        lim = np.array([float(v) for v in values])
    except ValueError:
        raise CLIError(f"--torque-limit {' '.join(values)}: give 'robot' or 1 or "
                       f"{robot.n} numbers (N m; inf: unlimited joint)") from None
    if lim.size not in (1, robot.n) or np.any(np.isnan(lim)) or np.any(lim <= 0):
        raise CLIError(f"--torque-limit {' '.join(values)}: give 'robot' or 1 or "
                       f"{robot.n} positive numbers (N m; inf: unlimited joint)")
    return lim if lim.size == robot.n else np.full(robot.n, lim[0])


def _scenario_options(args, robot) -> dict:
    """The real-arm loop options (:class:`foptsmc.LoopOptions` fields) of run's flags,
    only those given."""
    opts = {}
    lim = _torque_limit(args.torque_limit, robot, keep_robot=True)
    if lim is not None:
        opts["torque_limit"] = lim
    if args.disturbance_scale != 1.0:
        opts["disturbance_scale"] = args.disturbance_scale
    if args.noise_std is not None:
        if len(args.noise_std) > 2:
            raise CLIError("--noise-std takes Q or Q QD (rad, rad/s)")
        opts["noise_std"] = tuple(args.noise_std) if len(args.noise_std) == 2 \
            else args.noise_std[0]
    if args.quantization is not None:
        opts["quantization"] = args.quantization
    if args.seed is not None:
        opts["seed"] = args.seed
    if args.log_every != 1:
        opts["log_every"] = args.log_every
    return opts


def _print_scenario(res, scenario, params) -> None:
    """The real-arm options of a run and what they did (saturation)."""
    if not scenario and not (getattr(params, "boundary_layer", 0)
                             or getattr(params, "error_layer", 0)):
        return
    parts = []
    if "torque_limit" in scenario:  # as resolved for the run (numbers, or the robot's)
        parts.append("torque limit " + " / ".join(
            _fmt(v) for v in res.loop_options.torque_limit) + " N m")
    if getattr(params, "boundary_layer", 0) or getattr(params, "error_layer", 0):
        parts.append(f"boundary layer {params.boundary_layer:g}, error layer "
                     f"{params.error_layer:g}")
    if "disturbance_scale" in scenario:
        parts.append(f"disturbance x{scenario['disturbance_scale']:g}")
    if "noise_std" in scenario:
        parts.append(f"noise std {scenario['noise_std']}")
    if "quantization" in scenario:
        parts.append(f"quantization {scenario['quantization']:g} rad")
    if res.seed is not None:
        parts.append(f"seed {res.seed}")
    if "log_every" in scenario:
        parts.append(f"logged every {scenario['log_every']} samples")
    print("  scenario: " + "; ".join(parts))
    if "torque_limit" in scenario:
        cmd = np.abs(res.tau_command).max(axis=0)
        print("  peak |tau_command| (N m): " + "  ".join(f"{v:.1f}" for v in cmd))
        print("  saturated fraction of samples: "
              + "  ".join(f"{100 * v:.2f}%" for v in res.saturation))


def _cmd_budget(args) -> int:
    from . import budget

    robot = _robot(args)
    lim = _torque_limit(args.torque_limit, robot) if args.torque_limit else None
    if (args.T1 is None) != (args.T2 is None):
        raise CLIError("give both --T1 and --T2 (largest box for that design) or neither "
                       "(shortest time for the box)")
    if args.T1 is not None and args.ratio is not None:
        raise CLIError("--ratio applies without --T1/--T2 (the shortest-time search)")
    for name, v in (("--error", args.error), ("--speed", args.speed)):
        if len(v) not in (1, robot.n):
            raise CLIError(f"{name}: give 1 or {robot.n} values, got {len(v)}")
    error = args.error[0] if len(args.error) == 1 else args.error
    speed = args.speed[0] if len(args.speed) == 1 else args.speed
    common = dict(robot=robot, torque_limit=lim, error=error, speed=speed, dt=args.dt,
                  samples=args.samples, seed=args.seed, band=args.band, rtol=args.rtol,
                  workers=args.workers, speed_about=args.speed_about, law=args.law)
    t0 = time.perf_counter()
    if args.T1 is None:
        print("searching the shortest predefined time for the torque budget ...")
        res = budget.shortest_time_for_budget(ratio=args.ratio, **common)
    else:
        print(f"searching the largest box for T1 = {args.T1:g}, T2 = {args.T2:g} s ...")
        res = budget.largest_box_for_budget(args.T1, args.T2, **common)
    wall = time.perf_counter() - t0
    print(res.summary())
    print(f"  {len(res.evaluations)} designs tried, wall time {wall:.1f} s")
    if args.out:
        import json

        out = pathlib.Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        path = out / "budget.json"
        path.write_text(json.dumps({**res.to_dict(), "wall_s": wall}, indent=2))
        print(f"wrote {path}")
    return 0 if res.feasible else 3


def _names(names) -> str:
    """Joint names for the terminal: a name with control characters (a URDF's text could
    hold terminal escapes) is shown as its Python literal."""
    return ", ".join(n if n.isprintable() else ascii(n) for n in names)


def _cmd_codegen(args) -> int:
    import foptsmc
    from foptsmc import robot_build, robots

    from foptsmc import _extras
    _package = _extras.symbolic("package", "foptsmc codegen")
    _puma560 = _extras.symbolic("puma560", "foptsmc codegen")
    _urdf = _extras.symbolic("urdf", "foptsmc codegen")

    if (args.urdf is None) == (args.robot is None):
        raise CLIError("give exactly one of --urdf FILE and --robot NAME")
    _check_robot_args(args)
    out = pathlib.Path(args.out)
    if out.exists() and not out.is_dir():
        raise CLIError(f"--out {args.out!r} exists and is not a folder")
    installed = _inside_installation(out)
    if installed is not None:
        raise CLIError(f"--out {args.out!r} is inside the installed package folder "
                       f"{installed}; write the project somewhere of your own "
                       f"(e.g. --out ./{args.robot or args.name or 'robot'}_project)")
    if out.is_dir() and any(out.iterdir()) and not args.force:
        raise CLIError(f"--out {args.out!r} is not empty; pass --force to write into it")
    try:
        if args.robot == "puma560":
            model, key = _puma560.model(), "builtin"
        else:
            if args.robot is not None:
                src_path, name, home = robots.path(args.robot), args.robot, \
                    tuple(robots.BUILTIN[args.robot]["home"])
            else:
                src_path, name, home = _urdf_file(args.urdf), args.name, None
            options = {"joints": tuple(args.joints) if args.joints else None,
                       "root": args.root, "tip": args.tip, "name": name, "home": home}
            model = _urdf.load(src_path, joints=args.joints, root=args.root, tip=args.tip,
                               name=name, home=home)
            key = robot_build.cache_key(pathlib.Path(src_path).read_bytes(), options)
    except _urdf.URDFError as exc:
        raise CLIError(f"URDF: {exc}") from None
    laws = _codegen_laws(args.laws)
    try:
        paths = _package.write(model, out, header=robot_build.header_path(),
                               version=foptsmc.__version__, key=key,
                               laws=[law.spec for law in laws])
    except ValueError as exc:  # a name the generated code cannot hold (e.g. a NUL)
        raise CLIError(f"URDF: {exc}") from None
    print(f"robot {model.name} ({model.n} joints: {_names(model.joint_names)}), laws "
          f"{', '.join(law.name for law in laws)}: {len(paths)} files written to {out}")
    for path in paths:
        print(f"  {path}")
    print("build and run the example closed loop (the project names no folder of this "
          "machine: FOPTSMC_ROOT says where the runtime is):")
    print(f"  export FOPTSMC_ROOT={shlex.quote(str(robot_build.runtime_dir()))}")
    print(f"  cmake -S {out} -B {out / 'build'} && cmake --build {out / 'build'}")
    if any(law.name == "foptsmc" for law in laws):
        print(f"  {out / 'build' / (model.name + '_loop')}")
    else:
        print(f"  (no example loop: it runs the foptsmc law; add --law foptsmc)")
    return 0


def _codegen_laws(names):
    """The laws of ``codegen --law`` (repeatable; default the paper's foptsmc): built-in
    names or law files (.py), as ``run --law`` takes them, each once."""
    from .controller import resolve_law
    from .errors import InvalidInputError
    from .laws import Law

    laws = []
    for name in names or ["foptsmc"]:
        try:
            law = Law.from_file(name) if name.endswith(".py") else resolve_law(name)
        except InvalidInputError as exc:
            raise CLIError(f"--law {name}: {exc}") from None
        if any(other.name == law.name for other in laws):
            raise CLIError(f"--law {name}: law {law.name!r} is given twice")
        laws.append(law)
    return laws


def _cmd_reproduce(args) -> int:
    from . import _extras, reproduce

    # Before the simulations: the figures need matplotlib.
    _extras.require("matplotlib", "foptsmc reproduce (its figures)")

    print(f"reproducing the paper's Section 4 ({args.t_final:g} s at 10 kHz, in C)"
          + ("" if args.no_practice else ", then the practice section") + " ...")
    result = reproduce.reproduce(out=args.out, t_final=args.t_final, match=not args.no_match,
                                 progress=_progress(), practice=not args.no_practice,
                                 engine=not args.no_engine)
    for name in ("metrics.md", "practice.md", "real_arms.md"):
        md = next((p for p in result["files"] if p.name == name), None)
        if md is not None:
            print(md.read_text())
    for path in result["files"]:
        print(f"wrote {path}")
    print(f"output folder: {pathlib.Path(args.out).resolve()}")
    return 0


def _cmd_montecarlo(args) -> int:
    from . import _extras, montecarlo

    _extras.require("matplotlib", "foptsmc montecarlo (its figures)")
    from .params import predefined_time_bound

    bound = sum(predefined_time_bound())
    if args.t_final <= bound:
        raise CLIError(f"--t-final {args.t_final:g} must exceed the predefined-time bound "
                       f"T1 + T2 = {bound:.4f} s")
    runs = pathlib.Path(args.out) / "runs"  # finished batches: a rerun resumes from them
    try:
        report = montecarlo.run(n=args.n, seed=args.seed, band=args.band,
                                t_final=args.t_final, progress=_progress(),
                                workers=args.workers, store=runs,
                                smooth_start=args.smooth_start)
    except KeyboardInterrupt:
        print(f"foptsmc montecarlo: interrupted; {_batches_done(runs)} finished batches are "
              f"kept in {runs}: rerun the same command to resume", file=sys.stderr)
        return 130
    if args.json:
        print(json.dumps({"n": report["n"], "seed": report["seed"], "band_rad": args.band,
                          "bound": report["bound"], "summary": report["summary"]}))
        montecarlo.write(report, pathlib.Path(args.out))
        return 0
    for name, s in report["summary"].items():
        print(f"{name:8s}: {100 * s['fraction_inside_band_after_bound']:.1f}% of {args.n} "
              f"inside |e| < {args.band:g} rad from T1 + T2 = {report['bound']:.4f} s on; "
              f"settling time median {_seconds(s['settling_time_median'])}, max "
              f"{_seconds(s['settling_time_max'])}; never settled {s['never_settled']}, "
              f"failed {s['failed_runs']}")
    for path in montecarlo.write(report, pathlib.Path(args.out)):
        print(f"wrote {path}")
    return 0


C_CONFIG = ("cmake-prefix", "pkgconfig-path", "include", "libdir")


def c_config() -> dict:
    """Where this installation keeps the C API: the folder for CMAKE_PREFIX_PATH
    (find_package(foptsmc CONFIG)), for PKG_CONFIG_PATH, the header's and the library's."""
    import importlib.resources

    pkg = pathlib.Path(str(importlib.resources.files("foptsmc")))
    return {"cmake-prefix": str(pkg), "pkgconfig-path": str(pkg / "lib" / "pkgconfig"),
            "include": str(pkg / "include"), "libdir": str(pkg)}


def _cmd_c_config(args) -> int:
    paths = c_config()
    if not (pathlib.Path(paths["cmake-prefix"]) / "lib" / "cmake" / "foptsmc").is_dir():
        raise CLIError("this installation has no CMake package (a source tree or an "
                       "editable install without it): pip install foptsmc")
    if args.what:
        print(paths[args.what])
    else:
        print(json.dumps(paths, indent=2))
    return 0


def _cmd_bench(args) -> int:
    from . import bench

    import foptsmc

    robots = list(args.robot or ["puma560"])
    robots += [foptsmc.Robot.from_urdf(_urdf_file(u)) for u in args.urdf or ()]
    report = bench.run(quick=args.quick, realtime=args.realtime, robots=robots,
                       native_lib=args.native_lib, law=args.law)
    for path in bench.write(report, pathlib.Path(args.out)):
        print(f"wrote {path}")
    print(bench.to_markdown(report))
    if args.mujoco:
        _bench_mujoco(args)
    return 0


def _bench_mujoco(args) -> None:
    """foptsmc bench --mujoco FILE: the MuJoCo loop against its parts, the monitor A/B."""
    from . import bench_mujoco

    for f in args.mujoco:
        if not pathlib.Path(f).is_file():
            raise CLIError(f"MuJoCo model file {f!r} does not exist")
    report = bench_mujoco.run([pathlib.Path(f) for f in args.mujoco], quick=args.quick)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "mujoco.json").write_text(json.dumps(report, indent=2))
    (out / "mujoco.md").write_text(bench_mujoco.to_markdown(report) + "\n")
    print(f"wrote {out / 'mujoco.json'}\nwrote {out / 'mujoco.md'}")
    print(bench_mujoco.to_markdown(report))


def _cmd_bench_fractional(args) -> int:
    from . import bench_fractional

    n = 100_000 if args.quick else 1_000_000
    print(f"fractional engine benchmark: {n:,} steps",
          file=sys.stderr if args.json else sys.stdout)
    report = bench_fractional.run(n_steps=n, progress=not args.json)
    paths = bench_fractional.write(report, pathlib.Path(args.out))
    if args.json:
        print(json.dumps(report))
    else:
        print(bench_fractional.to_markdown(report))
    for path in paths:
        print(f"wrote {path}", file=sys.stderr if args.json else sys.stdout)
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = _Parser(prog="foptsmc", description=__doc__,
                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--version", action=_VersionAction)
    given = sys.argv[1:] if argv is None else list(argv)
    if given[:1] == ["--version"] and len(given) > 1:  # argparse exits at --version
        ap.error(f"--version takes no other arguments, got {' '.join(given[1:])!r}")
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run one scenario (default: the paper's) and print a "
                                   "summary")
    r.add_argument("--t-final", type=positive_float, default=None,
                   help="duration (s); default 10 for the PUMA 560 (the paper's), "
                        "max(5, 1.5 (T1 + T2)) otherwise")
    r.add_argument("--dt", type=positive_float, default=1e-4, help="controller period (s), default 1e-4")
    r.add_argument("--backend", choices=("c", "python"), default="c")
    r.add_argument("--controller", "--law", dest="controller", default="foptsmc",
                   metavar="LAW", help="control law: a built-in one (foptsmc, baseline, "
                   "computed_torque, ...; `foptsmc laws` lists them) or a law file (.py "
                   "defining LAW, see docs/contributing-laws.md); default foptsmc")
    r.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="a law parameter (repeatable; VALUE: a number or comma-separated "
                        "numbers, one per joint), e.g. --param kp=400")
    _add_robot_args(r, "puma560")
    r.add_argument("--mjcf", metavar="FILE",
                   help="the controller's model from an MJCF (Robot.from_mjcf; needs the "
                        "mujoco extra)")
    r.add_argument("--mujoco", metavar="FILE",
                   help="MuJoCo as the plant (MJCF or URDF file; its integrator and "
                        "timestep); the controller's model: --urdf/--mjcf/--robot, default "
                        "the file's own")
    r.add_argument("--mujoco-timestep", type=positive_float, default=None, metavar="S",
                   help="with --mujoco: replace the file's timestep (dt must be a multiple)")
    r.add_argument("--bench-cycles", type=nonnegative_int, default=20000, metavar="N",
                   help="also time N C controller steps (fop_bench_loop), default 20000; "
                        "0: skip")
    r.add_argument("--out", type=out_dir, metavar="DIR", help="folder for the run's data (NPZ)")
    r.add_argument("--torque-limit", nargs="+", metavar="N_M",
                   help="clip the applied torque: 'robot' (the robot's URDF / AKB Table 7 "
                        "limits) or 1 or n values in N m (inf: unlimited joint)")
    r.add_argument("--boundary-layer", type=nonnegative_float, default=0.0, metavar="PHI",
                   help="sat(sigma / PHI) for sign(sigma) (0: the paper's sign)")
    r.add_argument("--error-layer", type=nonnegative_float, default=0.0, metavar="EPS",
                   help="sat(e / EPS) for sign(e) in the fractional terms (0: sign)")
    r.add_argument("--disturbance-scale", type=nonnegative_float, default=1.0, metavar="S",
                   help="factor on the plant's uncertainty terms (default 1; 0: none)")
    r.add_argument("--noise-std", type=nonnegative_float, nargs="+", metavar="STD",
                   help="measurement noise std: Q (rad) [QD (rad/s)]; one value is used "
                        "for both q (rad) and qd (rad/s)")
    r.add_argument("--quantization", type=nonnegative_float, metavar="RAD",
                   help="encoder resolution of the measured q (rad)")
    r.add_argument("--seed", type=nonnegative_int, help="noise seed (default: drawn)")
    r.add_argument("--json", action="store_true",
                   help="print the summary as one JSON object instead of text")
    r.add_argument("--log-every", type=positive_int, default=1, metavar="K",
                   help="log every K-th sample (default 1)")
    r.add_argument("--smooth-start", type=positive_float, default=None, metavar="SECONDS",
                   help="start the reference where the arm is (e(0) = 0) and blend into "
                        "the task trajectory over SECONDS (quintic, Trajectory."
                        "smooth_start); default off: the paper's start, 0.2 rad off")
    r.add_argument("--mbar", metavar="auto|scale:K|V1,...",
                   help="foptsmc_tde's inertia M_bar: auto (the default: per joint, "
                        "foptsmc.mbar.default_mbar from the model over its position limits), "
                        "about:R (the same over home +- R rad), scale:K (K diag(M(home))) "
                        "or one value per joint (kg m^2); `foptsmc mbar` prints it")
    r.set_defaults(func=_cmd_run)
    _add_view_args(r)
    r.add_argument("--report", metavar="FILE.html",
                   help="write the run's report: one self-contained HTML page (the "
                        "'report' extra)")
    rep = sub.add_parser("report", help="the HTML report (and video) of a run saved by "
                                        "run --out")
    rep.add_argument("run", metavar="RUN.npz", help="a run saved by foptsmc run --out DIR")
    rep.add_argument("--out", required=True, metavar="FILE.html", help="the report to write")
    _add_view_args(rep)
    rep.set_defaults(func=_cmd_report)


    mb = sub.add_parser("mbar", help="the TDE inertia M_bar of an arm: per joint (the "
                                     "foptsmc_tde default) and one k, with their "
                                     "worst-case contraction (exit status 3: none is "
                                     "admissible)")
    _add_robot_args(mb, "puma560")
    mb.add_argument("--mjcf", metavar="FILE", help="the model from an MJCF (Robot.from_mjcf)")
    mb.add_argument("--about", type=positive_float, default=None, metavar="RAD",
                    help="the box home +- RAD (default: the position limits)")
    mb.add_argument("--samples", type=positive_int, default=2000,
                    help="random positions besides the centre and corners (default 2000)")
    mb.add_argument("--seed", type=nonnegative_int, default=0, help="their seed (default 0)")
    mb.add_argument("--json", action="store_true", help="print the report as JSON")
    mb.add_argument("--c", action="store_true",
                    help="also print the per-joint M_bar as a C initializer (the m_bar row)")
    mb.set_defaults(func=_cmd_mbar)
    lw = sub.add_parser("laws", help="list the built-in control laws and their parameters")
    lw.set_defaults(func=_cmd_laws)
    bg = sub.add_parser("budget", help="gains for a torque budget: shortest predefined time "
                                       "for a box of initial conditions, or largest box for "
                                       "--T1/--T2 (exit status 3: none passes)")
    _add_robot_args(bg, "puma560")
    bg.add_argument("--error", type=nonnegative_float, nargs="+", default=[0.5],
                    metavar="RAD", help="box half-side of q0 - q_des(0): 1 or n values "
                                        "(default 0.5 rad)")
    bg.add_argument("--speed", type=nonnegative_float, nargs="+", default=[0.0],
                    metavar="RAD_S", help="box half-side of qd0: 1 or n values "
                                          "(default 0)")
    bg.add_argument("--torque-limit", nargs="+", metavar="N_M",
                    help="'robot' (default: the robot's limits) or 1 or n values (N m)")
    bg.add_argument("--T1", type=positive_float, help="with --T2: find the largest box "
                                                      "(error, speed scaled together)")
    bg.add_argument("--T2", type=positive_float, help="see --T1")
    bg.add_argument("--ratio", type=positive_float,
                    help="T1 / T2 of the shortest-time search (default the paper's 1.7131)")
    bg.add_argument("--dt", type=positive_float, default=1e-4, help="controller period (s)")
    bg.add_argument("--samples", type=nonnegative_int, default=16,
                    help="seeded random initial conditions besides corners and centre "
                         "(default 16)")
    bg.add_argument("--seed", type=nonnegative_int, default=0, help="seed of the sample")
    bg.add_argument("--band", type=positive_float, default=1e-3,
                    help="error band of the settling times (rad)")
    bg.add_argument("--rtol", type=positive_float, default=0.01,
                    help="relative tolerance of the bisection (default 0.01)")
    bg.add_argument("--speed-about", choices=("rest", "trajectory"), default="rest",
                    help="the speed box is about rest (qd0 in [-V, V], default) or about "
                         "the trajectory's initial velocity (qd0 - qd_des(0) in [-V, V])")
    bg.add_argument("--workers", type=positive_int, default=2,
                    help="threads running a design's runs (default 2; the answer does not "
                         "depend on it)")
    bg.add_argument("--law", default="foptsmc",
                    help="the law to design: foptsmc (default), foptsmc_tde or "
                         "foptsmc_tde_hybrid (the laws with a predefined time T1 + T2)")
    bg.add_argument("--out", type=out_dir, metavar="DIR", help="write budget.json there")
    bg.set_defaults(func=_cmd_budget)
    cg = sub.add_parser("codegen", help="write a robot's C project (library + example loop)")
    _add_robot_args(cg, None)
    cg.add_argument("--out", type=out_dir, required=True, metavar="DIR",
                    help="output folder (not inside the installed package)")
    cg.add_argument("--force", action="store_true", help="write into a non-empty folder")
    cg.add_argument("--law", action="append", dest="laws", metavar="LAW",
                    help="a law to generate with the robot (repeatable): a built-in one "
                         "(`foptsmc laws`) or a law file (.py defining LAW); default the "
                         "paper's foptsmc, which the example loop runs")
    cg.set_defaults(func=_cmd_codegen)
    rp = sub.add_parser("reproduce", help="the paper's figures 2-4 and a metrics table")
    rp.add_argument("--out", type=out_dir, default="results/reproduce", metavar="DIR",
                    help="output folder")
    rp.add_argument("--t-final", type=positive_float, default=10.0, help="duration (s), default 10")
    rp.add_argument("--no-match", action="store_true",
                    help="skip the peak-torque-matched baseline")
    rp.add_argument("--no-practice", action="store_true",
                    help="skip the practice section (torque limits, boundary layers, dt; "
                         "its runs last --t-final too)")
    rp.add_argument("--no-engine", action="store_true",
                    help="skip the independent-engine section (MuJoCo; skipped anyway "
                         "without the mujoco package)")
    rp.set_defaults(func=_cmd_reproduce)
    mc = sub.add_parser("montecarlo", help="settling times from random initial conditions")
    mc.add_argument("--n", type=positive_int, default=200, help="initial conditions, default 200")
    mc.add_argument("--seed", type=nonnegative_int, default=1,
                    help="random seed (integer >= 0), default 1")
    mc.add_argument("--band", type=positive_float, default=1e-3, help="error band (rad), default 1e-3")
    mc.add_argument("--t-final", type=positive_float, default=6.0,
                    help="duration (s), default 6; must exceed T1 + T2")
    mc.add_argument("--out", type=out_dir, default="results/montecarlo", metavar="DIR",
                    help="output folder")
    mc.add_argument("--smooth-start", type=positive_float, default=None, metavar="SECONDS",
                    help="each run's reference starts at its drawn state and blends into "
                         "the paper's trajectory over SECONDS (default off)")
    mc.add_argument("--workers", type=positive_int, default=None, metavar="N",
                    help="run on a local Dask cluster of N processes (default: in-process)")
    mc.add_argument("--json", action="store_true",
                    help="print the summary as one JSON object instead of text")
    mc.set_defaults(func=_cmd_montecarlo)
    from .sweep.cli import add_parser as _add_sweep
    _add_sweep(sub, positive_int, out_dir)
    bb = sub.add_parser("bench", help="timing benchmarks, written as JSON and Markdown")
    bb.add_argument("--out", type=out_dir, default="results/bench", metavar="DIR",
                    help="output folder")
    bb.add_argument("--quick", action="store_true", help="short smoke run (CI)")
    bb.add_argument("--law", default="foptsmc",
                    help="the law whose steps, scenario and Python paths are timed (default "
                         "foptsmc; any built-in law, see foptsmc laws)")
    bb.add_argument("--realtime", type=positive_float, metavar="SECONDS",
                    help="also run the wall-clock 10 kHz loop for SECONDS")
    bb.add_argument("--robot", action="append", choices=ROBOTS, metavar="NAME",
                    help="per-step latencies for this robot too (repeatable; "
                         f"{', '.join(ROBOTS)}); the PUMA 560 is always measured")
    bb.add_argument("--urdf", action="append", metavar="FILE",
                    help="per-step latencies for the serial arm of this URDF too "
                         "(repeatable; built on first use like Robot.from_urdf)")
    bb.add_argument("--native-lib", metavar="PATH",
                    help="libfoptsmc.so of a build with -DFOPTSMC_NATIVE=ON (-march=native): "
                         "its PUMA 560 steps, breakdown and scenario beside the package's")
    bb.add_argument("--mujoco", action="append", metavar="FILE",
                    help="also the MuJoCo closed loop on this MJCF against mj_step alone + "
                         "the controller step, and the guarantee monitor's cost (A/B); "
                         "repeatable; needs the mujoco extra")
    bb.set_defaults(func=_cmd_bench)
    ccfg = sub.add_parser("c-config", help="the C API of this installation: folders for "
                                            "CMake, pkg-config, the header and the library")
    ccfg.add_argument("what", nargs="?", choices=C_CONFIG,
                      help="print only this folder (default: all of them, as JSON)")
    ccfg.set_defaults(func=_cmd_c_config)
    b = sub.add_parser("bench-fractional", help="fractional engine: cost and accuracy")
    b.add_argument("--out", type=out_dir, default="results", metavar="DIR",
                   help="output folder, default results/")
    b.add_argument("--quick", action="store_true", help="1e5 steps instead of 1e6")
    b.add_argument("--json", action="store_true",
                   help="print the report as JSON instead of the table")
    b.set_defaults(func=_cmd_bench_fractional)
    args = ap.parse_args(argv)
    from .errors import FoptsmcError

    try:
        return args.func(args)
    except KeyboardInterrupt:  # commands that keep partial results say so themselves
        print(f"foptsmc {args.command}: interrupted", file=sys.stderr)
        return 130
    except (CLIError, ValueError) as exc:
        print(f"foptsmc: error: {exc}", file=sys.stderr)
        return 2
    except (FoptsmcError, OSError) as exc:
        print(f"foptsmc: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
