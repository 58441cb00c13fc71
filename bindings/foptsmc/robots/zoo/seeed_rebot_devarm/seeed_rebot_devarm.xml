<!-- Dynamics-only copy of mujoco_menagerie/seeed_rebot_devarm/seeed_rebot_devarm.xml (commit 08ea356c1bf6ad38d8569ce5891e905b0dc55b8a), MIT; meshes, textures, materials and mesh geoms removed; nothing else changed. -->
<mujoco model="seeed_rebot_devarm">
  <default>
    <default class="robot">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2"/>
      </default>
      <default class="collision">
        <geom contype="0" conaffinity="1" group="3"/>
      </default>
      <joint armature="0.01" frictionloss="0.2"/>
      <default class="rs06">
        <joint damping="5"/>
        <position kp="900" kv="60" forcerange="-36 36"/>
      </default>
      <default class="rs00">
        <joint damping="2"/>
        <position kp="120" kv="10" forcerange="-14 14"/>
      </default>
      <default class="gripper">
        <joint damping="1"/>
        <position kp="5000" kv="41.28" forcerange="-1904 1904"/>
      </default>
    </default>
  </default>
  <compiler angle="radian" autolimits="true"/>
  <option integrator="implicitfast" cone="elliptic" impratio="10"/>
  <worldbody>
    <body name="base_link" childclass="robot" pos="0 0 0">
      <inertial pos="2.87641888266442E-06 -0.000122302488725115 0.0243376121934547" mass="1.1774"
        fullinertia="0.00133040 0.00213119 0.00275877 0.00000001 0.00000000 0.00000000"/>
      <body name="link1" pos="-0.00034283 -0.00098683 0.075">
        <inertial pos="0.00817652280320541 0.00122584211922395 0.0331419658967293" mass="0.4655"
          fullinertia="0.00025207 0.00015464 0.00023416 0.00000000 -0.00002832 0.00000000"/>
        <joint name="joint1" type="hinge" range="-2.8 2.8" axis="0 0 1" class="rs06"/>
        <body name="link2" pos="0.020343 0.027237 0.07" quat="0.7071 -0.7071 0 0">
          <inertial pos="-0.117864812717456 -0.00342226413942967 -0.0271551938501484" mass="1.552"
            fullinertia="0.000577466775 0.00988484698 0.0100847496 -3.3841785e-07 6.69752535e-06 1.00738337e-06"/>
          <joint name="joint2" type="hinge" range="-3.14 0" axis="0 0 -1" class="rs06"/>
          <body name="link3" pos="-0.236 0 0">
            <inertial pos="0.103427154487799 -0.0664137912104635 -0.0271068687716704" mass="1.252"
              fullinertia="0.000551811337 0.00745889021 0.00764192742 -4.07430508e-05 -5.02214689e-05 7.07344633e-08"/>
            <joint name="joint3" type="hinge" range="-3.14 0" axis="0 0 1" class="rs06"/>
            <body name="link4" pos="0.228 -0.072746 0.0045">
              <inertial pos="0.0475544540775559 -0.0441113470158517 -0.0314111924918381" mass="0.46"
                fullinertia="0.000320508485 0.000524525455 0.000465171515 0.000168799091 0 0"/>
              <joint name="joint4" type="hinge" range="-1.79 1.69" axis="0 0 1" class="rs00"/>
              <body name="link5" pos="0.087 -0.048 -0.03075" quat="0.7071 -0.7071 0 0">
                <inertial pos="-0.0114400622356175 4.7907739316217E-06 0.0480487481818926" mass="0.20120457182895"
                  fullinertia="9.84090046e-05 7.39220615e-05 7.10245279e-05 1.81878283e-08 -1.15016294e-06 -1.77912637e-08"/>
                <joint name="joint5" type="hinge" range="-1.57 1.57" axis="0 0 1" class="rs00"/>
                <body name="link6" pos="0.0365 0 0.048" quat="0.7071 0 0.7071 0">
                  <inertial pos="1.80196022567525E-05 2.48334592051007E-08 0.00434805764057547" mass="0.1"
                    fullinertia="1.47424612e-05 1.45728507e-05 2.8476646e-05 1.05586155e-11 5.06176061e-10 -7.39546725e-12"/>
                  <joint name="joint6" type="hinge" range="-3.14 3.14" axis="0 0 1" class="rs00"/>
                  <body name="gripper_end" pos="0 0 0.16621" quat="0 0.7071 0 0.7071">
                    <inertial pos="-0.112751692515958 0.000128443070436966 -5.72602449749882E-06" mass="0.65"
                      fullinertia="0.00037354 0.00015830 0.00045353 -0.00000011 0.00000050 0.00000348"/>
                    <body name="gripper_left" pos="-0.041939 -7.3385E-05 0" quat="0.5 0.5 -0.5 0.5">
                      <inertial pos="-0.00218008703135955 0.0187090355934181 0.00932188568692145" mass="0.0752"
                        fullinertia="1.09877964176176E-05 9.50146036720166E-06 9.30779991911125E-06 0 0 0"/>
                      <joint name="joint_left" type="slide" range="0 0.05" axis="0 0 1" class="gripper"/>
                    </body>
                    <body name="gripper_right" pos="-0.041939 7.3385E-05 0" quat="0.5 -0.5 -0.5 -0.5">
                      <inertial pos="0.00218008703135955 -0.018709035593418 0.00932188568692151" mass="0.0752"
                        fullinertia="1.09877964176176E-05 9.50146036720166E-06 9.30779991911125E-06 0 0 0"/>
                      <joint name="joint_right" type="slide" range="0 0.05" axis="0 0 1" class="gripper"/>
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
    <position class="rs06" name="joint1" joint="joint1" ctrlrange="-2.8 2.8"/>
    <position class="rs06" name="joint2" joint="joint2" ctrlrange="-3.14 0"/>
    <position class="rs06" name="joint3" joint="joint3" ctrlrange="-3.14 0"/>
    <position class="rs00" name="joint4" joint="joint4" ctrlrange="-1.79 1.69"/>
    <position class="rs00" name="joint5" joint="joint5" ctrlrange="-1.57 1.57"/>
    <position class="rs00" name="joint6" joint="joint6" ctrlrange="-3.14 3.14"/>
    <position class="gripper" name="joint_left" joint="joint_left" ctrlrange="0 0.05"/>
    <position class="gripper" name="joint_right" joint="joint_right" ctrlrange="0 0.05"/>
  </actuator>
  <equality>
    <joint joint1="joint_left" joint2="joint_right" polycoef="0 1 0 0 0"
      solref="0.004 1" solimp="0.9999 0.99999 0.001 0.5 2"/>
  </equality>
  <keyframe>
    <key name="home" qpos="0 0 0 0 0 0 0 0" ctrl="0 0 0 0 0 0 0 0"/>
    <key name="raised" qpos="0 -0.7 -1.1 0 0 0 0 0" ctrl="0 -0.7 -1.1 0 0 0 0 0"/>
  </keyframe>
</mujoco>
