"""The command line: ``foptsmc codegen``, ``run`` on other robots, ``bench --robot``."""
from __future__ import annotations

import json
import os
import pathlib
import re
import shutil
import subprocess

import pytest

from foptsmc import bench, cli


def _run(capsys, *argv):
    rc = cli.main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def _float_after(label: str, text: str) -> float:
    m = re.search(re.escape(label) + r"\s*([-+0-9.e]+)", text)
    assert m, f"{label!r} not in output:\n{text}"
    return float(m.group(1))


# --- codegen ----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def ur5_project(tmp_path_factory):
    out = tmp_path_factory.mktemp("codegen") / "ur5"
    rc = cli.main(["codegen", "--robot", "ur5", "--out", str(out)])
    assert rc == 0
    return out


def test_codegen_writes_project(ur5_project):
    for name in ("fopgen_ur5.c", "fopgen_ur5.h", "ur5_robot.c", "ur5_robot.h",
                 "include/foptsmc.h", "CMakeLists.txt", "ur5_loop.c", "manifest.json"):
        assert (ur5_project / name).is_file(), name
    manifest = json.loads((ur5_project / "manifest.json").read_text())
    assert manifest["n"] == 6 and manifest["robot"] == "ur5"
    assert len(manifest["joint_names"]) == 6


def test_codegen_prints_files_and_build_commands(tmp_path, capsys):
    out = tmp_path / "p"
    rc, text, _ = _run(capsys, "codegen", "--robot", "puma560", "--out", str(out))
    assert rc == 0
    assert str(out / "manifest.json") in text
    assert f"cmake -S {out} -B {out / 'build'} && cmake --build {out / 'build'}" in text
    assert str(out / "build" / "puma560_loop") in text


def test_codegen_refuses_non_empty_dir(ur5_project, capsys):
    before = (ur5_project / "manifest.json").stat().st_mtime_ns
    rc, _, err = _run(capsys, "codegen", "--robot", "ur5", "--out", str(ur5_project))
    assert rc == 2
    assert "not empty" in err and "--force" in err and "Traceback" not in err
    assert (ur5_project / "manifest.json").stat().st_mtime_ns == before


def test_codegen_force_and_argument_errors(tmp_path, capsys):
    out = tmp_path / "x"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    assert _run(capsys, "codegen", "--robot", "puma560", "--out", str(out), "--force")[0] == 0
    assert (out / "keep.txt").read_text() == "mine" and (out / "manifest.json").is_file()
    rc, _, err = _run(capsys, "codegen", "--out", str(tmp_path / "y"))
    assert rc == 2 and "exactly one of --urdf" in err
    rc, _, err = _run(capsys, "codegen", "--robot", "ur5", "--name", "z",
                      "--out", str(tmp_path / "z"))
    assert rc == 2 and "--urdf" in err
    assert not (tmp_path / "y").exists() and not (tmp_path / "z").exists()
    rc, _, err = _run(capsys, "run", "--robot", "ur5", "--urdf", str(tmp_path / "a.urdf"))
    assert rc == 2 and "not both" in err


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("cmake") is None, reason="needs cmake")
def test_codegen_project_builds_and_example_converges(ur5_project):
    build = ur5_project / "build"
    # The project names no machine folder: the runtime is found through FOPTSMC_ROOT, as
    # `foptsmc codegen` prints (issue 21).
    from foptsmc import robot_build
    env = dict(os.environ, FOPTSMC_ROOT=str(robot_build.runtime_dir()))
    for cmd in (["cmake", "-S", str(ur5_project), "-B", str(build)],
                ["cmake", "--build", str(build), "-j2"]):
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env)
        assert proc.returncode == 0, proc.stdout + proc.stderr
    exe = build / "ur5_loop"
    assert exe.is_file(), "the example was not built (foptsmc runtime not found?)"
    proc = subprocess.run([str(exe)], capture_output=True, text=True, timeout=30)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "robot ur5 (6 joints)" in proc.stdout
    assert _float_after("max |e| for t >= T1 + T2:", proc.stdout) < 1e-4


