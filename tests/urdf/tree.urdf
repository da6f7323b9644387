<?xml version="1.0"?>
<!-- A tree with two arms and a gripper, for dhgen's URDF tests: fixed joints between moving
     ones, negative and non-axis-aligned axes, rpy written as 1.570796325, continuous joints,
     prismatic fingers, a tip that is a fixed child link, and inertial data. -->
<robot name="two_arms">
  <link name="world"/>
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <mass value="12.5"/>
      <inertia ixx="0.4" iyy="0.4" izz="0.2" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="left_upper">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 1.570796325 0"/>
      <mass value="2.1"/>
      <inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="left_mount">
    <inertial>
      <origin xyz="0.02 0.01 0.05" rpy="0.3 -0.2 0.1"/>
      <mass value="0.7"/>
      <inertia ixx="0.003" iyy="0.002" izz="0.004" ixy="0.0002" ixz="-0.0001" iyz="0.0003"/>
    </inertial>
  </link>
  <link name="left_fore"/>
  <link name="left_hand"/>
  <link name="gripper_base">
    <inertial>
      <origin xyz="0.04 0 0" rpy="0 0 0.7853981633974483"/>
      <mass value="0.45"/>
      <inertia ixx="0.0004" iyy="0.0006" izz="0.0007" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="left_finger">
    <inertial>
      <mass value="0.02"/>
      <inertia ixx="0.000001" iyy="0.000001" izz="0.000001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="right_finger"/>
  <link name="left_tcp"/>
  <link name="right_upper"/>
  <link name="right_fore"/>
  <link name="right_tool"/>

  <joint name="world_to_torso" type="fixed">
    <parent link="world"/>
    <child link="torso"/>
    <origin xyz="0.05 -0.02 0.8" rpy="0 0 0.3"/>
  </joint>

  <joint name="left_shoulder" type="revolute">
    <parent link="torso"/>
    <child link="left_upper"/>
    <origin xyz="0 0.2 0.5" rpy="1.570796325 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="30" velocity="1.5"/>
  </joint>
  <joint name="left_mount_joint" type="fixed">
    <parent link="left_upper"/>
    <child link="left_mount"/>
    <origin xyz="0.3 0 0.02" rpy="0 1.570796327 0"/>
  </joint>
  <joint name="left_elbow" type="continuous">
    <parent link="left_mount"/>
    <child link="left_fore"/>
    <origin xyz="0 0.05 0.1" rpy="0.25 -0.1 0"/>
    <axis xyz="0 0.6 -0.8"/>
  </joint>
  <joint name="left_wrist" type="revolute">
    <parent link="left_fore"/>
    <child link="left_hand"/>
    <origin xyz="0.25 0 0" rpy="0 0 -0.7853981633974483"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/>
  </joint>
  <joint name="left_slide" type="prismatic">
    <parent link="left_hand"/>
    <child link="gripper_base"/>
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
    <axis xyz="0.7071067811865476 0.7071067811865476 0"/>
    <limit lower="-0.1" upper="0.1" effort="50" velocity="0.2"/>
  </joint>
  <joint name="finger_left" type="prismatic">
    <parent link="gripper_base"/>
    <child link="left_finger"/>
    <origin xyz="0.05 0.01 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.1"/>
  </joint>
  <joint name="finger_right" type="prismatic">
    <parent link="gripper_base"/>
    <child link="right_finger"/>
    <origin xyz="0.05 -0.01 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.1"/>
  </joint>
  <joint name="tcp_joint" type="fixed">
    <parent link="gripper_base"/>
    <child link="left_tcp"/>
    <origin xyz="0.12 0 0" rpy="3.14159265 0 0"/>
  </joint>

  <joint name="right_shoulder" type="continuous">
    <parent link="torso"/>
    <child link="right_upper"/>
    <origin xyz="0 -0.2 0.5" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <joint name="right_elbow" type="revolute">
    <parent link="right_upper"/>
    <child link="right_fore"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="2"/>
  </joint>
  <joint name="right_tool_joint" type="fixed">
    <parent link="right_fore"/>
    <child link="right_tool"/>
    <origin xyz="0.25 0 0" rpy="0 0 0"/>
  </joint>
</robot>
