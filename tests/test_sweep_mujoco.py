"""Sweeps on a MuJoCo plant (issue 20, item 4): a [plant] table names a variant of a shipped
MJCF arm (foptsmc.mujoco_variant.write_variant), frictionloss and payload are sweep axes,
run by the sweep engine, rows stored as every sweep's (with the guarantee column)."""
import numpy as np
import pytest

pytest.importorskip("mujoco", reason="the MuJoCo plant needs the mujoco extra")

import foptsmc  # noqa: E402
from foptsmc import sweep  # noqa: E402
from foptsmc.mujoco_variant import write_variant  # noqa: E402
from foptsmc.sweep import engine, store  # noqa: E402

LIMITS = [87.0] * 4 + [12.0] * 3


def _spec(**over):
    spec = {"sweep": {"name": "mj", "batch_size": 1, "check_after": 0.15},
            "robot": {"mjcf": "panda"},
            "plant": {"mujoco": "panda", "payload_pos": [0.0, 0.0, 0.107],
                      "timestep": 1e-4},
            "trajectory": {"kind": "around", "amplitude": 0.3, "smooth_start": 0.1},
            "run": {"t_final": 0.2, "dt": 1e-4, "torque_limit": "robot"},
            "controllers": [{"label": "fop", "kind": "foptsmc"}],
            "axes": {"frictionloss": [0.0, 2.0], "payload": [1.0]}}
    spec.update(over)
    return spec


def test_tiny_mujoco_sweep_rows_are_the_runs(tmp_path):
    """A 2 x 1 map (frictionloss 0 and 2 N m, payload 1 kg): each row is the run made by
    hand with the same variant, bit for bit, and stored as Parquet."""
    spec = sweep.load(_spec())
    assert spec.data["plant"]["mujoco"] == "panda" and sweep.expand(spec).runs == 2
    out = engine.execute(spec, out=tmp_path / "s", workers=0, progress=False)
    rows = out.table.to_pydict()
    assert rows["frictionloss"] == [0.0, 2.0] and rows["payload"] == [1.0, 1.0]
    assert rows["error"] == ["", ""]
    assert (tmp_path / "s" / "results.parquet").is_file()
    assert store.rows_identical(out.table, store.pq.read_table(tmp_path / "s" /
                                                               "results.parquet"))
    robot = foptsmc.Robot.from_mjcf(foptsmc.robots.mjcf_path("panda"))
    task = foptsmc.Trajectory.around(robot, amplitude=0.3)
    q0 = task.evaluate(0.0)[0] - 0.2
    for i, friction in enumerate((0.0, 2.0)):
        path = write_variant(foptsmc.robots.mjcf_path("panda"), tmp_path / "v",
                             frictionloss=friction, payload=1.0, payload_pos=(0, 0, 0.107),
                             joint_names=robot.joint_names)
        run = foptsmc.simulate(robot=robot, plant=foptsmc.MujocoPlant(path, timestep=1e-4),
                               trajectory=task.smooth_start(q0, 0.1, np.zeros(7)), q0=q0,
                               qd0=np.zeros(7), t_final=0.2, torque_limit=LIMITS,
                               seed=rows["seed"][i])
        assert rows["final_abs_e"][i] == float(np.max(np.abs(run.e[-1])))
        assert rows["max_abs_e_after_check"][i] == run.max_abs_error_after(0.15)
        assert rows["guarantee_held"][i] == float(run.guarantee.held)
        assert rows["peak_abs_tau_0"][i] == float(np.max(np.abs(run.tau[:, 0])))
    # friction the controller does not know changes the run
    assert rows["final_abs_e"][0] != rows["final_abs_e"][1]


def test_plant_spec_is_checked():
    with pytest.raises(sweep.SpecError, match="axes.frictionloss: frictionloss changes the "
                                              "MuJoCo plant: it needs a \\[plant\\] table"):
        sweep.load({k: v for k, v in _spec().items() if k != "plant"})
    with pytest.raises(sweep.SpecError, match="axes.payload: also set in \\[plant\\]"):
        sweep.load(_spec(plant={"mujoco": "panda", "payload": 1.0}))
    with pytest.raises(sweep.SpecError, match="plant.mujoco: neither a shipped MJCF arm"):
        sweep.load(_spec(plant={"mujoco": "no_such_arm.xml"}))
    with pytest.raises(sweep.SpecError, match="plant.frictionloss: must be >= 0"):
        sweep.load(_spec(plant={"mujoco": "panda", "frictionloss": -1.0},
                         axes={"payload": [0.0]}))
    with pytest.raises(sweep.SpecError, match="plant.mujoco: mujoco:ur5e.xml has 6 degrees "
                                              "of freedom, the robot 7"):
        sweep.load(_spec(plant={"mujoco": "ur5e"}))
    with pytest.raises(sweep.SpecError, match="axes.frictionloss.values\\[0\\]: must be >= 0"):
        sweep.load(_spec(axes={"frictionloss": [-0.5]}))
    with pytest.raises(sweep.SpecError, match="plant.timestep: must be > 0"):
        sweep.load(_spec(plant={"mujoco": "panda", "timestep": 0.0}))


def test_variant_payload_is_in_the_written_file(tmp_path):
    """The payload body's mass reaches the written MJCF (MuJoCo's MjSpec.to_xml leaves a new
    body's <inertial> out unless its frame is set: the payload was silently massless)."""
    import mujoco

    base = foptsmc.robots.mjcf_path("panda")
    bare = mujoco.MjModel.from_xml_path(str(base))
    path = write_variant(base, tmp_path, payload=1.5, payload_pos=(0.0, 0.0, 0.107))
    m = mujoco.MjModel.from_xml_path(str(path))
    body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "foptsmc_payload")
    assert body > 0 and m.body_mass[body] == 1.5
    assert float(np.sum(m.body_mass)) == pytest.approx(float(np.sum(bare.body_mass)) + 1.5)
    assert m.body_ipos[body].tolist() == [0.0, 0.0, 0.0]
