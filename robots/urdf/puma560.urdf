<?xml version="1.0"?>
<!-- Unimation PUMA 560 as a URDF, written from its published DH dimensions (standard DH, Corke's
     classic values: a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318 m), laid out as a ROS
     description package lays it out: a base link 0.6604 m below the shoulder, six links whose
     frames sit on the joints, and a fixed flange, tool0. Pi/2 is written the ways vendors write it. -->
<robot name="puma560">
  <link name="base_link"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="link3"/>
  <link name="link4"/>
  <link name="link5"/>
  <link name="link6"/>
  <link name="tool0"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.6604" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792" upper="2.792" effort="50" velocity="2"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.927" upper="0.7854" effort="50" velocity="2"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 0.15005" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7854" upper="3.927" effort="50" velocity="2"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0203 0.4318 0" rpy="-1.570796325 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.9199" upper="2.967" effort="50" velocity="2"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7453" upper="1.7453" effort="50" velocity="2"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="-1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.6426" upper="4.6426" effort="50" velocity="2"/>
  </joint>
  <joint name="flange_joint" type="fixed">
    <parent link="link6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.05625" rpy="0 0 0"/>
  </joint>
</robot>
