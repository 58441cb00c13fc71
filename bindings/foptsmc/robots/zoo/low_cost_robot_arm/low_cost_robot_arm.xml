<!-- Dynamics-only copy of mujoco_menagerie/low_cost_robot_arm/low_cost_robot_arm.xml (commit 4caaf29f00c71b62904bb85d3e1df2a6a34de505), Apache-2.0; meshes, textures, materials and mesh geoms removed; also removed the 4 primitive finger-pad box geoms (mass="0", collision only); nothing else changed. -->
<mujoco model="low_cost_robot_arm">
  <compiler angle="radian"/>

  <option cone="elliptic" impratio="10"/>

  <default>
    <default class="low_cost_robot_arm">
      <joint armature="0.5" damping="1.5" stiffness="0" frictionloss="0.2"/>
      <position kp="100" kv="10" inheritrange="1"/>
      <default class="visual">
        <geom type="mesh" group="2" contype="0" conaffinity="0"/>
      </default>
      <default class="collision">
        <geom type="mesh" group="3" mass="0" density="0"/>
        <default class="pad_box1">
          <geom type="box" friction="0.7" solimp="0.95 0.99 0.001" solref="0.004 1" mass="0" priority="1" size="0.002 0.002 0.0025" rgba="0.2 0.2 0.2 1"/>
        </default>
        <default class="pad_box2">
          <geom type="box" friction="0.6" solimp="0.95 0.99 0.001" solref="0.004 1" mass="0" priority="1" size="0.002 0.002 0.0052" rgba="0.1 0.1 0.1 1"/>
        </default>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base_link" childclass="low_cost_robot_arm" quat="-0.707 0. 0. 0.707">
      
      <body name="shoulder_rotation" pos="0.012 0 0.0409" >
        <inertial pos="0.011924 -0.00048792 0.013381" quat="-0.0190903 0.705417 0.0178052 0.708312" mass="0.05014" diaginertia="1.44921e-05 1.2371e-05 7.59138e-06"/>
        <joint name="base_rotation" pos="0 0 0" axis="0 0 -1" range="-2.2 2.2"/>

        <body name="shoulder_to_elbow" pos="0 -0.0209 0.0154">
          <inertial pos="0.0011747 0.02097 0.071547" quat="0.998768 2.01447e-05 0.0496266 0.000367169" mass="0.050177" diaginertia="3.73065e-05 3.3772e-05 7.94901e-06"/>
          <joint name="pitch" pos="0 0 0" axis="0 1 0" range="-1.57 0.6"/>
          
          <body name="elbow_to_wrist_extension" pos="-0.0148 0.0065 0.1083">
            <inertial pos="-0.05537 0.014505 0.0028659" quat="8.17663e-05 0.710999 -4.16983e-05 0.703193" mass="0.06379" diaginertia="2.45081e-05 2.2231e-05 7.34061e-06"/>
            <joint name="elbow" pos="0 0 0" axis="0 -1 0" range="-1.57 1.45"/>

            <body name="elbow_to_wrist" pos="-0.10048 5e-05 0.0026999">
              <inertial pos="-0.02652 0.019195 -9.0614e-06" quat="0.707361 0.706812 0.00580344 0.00484124" mass="0.019805" diaginertia="2.95813e-06 2.8759e-06 1.07787e-06"/>
              <joint name="wrist_pitch" pos="0 0 0" axis="0 1 0" range="-2.0 2.0"/>

              <body name="gripper_static_finger" pos="-0.045 0.013097 0">
                <inertial pos="-0.019091 0.0053379 0.00018011" quat="0.105295 0.703509 -0.0986543 0.695885" mass="0.029277" diaginertia="8.11303e-06 7.14908e-06 3.27429e-06"/>
                <joint name="wrist_roll" pos="0 0 0" axis="1 0 0" range="-3.14 3.14"/>

                <body name="gripper_moving_finger" pos="-0.01315 -0.0075 0.0145">
                  <inertial pos="-0.02507 0.0010817 -0.01414" quat="0.528148 0.5474 0.466496 0.451436" mass="0.012831" diaginertia="3.49922e-06 2.45768e-06 1.4645e-06"/>
                  <joint name="gripper" pos="0 0 0" axis="0 0 -1" range="-1.60 0.032" frictionloss="0.1"/>
                  
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude name="exclude_base_link_shoulder_rotation" body1="base_link" body2="shoulder_rotation"/>
  </contact>

  <actuator>
      <position class="low_cost_robot_arm" name="base_rotation" joint="base_rotation" forcerange="-87 87"/>
      <position class="low_cost_robot_arm" name="pitch" joint="pitch" forcerange="-87 87"/>
      <position class="low_cost_robot_arm" name="elbow" joint="elbow" forcerange="-87 87"/>
      <position class="low_cost_robot_arm" name="wrist_pitch" joint="wrist_pitch" forcerange="-12 12"/>
      <position class="low_cost_robot_arm" name="wrist_roll" joint="wrist_roll" forcerange="-10 10"/>
      <position class="low_cost_robot_arm" name="gripper" joint="gripper" forcerange="-5 5"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 0 0 0 0 0"/>
  </keyframe>

</mujoco>
