"""Videos of runs (foptsmc.video): frames sampled at the video's rate from a decimated log,
the overlay's monitor state, the drawing models, the headless-GL error, a real short clip
decoded and looked at, the missing extra, and that `import foptsmc` stays without them."""
from __future__ import annotations

import subprocess
import sys
from types import SimpleNamespace

import numpy as np
import pytest

import foptsmc
from foptsmc import render_gl, video

mujoco = pytest.importorskip("mujoco")
ffmpeg = pytest.importorskip("imageio_ffmpeg")


def _fake_run(t, n=2, guarantee=None, e_scale=1e-3):
    t = np.asarray(t, dtype=float)
    q = np.column_stack([np.sin(t + i) for i in range(n)])
    e = np.column_stack([e_scale * np.exp(-5 * t)] * n)
    return SimpleNamespace(t=t, q=q, q_des=q + e, e=e, sigma=e * 10, guarantee=guarantee,
                           guarantee_reason=None if guarantee else "no monitor here")


# --- frames from the log ----------------------------------------------------------------------
def test_frames_are_sampled_at_the_video_rate_from_a_decimated_log():
    t = np.arange(0, 2.0 + 1e-12, 0.005)  # a log every 5 ms (dt 1e-4, log_every 50)
    run = _fake_run(t)
    times = video.frame_times(run.t, 30)
    assert len(times) == 61 == video.count(run, 30)
    np.testing.assert_allclose(np.diff(times), 1 / 30, rtol=0, atol=1e-12)
    q = video.sample(run.t, run.q, times)
    np.testing.assert_allclose(q[:, 1], np.interp(times, t, run.q[:, 1]))
    # between two logged samples, not a repeat of either: interpolated
    k = 7
    assert not np.any(np.isclose(q[k, 0], run.q[:, 0], rtol=0, atol=1e-15))
    part = video.frame_times(run.t, 10, t_start=0.5, t_end=1.0)
    np.testing.assert_allclose(part, [0.5, 0.6, 0.7, 0.8, 0.9, 1.0])
    with pytest.raises(foptsmc.InvalidInputError):
        video.frame_times(run.t, 30, t_start=1.5, t_end=1.0)


def test_overlay_follows_the_monitor_state_over_time():
    g = {"held": False, "t_sigma": 0.5, "t_band": 1.0, "band": 1e-4, "sigma_layer": 1e-3}
    t = np.linspace(0, 2, 201)
    run = _fake_run(t, guarantee=g, e_scale=1.0)  # |e| = exp(-5 t): 6.7e-3 at 1 s
    mon = video.MonitorView(run)
    left, right = mon.lines(0.2)
    assert "phase" in left and "reaching" in right and "0/2 joints" in right
    assert "sliding" in mon.lines(0.7)[1]
    late = mon.lines(1.5)[1]
    assert "after T1 + T2" in late and "MISSED" in late
    assert mon.verdict() == "run's verdict: NOT HELD"
    ok = video.MonitorView(_fake_run(t, guarantee=dict(g, held=True), e_scale=1e-6))
    assert "held (max" in ok.lines(1.5)[1] and ok.verdict() == "run's verdict: HELD"
    none = video.MonitorView(_fake_run(t))
    assert none.verdict().startswith("monitor: none (no monitor here")
    bare = video.MonitorView(_fake_run(t, guarantee={"held": True}))  # no phase settings
    assert bare.verdict() == "run's verdict: HELD" and "phase" not in bare.lines(1.5)[0]


# --- drawing models ---------------------------------------------------------------------------
def test_drawing_models_of_the_shipped_arms():
    from foptsmc import render_model

    panda = render_model.for_run(
        SimpleNamespace(robot="x", q=np.zeros((1, 7)), options={
            "mujoco": {"file": str(foptsmc.robots.mjcf_path("panda"))}}))
    assert panda.plain and panda.model.ngeom > 7  # capsules added to a dynamics-only MJCF
    assert list(panda.qpos) == list(range(7))
    ur5 = render_model.for_run(SimpleNamespace(robot="ur5", q=np.zeros((1, 6)), options={}))
    assert ur5.plain and ur5.model.ngeom > 6
    puma = render_model.for_run(SimpleNamespace(robot="puma560", q=np.zeros((1, 3))))
    assert not puma.plain and puma.model.njnt == 3
    with pytest.raises(foptsmc.InvalidInputError, match="no model to draw"):
        render_model.for_run(SimpleNamespace(robot="mine", q=np.zeros((1, 3)), options={}))


def test_joints_are_matched_by_name_when_the_model_has_them():
    from foptsmc import render_model

    model, _ = render_model.load(foptsmc.robots.mjcf_path("panda"))
    names = ("joint3", "joint1", "joint2", "joint4", "joint5", "joint6", "joint7")
    assert list(render_model.qpos_map(model, names, 7))[:3] == [2, 0, 1]
    assert list(render_model.qpos_map(model, ("a",) * 7, 7)) == list(range(7))  # by order


