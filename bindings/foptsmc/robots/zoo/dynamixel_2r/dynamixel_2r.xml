<?xml version="1.0"?>
<!-- Dynamics-only copy of mujoco_menagerie/dynamixel_2r/dynamixel_2r.xml (commit 1ad88ecfa849fc68e9a0159f863633594a1b1437), MIT (Copyright (c) Marc Duclusaud and Grégoire Passault); meshes, textures, materials and mesh geoms removed; nothing else changed. -->
<!-- Generated using onshape-to-robot -->
<!-- Onshape
https://cad.onshape.com/documents/c261e707fbd05d9a111bbdd3/w/2b2b7908e9fc282f8fc113ce/e/67a067163b98ae778d880134 -->
<mujoco model="dynamixel_2r">
  <compiler angle="radian" autolimits="true"/>
  <option noslip_iterations="1"/>
  <default>
    <default class="dynamixel_2r">
      <joint frictionloss="0.1" armature="0.005"/>
      <position kp="50" dampratio="1"/>
      <default class="visual">
        <geom type="mesh" contype="0" conaffinity="0" group="2"/>
      </default>
      <default class="collision">
        <geom group="3"/>
      </default>
    </default>
  </default>
  <worldbody>
    <!-- Link base_2 -->
    <body name="base_2" pos="0 0 0" quat="1 0 0 0" childclass="dynamixel_2r">
      <inertial pos="2.30111e-06 -0.000112826 0.572136" mass="0.24962"
        fullinertia="0.000178516 0.000198872 0.000154932 3.91579e-09 9.44129e-09 8.09383e-07"/>
      <!-- Frame base -->
      <site group="0" name="base" pos="1.73264e-35 9.3735e-36 0.6" quat="3.06162e-17 1 -5.39977e-17 -5.65924e-17"/>
      <!-- Link first_segment -->
      <body name="first_segment" pos="7.12552e-17 0.02597 0.5452" quat="0.707107 0.707107 0 6.86915e-17">
        <!-- Joint from base_2 to first_segment -->
        <joint name="R1" type="hinge" range="-1.9198621771937625 1.9198621771937625"/>
        <inertial pos="5.5506e-09 -0.128359 0.0261154" mass="0.287381"
          fullinertia="0.000864932 0.000126807 0.000800724 2.26291e-11 1.2818e-11 6.69056e-07"/>
        <!-- Link second_segment -->
        <body name="second_segment" pos="-1.11223e-16 -0.18 0.0025" quat="1 0 1.49672e-32 -1.73472e-17">
          <!-- Joint from first_segment to second_segment -->
          <joint name="R2" type="hinge" range="-2.6179938779914944 2.6179938779914944"/>
          <inertial pos="1.17101e-16 -0.173709 0.0234758" mass="1.11614"
            fullinertia="0.00242421 0.00147223 0.00378813 4.27328e-19 1.64127e-09 -8.91912e-08"/>
          <!-- Frame end -->
          <site group="0" name="end" pos="1.11817e-16 -0.18 0.02347" quat="0.707107 0.707107 1.11022e-16 2.90511e-17"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position class="dynamixel_2r" name="R2" joint="R2" ctrlrange="-2.6179938779914944 2.6179938779914944"/>
    <position class="dynamixel_2r" name="R1" joint="R1" ctrlrange="-1.9198621771937625 1.9198621771937625"/>
  </actuator>
  <equality/>
</mujoco>
