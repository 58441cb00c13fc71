"""The package as users install it: extras named in one line, the out-of-line cffi module,
the export macro and version macros of foptsmc.h, py.typed, the C package in the wheel,
and the controller's own-trajectory step (fop_controller_step_traj)."""
from __future__ import annotations

import importlib.metadata
import importlib.resources
import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest

import foptsmc
from foptsmc import _extras
from foptsmc._ffi import ffi, lib

ROOT = pathlib.Path(__file__).resolve().parents[1]
HEADER = ROOT / "csrc" / "include" / "foptsmc.h"
PKG = importlib.resources.files("foptsmc")


def _without(modules: list[str], code: str, tmp_path) -> subprocess.CompletedProcess:
    """Run ``code`` in a fresh interpreter in which ``modules`` cannot be imported (as if
    their extra were not installed)."""
    block = "".join(f"sys.modules[{m!r}] = None\n" for m in modules)
    return subprocess.run([sys.executable, "-c", f"import sys\n{block}{code}"],
                          capture_output=True, text=True, cwd=tmp_path,
                          env={"FOPTSMC_CACHE_DIR": str(tmp_path / "cache"), "PATH": "/usr/bin"})


# --- a missing extra: one line naming it ----------------------------------------------------
@pytest.mark.parametrize("blocked, argv, extra", [
    (["matplotlib"], ["reproduce", "--t-final", "0.01", "--out", "out"], "plots"),
    (["matplotlib"], ["montecarlo", "--n", "2", "--t-final", "4", "--out", "out"], "plots"),
    (["pyarrow"], ["sweep", "spec.toml", "--out", "out", "--in-process"], "sweep"),
    (["casadi"], ["codegen", "--robot", "ur5", "--out", "out"], "codegen"),
    (["casadi"], ["run", "--backend", "python", "--t-final", "0.001", "--bench-cycles", "0"],
     "codegen"),
    (["casadi"], ["bench", "--quick", "--out", "out"], "codegen"),
])
def test_cli_names_the_missing_extra_in_one_line(tmp_path, blocked, argv, extra):
    (tmp_path / "spec.toml").write_text('[sweep]\nname = "x"\n')
    r = _without(blocked, f"from foptsmc.cli import main\nsys.exit(main({argv!r}))",
                 tmp_path)
    assert r.returncode == 1, (r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert "Traceback" not in r.stderr
    assert f"pip install 'foptsmc[{extra}]'" in lines[0] and blocked[0] in lines[0], lines
    assert not (tmp_path / "out" / "metrics.md").exists()  # refused before the runs


@pytest.mark.parametrize("code, extra", [
    ("foptsmc.simulate(backend='python', t_final=0.001)", "codegen"),
    # A URDF arm of one's own needs the code generator (the shipped UR5 and Panda are built
    # in: tests/test_builtin_arms.py runs them without CasADi); so does a plant variant.
    ("foptsmc.Robot.from_urdf(foptsmc.robots.path('ur5'))", "codegen"),
    ("foptsmc.Robot.ur5().variant(mass_scale=2.0)", "codegen"),
    ("foptsmc.Trajectory.from_samples([0, 1, 2], [[0], [1], [0]])", "codegen"),
])
def test_api_raises_missing_extra_error(tmp_path, code, extra):
    r = _without(["casadi", "scipy"], "import foptsmc\ntry:\n"
                 f"    {code}\nexcept foptsmc._extras.MissingExtraError as exc:\n"
                 "    print(type(exc).__name__, exc.extra, exc)\n", tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(f"MissingExtraError {extra} "), r.stdout
    assert f"pip install 'foptsmc[{extra}]'" in r.stdout


def test_base_install_needs_only_numpy_cffi_tqdm():
    requires = importlib.metadata.requires("foptsmc")
    core = sorted(re.split(r"[<>=!~; \[]", r)[0] for r in requires if "extra ==" not in r)
    assert core == ["cffi", "numpy", "tomli", "tqdm"], core
    tomli = [r for r in requires if r.startswith("tomli")]
    assert "python_version < \"3.11\"" in tomli[0], tomli
    for extra, names in (("codegen", ("casadi==3.8.2", "adam-robotics", "scipy")),
                         ("plots", ("matplotlib",)), ("sweep", ("pyarrow", "dask")),
                         ("mujoco", ("mujoco",)), ("video", ("mujoco", "imageio-ffmpeg")),
                         ("report", ("plotly",))):
        got = [r for r in requires if f'extra == "{extra}"' in r]
        for name in names:
            assert any(r.startswith(name) for r in got), (extra, name, got)
    assert set(_extras.EXTRA_OF.values()) <= {"codegen", "plots", "sweep", "mujoco", "video",
                                              "report"}


def test_require_passes_through_and_error_type():
    assert _extras.require("numpy", "x") is np
    err = _extras.MissingExtraError("casadi", "codegen", "feature X")
    assert isinstance(err, ImportError) and isinstance(err, foptsmc.FoptsmcError)
    assert str(err) == ("feature X needs casadi, which is not installed: "
                        "pip install 'foptsmc[codegen]'")


# --- the cffi declarations ------------------------------------------------------------------
def test_out_of_line_module_is_installed_and_matches_the_header():
    """The build-time module declares what the installed header's cffi section declares,
    with the same C types (a stale module would be caught here)."""
    from foptsmc import _cdef, _ffi
    assert not _ffi._INLINE, "the out-of-line module foptsmc._fop_cffi is missing"
    import cffi
    inline = cffi.FFI()
    inline.cdef(_cdef.from_header((PKG / "include" / "foptsmc.h").read_text()))
    ref = inline.dlopen(str(PKG / "libfoptsmc.so"))
    assert sorted(dir(ref)) == sorted(dir(lib))
    for name in dir(ref):
        a, b = getattr(ref, name), getattr(lib, name)
        if isinstance(a, int):
            assert a == b, name
        else:  # the same signature ("struct x" and its typedef "x" alike)
            def sig(t):
                return re.sub(r"\bstruct |\benum ", "", t.cname)
            assert sig(inline.typeof(a)) == sig(ffi.typeof(b)), name
    # and the same struct layouts
    for struct in re.findall(r"typedef struct (fop_\w+) \{", _cffi_section_installed()):
        assert inline.sizeof(struct) == ffi.sizeof(struct), struct
        assert [f[0] for f in inline.typeof(struct).fields] == \
            [f[0] for f in ffi.typeof(struct).fields], struct


def _cffi_section_installed() -> str:
    return (PKG / "include" / "foptsmc.h").read_text()


def test_installed_header_is_the_source_header():
    if not HEADER.is_file():
        pytest.skip("no source tree")
    assert (PKG / "include" / "foptsmc.h").read_text() == HEADER.read_text()


def _cffi_section() -> str:
    text = HEADER.read_text()
    return text[text.index("/* --- cffi-begin --- */"):text.index("/* --- cffi-end --- */")]


@pytest.mark.skipif(not HEADER.is_file(), reason="no source tree")
def test_every_function_declaration_carries_the_export_macro():
    """Hidden visibility: a declaration without FOP_API would not be exported at all."""
    section = re.sub(r"/\*.*?\*/", "", _cffi_section(), flags=re.S)
    decls = [d.strip() for d in section.split(";")]
    funcs = [d for d in decls if re.search(r"\bfop_\w+\s*\(", d)
             and not d.startswith(("typedef", "struct", "enum", "FOP_", "}"))
             and "(*" not in d.split("fop_", 1)[0]]
    funcs = [d for d in funcs if not d.startswith("FOP_API ")]
    assert funcs == [], funcs
    assert _cffi_section().count("FOP_API ") >= 80


@pytest.mark.skipif(not HEADER.is_file(), reason="no source tree")
def test_version_macros_agree_with_pyproject_and_library():
    text = HEADER.read_text()
    macro = {k: v for k, v in re.findall(r"#define FOPTSMC_VERSION_(\w+) (\S+)", text)}
    version = re.search(r'^version = "(.*)"$', (ROOT / "pyproject.toml").read_text(),
                        re.M).group(1)
    assert macro["STRING"] == f'"{version}"'
    assert ".".join(macro[k] for k in ("MAJOR", "MINOR", "PATCH")) == version
    assert ffi.string(lib.fop_version()).decode() == version
    assert foptsmc.__version__ == version


def test_typed_and_c_package_in_the_install():
    assert (PKG / "py.typed").is_file()
    cmake = PKG / "lib" / "cmake" / "foptsmc"
    for name in ("foptsmcConfig.cmake", "foptsmcConfigVersion.cmake", "foptsmcTargets.cmake"):
        assert (cmake / name).is_file(), name
    pc = (PKG / "lib" / "pkgconfig" / "foptsmc.pc").read_text()
    assert "prefix=${pcfiledir}/../.." in pc and "-lfoptsmc" in pc
    assert "libdir=${prefix}" in pc and "includedir=${prefix}/include" in pc


# --- Controller.step with its own trajectory: one C call ------------------------------------
def _trajectories():
    return [foptsmc.Trajectory.paper(),
            foptsmc.Trajectory.sinusoid(center=[0.1, -0.2, 0.3], amplitude=[0.5, 0.4, 0.3],
                                        omega=[1.0, 2.0, 3.0])]


@pytest.mark.parametrize("controller", ["foptsmc", "baseline"])
@pytest.mark.parametrize("which", [0, 1])
def test_own_trajectory_step_equals_explicit_desired_values(controller, which):
    traj = _trajectories()[which]
    own = foptsmc.Controller(controller=controller, trajectory=traj)
    explicit = foptsmc.Controller(controller=controller)
    q, qd = np.array([-0.2, 0.1, -0.4]), np.array([0.05, 0.0, -0.1])
    for k in range(300):
        t = k * 1e-4
        a = own.step(t, q, qd)
        b = explicit.step(t, q, qd, *traj.evaluate(t))
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(own.sigma, explicit.sigma)
        qd = qd + 1e-6 * a
        q = q + 1e-4 * qd


def test_own_trajectory_step_follows_a_replaced_trajectory_and_checks_it():
    ctl = foptsmc.Controller()
    q, z = np.array([0.1, 0.2, 0.3]), np.zeros(3)
    paper = ctl.step(0.0, q, z)
    sin = _trajectories()[1]
    ctl2 = foptsmc.Controller()
    ctl2.step(0.0, q, z)
    ctl2.trajectory = sin
    ref = foptsmc.Controller(trajectory=sin)
    ref.step(0.0, q, z, *foptsmc.Trajectory.paper().evaluate(0.0))
    np.testing.assert_array_equal(ctl2.step(1e-4, q, z), ref.step(1e-4, q, z))
    assert paper.shape == (3,)
    ctl2.trajectory = foptsmc.Trajectory.sinusoid(center=[0, 0], amplitude=[1, 1],
                                                  omega=[1, 1])
    with pytest.raises(foptsmc.InvalidInputError, match="3 joints"):
        ctl2.step(2e-4, q, z)
    with pytest.raises(foptsmc.InvalidInputError, match="qd contains NaN or Inf"):
        ctl.step(1e-4, q, [0, np.nan, 0])
    with pytest.raises(foptsmc.InvalidInputError, match="t"):
        ctl.step(float("nan"), q, z)
