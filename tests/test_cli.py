"""The command line: ``foptsmc codegen``, ``run`` on other robots, ``bench --robot``."""
from __future__ import annotations

import json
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
    for cmd in (["cmake", "-S", str(ur5_project), "-B", str(build)],
                ["cmake", "--build", str(build), "-j2"]):
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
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


@pytest.mark.slow
def test_bench_quick_with_robot(tmp_path, capsys):
    rc, out, _ = _run(capsys, "bench", "--quick", "--robot", "ur5", "--out", str(tmp_path))
    assert rc == 0
    r = json.loads((tmp_path / "bench.json").read_text())
    for key in ("machine", "c", "scenario_10s", "python", "ratios_median", "fractional"):
        assert key in r
    assert r["c"]["controller_step_ns"]["n"] == 100000
    assert set(r["robots"]) == {"puma560", "ur5"}
    assert r["robots"]["ur5"]["n"] == 6
    assert r["robots"]["puma560"]["controller_step_ns"] == r["c"]["controller_step_ns"]
    assert r["ratios_robot_over_puma560_controller_step_median"]["puma560"] == 1.0
    md = (tmp_path / "bench.md").read_text()
    assert re.search(r"^\| ur5 \| 6 \| [0-9,]+ \|", md, re.M)
    assert "| puma560 | 3 |" in md
