"""The TDE inertia check (issue 20, item 1): foptsmc.mbar.admissible_mbar; per joint and the
TDE law's default (issue 27, item 4); its input checks (issue 31)."""
import json

import numpy as np
import pytest

import foptsmc
from foptsmc import Robot, mbar
from foptsmc.errors import InvalidInputError


@pytest.fixture(scope="module")
def puma_report():
    return mbar.admissible_mbar("puma560", samples=300, seed=1)


def test_puma_has_an_admissible_range_that_holds_on_fresh_positions(puma_report):
    rep = puma_report
    assert rep.spectral_interval is not None
    lo, hi = rep.spectral_interval
    k, factor, which = rep.recommended
    assert which == "weighted+spectral" and lo < k < hi and factor < 1
    assert k == rep.weighted_best[0]
    assert rep.admits(k) == {"spectral": True, "weighted": True}
    assert not rep.admits(1.01 * rep.weighted_max)["weighted"]
    # The condition at positions the search did not see (same box), with the recommended k.
    robot = Robot.puma560()
    rng = np.random.default_rng(99)
    lower, upper = mbar._box(robot, None)  # the PUMA has no limits: home +- pi
    for q in lower + rng.random((50, 3)) * (upper - lower):
        b = np.linalg.solve(robot.mass_matrix(q), np.diag(rep.d))
        assert np.linalg.norm(np.eye(3) - k * b, 2) < 1
    # Beyond the upper end the condition fails somewhere on the searched set.
    assert not rep.admits(hi * 1.001)["spectral"]


def test_weighted_bound_is_two_over_the_largest_eigenvalue():
    robot = Robot.puma560()
    box = ([-0.5, -0.5, -0.5], [0.5, 0.5, 0.5])
    rep = mbar.admissible_mbar(robot, box=box, samples=40, seed=3)
    d = rep.d
    lam = []
    for q in mbar._positions(np.array(box[0], float), np.array(box[1], float), 40, 3):
        s = np.sqrt(d)[:, None] * np.linalg.inv(robot.mass_matrix(q)) * np.sqrt(d)[None, :]
        lam.extend(np.linalg.eigvalsh((s + s.T) / 2))
    assert rep.weighted_max == pytest.approx(2 / max(lam), rel=1e-12)
    assert rep.lam_min == pytest.approx(min(lam), rel=1e-12)
    # The spectral range lies inside the weighted one (the norm bounds the spectral radius).
    assert rep.spectral_interval[1] <= rep.weighted_max * (1 + 1e-12)


def test_deterministic_and_default_diagonal_is_home_inertia():
    a = mbar.admissible_mbar("puma560", samples=50, seed=7)
    b = mbar.admissible_mbar("puma560", samples=50, seed=7)
    assert a.to_dict() == b.to_dict()
    home = Robot.puma560().home
    assert np.array_equal(a.d, np.diag(Robot.puma560().mass_matrix(home)))
    assert "recommended" in a.summary()


