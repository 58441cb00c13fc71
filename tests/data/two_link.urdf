<?xml version="1.0"?>
<!-- Two-link planar arm for tests/test_urdf.py: both joints about -y, so q is the usual
     planar angle in the x-z plane (q1 from the horizontal x axis, q2 relative to link 1)
     and gravity (-z) acts in the plane.  Link i: length l_i along its x axis, mass m_i
     with its centre of mass at lc_i on that axis, inertia I_i about the joint axis through
     the centre of mass.  l1 = 0.5, lc1 = 0.25, m1 = 2.0, I1 = 0.02;
     l2 = 0.4, lc2 = 0.2, m2 = 1.0, I2 = 0.01.  joint2 is continuous (no position limits). -->
<robot name="Two-Link Planar">
  <link name="world"/>
  <joint name="joint1" type="revolute">
    <parent link="world"/>
    <child link="link1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="50" velocity="4"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="30" velocity="5"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/>
    <child link="tool"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