# --- bad URDF ---------------------------------------------------------------------------
@pytest.mark.parametrize("command", ["run", "codegen"])
@pytest.mark.parametrize("content", ['<robot name="x"><link name="a"/></robot',
                                     "<notarobot/>", None])
def test_bad_urdf_is_a_clean_error(tmp_path, capsys, command, content):
    path = tmp_path / "bad.urdf"
    if content is not None:
        path.write_text(content)
    argv = [command, "--urdf", str(path)]
    if command == "codegen":
        argv += ["--out", str(tmp_path / "out")]
    rc, out, err = _run(capsys, *argv)
    assert rc == 2
    assert "Traceback" not in err and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("foptsmc: error: ")
    assert ("URDF" in lines[0]) and (str(path) in lines[0] or content is not None)
    assert not (tmp_path / "out").exists()


# --- run ----------------------------------------------------------------------------------
def test_run_panda(capsys):
    rc, out, _ = _run(capsys, "run", "--robot", "panda", "--t-final", "3.5")
    assert rc == 0
    assert "robot panda, n = 7" in out
    total = float(re.search(r"T1 \+ T2 = [0-9.]+ \+ [0-9.]+ = ([0-9.]+) s", out).group(1))
    assert 0 < total < 3.5
    settle = _float_after("settling time to 0.001 rad:", out)
    assert settle <= total
    assert _float_after("max |e| for t >= T1 + T2:", out) < 1e-3
    for i in range(1, 8):
        assert f"panda_joint{i}" in out
    assert "per-step cost (C run, wall / samples):" in out
    assert "C controller step (fop_bench_loop, 20000 cycles): median" in out
    assert "0000000" not in out  # no binary noise in the printed floats


def test_run_puma_keeps_its_lines(capsys):
    rc, out, _ = _run(capsys, "run", "--t-final", "3.5", "--bench-cycles", "1000")
    assert rc == 0
    lines = out.splitlines()
    assert lines[0] == "FoPtSMC, PUMA 560 (3 joints), paper Section 4 / Table 1; backend: c"
    for start in ("35001 samples, dt = 0.0001 s, t_final = 3.5 s, wall time",
                  "predefined-time bound T1 + T2 =", "max |e| for t >= T1 + T2:",
                  "peak |tau| (N m):", "(peaks come from the start-up transient",
                  "settling time to 0.001 rad:"):
        assert any(line.strip().startswith(start) for line in lines), start


def test_run_baseline_and_python_backend_other_robot(capsys):
    rc, out, _ = _run(capsys, "run", "--robot", "ur5", "--controller", "baseline",
                      "--t-final", "0.5", "--bench-cycles", "500")
    assert rc == 0 and out.startswith("baseline, robot ur5 (6 joints)")
    assert "n/a (t_final < T1 + T2)" in out
    rc, out, _ = _run(capsys, "run", "--robot", "ur5", "--backend", "python",
                      "--t-final", "0.003", "--bench-cycles", "0")
    assert rc == 0 and "backend: python" in out and "31 samples" in out


def test_run_urdf_subchain(capsys):
    from foptsmc import robots
    rc, out, _ = _run(capsys, "run", "--urdf", str(robots.path("ur5")), "--joints",
                      "shoulder_pan_joint", "shoulder_lift_joint", "--name", "ur5two",
                      "--t-final", "0.2", "--bench-cycles", "0")
    assert rc == 0 and "robot ur5two, n = 2" in out


# --- bench ----------------------------------------------------------------------------------
def test_bench_robot_steps_small():
    r = bench.bench_robot_steps("ur5", 2000, warm=200)
    assert r["n"] == 6 and r["cycles"] == 2000 and r["trajectory"] == "sinusoid"
    for key in ("controller_step_ns", "plant_rk4_step_ns", "closed_loop_step_ns"):
        assert r[key]["n"] == 2000 and r[key]["median"] > 0
    both = bench.bench_robots(["ur5"], 1000, progress=False)
    assert list(both) == ["puma560", "ur5"]
    assert both["puma560"]["controller_step_ratio"] == 1.0
    assert both["ur5"]["controller_step_ratio"] > 0


