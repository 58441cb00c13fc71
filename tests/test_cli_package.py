"""Command-line behaviour added with the packaging work: montecarlo keeps finished batches
and resumes after an interruption, one-line interruption messages, ``--json`` summaries,
``bench-fractional``'s table, ``c-config``."""
from __future__ import annotations

import json
import pathlib

import pytest

from foptsmc import cli
from foptsmc.sweep import engine


def _run(capsys, *argv):
    rc = cli.main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_montecarlo_keeps_finished_batches_and_resumes(tmp_path, capsys, monkeypatch):
    args = ["montecarlo", "--n", "6", "--t-final", "3.5", "--json"]
    rc, out, err = _run(capsys, *args, "--out", str(tmp_path / "fresh"))
    assert rc == 0, err
    fresh = json.loads(out.strip().splitlines()[-1])

    real = engine.run_batch
    calls = []

    def interrupted(spec, batch):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(spec, batch)

    monkeypatch.setattr(engine, "run_batch", interrupted)
    out_dir = tmp_path / "mc"
    rc, out, err = _run(capsys, *args, "--out", str(out_dir))
    assert rc == 130
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert "interrupted; 1 finished batches are kept" in err and "rerun" in err
    kept = sorted((out_dir / "runs" / "batches").glob("batch-*.parquet"))
    assert len(kept) == 1

    monkeypatch.setattr(engine, "run_batch", real)
    rc, out, err = _run(capsys, *args, "--out", str(out_dir))
    assert rc == 0, err
    resumed = json.loads(out.strip().splitlines()[-1])
    assert resumed == fresh  # the kept batch and the rest give the same study
    assert (out_dir / "montecarlo.json").is_file()
    assert len(list((out_dir / "runs" / "batches").glob("batch-*.parquet"))) > 1


def test_interrupt_of_any_command_is_one_line(capsys, monkeypatch):
    def stop(args):
        raise KeyboardInterrupt
    monkeypatch.setattr(cli, "_cmd_budget", stop)
    rc, out, err = _run(capsys, "budget")
    assert rc == 130 and err == "foptsmc budget: interrupted\n"


def test_run_json_summary(capsys):
    rc, out, err = _run(capsys, "run", "--t-final", "0.2", "--bench-cycles", "200", "--json")
    assert rc == 0, err
    lines = out.strip().splitlines()
    assert len(lines) == 1
    s = json.loads(lines[0])
    assert s["robot"] == "puma560" and s["n"] == 3 and s["samples"] == 2001
    assert s["bound"] == pytest.approx(s["T1"] + s["T2"])
    assert len(s["peak_abs_tau"]) == 3 and s["controller_step_ns"]["n"] == 200


def test_bench_fractional_prints_a_table(tmp_path, capsys, monkeypatch):
    from foptsmc import bench_fractional
    real = bench_fractional.run
    monkeypatch.setattr(bench_fractional, "run",
                        lambda n_steps, progress=True: real(n_steps=4000, block=500,
                                                            repeats=1, progress=progress))
    rc, out, err = _run(capsys, "bench-fractional", "--quick", "--out", str(tmp_path))
    assert rc == 0, err
    assert "| method | K | window |" in out and "{" not in out
    assert (tmp_path / "fractional.json").is_file() and (tmp_path / "fractional.md").is_file()
    rc, out, err = _run(capsys, "bench-fractional", "--quick", "--json", "--out",
                        str(tmp_path))
    assert rc == 0 and json.loads(out)["benchmark"] == "fractional engine"


def test_c_config_points_at_the_installed_c_package(capsys):
    rc, out, err = _run(capsys, "c-config")
    assert rc == 0, err
    paths = json.loads(out)
    prefix = pathlib.Path(paths["cmake-prefix"])
    assert (prefix / "lib" / "cmake" / "foptsmc" / "foptsmcConfig.cmake").is_file()
    assert (pathlib.Path(paths["include"]) / "foptsmc.h").is_file()
    assert (pathlib.Path(paths["pkgconfig-path"]) / "foptsmc.pc").is_file()
    rc, out, err = _run(capsys, "c-config", "libdir")
    assert rc == 0 and (pathlib.Path(out.strip()) / "libfoptsmc.so").is_file()


def test_sweep_workers_ignore_sigint():
    """The local cluster's workers run worker_setup (a Dask preload) and ignore Ctrl-C, so
    that only the sweep's own process reports the interruption (one line)."""
    import subprocess
    import sys
    code = ("import signal\nfrom foptsmc.sweep import worker_setup\n"
            "assert signal.getsignal(signal.SIGINT) is not signal.SIG_IGN\n"
            "worker_setup.dask_setup(None)\n"
            "print(signal.getsignal(signal.SIGINT) is signal.SIG_IGN)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "True"
    import inspect
    assert 'preload=["foptsmc.sweep.worker_setup"]' in inspect.getsource(engine._client)


@pytest.mark.skipif(__import__("shutil").which("cmake") is None, reason="needs cmake")
def test_generated_project_leaves_a_parents_cache_alone(tmp_path, capsys):
    """add_subdirectory of a `foptsmc codegen` project from a parent without a build type:
    the parent's CMAKE_BUILD_TYPE stays empty, and the robot's code is still optimised."""
    import subprocess
    project = tmp_path / "puma"
    assert _run(capsys, "codegen", "--robot", "puma560", "--out", str(project))[0] == 0
    parent = tmp_path / "parent"
    parent.mkdir()
    (parent / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.18)\nproject(parent C)\n"
        f"add_subdirectory({project.as_posix()} robot)\n")
    build = tmp_path / "build"
    cfg = subprocess.run(["cmake", "-S", str(parent), "-B", str(build),
                          "-DFOPTSMC_ROBOT_EXAMPLE=OFF"],
                         capture_output=True, text=True, check=True)
    assert "foptsmc_robot_puma560: no CMAKE_BUILD_TYPE: compiled with -O3 -DNDEBUG" in cfg.stdout
    cache = (build / "CMakeCache.txt").read_text()
    line = next(l for l in cache.splitlines() if l.startswith("CMAKE_BUILD_TYPE:"))
    assert line.endswith("="), line
    flags = subprocess.run(["cmake", "--build", str(build), "--", "VERBOSE=1"],
                           capture_output=True, text=True, check=True).stdout
    assert "-O3" in flags and "-DNDEBUG" in flags
