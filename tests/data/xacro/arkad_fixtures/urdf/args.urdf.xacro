<?xml version="1.0"?>
<!-- xacro:arg defaults, $(arg NAME), caller-given arguments -->
<robot name="args" xmlns:xacro="http://ros.org/wiki/xacro">
  <xacro:arg name="robot_name" default="args"/>
  <xacro:arg name="prefix" default=""/>
  <xacro:arg name="arm_length" default="0.5"/>
  <xacro:arg name="with_tool" default="false"/>
  <xacro:property name="length" value="$(arg arm_length)"/>
  <xacro:property name="p" value="$(arg prefix)"/>
  <link name="${p}base_$(arg robot_name)"/>
  <link name="${p}arm"/>
  <joint name="${p}shoulder" type="revolute">
    <parent link="${p}base_$(arg robot_name)"/>
    <child link="${p}arm"/>
    <origin xyz="0 0 ${length * 2}"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <xacro:if value="$(arg with_tool)">
    <link name="${p}tool"/>
    <joint name="${p}tool_joint" type="revolute">
      <parent link="${p}arm"/>
      <child link="${p}tool"/>
      <origin xyz="${length} 0 0"/>
      <axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/>
    </joint>
  </xacro:if>
</robot>
