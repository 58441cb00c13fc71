"""Any serial arm: the generated C of UR5, Panda and a two-link arm against Pinocchio, the
robot cache, trajectories, and the closed loop on UR5 and Panda (C, and C vs the Python
reference by the two-phase argument of test_c_vs_python.py)."""
from __future__ import annotations

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import foptsmc
from foptsmc import robots

pin = pytest.importorskip("pinocchio")

DATA = pathlib.Path(__file__).parent / "data"
URDFS = {"ur5": robots.path("ur5"), "panda": robots.path("panda"),
         "two_link": DATA / "two_link.urdf"}


@pytest.fixture(scope="module", params=sorted(URDFS))
def arm(request):
    name = request.param
    robot = foptsmc.Robot.from_urdf(URDFS[name], name=name) if name == "two_link" \
        else foptsmc.Robot.builtin(name)
    return name, robot, pin.buildModelFromUrdf(str(URDFS[name]))


def _rel(a, b):
    return np.linalg.norm(a - b) / max(np.linalg.norm(b), 1e-300)


def test_generated_c_matches_pinocchio(arm):
    """M, h and G of the compiled generated code at 50 random states, relative error
    <= 1e-10 against Pinocchio (pin.crba fills the upper triangle: symmetrised)."""
    name, robot, model = arm
    data = model.createData()
    rng = np.random.default_rng(8)
    lo = np.maximum(np.array(robot.position_lower), -np.pi)
    hi = np.minimum(np.array(robot.position_upper), np.pi)
    worst = {"M": 0.0, "h": 0.0, "G": 0.0}
    for _ in range(50):
        q, qd = rng.uniform(lo, hi), rng.uniform(-2, 2, robot.n)
        # Continuous joints are (cos, sin) in Pinocchio's configuration vector.
        qp = pin.integrate(model, pin.neutral(model), q)
        m_pin = pin.crba(model, data, qp)
        m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
        worst["M"] = max(worst["M"], _rel(robot.mass_matrix(q), m_pin))
        # h includes the URDF's <dynamics damping> (Panda: 0.003), which Pinocchio reads
        # into model.damping but leaves out of nonLinearEffects; no file here has friction.
        assert not np.any(model.friction)
        h_pin = pin.nonLinearEffects(model, data, qp, qd) + model.damping * qd
        worst["h"] = max(worst["h"], _rel(robot.bias(q, qd), h_pin))
        worst["G"] = max(worst["G"], _rel(robot.gravity(q), pin.computeGeneralizedGravity(model, data, qp)))
    assert max(worst.values()) <= 1e-10, (name, worst)


def test_puma560_robot_is_the_paper_model():
    r = foptsmc.Robot.puma560()
    assert (r.n, r.name) == (3, "puma560")
    assert r.torque_limit == (97.6, 186.4, 89.4)  # AKB Table 7
    q, qd = np.array([0.3, -0.7, 1.1]), np.array([0.5, -1.0, 2.0])
    np.testing.assert_array_equal(r.mass_matrix(q), foptsmc.model.mass_matrix(q))
    np.testing.assert_allclose(r.bias(q, qd), foptsmc.model.coriolis_matrix(q, qd) @ qd
                               + foptsmc.model.gravity(q), rtol=1e-14, atol=1e-14)
    assert foptsmc.Robot.builtin("puma560") is r


def test_urdf_robot_has_no_coriolis_matrix_and_checks_shapes():
    r = foptsmc.Robot.ur5()
    with pytest.raises(foptsmc.InvalidInputError, match="C\\(q, qd\\)"):
        r.coriolis_matrix(np.zeros(6), np.zeros(6))
    with pytest.raises(foptsmc.InvalidInputError, match="shape \\(6,\\)"):
        r.mass_matrix(np.zeros(3))
    with pytest.raises(foptsmc.InvalidInputError, match="NaN"):
        r.gravity([0, 0, np.nan, 0, 0, 0])


def test_bad_urdf_input_is_refused_clearly(tmp_path):
    with pytest.raises(foptsmc.InvalidInputError, match="does not exist"):
        foptsmc.Robot.from_urdf(tmp_path / "missing.urdf")
    bad = (DATA / "two_link.urdf").read_text().replace('type="revolute"', 'type="prismatic"', 1)
    with pytest.raises(foptsmc.InvalidInputError, match="prismatic"):
        foptsmc.Robot.from_urdf(bad)
    with pytest.raises(foptsmc.InvalidInputError, match="unknown robot"):
        foptsmc.Robot.builtin("kuka")
    zero_axis = (DATA / "two_link.urdf").read_text().replace('xyz="0 -1 0"', 'xyz="0 0 0"', 1)
    with pytest.raises(foptsmc.InvalidInputError, match="invalid axis"):
        foptsmc.Robot.from_urdf(zero_axis)
    tip_gripper = bad.replace('type="revolute"', 'type="prismatic"')
    with pytest.raises(foptsmc.InvalidInputError, match="--joints"):
        foptsmc.Robot.from_urdf(tip_gripper)


