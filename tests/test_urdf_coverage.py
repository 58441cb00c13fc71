"""URDF coverage a user meets with real files (issue 19, item 5): joints without a range,
mimic joints, invalid inertias on links the chain does not move."""
from __future__ import annotations

import math
import warnings

import pytest

from foptsmc.symbolic import urdf

LINK = ('<link name="{0}"><inertial><origin xyz="0.1 0 0"/><mass value="{1}"/>'
        '<inertia ixx="{2}" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>')


def _arm(limit1='<limit lower="-2" upper="2" effort="10" velocity="2"/>', extra="",
         side_ixx="0.001", mimic=""):
    return f"""<robot name="arm">
  <link name="base"/>{LINK.format("a", 1.0, 0.01)}{LINK.format("b", 0.5, 0.01)}
  {LINK.format("side", 1e-6, side_ixx)}{LINK.format("finger", 0.05, 0.001)}
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <axis xyz="0 0 1"/>{limit1}</joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="2"/></joint>
  <joint name="side_mount" type="fixed"><parent link="base"/><child link="side"/></joint>
  <joint name="finger_joint" type="revolute"><parent link="b"/><child link="finger"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.5" effort="1" velocity="1"/>{mimic}</joint>
  {extra}
</robot>"""


def test_a_revolute_joint_without_range_is_unlimited():
    model = urdf.load(_arm(limit1='<limit effort="10" velocity="2"/>'), joints=["j1", "j2"])
    assert model.position_lower[0] == -math.inf and model.position_upper[0] == math.inf
    same = urdf.load(_arm(limit1='<limit lower="0" upper="0" effort="10" velocity="2"/>'),
                     joints=["j1", "j2"])
    assert same.position_lower[0] == -math.inf
    assert model.home_pose()[0] == 0.0
    half = urdf.load(_arm(limit1='<limit lower="-1" effort="10" velocity="2"/>'),
                     joints=["j1", "j2"])
    assert (half.position_lower[0], half.position_upper[0]) == (-1.0, math.inf)


def test_bad_inertia_off_the_chain_is_a_warning_on_it_an_error():
    # 'side' hangs on the fixed base: nothing the chain moves; its ixx breaks PSD
    with pytest.warns(urdf.URDFWarning, match="link 'side'.*no joint of the chain moves it"):
        model = urdf.load(_arm(side_ixx="-0.5"), joints=["j1", "j2"])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        reference = urdf.load(_arm(), joints=["j1", "j2"])
    import casadi as ca
    q = ca.SX.sym("q", 2)
    f = ca.Function("M", [q], [model.mass(q) - reference.mass(q)])
    assert float(ca.norm_inf(f([0.3, -0.4]))) == 0.0
    bad_finger = _arm().replace('<mass value="0.05"/><inertia ixx="0.001"',
                                '<mass value="0.05"/><inertia ixx="-0.5"')
    with pytest.raises(urdf.URDFError, match="link 'finger': inertia tensor is not positive"):
        urdf.load(bad_finger, joints=["j1", "j2"])


def test_mimic_joints():
    mimic = '<mimic joint="j2" multiplier="1"/>'
    with pytest.raises(urdf.URDFError, match="joint 'finger_joint' mimics joint 'j2'"):
        urdf.load(_arm(mimic=mimic), joints=["j1", "j2", "finger_joint"])
    with pytest.warns(urdf.URDFWarning, match="'finger_joint' mimics chain joint 'j2'.*locks"):
        urdf.load(_arm(mimic=mimic), joints=["j1", "j2"])
