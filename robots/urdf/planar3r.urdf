<?xml version="1.0"?>
<!-- Planar 3R arm with base and tool: written by dhgen's test fixtures from robots/planar3r.toml
     (link frames on the joint axes, turned; pi/2 spelt as vendors spell it). -->
<robot name="planar3r_urdf">
  <link name="base_link"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="link3"/>
  <link name="tool0"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="1.0 0.5 0" rpy="1.5707963267948966 0 1.570796327"/>
    <axis xyz="0 1.0 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="10" velocity="1"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.4 0 0" rpy="0 -1.57079632679 -1.570796325"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="10" velocity="1"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0.3 0" rpy="3.141592653589793 0 -1.5707963267948966"/>
    <axis xyz="0 0 -1.0"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="1"/>
  </joint>
  <joint name="tool0_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool0"/>
    <origin xyz="-0.25 0 0" rpy="3.141592653589793 0 3.141592653589793"/>
  </joint>
</robot>
