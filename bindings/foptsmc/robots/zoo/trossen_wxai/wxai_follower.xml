<!-- Dynamics-only copy of mujoco_menagerie/trossen_wxai/wxai_follower.xml (commit 191a7ba5e6d5ca0af05303bf725a644bcceffb0c), BSD-3-Clause (Copyright (c) 2025, Trossen Robotics); meshes, textures, materials and mesh geoms removed; nothing else changed. -->
<mujoco model="wxai">
  <compiler angle="radian"/>
  <visual>
    <headlight diffuse="0.8 0.8 0.8" ambient="0.3 0.3 0.3" specular="0 0 0"/>
  </visual>
  <option impratio="10" cone="elliptic"/>

  <default>
    <default class="visual">
      <geom type="mesh" contype="0" conaffinity="0" group="1" density="0" material="trossen_material"/>
    </default>
    <default class="collision">
      <geom type="mesh" group="3" condim="3" friction="1 5e-3 5e-4" solref=".01 1"/>
      <default class="gripper_collision">
        <geom condim="6"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base_link">
      <inertial pos="-0.00014175 -5.228e-05 0.0317518" quat="0.708444 0.00673042 0.00910019 0.705677" mass="0.459699" diaginertia="0.000448963 0.000416701 0.000213926"/>
      <body name="link_1" pos="0 0 0.05725">
        <inertial pos="-0.00011075 0.00171176 0.0204459" quat="0.313955 0.305238 -0.643575 0.627752" mass="0.152704" diaginertia="0.000203432 0.000173907 8.3521e-05"/>
        <joint name="joint_0" axis="0 0 1" range="-3.05433 3.05433" actuatorfrcrange="-27 27" damping="5.76"/>
        <body name="link_2" pos="0.02 0 0.04625">
          <inertial pos="-0.131215 -0.00292583 0.00021345" quat="-0.00123582 0.706546 -0.00109575 0.707665" mass="1.15316" diaginertia="0.0179449 0.0173612 0.00102628"/>
          <joint name="joint_1" axis="0 1 0" range="0 3.14159" actuatorfrcrange="-27 27" damping="20.0"/>
          <body name="link_3" pos="-0.264 0 0">
            <inertial pos="0.180836 -0.0009409 0.0555494" quat="0.0103901 0.669684 -0.0033175 0.742566" mass="0.686666" diaginertia="0.00566898 0.00547578 0.00059316"/>
            <joint name="joint_2" axis="0 -1 0" range="0 2.35619" actuatorfrcrange="-27 27" damping="5.0"/>
            <body name="link_4" pos="0.245 0 0.06">
              <inertial pos="0.0579784 0.00027145 0.0588445" quat="0.948688 0.0346237 0.307828 0.0635164" mass="0.457899" diaginertia="0.000670827 0.000661455 0.000288648"/>
              <joint name="joint_3" axis="0 -1 0" range="-1.5708 1.5708" actuatorfrcrange="-7 7" damping="1.0"/>
              <body name="link_5" pos="0.06775 0 0.0455">
                <inertial pos="0.00412447 -1.138e-05 -0.0428318" quat="0.496144 0.502128 0.503595 0.498098" mass="0.366939" diaginertia="0.000320622 0.00026751 0.000189108"/>
                <joint name="joint_4" axis="0 0 -1" range="-1.5708 1.5708" actuatorfrcrange="-7 7" damping="1.0"/>
                <body name="link_6" pos="0.02895 0 -0.0455">
                  <inertial pos="0.0457277 -7.26e-06 1.402e-05" quat="0.500491 0.4997 -0.500266 0.499542" mass="0.554693" diaginertia="0.001086 0.000824291 0.000487589"/>
                  <joint name="joint_5" axis="1 0 0" range="-3.14159 3.14159" actuatorfrcrange="-7 7" damping="0.6"/>
                  <site name="ee_gripper_link" pos="0.156062 0 0" size="0.01" type="sphere" rgba="1 0 0 1" group="5"/>
                  <body name="camera_mount_d405" pos="0.012 0 0">
                    <inertial pos="0.0302338 0.00679835 0.0500669" quat="0.501514 0.851949 0.0948108 -0.116954" mass="0.0451801" diaginertia="3.52003e-05 2.55005e-05 1.80592e-05"/>
                    <body name="camera_bottom_screw_frame" pos="0.0292721 0 0.0382495" quat="0.984808 0 0.173648 0">
                      <body name="camera_link" pos="0.01085 0.009 0.021">
                        <inertial pos="0 0 0" mass="0.072" diaginertia="2.117e-05 1.3758e-05 1.3758e-05"/>
                        <geom class="collision" type="box" size="0.0115 0.021 0.021" pos="-0.0078 -0.009 0"/>
                        <body name="camera_depth_frame">
                          <body name="camera_depth_optical_frame" quat="0.5 -0.5 0.5 -0.5"/>
                        </body>
                        <body name="camera_infra1_frame">
                          <body name="camera_infra1_optical_frame" quat="0.5 -0.5 0.5 -0.5"/>
                        </body>
                        <body name="camera_infra2_frame" pos="0 -0.018 0">
                          <body name="camera_infra2_optical_frame" quat="0.5 -0.5 0.5 -0.5"/>
                        </body>
                        <body name="camera_color_frame">
                          <body name="camera_color_optical_frame" quat="0.5 -0.5 0.5 -0.5"/>
                        </body>
                      </body>
                    </body>
                  </body>
                  <body name="carriage_right" pos="0.0865 -0.023 0">
                    <inertial pos="-0.00889602 0.00403514 0.00457901" quat="0.616415 0.778591 0.0236991 -0.115186" mass="0.0503631" diaginertia="1.77614e-05 1.40157e-05 5.27289e-06"/>
                    <joint name="right_carriage_joint" axis="0 -1 0" type="slide" range="0 0.044" actuatorfrcrange="-400 400" damping="40"/>
                    <body name="gripper_right">
                      <inertial pos="0.0189399 0.00901216 -0.00215461" quat="0.382396 0.419236 0.596564 0.567562" mass="0.0309079" diaginertia="1.60975e-05 1.18601e-05 6.44247e-06"/>
                    </body>
                  </body>
                  <body name="carriage_left" pos="0.0865 0.023 0">
                    <inertial pos="-0.00889602 -0.00403515 -0.00457908" quat="0.616415 0.778591 0.0236991 -0.115186" mass="0.0503631" diaginertia="1.77614e-05 1.40157e-05 5.27289e-06"/>
                    <joint name="left_carriage_joint" axis="0 1 0" type="slide" range="0 0.044" actuatorfrcrange="-400 400" damping="40"/>
                    <body name="gripper_left">
                      <inertial pos="0.0189399 -0.00901223 -0.00215453" quat="0.567562 0.596564 0.419236 0.382396" mass="0.0309079" diaginertia="1.60975e-05 1.18601e-05 6.44247e-06"/>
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

  <contact>
    <exclude body1="base_link" body2="link_1"/>
    <exclude body1="link_1" body2="link_2"/>
  </contact>

  <equality>
    <joint joint1="left_carriage_joint" joint2="right_carriage_joint" polycoef="0 1 0 0 0"/>
  </equality>

  <actuator>
    <position name="joint_0" joint="joint_0" kp="43.0" forcerange="-35 35" inheritrange="1"/>
    <position name="joint_1" joint="joint_1" kp="265.0" forcerange="-144 144" inheritrange="1"/>
    <position name="joint_2" joint="joint_2" kp="227.0" forcerange="-59 59" inheritrange="1"/>
    <position name="joint_3" joint="joint_3" kp="78.0" forcerange="-22 22" inheritrange="1"/>
    <position name="joint_4" joint="joint_4" kp="37.0" forcerange="-35 35" inheritrange="1"/>
    <position name="joint_5" joint="joint_5" kp="10.4" forcerange="-35 35" inheritrange="1"/>
    <position name="right_carriage_joint" joint="right_carriage_joint" kp="2000.0" forcerange="-35 35" inheritrange="1"/>
  </actuator>
</mujoco>