def test_cache_is_reused_by_a_new_process(tmp_path):
    """A second from_urdf in a new process loads the cached library: nothing is rebuilt."""
    env = dict(os.environ, FOPTSMC_CACHE_DIR=str(tmp_path))
    code = ("import foptsmc, sys; r = foptsmc.Robot.from_urdf(sys.argv[1], name='cached');"
            "print(r.n)")
    for _ in range(2):
        out = subprocess.run([sys.executable, "-c", code, str(DATA / "two_link.urdf")],
                             env=env, capture_output=True, text=True, check=True)
        assert out.stdout.strip() == "2"
        libs = sorted(tmp_path.glob("robots/cached-*/build/libfoptsmc_robot_cached.so"))
        assert len(libs) == 1
        stamp = libs[0].stat().st_mtime_ns
    assert libs[0].stat().st_mtime_ns == stamp
    assert not list((tmp_path / "robots").glob(".*")), "a temporary build was left behind"


def test_compile_failure_is_a_clear_error(tmp_path, monkeypatch):
    monkeypatch.setenv("FOPTSMC_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("CC", str(tmp_path / "no-such-compiler"))
    with pytest.raises(foptsmc.FoptsmcError, match="configuring robot broken"):
        foptsmc.Robot.from_urdf(DATA / "two_link.urdf", name="broken")


# --- trajectories -----------------------------------------------------------------------

def test_sinusoid_trajectory_values():
    c, a, w, ph = np.array([0.1, -0.4]), np.array([0.3, 0.2]), np.array([1.3, 2.0]), \
        np.array([0.0, 0.5])
    tr = foptsmc.Trajectory.sinusoid(c, a, w, ph)
    for t in (0.0, 0.37, 5.0):
        q, qd, qdd = tr.evaluate(t)
        np.testing.assert_allclose(q, c + a * np.sin(w * t + ph), rtol=0, atol=1e-15)
        np.testing.assert_allclose(qd, a * w * np.cos(w * t + ph), rtol=0, atol=1e-15)
        np.testing.assert_allclose(qdd, -a * w**2 * np.sin(w * t + ph), rtol=0, atol=1e-14)
    ref = tr.reference_evaluator()(0.37)
    for x, y in zip(ref, tr.evaluate(0.37)):
        np.testing.assert_allclose(x, y, rtol=0, atol=1e-15)


def test_samples_derivatives_by_spline():
    """Derivatives computed by the documented cubic spline: for sin sampled at 1 ms, qd
    within 1e-7 and qdd within 1e-4 in the interior (spline errors O(h^3), O(h^2))."""
    t = np.arange(0, 2.0001, 1e-3)
    tr = foptsmc.Trajectory.from_samples(t, np.sin(t))
    for tt in (0.5, 1.0005, 1.5):
        q, qd, qdd = tr.evaluate(tt)
        assert abs(q[0] - np.sin(tt)) < 1e-10
        assert abs(qd[0] - np.cos(tt)) < 1e-7
        assert abs(qdd[0] + np.sin(tt)) < 1e-4
    # Non-uniform samples are resampled onto a uniform grid.
    tn = np.sort(np.concatenate([t[::2], [0.0105, 1.2345]]))
    trn = foptsmc.Trajectory.from_samples(tn, np.sin(tn))
    assert abs(trn.evaluate(1.0)[0][0] - np.sin(1.0)) < 1e-8
    # Outside the samples the end pose is held at rest.
    for tt, end in ((-1.0, 0.0), (5.0, 2.0)):
        q, qd, qdd = tr.evaluate(tt)
        assert q[0] == np.sin(end) and qd[0] == 0.0 and qdd[0] == 0.0
        rq, rqd, rqdd = tr.reference_evaluator()(tt)
        assert rq[0] == q[0] and rqd[0] == 0.0 and rqdd[0] == 0.0
    with pytest.raises(foptsmc.InvalidInputError, match="amplitude"):
        foptsmc.Trajectory.sinusoid([0.1, 0.2, -0.3, 0.4], [0.3, 0.3], 1.0)
    with pytest.raises(foptsmc.InvalidInputError, match="increasing"):
        foptsmc.Trajectory.from_samples([0, 1, 1], [0, 1, 2])
    with pytest.raises(foptsmc.InvalidInputError, match="shape"):
        foptsmc.Trajectory.from_samples([0, 1, 2], np.zeros((2, 2)))


def test_sampled_trajectory_reproduces_the_sinusoid_run_bit_for_bit():
    """Samples taken from a sinusoid on the controller's grid drive the C loop exactly as the
    sinusoid does (on-grid evaluation returns the sample itself)."""
    robot = foptsmc.Robot.ur5()
    sin = robot.default_trajectory()
    t = np.arange(0, 5001) * 1e-4
    vals = [sin.evaluate(tt) for tt in t]
    samples = foptsmc.Trajectory.from_samples(
        t, np.array([v[0] for v in vals]), np.array([v[1] for v in vals]),
        np.array([v[2] for v in vals]))
    a = foptsmc.simulate(robot=robot, trajectory=sin, t_final=0.5)
    b = foptsmc.simulate(robot=robot, trajectory=samples, t_final=0.5)
    np.testing.assert_array_equal(a.tau, b.tau)
    np.testing.assert_array_equal(a.q, b.q)


def test_trajectory_and_robot_sizes_must_agree():
    with pytest.raises(foptsmc.InvalidInputError, match="3 joints"):
        foptsmc.simulate(robot=foptsmc.Robot.panda(), trajectory=foptsmc.Trajectory.paper())
    with pytest.raises(foptsmc.InvalidInputError, match="shape \\(7,\\)"):
        foptsmc.simulate(robot="panda", q0=np.zeros(3), t_final=0.01)


def test_controller_for_a_robot_uses_its_trajectory():
    robot = foptsmc.Robot.panda()
    ctl = foptsmc.Controller(robot=robot)
    q_des = robot.default_trajectory().evaluate(0.0)[0]
    tau = ctl.step(0.0, q_des - 0.1, np.zeros(7))
    assert tau.shape == (7,) and np.all(np.isfinite(tau))


# --- closed loop --------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["ur5", "panda"])
@pytest.mark.parametrize("offset,velocity", [(-0.2, 0.0), (0.5, 1.0), (-1.0, -2.0)])
def test_closed_loop_meets_the_bound(name, offset, velocity):
    """From several initial conditions the error is below 1e-4 rad after T1 + T2 (n joints)."""
    robot = foptsmc.Robot.builtin(name)
    t1, t2 = foptsmc.predefined_time_bound(n=robot.n)
    q_des0 = robot.default_trajectory().evaluate(0.0)[0]
    run = foptsmc.simulate(robot=robot, t_final=t1 + t2 + 1.0, q0=q_des0 + offset,
                           qd0=np.full(robot.n, velocity))
    assert run.q.shape == (len(run.t), robot.n)
    assert run.max_abs_error_after(t1 + t2) < 1e-4


@pytest.mark.slow
@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_c_loop_agrees_with_the_python_reference(name):
    """The two-phase argument of test_c_vs_python.py: tight agreement until the error first
    crosses zero; afterwards the window means of tau agree within the telescoping bound
    (no disturbance in these plants, so its |dphi| term is 0)."""
    from test_c_vs_python import _end_of_smooth_phase, _first_decision_divergence

    robot = foptsmc.Robot.builtin(name)
    t1, t2 = foptsmc.predefined_time_bound(n=robot.n)
    t_final = 3.5
    c = foptsmc.simulate(robot=robot, t_final=t_final)
    py = foptsmc.simulate(robot=robot, t_final=t_final, backend="python")
    k = _end_of_smooth_phase(c, py)
    assert c.t[k] > 0.1
    assert _first_decision_divergence(c, py) >= k
    s = slice(0, k)
    np.testing.assert_allclose(c.q[s], py.q[s], rtol=0, atol=1e-9)
    np.testing.assert_allclose(c.qd[s], py.qd[s], rtol=0, atol=1e-7)
    np.testing.assert_allclose(c.tau[s], py.tau[s], rtol=1e-6, atol=1e-6)

    window = int(round(0.1 / c.dt))
    n_win = (len(c.t) - k) // window
    assert n_win >= 15
    s = slice(k, k + n_win * window)
    mean_c = c.tau[s].reshape(n_win, window, robot.n).mean(axis=1)
    mean_py = py.tau[s].reshape(n_win, window, robot.n).mean(axis=1)
    masses = np.array([robot.mass_matrix(q) for q in c.q[s][::window]])
    m_max = np.abs(masses).sum(axis=2).max()
    edot_band = (np.abs(c.qd[s] - c.qd_des[s]).max() + np.abs(py.qd[s] - py.qd_des[s]).max())
    bound = 2 * m_max * (2 * edot_band / (window * c.dt))
    worst = np.abs(mean_c - mean_py).max()
    assert worst <= bound, f"window-mean torque differs by {worst:.3g} N m > {bound:.3g}"
    assert c.max_abs_error_after(t1 + t2) < 1e-4
    assert py.max_abs_error_after(t1 + t2) < 1e-4


def _chain_urdf(n: int) -> str:
    """A serial chain of n revolute joints alternating about z and y, 0.3 m links."""
    parts = [f'<robot name="chain{n}">', '<link name="base"/>']
    for i in range(n):
        axis = "0 0 1" if i % 2 == 0 else "0 1 0"
        parts.append(f'<link name="l{i}"><inertial><origin xyz="0 0 0.15"/>'
                     f'<mass value="{2.0 - 0.1 * i:.2f}"/><inertia ixx="0.02" iyy="0.02" '
                     f'izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>')
        parent = "base" if i == 0 else f"l{i - 1}"
        parts.append(f'<joint name="j{i}" type="revolute"><parent link="{parent}"/>'
                     f'<child link="l{i}"/><origin xyz="0 0 {0.1 if i == 0 else 0.3}"/>'
                     f'<axis xyz="{axis}"/><limit lower="-3" upper="3" effort="100" '
                     f'velocity="3"/></joint>')
    return "\n".join(parts + ["</robot>"])


@pytest.mark.parametrize("n", [1, 12])
def test_any_number_of_joints(n):
    """The runtime at both ends of the range the issue asks for (n = 1 ... 12): generated,
    compiled, and converged after T1 + T2 for that n."""
    robot = foptsmc.Robot.from_urdf(_chain_urdf(n))
    assert robot.n == n and robot.joint_names == tuple(f"j{i}" for i in range(n))
    t1, t2 = foptsmc.predefined_time_bound(n=n)
    run = foptsmc.simulate(robot=robot, t_final=t1 + t2 + 0.5)
    assert run.tau.shape == (len(run.t), n)
    assert run.max_abs_error_after(t1 + t2) < 1e-4


def test_robot_library_exports_only_its_descriptor():
    """A generated robot's shared library is the arm: it exports its descriptor,
    fop_robot_desc_<name>, and nothing else; each law (foptsmc included) is a cached law
    library exporting its descriptor fop_law_desc_<name>_<law> only.  CasADi functions and
    helpers are internal (no clash between robots or with user code)."""
    import shutil

    from foptsmc import robot_build

    nm = shutil.which("nm")
    if nm is None:
        pytest.skip("nm (binutils) not installed")

    def exported(path):
        out = subprocess.run([nm, "-D", "--defined-only", str(path)], capture_output=True,
                             text=True, check=True).stdout
        names = {line.split()[-1] for line in out.splitlines() if line.strip()}
        return names - {"_init", "_fini", "__bss_start", "_edata", "_end"}

    # The shipped UR5 built through the cache (Robot.ur5() itself is built into the library).
    robot = foptsmc.Robot.from_urdf(foptsmc.robots.path("ur5"), name="ur5",
                                    home=foptsmc.robots.BUILTIN["ur5"]["home"])
    lib = robot_build.cache_root() / "robots" / f"ur5-{robot.key}" / "build" / \
        robot_build.library_file("ur5")
    # The robot's descriptor, nothing else (no law).
    assert exported(lib) == {"fop_robot_desc_ur5"}, sorted(exported(lib))[:20]
    law = foptsmc.Law.builtin("foptsmc")
    so = robot_build.law_library_for(law.spec, robot.model, robot.content_hash)
    assert exported(so) == {"fop_law_desc_ur5_foptsmc"}, sorted(exported(so))[:20]


def test_unevenly_spaced_samples_keep_the_last_one():
    """Resampled onto a grid that ends at the last sample (found in review: the last sample
    was dropped when the span was not a multiple of the smallest spacing)."""
    tr = foptsmc.Trajectory.from_samples([0.0, 1.0, 2.5], [0.0, 1.0, 5.0])
    assert tr.evaluate(2.5)[0][0] == pytest.approx(5.0, abs=1e-12)
    q, qd, qdd = tr.evaluate(3.0)
    assert q[0] == pytest.approx(5.0, abs=1e-12) and qd[0] == 0.0 and qdd[0] == 0.0


def test_generated_manifest_is_strict_json(tmp_path):
    """Continuous joints have infinite position limits: the manifest writes null for them."""
    import json

    from foptsmc import robot_build
    from foptsmc.symbolic import package, urdf

    model = urdf.load(DATA / "two_link.urdf", name="two_link")
    package.write(model, tmp_path, header=robot_build.header_path(), version="test")

    def no_constants(name):
        raise ValueError(f"non-standard JSON constant {name}")

    manifest = json.loads((tmp_path / "manifest.json").read_text(), parse_constant=no_constants)
    assert manifest["n"] == 2