def test_bench_breakdown_and_second_library():
    """fop_bench_breakdown's parts are positive and finite (no timing is asserted); a second
    library (here the package's own file, standing in for a -DFOPTSMC_NATIVE=ON build) is
    loaded beside the first and measured the same way."""
    import importlib.resources

    from foptsmc._ffi import ffi, lib

    r = bench.bench_breakdown(n=2000, passes=2)
    parts = r["mean_ns_per_cycle"]
    for key in bench.BREAKDOWN_PARTS:
        assert 0 < parts[key] < 1e7, key
    other = bench.load_library(importlib.resources.files("foptsmc") / "libfoptsmc.so")
    b = bench.bench_build(other, n=2000, scenario_repeats=1)
    assert b["controller_step_ns"]["n"] == 2000 and b["breakdown"]["cycles"] == 50000
    assert "| controller: fractional engine (3 channels) |" in "\n".join(
        bench.builds_markdown({"portable": b, "native": b}))
    with pytest.raises(FileNotFoundError):
        bench.load_library("/nonexistent/libfoptsmc.so")
    # substeps other than 1 and too few cycles are refused with a message.
    ctl, plant = bench._lib_puma_objects(lib)
    cfg = ffi.new("fop_loop_config *")
    lib.fop_loop_config_default(cfg)
    out = ffi.new("double[]", len(bench.BREAKDOWN_PARTS))
    assert lib.fop_bench_breakdown(ctl, plant, cfg, 8, 1, out) == lib.FOP_ERR_CONFIG
    cfg.substeps = 2
    assert lib.fop_bench_breakdown(ctl, plant, cfg, 2000, 1, out) == lib.FOP_ERR_CONFIG
    assert b"substeps" in ffi.string(lib.fop_last_error())
    # The comparison controller's parts (its switch and law) replay too.
    cfg.substeps = 1
    base = ffi.new("fop_controller **")
    assert lib.fop_controller_create_baseline(ffi.NULL, 1e-4, ffi.NULL, base) == 0
    base = ffi.gc(base[0], lib.fop_controller_destroy)
    assert lib.fop_bench_breakdown(base, plant, cfg, 2000, 1, out) == 0
    assert all(0 < out[i] < 1e7 for i in range(len(bench.BREAKDOWN_PARTS)))


@pytest.mark.slow
def test_bench_quick_with_robot(tmp_path, capsys):
    rc, out, _ = _run(capsys, "bench", "--quick", "--robot", "ur5", "--out", str(tmp_path))
    assert rc == 0
    r = json.loads((tmp_path / "bench.json").read_text())
    for key in ("machine", "c", "scenario_10s", "python", "ratios_median", "fractional",
                "builds"):
        assert key in r
    assert set(r["builds"]) == {"portable"}
    assert set(r["builds"]["portable"]["breakdown"]["mean_ns_per_cycle"]) >= set(
        bench.BREAKDOWN_PARTS)
    assert r["c"]["controller_step_ns"]["n"] == 100000
    assert set(r["robots"]) == {"puma560", "ur5"}
    assert r["robots"]["ur5"]["n"] == 6
    assert r["robots"]["puma560"]["controller_step_ns"] == r["c"]["controller_step_ns"]
    assert r["ratios_robot_over_puma560_controller_step_median"]["puma560"] == 1.0
    md = (tmp_path / "bench.md").read_text()
    assert re.search(r"^\| ur5 \| 6 \| [0-9,]+ \|", md, re.M)
    assert "| puma560 | 3 |" in md
    # each robot's replayed parts (fop_bench_breakdown on its own closed loop)
    for name in ("puma560", "ur5"):
        parts = r["robots"][name]["breakdown"]["mean_ns_per_cycle"]
        assert all(0 < parts[k] < 1e7 for k in bench.BREAKDOWN_PARTS), name
    assert "| replayed parts (ns) |" in md
    assert re.search(r"^\| ur5 \| [0-9,]+ \| [0-9,]+ \| [0-9,]+ \|", md, re.M)


