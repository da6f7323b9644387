<?xml version="1.0"?>
<!-- Franka Emika Panda: written by dhgen's test fixtures from robots/panda.toml
     (link frames on the joint axes, turned; pi/2 spelt as vendors spell it). -->
<robot name="panda_urdf">
  <link name="base_link"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="link3"/>
  <link name="link4"/>
  <link name="link5"/>
  <link name="link6"/>
  <link name="link7"/>
  <link name="tool0"/>
  <link name="flange"/>
  <link name="hand"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.333" rpy="1.57079632679 0 0"/>
    <axis xyz="0 1.0 0"/>
    <limit lower="-2.8973" upper="2.8973" effort="10" velocity="1"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="-3.141592653589793 0 1.570796325"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="10" velocity="1"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.316 0 0" rpy="1.5707963267948966 0 -1.570796327"/>
    <axis xyz="0 0 -1.0"/>
    <limit lower="-2.8973" upper="2.8973" effort="10" velocity="1"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="-0.0825 0 0" rpy="-3.141592653589793 0 1.57079632679"/>
    <axis xyz="-1.0 0 0"/>
    <limit lower="-3.0718" upper="-0.0698" effort="10" velocity="1"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0.0825 0.384" rpy="0 0 1.570796325"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="10" velocity="1"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.570796327"/>
    <axis xyz="-1.0 0 0"/>
    <limit lower="-0.0175" upper="3.7525" effort="10" velocity="1"/>
  </joint>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0 0 -0.088" rpy="0 1.57079632679 1.570796325"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-2.8973" upper="2.8973" effort="10" velocity="1"/>
  </joint>
  <joint name="tool0_joint" type="fixed">
    <parent link="link7"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="flange_joint" type="fixed">
    <parent link="link7"/>
    <child link="flange"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <joint name="hand_joint" type="fixed">
    <parent link="flange"/>
    <child link="hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
  </joint>
</robot>
