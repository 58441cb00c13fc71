<!-- Dynamics-only copy of mujoco_menagerie/universal_robots_ur3e/ur3e.xml (commit b7f127424379c90002e76d6d2de59e0bf95082cb), BSD-3-Clause; meshes, textures, materials and mesh geoms removed; nothing else changed. -->
<mujoco model="ur3e">
  <compiler angle="radian" autolimits="true"/>

  <option integrator="implicitfast"/>

  <default>
    <default class="ur3e">
      <material specular="0.5" shininess="0.25"/>
      <joint axis="0 1 0" range="-6.28319 6.28319" armature="0.1"/>
      <general gaintype="fixed" biastype="affine" ctrlrange="-6.28319 6.28319"/>
      <default class="shoulder">
        <general gainprm="3800" biasprm="0 -3800 -180" forcerange="-54 54"/>
      </default>
      <default class="elbow">
        <joint range="-3.14159 3.14159"/>
        <general ctrlrange="-3.14159 3.14159" gainprm="1500" biasprm="0 -1500 -87" forcerange="-28 28"/>
      </default>
      <default class="wrist">
        <general gainprm="210" biasprm="0 -210 -12" forcerange="-9 9"/>
      </default>
      <default class="visual">
        <geom type="mesh" contype="0" conaffinity="0" group="2"/>
      </default>
      <default class="collision">
        <geom type="capsule" group="3"/>
        <default class="eef_collision">
          <geom type="cylinder"/>
        </default>
      </default>
      <site size="0.001" rgba="0.5 0.5 0.5 0.3" group="4"/>
    </default>
  </default>

  <worldbody>
    <light name="spotlight" mode="targetbodycom" target="wrist_2_link" pos="0 -1 2"/>
    <body name="base" quat="0 0 0 -1" childclass="ur3e">
      <inertial mass="2" pos="0 0 0" diaginertia="0.00305317 0.00305317 0.005625"/>
      <body name="shoulder_link" pos="0 0 0.15185">
        <inertial mass="1.98" pos="0 0 -0.02" quat="0.692364 0.101122 0.696578 0.1587"
          diaginertia="0.00207745 0.00263413 0.00276682"/>
        <joint name="shoulder_pan_joint" class="shoulder" axis="0 0 1"/>
        <geom class="collision" pos="0 0 0.0121" size="0.047 0.0222"/>
        <body name="upper_arm_link" pos="0 0.12 0" quat="1 0 1 0">
          <inertial mass="3.4445" pos="0 -0.0043 0.11355" quat="0.707258 0.0167324 -0.706697 -0.0092569"
            diaginertia="0.00420725 0.0449496 0.0460286"/>
          <joint name="shoulder_lift_joint" class="shoulder"/>
          <geom class="collision" pos="0 -0.0545 0" quat="1 1 0 0" size="0.0471 0.0885"/>
          <geom class="collision" pos="0 0 0.123" size="0.0454 0.0889"/>
          <body name="forearm_link" pos="0 -0.093 0.24355">
            <inertial mass="1.437" pos="0 -0.0032 0.1632" quat="0.707104 -0.00194527 -0.707094 -0.00427679"
              diaginertia="0.00105099 0.0110896 0.0113396"/>
            <joint name="elbow_joint" class="elbow"/>
            <geom class="collision" pos="0 0.0621 0" quat="1 1 0 0" size="0.0394 0.0676"/>
            <geom class="collision" pos="0 0 0.107" size="0.0313 0.0822"/>
            <body name="wrist_1_link" pos="0 0 0.2132" quat="1 0 1 0">
              <inertial mass="0.871" pos="0 0.10405 0.01" quat="0.69226 0.130809 -0.697707 -0.129885"
                diaginertia="0.000525695 0.000708389 0.000817416"/>
              <joint name="wrist_1_joint" class="wrist"/>
              <geom class="collision" pos="0 0.0448 0" quat="1 1 0 0" size="0.0325 0.075"/>
              <body name="wrist_2_link" pos="0 0.10405 0">
                <inertial mass="0.805" pos="0 0.01 0.08535" quat="0.539078 0.45922 0.52459 0.472564"
                  diaginertia="0.000379501 0.000587282 0.000605916"/>
                <joint name="wrist_2_joint" class="wrist" axis="0 0 1"/>
                <geom class="collision" pos="0 0 0.0351" size="0.0323 0.0658"/>
                <geom class="collision" pos="0 0.00202 0.0853" quat="1 1 0 0" size="0.0323 0.0322"/>
                <body name="wrist_3_link" pos="0 0 0.08535">
                  <inertial mass="0.261" pos="0 0.0721 0" quat="0.707149 -0.702407 0.0558725 0.0586785"
                    diaginertia="0.000107983 0.000108615 0.000137102"/>
                  <joint name="wrist_3_joint" class="wrist" limited="false"/>
                  <geom class="eef_collision" pos="0 0.0713 0" quat="1 1 0 0" size="0.0376 0.0209"/>
                  <site name="attachment_site" pos="0 0.0921 0" quat="-1 1 0 0"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general class="shoulder" name="shoulder_pan" joint="shoulder_pan_joint"/>
    <general class="shoulder" name="shoulder_lift" joint="shoulder_lift_joint"/>
    <general class="elbow" name="elbow" joint="elbow_joint"/>
    <general class="wrist" name="wrist_1" joint="wrist_1_joint"/>
    <general class="wrist" name="wrist_2" joint="wrist_2_joint"/>
    <general class="wrist" name="wrist_3" joint="wrist_3_joint"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="-1.5708 -1.5708 1.5708 -1.5708 -1.5708 0" ctrl="-1.5708 -1.5708 1.5708 -1.5708 -1.5708 0"/>
  </keyframe>
</mujoco>
