"""URDF robot packages hold the arm; laws come per (robot, law) from the law cache, and
``foptsmc codegen --law`` chooses which laws a user's project holds (default foptsmc)."""
import json
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

import foptsmc
from foptsmc import cli, robot_build
from foptsmc.symbolic import package, urdf

DATA = pathlib.Path(__file__).resolve().parent / "data"
EXAMPLE_LAW = pathlib.Path(__file__).resolve().parent.parent / "examples" / "pd_gravity_law.py"


def _model():
    return urdf.load(DATA / "two_link.urdf", name="two_link")


def _write(tmp_path, **kw):
    return package.write(_model(), tmp_path, header=robot_build.header_path(),
                         version="test", **kw)


def test_arm_only_package_has_no_law_and_no_example(tmp_path):
    paths = _write(tmp_path, laws=())
    names = {p.name for p in paths}
    assert not any("_law_" in n for n in names), sorted(names)
    assert "two_link_loop.c" not in names and not (tmp_path / "two_link_loop.c").exists()
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert manifest["laws"] == [] and manifest["descriptor"] == "fop_robot_desc_two_link"
    assert "fop_law_desc" not in (tmp_path / "two_link_robot.h").read_text()


def test_default_package_still_holds_the_paper_law_and_its_example(tmp_path):
    names = {p.name for p in _write(tmp_path)}
    assert {"fopgen_two_link_law_foptsmc.c", "two_link_loop.c"} <= names
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert manifest["laws"] == ["fop_law_desc_two_link_foptsmc"]


def test_laws_are_the_ones_given_in_order_each_once(tmp_path):
    _write(tmp_path, laws=("computed_torque", "foptsmc"))
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert manifest["laws"] == ["fop_law_desc_two_link_computed_torque",
                                "fop_law_desc_two_link_foptsmc"]
    with pytest.raises(ValueError, match="'foptsmc' is given twice"):
        _write(tmp_path / "b", laws=("foptsmc", "foptsmc"))
    with pytest.raises(ValueError, match=r"laws\[0\]: 'Bad Name' is not a law name"):
        _write(tmp_path / "c", laws=("Bad Name",))


def _run(capsys, *argv):
    rc = cli.main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_codegen_law_option(tmp_path, capsys):
    urdf_file = str(DATA / "two_link.urdf")
    out = tmp_path / "p"
    rc, text, err = _run(capsys, "codegen", "--urdf", urdf_file, "--name", "two_link",
                         "--out", str(out), "--law", "computed_torque", "--law",
                         str(EXAMPLE_LAW))
    assert rc == 0, err
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["laws"] == ["fop_law_desc_two_link_computed_torque",
                                "fop_law_desc_two_link_pd_gravity"]
    assert not (out / "two_link_loop.c").exists()
    assert "laws computed_torque, pd_gravity" in text and "no example loop" in text
    # default: the paper's law, as before
    rc, text, err = _run(capsys, "codegen", "--urdf", urdf_file, "--name", "two_link",
                         "--out", str(tmp_path / "d"))
    assert rc == 0, err
    manifest = json.loads((tmp_path / "d" / "manifest.json").read_text())
    assert manifest["laws"] == ["fop_law_desc_two_link_foptsmc"]
    assert (tmp_path / "d" / "two_link_loop.c").exists()
    for bad, message in ((["--law", "nope"], "--law nope: controller = 'nope' must be one of"),
                         (["--law", "foptsmc", "--law", "foptsmc"], "given twice"),
                         (["--law", str(tmp_path / "missing.py")], "--law ")):
        rc, text, err = _run(capsys, "codegen", "--urdf", urdf_file, "--name", "two_link",
                             "--out", str(tmp_path / "x"), "--force", *bad)
        assert rc != 0 and message in err, err


@pytest.mark.skipif(shutil.which("cmake") is None, reason="needs CMake")
def test_arm_only_project_builds(tmp_path):
    """The arm-only project configures and builds its library (no example loop)."""
    package.write(_model(), tmp_path / "src", header=robot_build.header_path(),
                  version=foptsmc.__version__, laws=())
    build = tmp_path / "build"
    subprocess.run(["cmake", "-S", str(tmp_path / "src"), "-B", str(build),
                    "-DCMAKE_BUILD_TYPE=Release"], check=True, capture_output=True)
    proc = subprocess.run(["cmake", "--build", str(build)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert (build / "libfoptsmc_robot_two_link.so").is_file()
    assert not (build / "two_link_loop").exists()


def test_urdf_robot_laws_come_from_the_law_cache():
    """Controller/simulate on a URDF robot: the robot library is the arm, foptsmc and the
    other laws are law packages keyed by the robot's content hash."""
    robot = foptsmc.Robot.from_urdf(DATA / "two_link.urdf", name="two_link")
    law = foptsmc.Law.builtin("foptsmc")
    run = foptsmc.simulate(robot=robot, t_final=0.05)
    assert np.isfinite(run.e).all()
    so = robot_build.law_library_for(law.spec, robot.model, robot.content_hash)
    key = robot_build.law_cache_key(robot.content_hash, law.spec, robot.model)
    assert so.parent.parent.name == f"two_link-foptsmc-{key}"
    # another robot content hash, another key
    assert robot_build.law_cache_key("0" * 16, law.spec, robot.model) != key
