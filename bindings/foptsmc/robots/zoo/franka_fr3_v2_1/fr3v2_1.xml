<!-- Dynamics-only copy of mujoco_menagerie/franka_fr3_v2_1/fr3v2_1.xml (commit 2fef6d555b54b79617919edb3cbe956fcff49c37), Apache-2.0; meshes, textures, materials and mesh geoms removed; nothing else changed. -->
<mujoco model="fr3v2_1">
  <compiler angle="radian"/>

  <default>
    <default class="fr3v2_1">
      <!-- Overwritten in joints 5, 6, and 7. -->
      <joint damping="0.21" armature="0.195" frictionloss="1.137"/>
      <position inheritrange="1"/>
      <default class="visual">
        <geom type="mesh" group="2" contype="0" conaffinity="0"/>
      </default>
      <default class="collision">
        <geom type="mesh" group="3" mass="0" density="0"/>
      </default>
      <site size="0.001" rgba="0.5 0.5 0.5 0.3" group="4"/>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="fr3v2_1">
      <body name="fr3v2_1_link0">
        <inertial pos="-0.0172 0.0004 0.0745" quat="0.661377 -0.250161 -0.250161 0.661377" mass="2.3966" diaginertia="0.0115 0.0107656 0.00673444"/>
        <body name="fr3v2_1_link1" pos="0 0 0.333">
          <inertial pos="-0.00458 0.027016 -0.0618" quat="0.989811 0.110789 0.00992127 0.0888923" mass="2.4377" diaginertia="0.0233003 0.0222611 0.00463865"/>
          <joint name="fr3v2_1_joint1" pos="0 0 0" axis="0 0 1" range="-2.90074 2.90074" actuatorfrcrange="-87 87" damping="0.003" frictionloss="0.2"/>
          <body name="fr3v2_1_link2" quat="0.707107 -0.707107 0 0">
            <inertial pos="-0.01063 -0.184739 -0.010479" quat="0.644329 0.758803 -0.0323054 0.0895283" mass="2.2375" diaginertia="0.0192001 0.0173406 0.0052593"/>
            <joint name="fr3v2_1_joint2" pos="0 0 0" axis="0 0 1" range="-1.83609 1.83609" actuatorfrcrange="-87 87" damping="0.003" frictionloss="0.2"/>
            <body name="fr3v2_1_link3" pos="0 -0.316 0" quat="0.707107 0.707107 0 0">
              <inertial pos="0.091995 0.023003 0.047348" quat="0.877348 -0.0280595 -0.265819 0.398514" mass="2.19638" diaginertia="0.0146052 0.0104212 0.00447362"/>
              <joint name="fr3v2_1_joint3" pos="0 0 0" axis="0 0 1" range="-2.90074 2.90074" actuatorfrcrange="-87 87" damping="0.003" frictionloss="0.2"/>
              <body name="fr3v2_1_link4" pos="0.0825 0 0" quat="0.707107 0.707107 0 0">
                <inertial pos="-0.084334 0.096836 0.006248" quat="0.725019 0.567552 -0.379628 -0.0900828" mass="2.18642" diaginertia="0.0126388 0.00973606 0.00442618"/>
                <joint name="fr3v2_1_joint4" pos="0 0 0" axis="0 0 1" range="-3.07702 -0.116937" actuatorfrcrange="-87 87" damping="0.003" frictionloss="0.2"/>
                <body name="fr3v2_1_link5" pos="-0.0825 0.384 0" quat="0.707107 -0.707107 0 0">
                  <inertial pos="3.9e-05 0.011821 -0.054936" quat="0.993747 -0.0901363 0.0101557 0.0651102" mass="2.19078" diaginertia="0.0318998 0.0305191 0.0038801"/>
                  <joint name="fr3v2_1_joint5" pos="0 0 0" axis="0 0 1" range="-2.8763 2.8763" actuatorfrcrange="-12 12" damping="0.003" frictionloss="0.2"/>
                  <body name="fr3v2_1_link6" quat="0.707107 0.707107 0 0">
                    <inertial pos="0.069627 -0.016716 -0.037235" quat="-0.141552 0.574736 0.130817 0.795317" mass="1.58358" diaginertia="0.0047496 0.0041461 0.0024043"/>
                    <joint name="fr3v2_1_joint6" pos="0 0 0" axis="0 0 1" range="0.439823 4.62163" actuatorfrcrange="-12 12" damping="0.003" frictionloss="0.2"/>
                    <body name="fr3v2_1_link7" pos="0.088 0 0" quat="0.707107 0.707107 0 0">
                      <inertial pos="-0.014555 0.00923 0.065858" quat="0.70836 0.00347393 0.0424735 0.704564" mass="0.698686" diaginertia="0.00110022 0.000899844 0.000699938"/>
                      <joint name="fr3v2_1_joint7" pos="0 0 0" axis="0 0 1" range="-3.05083 3.05083" actuatorfrcrange="-12 12" damping="0.003" frictionloss="0.2"/>
                      <body name="fr3v2_1_link8" pos="0 0 0.107"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>



  <actuator>
    <position class="fr3v2_1" name="fr3v2_1_joint1" joint="fr3v2_1_joint1" kp="4500" kv="450"/>
    <position class="fr3v2_1" name="fr3v2_1_joint2" joint="fr3v2_1_joint2" kp="4500" kv="450"/>
    <position class="fr3v2_1" name="fr3v2_1_joint3" joint="fr3v2_1_joint3" kp="3500" kv="350"/>
    <position class="fr3v2_1" name="fr3v2_1_joint4" joint="fr3v2_1_joint4" kp="3500" kv="350"/>
    <position class="fr3v2_1" name="fr3v2_1_joint5" joint="fr3v2_1_joint5" kp="2000" kv="200"/>
    <position class="fr3v2_1" name="fr3v2_1_joint6" joint="fr3v2_1_joint6" kp="2000" kv="200"/>
    <position class="fr3v2_1" name="fr3v2_1_joint7" joint="fr3v2_1_joint7" kp="2000" kv="200"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 0 0 -1.57079 0 1.57079 -0.7853" ctrl="0 0 0 -1.57079 0 1.57079 -0.7853"/>
  </keyframe>
</mujoco>