# --- headless GL ------------------------------------------------------------------------------
def test_no_gl_backend_is_one_line_naming_both_and_what_to_install(monkeypatch):
    monkeypatch.setattr(render_gl, "_CHOSEN", None)
    monkeypatch.setenv("MUJOCO_GL", "")
    monkeypatch.setenv("PYOPENGL_PLATFORM", "")  # restored after the test (backend() sets it)
    monkeypatch.setattr(render_gl, "_probe", lambda name: f"no {name} here")
    with pytest.raises(render_gl.RenderError) as info:
        render_gl.backend()
    msg = str(info.value)
    assert "\n" not in msg and "egl: no egl here" in msg and "osmesa: no osmesa here" in msg
    assert "libosmesa6" in msg and "libegl1" in msg
    monkeypatch.setenv("MUJOCO_GL", "osmesa")
    assert render_gl.candidates() == ("osmesa",)
    for var, value in (("MUJOCO_GL", "glfw"), ("PYOPENGL_PLATFORM", "glx")):
        monkeypatch.setenv(var, value)
        with pytest.raises(render_gl.RenderError, match=f"{var}='{value}'"):
            render_gl.candidates()


def test_egl_then_osmesa(monkeypatch):
    monkeypatch.setattr(render_gl, "_CHOSEN", None)
    monkeypatch.setenv("MUJOCO_GL", "")
    monkeypatch.setenv("PYOPENGL_PLATFORM", "")  # restored after the test (backend() sets it)
    tried = []
    monkeypatch.setattr(render_gl, "_probe",
                        lambda name: tried.append(name) or (None if name == "osmesa" else "x"))
    assert render_gl.backend() == "osmesa" and tried == ["egl", "osmesa"]


# --- a real clip ------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def panda_run():
    path = foptsmc.robots.mjcf_path("panda")
    return foptsmc.simulate(robot=foptsmc.Robot.from_mjcf(path),
                            plant=foptsmc.MujocoPlant(path, timestep=1e-4), t_final=1.0,
                            log_every=20)


def _decode(path, width, height):
    reader = ffmpeg.read_frames(str(path))
    meta = next(reader)
    frames = [np.frombuffer(f, np.uint8).reshape(height, width, 3) for f in reader]
    return meta, frames


def _orange(frame):  # the plain rendering's arm colour (render_model.ARM_RGBA), shaded
    r, g, b = (frame[..., i].astype(int) for i in range(3))
    return (r > 120) & (r > g + 30) & (g > b + 20)


def _green(frame):  # the ghost (video.GHOST_RGBA blended over the scene)
    r, g, b = (frame[..., i].astype(int) for i in range(3))
    return (g > r + 25) & (g > b + 15)


def test_short_clip_of_a_mujoco_panda_shows_the_arm_moving(panda_run, tmp_path):
    path = video.render(panda_run, tmp_path / "run.mp4", fps=15, width=320, height=240,
                        progress=False)
    meta, frames = _decode(path, 320, 240)
    assert tuple(meta["size"]) == (320, 240) and meta["fps"] == 15
    assert len(frames) == 16 == video.count(panda_run, 15)
    for f in frames:
        assert f.std() > 10  # not a blank frame
        assert _orange(f).mean() > 0.005  # the arm is in the picture
    assert _green(frames[0]).mean() > 0.002  # the ghost, 0.2 rad away at t = 0
    diffs = [np.abs(frames[i].astype(int) - frames[i + 1].astype(int)).mean()
             for i in range(len(frames) - 1)]
    assert min(diffs) > 0.05, diffs  # every frame differs from the next (arm, clock)
    assert np.abs(frames[0].astype(int) - frames[-1].astype(int)).mean() > 1.0


def test_the_arm_is_drawn_at_the_logged_q(panda_run):
    """Turning joint 1 by 0.8 rad in the log moves the drawn arm (not the ghost)."""
    import dataclasses

    turned = dataclasses.replace(panda_run, q=panda_run.q + np.r_[0.8, np.zeros(6)])
    a, b = (next(video.frames(r, fps=1, width=320, height=240, ghost=False))
            for r in (panda_run, turned))
    moved = (_orange(a) ^ _orange(b)).mean()
    assert moved > 0.3 * _orange(a).mean(), (moved, _orange(a).mean())
    assert _green(a).mean() < 0.001  # no ghost when asked for none


def test_a_failed_render_leaves_no_file(panda_run, tmp_path, monkeypatch):
    calls = []

    def broken(self, *args):
        calls.append(1)
        if len(calls) > 3:
            raise KeyboardInterrupt
        return np.zeros((240, 320, 3), np.uint8)

    monkeypatch.setattr(video._Scene, "render", broken)
    with pytest.raises(KeyboardInterrupt):
        video.render(panda_run, tmp_path / "run.mp4", width=320, height=240, progress=False)
    assert len(calls) == 4 and not (tmp_path / "run.mp4").exists()


