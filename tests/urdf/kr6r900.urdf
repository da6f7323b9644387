<?xml version="1.0" ?>
<!-- A KUKA KR 6 R900 sixx laid out as the ROS-Industrial support package lays it out (link
     frames aligned with the base, axes along -z, y and -x), from its published dimensions. -->
<robot name="kuka_kr6r900sixx">
  <link name="base_link"></link>
  <link name="link_1"/><link name="link_2"/><link name="link_3"/><link name="link_4"/><link name="link_5"/><link name="link_6"/>
  <link name="tool0"/><link name="base"/>
  <joint name="joint_a1" type="revolute">
    <origin xyz="0 0 0.400" rpy="0 0 0"/><parent link="base_link"/><child link="link_1"/>
    <axis xyz="0 0 -1"/><limit effort="0" lower="-2.967" upper="2.967" velocity="6.28"/>
  </joint>
  <joint name="joint_a2" type="revolute">
    <origin xyz="0.025 0 0" rpy="0 0 0"/><parent link="link_1"/><child link="link_2"/>
    <axis xyz="0 1 0"/><limit effort="0" lower="-3.316" upper="0.785" velocity="5.24"/>
  </joint>
  <joint name="joint_a3" type="revolute">
    <origin xyz="0.455 0 0" rpy="0 0 0"/><parent link="link_2"/><child link="link_3"/>
    <axis xyz="0 1 0"/><limit effort="0" lower="-2.094" upper="2.722" velocity="6.28"/>
  </joint>
  <joint name="joint_a4" type="revolute">
    <origin xyz="0 0 0.035" rpy="0 0 0"/><parent link="link_3"/><child link="link_4"/>
    <axis xyz="-1 0 0"/><limit effort="0" lower="-3.228" upper="3.228" velocity="6.28"/>
  </joint>
  <joint name="joint_a5" type="revolute">
    <origin xyz="0.420 0 0" rpy="0 0 0"/><parent link="link_4"/><child link="link_5"/>
    <axis xyz="0 1 0"/><limit effort="0" lower="-2.094" upper="2.094" velocity="6.28"/>
  </joint>
  <joint name="joint_a6" type="revolute">
    <origin xyz="0.080 0 0" rpy="0 0 0"/><parent link="link_5"/><child link="link_6"/>
    <axis xyz="-1 0 0"/><limit effort="0" lower="-6.108" upper="6.108" velocity="8.38"/>
  </joint>
  <joint name="joint_a6-tool0" type="fixed">
    <parent link="link_6"/><child link="tool0"/><origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <joint name="base_link-base" type="fixed">
    <origin xyz="0 0 0.400" rpy="0 0 0"/><parent link="base_link"/><child link="base"/>
  </joint>
  <transmission name="t1"><type>transmission_interface/SimpleTransmission</type></transmission>
</robot>
