<?xml version="1.0" ?>
<!-- A Universal Robots UR5 laid out as ur_description (ROS, kinetic) lays it out: link frames
     turned by rpy="0 1.570796325 0" (the rounded pi/2 written there), axes along y and z, and
     the inertial data published there: each link's mass, its centre of mass, and the inertia
     of a solid cylinder (radius, length) about it, the wrists' radius of 0.6 m included as
     written. For the held-out check of the dynamics against Pinocchio's own URDF reader. -->
<robot name="ur5">
  <link name="world"/>
  <link name="base_link">
    <inertial>
      <mass value="4.0"/><origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.00443333" ixy="0" ixz="0" iyy="0.00443333" iyz="0" izz="0.0072"/>
    </inertial>
  </link>
  <link name="shoulder_link">
    <inertial>
      <mass value="3.7"/><origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.0102675" ixy="0" ixz="0" iyy="0.0102675" iyz="0" izz="0.00666"/>
    </inertial>
  </link>
  <link name="upper_arm_link">
    <inertial>
      <mass value="8.393"/><origin xyz="0 0 0.28" rpy="0 0 0"/>
      <inertia ixx="0.133886" ixy="0" ixz="0" iyy="0.133886" iyz="0" izz="0.0151074"/>
    </inertial>
  </link>
  <link name="forearm_link">
    <inertial>
      <mass value="2.275"/><origin xyz="0 0 0.25" rpy="0 0 0"/>
      <inertia ixx="0.0312168" ixy="0" ixz="0" iyy="0.0312168" iyz="0" izz="0.004095"/>
    </inertial>
  </link>
  <link name="wrist_1_link">
    <inertial>
      <mass value="1.219"/><origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.111173" ixy="0" ixz="0" iyy="0.111173" iyz="0" izz="0.21942"/>
    </inertial>
  </link>
  <link name="wrist_2_link">
    <inertial>
      <mass value="1.219"/><origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.111173" ixy="0" ixz="0" iyy="0.111173" iyz="0" izz="0.21942"/>
    </inertial>
  </link>
  <link name="wrist_3_link">
    <inertial>
      <mass value="0.1879"/><origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="8.46959e-05" ixy="0" ixz="0" iyy="8.46959e-05" iyz="0" izz="0.000132117"/>
    </inertial>
  </link>
  <link name="ee_link"/>
  <link name="tool0"/>
  <joint name="world_joint" type="fixed">
    <parent link="world"/><child link="base_link"/><origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="150" velocity="3.15"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0.13585 0" rpy="0 1.570796325 0"/><axis xyz="0 1 0"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="150" velocity="3.15"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="0 -0.1197 0.425" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="150" velocity="3.15"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="0 0 0.39225" rpy="0 1.570796325 0"/><axis xyz="0 1 0"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="28" velocity="3.2"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 0.093 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="28" velocity="3.2"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="28" velocity="3.2"/>
  </joint>
  <joint name="ee_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/><child link="ee_link"/>
    <origin xyz="0 0.0823 0" rpy="0 0 1.570796325"/>
  </joint>
  <joint name="wrist_3_link-tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/><child link="tool0"/>
    <origin xyz="0 0.0823 0" rpy="-1.570796325 0 0"/>
  </joint>
</robot>