def test_render_checks_its_inputs(panda_run, tmp_path):
    with pytest.raises(foptsmc.InvalidInputError, match=r"\.mp4"):
        video.render(panda_run, tmp_path / "run.avi")
    with pytest.raises(foptsmc.InvalidInputError, match="does not exist"):
        video.render(panda_run, tmp_path / "no" / "run.mp4")
    with pytest.raises(foptsmc.InvalidInputError, match="fps"):
        next(video.frames(panda_run, fps=0))


# --- packaging ----------------------------------------------------------------------------------
def test_import_foptsmc_does_not_load_video_or_report():
    code = ("import sys, foptsmc\n"
            "bad = [m for m in ('foptsmc.video', 'foptsmc.report', 'foptsmc.figures', "
            "'foptsmc.render_gl', 'imageio_ffmpeg', 'plotly') if m in sys.modules]\n"
            "print(bad)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]", out
    lazy = subprocess.run([sys.executable, "-c", "import foptsmc\n"
                           "print(foptsmc.video.render.__module__, foptsmc.report.write.__module__)"],
                          capture_output=True, text=True, check=True).stdout.split()
    assert lazy == ["foptsmc.video", "foptsmc.report"]  # foptsmc.video.render(...) works


@pytest.mark.parametrize("blocked, flag, extra", [
    ("imageio_ffmpeg", ["--video", "run.mp4"], "video"),
    ("plotly", ["--report", "run.html"], "report"),
])
def test_cli_names_the_missing_extra_before_the_run(tmp_path, blocked, flag, extra):
    code = (f"import sys\nsys.modules[{blocked!r}] = None\nfrom foptsmc.cli import main\n"
            f"sys.exit(main(['run', '--t-final', '0.01', '--bench-cycles', '0', *{flag!r}]))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       cwd=tmp_path)
    assert r.returncode == 1, (r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and f"pip install 'foptsmc[{extra}]'" in lines[0], r.stderr
    assert "FoPtSMC" not in r.stdout  # refused before the run
    assert not (tmp_path / flag[1]).exists()


MESHED = """<mujoco model="meshed">
  <asset>
    <mesh name="wedge" vertex="0 0 0  0.3 0 0  0 0.1 0  0 0 0.1  0.3 0.1 0.1"/>
  </asset>
  <worldbody>
    <body name="l1" pos="0 0 0.2">
      <joint name="a" axis="0 0 1"/>
      <geom type="mesh" mesh="wedge" group="2" contype="0" conaffinity="0" rgba="0.9 0.5 0.1 1"/>
      <body name="l2" pos="0.3 0 0">
        <joint name="b" axis="0 1 0"/>
        <geom type="box" size="0.15 0.03 0.03" pos="0.15 0 0" group="2" rgba="0.9 0.5 0.1 1"/>
        <body name="finger" pos="0.3 0 0">
          <joint name="finger" type="slide" axis="1 0 0"/>
          <geom type="box" size="0.02 0.02 0.02" group="2" rgba="0.9 0.5 0.1 1"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


def test_a_model_with_its_own_meshes_is_drawn_as_it_is(tmp_path):
    """A Menagerie-like file (visual meshes in group 2, an extra finger joint): drawn with
    its own geometry, the run's joints found by name, the ghost drawn from its meshes."""
    from foptsmc import render_model

    path = tmp_path / "meshed.xml"
    path.write_text(MESHED)
    t = np.linspace(0, 1, 11)
    q = np.column_stack([0.5 * t, 0.3 * t])
    run = SimpleNamespace(t=t, q=q, q_des=q + 0.5, e=np.full_like(q, 0.5), sigma=q,
                          joint_names=("b", "a"), guarantee=None, guarantee_reason=None,
                          options={"mujoco": {"file": str(path)}}, robot="meshed")
    view = render_model.for_run(run)
    assert not view.plain and list(view.qpos) == [1, 0]
    frame = next(video.frames(run, fps=1, width=320, height=240))
    assert _orange(frame).mean() > 0.002 and _green(frame).mean() > 0.001


def test_every_zoo_arm_file_can_be_drawn():
    """The zoo's dynamics-only Menagerie copies (childclasses naming materials the copies
    no longer have) all compile for drawing, with the plain geometry added."""
    import pathlib
    from foptsmc import render_model

    files = sorted((pathlib.Path(foptsmc.__file__).parent / "robots" / "zoo").glob("*/*.xml"))
    if not files:
        pytest.skip("no zoo shipped in this tree")
    for path in files:
        model, plain = render_model.load(path)
        assert model.ngeom > 3, path
