<?xml version="1.0"?>
<!-- Mitsubishi RH-5AH55 SCARA (RRPR): written by dhgen's test fixtures from robots/rh5ah55.toml
     (link frames on the joint axes, turned; pi/2 spelt as vendors spell it). -->
<robot name="rh5ah55_urdf">
  <link name="base_link"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="link3"/>
  <link name="link4"/>
  <link name="tool0"/>
  <link name="C"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="1.570796327 0 0"/>
    <axis xyz="0 1.0 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="10" velocity="1"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.325 0 0" rpy="0 -1.57079632679 -1.570796325"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="10" velocity="1"/>
  </joint>
  <joint name="joint3" type="prismatic">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0.225 0" rpy="3.141592653589793 0 -1.5707963267948966"/>
    <axis xyz="0 0 -1.0"/>
    <limit lower="-0.5" upper="0.0" effort="10" velocity="1"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 0" rpy="0 -1.570796327 -1.57079632679"/>
    <axis xyz="-1.0 0 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="10" velocity="1"/>
  </joint>
  <joint name="tool0_joint" type="fixed">
    <parent link="link4"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="1.570796325 0 -1.5707963267948966"/>
  </joint>
  <joint name="C_joint" type="fixed">
    <parent link="link2"/>
    <child link="C"/>
    <origin xyz="0 0.325 0" rpy="3.141592653589793 0 -1.570796327"/>
  </joint>
</robot>