# --- --version ------------------------------------------------------------------------------
def test_version_names_all_three(capsys):
    import foptsmc
    from foptsmc._ffi import ffi, lib

    with pytest.raises(SystemExit) as exc:
        cli.main(["--version"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    c_version = ffi.string(lib.fop_version()).decode()
    casadi_version = ffi.string(lib.fop_generated_casadi_version()).decode()
    assert out.strip() == (f"foptsmc {foptsmc.__version__} (C library {c_version}, "
                           f"generated code from CasADi {casadi_version})")
    assert "n/a" not in out


# --- bad arguments: argparse's exit 2, one line naming the argument -----------------------
BAD_ARGUMENTS = [
    (["montecarlo", "--n", "0"], "--n"),
    (["montecarlo", "--n", "-5"], "--n"),
    (["montecarlo", "--n", "1.5"], "--n"),
    (["montecarlo", "--n", "many"], "--n"),
    (["montecarlo", "--band", "-1"], "--band"),
    (["montecarlo", "--band", "0"], "--band"),
    (["montecarlo", "--band", "nan"], "--band"),
    (["montecarlo", "--band", "inf"], "--band"),
    (["montecarlo", "--t-final", "nan"], "--t-final"),
    (["montecarlo", "--t-final", "-1"], "--t-final"),
    (["montecarlo", "--seed", "-1"], "--seed"),
    (["montecarlo", "--seed", "x"], "--seed"),
    (["run", "--dt", "0"], "--dt"),
    (["run", "--dt", "nan"], "--dt"),
    (["run", "--dt", "-1"], "--dt"),
    (["run", "--t-final", "nan"], "--t-final"),
    (["run", "--t-final", "-1"], "--t-final"),
    (["run", "--t-final", "0"], "--t-final"),
    (["run", "--bench-cycles", "-1"], "--bench-cycles"),
    (["reproduce", "--t-final", "nan"], "--t-final"),
    (["reproduce", "--t-final", "0"], "--t-final"),
    (["bench", "--realtime", "-1"], "--realtime"),
    (["bench", "--realtime", "nan"], "--realtime"),
]
OUT_COMMANDS = [["reproduce"], ["montecarlo"], ["run"], ["bench"], ["bench-fractional"],
                ["codegen", "--robot", "ur5"]]


def _argparse_error(capsys, argv):
    with pytest.raises(SystemExit) as exc:
        cli.main(argv)
    out, err = capsys.readouterr()
    assert exc.value.code == 2
    assert out == "" and "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


@pytest.mark.parametrize("argv, name", BAD_ARGUMENTS, ids=lambda v: " ".join(v)
                         if isinstance(v, list) else v)
def test_bad_argument_exits_2_naming_it(capsys, argv, name):
    line = _argparse_error(capsys, argv)
    assert line.startswith(f"foptsmc {argv[0]}: error: argument {name}: "), line
    assert repr(argv[-1]) in line  # the value given is quoted back


@pytest.mark.parametrize("command", OUT_COMMANDS, ids=lambda c: c[0])
def test_out_existing_file_exits_2(tmp_path, capsys, command):
    path = tmp_path / "a_file"
    path.write_text("mine")
    line = _argparse_error(capsys, [*command, "--out", str(path)])
    assert line.startswith(f"foptsmc {command[0]}: error: argument --out: ")
    assert f"{str(path)!r} exists and is not a folder" in line
    assert path.read_text() == "mine"


def test_montecarlo_t_final_within_bound_is_refused(tmp_path, capsys):
    rc, out, err = _run(capsys, "montecarlo", "--t-final", "1", "--out", str(tmp_path / "m"))
    assert rc == 2 and out == ""
    assert re.fullmatch(r"foptsmc: error: --t-final 1 must exceed the predefined-time bound "
                        r"T1 \+ T2 = [0-9]+\.[0-9]{4} s\n", err), err
    assert not (tmp_path / "m").exists()


def test_montecarlo_library_checks_its_inputs():
    from foptsmc import montecarlo
    for kwargs in ({"n": 0}, {"n": 2.5}, {"seed": -1}, {"band": float("nan")},
                   {"band": -1.0}, {"t_final": float("inf")}, {"dt": 0.0}):
        with pytest.raises(ValueError, match=next(iter(kwargs))):
            montecarlo.run(progress=False, **kwargs)


# --- codegen refuses the installation --------------------------------------------------------
def _codegen_refused(capsys, out):
    rc, text, err = _run(capsys, "codegen", "--robot", "puma560", "--out", str(out))
    assert rc == 2 and text == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"foptsmc: error: --out {str(out)!r} is "
                                                   "inside the installed package folder ")
    assert not out.exists()
    return lines[0]


def test_codegen_refuses_package_folder(capsys):
    import os
    import pathlib

    import foptsmc
    package = pathlib.Path(os.path.dirname(foptsmc.__file__)).resolve()
    line = _codegen_refused(capsys, package / "my_robot_project")
    assert line.split(" folder ", 1)[1].startswith(str(package) + ";")


def test_codegen_refuses_site_packages(tmp_path, capsys):
    import sysconfig
    import pathlib
    _codegen_refused(capsys, pathlib.Path(sysconfig.get_paths()["purelib"]) / "proj_x")
    # any site-packages (another interpreter's) too
    _codegen_refused(capsys, tmp_path / "lib" / "site-packages" / "proj")


# --- numbers and n/a -------------------------------------------------------------------------
def test_formatting_helpers():
    assert cli._fmt(0.5234000000000001) == "0.5234" and cli._fmt(None) == "n/a"
    assert cli._seconds(0.5234000000000001) == "0.5234 s" and cli._seconds(None) == "n/a"
    from foptsmc import reproduce
    assert reproduce._fmt(None) == "n/a (not within run)"
    assert reproduce._fmt([1.0, None], ".2f") == "1.00 / n/a"


def test_montecarlo_summary_precision_and_no_bar(tmp_path, capsys):
    rc, out, err = _run(capsys, "montecarlo", "--n", "2", "--t-final", "3.5",
                        "--out", str(tmp_path))
    assert rc == 0 and err == ""  # no progress bar: stderr is not a terminal
    summary = [line for line in out.splitlines() if "inside |e| <" in line]
    assert len(summary) == 2
    for line in summary:
        assert re.search(r"settling time median [0-9]+\.[0-9]{4} s, max [0-9]+\.[0-9]{4} s;",
                         line), line
    assert "0000000" not in out and "99999" not in out


def test_montecarlo_never_settled_prints_n_a(tmp_path, capsys):
    rc, out, err = _run(capsys, "montecarlo", "--n", "1", "--t-final", "3", "--band", "1e-300",
                        "--out", str(tmp_path))
    assert rc == 0 and err == ""
    assert out.count("settling time median n/a, max n/a; never settled 1") == 2
    assert (tmp_path / "montecarlo_settling_times.png").is_file()


# --- progress bars only on a terminal --------------------------------------------------------
class _FakeTerminal:
    """stderr that claims to be a terminal and records what is written."""

    def __init__(self):
        self.text = ""

    def write(self, s):
        self.text += s
        return len(s)

    def flush(self):
        pass

    def isatty(self):
        return True


def test_progress_bars_only_on_a_terminal(monkeypatch, capsys):
    import sys

    from foptsmc import montecarlo, reproduce
    reproduce.run_all(t_final=0.02, match=False, progress=True)
    montecarlo.run(n=1, t_final=3.0, progress=True)
    assert capsys.readouterr().err == ""
    assert cli._progress() is False
    fake = _FakeTerminal()
    monkeypatch.setattr(sys, "stderr", fake)
    assert cli._progress() is True
    montecarlo.run(n=1, t_final=3.0, progress=True)
    reproduce.run_all(t_final=0.02, match=False, progress=True)
    assert "monte carlo" in fake.text and "reproduce" in fake.text


def test_run_python_backend_no_bar_off_terminal(capsys):
    rc, out, err = _run(capsys, "run", "--backend", "python", "--t-final", "0.002",
                        "--bench-cycles", "0")
    assert rc == 0 and err == "" and "backend: python" in out


# --- scripts/setup.sh without root -----------------------------------------------------------
SETUP_PACKAGES = ("build-essential cmake pkg-config libeigen3-dev python3 python3-venv python3-dev"
                  # headless video (EGL, OSMesa) and the report's browser test (issue 29)
                  " libegl1 libgl1-mesa-dri libegl-mesa0 libosmesa6 chromium")


def _fake_setup(tmp_path, uid: int, sudo: str | None):
    """A copy of setup.sh run with a PATH of stubs: nothing installed, no python3."""
    import os
    import pathlib

    repo = tmp_path / "repo"
    (repo / "scripts").mkdir(parents=True)
    src = pathlib.Path(__file__).resolve().parents[1] / "scripts" / "setup.sh"
    shutil.copy(src, repo / "scripts" / "setup.sh")
    bin_ = tmp_path / "bin"
    bin_.mkdir()
    for tool in ("dirname", "grep", "env"):
        os.symlink(shutil.which(tool), bin_ / tool)
    log = tmp_path / "log"
    stubs = {"id": f"echo {uid}",
             "dpkg-query": "exit 1",
             "python3": "exit 1",
             "apt-get": f'echo "apt-get $*" >> {log}'}
    if sudo is not None:
        stubs["sudo"] = sudo.replace("LOG", str(log))
    for name, body in stubs.items():
        (bin_ / name).write_text(f"#!{shutil.which('bash')}\n{body}\n")
        (bin_ / name).chmod(0o755)
    proc = subprocess.run([shutil.which("bash"), str(repo / "scripts" / "setup.sh")],
                          env={"PATH": str(bin_)}, stdin=subprocess.DEVNULL,
                          capture_output=True, text=True, timeout=60)
    return proc, (log.read_text() if log.exists() else "")


setup_needs = pytest.mark.skipif(
    any(shutil.which(t) is None for t in ("bash", "dirname", "grep", "env"))
    or not (pathlib.Path(__file__).resolve().parents[1] / "scripts" / "setup.sh").is_file(),
    reason="needs bash, dirname, grep, env and scripts/setup.sh (not in the sdist)")


@setup_needs
@pytest.mark.parametrize("sudo, why", [
    (None, "you are not root and sudo is not installed"),
    ('[ "$1" = -n ] && exit 1; echo "sudo $*" >> LOG',
     "sudo needs a password but there is no terminal"),
])
def test_setup_without_root_or_sudo_says_what_to_run(tmp_path, sudo, why):
    proc, log = _fake_setup(tmp_path, uid=1000, sudo=sudo)
    assert proc.returncode == 1
    assert log == ""  # neither apt-get nor sudo apt-get was run
    err = proc.stderr
    assert f"setup: missing Debian packages: {SETUP_PACKAGES}\n" in err
    assert why in err
    assert ("    apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y "
            f"{SETUP_PACKAGES}\n") in err


@setup_needs
@pytest.mark.parametrize("uid, sudo, prefix", [
    (0, None, ""),
    (1000, '[ "$1" = -n ] && exit 0; echo "sudo $*" >> LOG; exec "$@"', "sudo "),
])
def test_setup_as_root_or_passwordless_sudo_installs(tmp_path, uid, sudo, prefix):
    proc, log = _fake_setup(tmp_path, uid=uid, sudo=sudo)
    # It goes on to `python3 -m venv`, which the stub python3 fails: that is after apt-get.
    assert proc.returncode != 0 and "cannot install" not in proc.stderr
    assert f"setup: installing Debian packages: {SETUP_PACKAGES}" in proc.stdout
    lines = log.splitlines()
    assert f"apt-get install -y -qq {SETUP_PACKAGES}" in lines
    assert "apt-get update -qq" in lines
    if prefix:
        assert f"sudo apt-get update -qq" in lines


def test_run_accepts_every_shipped_robot(capsys):
    """--robot offers every shipped arm (the list comes from foptsmc.robots, not a copy):
    the xArm7, shipped later than the others, runs by name."""
    from foptsmc import robots
    assert set(robots.names()) <= set(cli.ROBOTS) and "puma560" in cli.ROBOTS
    rc, out, _ = _run(capsys, "run", "--robot", "xarm7", "--t-final", "0.05")
    assert "robot xarm7, n = 7" in out
    assert rc in (0, 1)  # 1: the monitor's "not held" on a run shorter than T1 + T2