@pytest.mark.parametrize("kwargs, match", [
    ({"samples": 0}, "samples"), ({"samples": 1.5}, "samples"), ({"seed": -1}, "seed"),
    ({"d": [1.0, -1.0, 1.0]}, "d must"), ({"d": [1.0, np.nan, 1.0]}, "d must"),
    ({"box": ([0, 0, 0], [1, 1, -1])}, "exceeds"), ({"box": 3}, "pair"),
    ({"box": ([0, 0, np.inf], [1, 1, 1])}, "finite"),
])
def test_bad_input_is_refused(kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        mbar.admissible_mbar("puma560", **kwargs)


# --- Per joint (issue 27, item 4) and the TDE law's default ----------------------------

def _stack(robot, lo, hi, samples, seed):
    qs = mbar._positions(np.asarray(lo, float), np.asarray(hi, float), samples, seed)
    return qs, np.linalg.inv(np.array([robot.mass_matrix(q) for q in qs]))


def _worst_rho(p, m):
    """max over the stack of rho(I - M^-1 diag(m)), from the eigenvalues of M^-1 diag(m)."""
    lam = np.linalg.eigvals(p @ np.diag(m)).real
    return float(np.max(np.abs(1 - lam)))


@pytest.fixture(scope="module")
def xarm7():
    return Robot.builtin("xarm7")


def test_per_joint_beats_one_k_on_a_light_wristed_arm_and_is_certified(xarm7):
    home = np.array(xarm7.home)
    box = (home - 0.5, home + 0.5)
    rep = mbar.admissible_mbar(xarm7, box=box, samples=300, seed=2)
    pj = rep.per_joint
    # Against an independent evaluation (general eigenvalues of M^-1 M_bar) on the same set.
    _, p = _stack(xarm7, *box, 300, 2)
    assert _worst_rho(p, pj.m_bar) == pytest.approx(pj.contraction, abs=1e-9)
    assert _worst_rho(p, rep.m_bar) == pytest.approx(rep.recommended[1], abs=1e-9)
    assert pj.admissible and pj.contraction < rep.recommended[1]
    assert pj.contraction <= pj.jacobi[1] + 1e-12
    # The certificate: no diagonal M_bar does better on the samples than lower_bound, and
    # the found one is within the ellipsoid method's tolerance of it.
    assert pj.lower_bound <= pj.contraction <= pj.lower_bound + 1e-5
    # ... which random diagonals (each at its best scale, W1) confirm.
    rng = np.random.default_rng(5)
    for _ in range(200):
        m = pj.m_bar * np.exp(rng.normal(0.0, 0.3, xarm7.n))
        m_scaled, f = mbar._scaled(p, m)
        assert f >= pj.lower_bound - 1e-9
    # The light wrist joints keep a larger share of their inertia than one k gives them.
    assert np.max(pj.k) > 5 * rep.recommended[0]


def test_per_joint_finds_the_known_optimum_of_uncoupled_joints():
    """M(q) = diag(a_i(q)): the eigenvalues of M^-1 M_bar are m_i / a_i(q), so the best
    worst-case contraction is max_i (r_i - 1) / (r_i + 1), r_i = max a_i / min a_i, at
    m_i = 2 / (1 / min a_i + 1 / max a_i) scaled to the worst joint's interval -- while one
    k for all joints (m = k a(home)) is worse whenever the joints' spreads differ."""
    rng = np.random.default_rng(0)
    a = np.exp(rng.normal(0.0, 2.0, (300, 5))) ** 0.2 * np.array([5.0, 2.0, 1.0, 0.01, 1e-4])
    p = np.array([np.diag(1 / row) for row in a])
    r = a.max(axis=0) / a.min(axis=0)
    pj = mbar.per_joint_mbar(p, a[0], a.min(axis=0))
    assert pj.contraction == pytest.approx(np.max((r - 1) / (r + 1)), abs=2e-6)
    assert pj.lower_bound <= pj.contraction + 1e-12
    # The worst joint sits at the centre of its interval: m_i / a_i spans [1 - t, 1 + t].
    worst = int(np.argmax(r))
    lam = pj.m_bar[worst] / a[:, worst]
    assert lam.min() == pytest.approx(1 - pj.contraction, abs=1e-6)
    assert lam.max() == pytest.approx(1 + pj.contraction, abs=1e-6)
    one_k = mbar._scaled(p, a[0])[1]
    assert one_k > pj.contraction + 1e-3


def test_per_joint_holds_on_positions_the_search_did_not_see():
    robot = Robot.puma560()
    box = ([-0.5] * 3, [0.5] * 3)
    pj = mbar.admissible_mbar(robot, box=box, samples=200, seed=4).per_joint
    qs, p = _stack(robot, *box, 500, 123)
    assert _worst_rho(p, pj.m_bar) < 1
    # 0 < M_bar < 2 M(q) in the matrix order, directly.
    for q in qs[:100]:
        mq = robot.mass_matrix(q)
        assert np.linalg.eigvalsh(2 * mq - np.diag(pj.m_bar))[0] > 0
    assert pj.norm2 == pytest.approx(max(np.linalg.norm(np.eye(3) - pi @ np.diag(pj.m_bar), 2)
                                         for pi in _stack(robot, *box, 200, 4)[1]), rel=1e-12)


def test_default_mbar_is_deterministic_bit_for_bit_and_is_what_the_law_uses():
    robot = Robot.ur5()
    a = mbar.default_mbar(robot)
    mbar._DEFAULTS.clear()
    b = mbar.default_mbar(robot)
    assert a is not b and a.m_bar.tobytes() == b.m_bar.tobytes()
    assert a.box == mbar.admissible_mbar(robot, samples=10).box  # the position limits
    full = mbar.admissible_mbar(robot, per_joint=True)
    assert full.per_joint.m_bar.tobytes() == a.m_bar.tobytes()
    ctl = foptsmc.Controller(law="foptsmc_tde", robot=robot)
    assert ctl.m_bar_default is not None
    assert ctl.m_bar_default.m_bar.tobytes() == a.m_bar.tobytes()
    # The same run as passing it explicitly; the run says what it used and why.
    kw = dict(controller="foptsmc_tde", robot=robot, t_final=0.05)
    auto = foptsmc.simulate(**kw)
    given = foptsmc.simulate(params={"m_bar": a.m_bar.tolist()}, **kw)
    assert np.array_equal(auto.tau, given.tau)
    assert auto.options["m_bar"]["m_bar"] == a.m_bar.tolist()
    assert "default_mbar" in auto.options["m_bar"]["why"]
    assert "m_bar" not in given.options  # an explicit M_bar is the user's, not reported
    loop = foptsmc.Loop(controller="foptsmc_tde", robot=robot, t_final=0.05)
    chunked = loop.advance(10**6)
    assert loop.m_bar_default.m_bar.tobytes() == a.m_bar.tobytes()
    assert np.array_equal(chunked.tau, auto.tau)
    assert chunked.options["m_bar"] == auto.options["m_bar"]
    # m_bar_scale given: the old family, no default.
    scaled = foptsmc.Controller(law="foptsmc_tde", robot=robot, params={"m_bar_scale": 0.25})
    assert scaled.m_bar_default is None


def test_c_callers_passing_zeros_get_the_first_default():
    """In C (no Python fill), m_bar = 0 and m_bar_scale = 0 is 0.25 diag(M(q_home))."""
    from foptsmc._ffi import ffi, lib

    robot = Robot.panda()
    law = foptsmc.Law.builtin("foptsmc_tde")
    raw = law.vector(robot, {})  # the table's defaults: m_bar = 0, m_bar_scale = 0
    out = ffi.new("fop_controller **")
    assert lib.fop_controller_create(robot._ptr, law.descriptor(robot),
                                     ffi.new("double[]", raw), len(raw), 1e-4, ffi.NULL,
                                     out) == lib.FOP_OK
    ref = foptsmc.Controller(law="foptsmc_tde", robot=robot, params={"m_bar_scale": 0.25})
    q_des, qd_des, qdd_des = robot.default_trajectory().evaluate(0.0)
    q = q_des - 0.1
    tau_c, sig = np.zeros(robot.n), np.zeros(robot.n)
    bufs = [np.ascontiguousarray(v, float) for v in (q, np.zeros(robot.n), q_des, qd_des,
                                                     qdd_des)]
    for _ in range(3):  # the second step onwards uses M_bar (H_hat)
        assert lib.fop_controller_step(out[0], *(ffi.from_buffer("double[]", b) for b in bufs),
                                       ffi.from_buffer("double[]", tau_c),
                                       ffi.from_buffer("double[]", sig)) == lib.FOP_OK
        tau_r = ref.step(0.0, *bufs)
        bufs[1] = bufs[1] + 1e-3
        assert np.array_equal(tau_c, tau_r)
    lib.fop_controller_destroy(out[0])


@pytest.mark.parametrize("kwargs, match", [
    ({"box": ([0, 0], [1, 1])}, r"box lower must hold one number or 3 \(one per joint"),
    ({"box": ([0, 0, 0], [1, 1, 1, 1])}, r"box upper must hold one number or 3"),
    ({"d": [1.0, 2.0]}, r"d must hold one number or 3"),
    ({"box": ([-1e300] * 3, [1e300] * 3)}, r"too large.*within \+-10000"),
    ({"box": (-2e4, 0.0)}, "too large"),
])
def test_issue_31_boxes_of_the_wrong_length_or_size(kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        mbar.admissible_mbar("puma560", samples=5, **kwargs)
    if "box" in kwargs:
        with pytest.raises(InvalidInputError, match=match):
            mbar.default_mbar("puma560", box=kwargs["box"])


def test_cli_mbar_and_run_option(capsys):
    from foptsmc.cli import main

    assert main(["mbar", "--robot", "panda", "--json", "--samples", "50"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert len(rep["per_joint"]["k"]) == 7 and rep["per_joint"]["contraction"] < 1
    assert main(["mbar", "--robot", "panda", "--c"]) == 0
    text = capsys.readouterr().out
    assert "double m_bar[7] = {" in text and "per joint (recommended" in text
    line = [ln for ln in text.splitlines() if ln.startswith("double m_bar")][0]
    values = [float(v) for v in line.split("{")[1].split("}")[0].split(",")]
    assert values == mbar.default_mbar("panda").m_bar.tolist()
    base = ["run", "--robot", "ur5", "--law", "foptsmc_tde", "--t-final", "0.02",
            "--bench-cycles", "0", "--json"]
    assert main(base) == 0
    auto = json.loads(capsys.readouterr().out)["m_bar"]
    assert auto["m_bar"] == mbar.default_mbar("ur5").m_bar.tolist()
    assert main(base + ["--mbar", "scale:0.3"]) == 0
    assert json.loads(capsys.readouterr().out)["m_bar"]["m_bar_scale"] == 0.3
    half = (0.5 * mbar.default_mbar("ur5").m_bar).tolist()
    assert main(base + ["--mbar", ",".join(repr(v) for v in half)]) == 0
    assert json.loads(capsys.readouterr().out)["m_bar"]["m_bar"] == half
    assert main(base + ["--mbar", "1,2"]) == 2
    assert "give 6 positive" in capsys.readouterr().err
    assert main(base + ["--mbar", "auto", "--param", "m_bar_scale=0.2"]) == 2
    assert main(["run", "--t-final", "0.01", "--bench-cycles", "0", "--mbar", "auto"]) == 2
    assert "no M_bar" in capsys.readouterr().err


def test_a_short_step_budget_still_gives_a_valid_answer(xarm7):
    home = np.array(xarm7.home)
    _, p = _stack(xarm7, home - 0.5, home + 0.5, 100, 1)
    d = np.diag(xarm7.mass_matrix(home))
    mdiag = np.array([np.diag(np.linalg.inv(pi)) for pi in p]).min(axis=0)
    full = mbar.per_joint_mbar(p, d, mdiag)
    short = mbar.per_joint_mbar(p, d, mdiag, max_iter=30)
    assert short.iterations <= 30 < full.iterations
    # Never worse than the Jacobi start; its lower bound is weaker but still below the optimum.
    assert short.contraction <= short.jacobi[1] + 1e-12
    assert short.lower_bound <= full.contraction + 1e-9
    assert _worst_rho(p, short.m_bar) == pytest.approx(short.contraction, abs=1e-9)
