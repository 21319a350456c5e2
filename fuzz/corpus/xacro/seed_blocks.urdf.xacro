<?xml version="1.0"?>
<!-- Block arguments (*, **), block properties, defaults (:=, ^, ^|) -->
<robot name="blocks" xmlns:xacro="http://ros.org/wiki/xacro">
  <xacro:property name="mass" value="1.5"/>
  <xacro:property name="inertia_block">
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/>
  </xacro:property>

  <xacro:macro name="body" params="name length:=0.3 mass:=^ colour:=^|grey **inertial_extra">
    <link name="${name}">
      <inertial>
        <mass value="${mass}"/>
        <origin xyz="0 0 ${length / 2}"/>
        <xacro:insert_block name="inertial_extra"/>
      </inertial>
      <visual>
        <geometry><cylinder radius="0.05" length="${length}"/></geometry>
        <material name="${colour}"/>
      </visual>
    </link>
  </xacro:macro>

  <xacro:macro name="joint" params="name parent child *origin *axis">
    <joint name="${name}" type="revolute">
      <parent link="${parent}"/>
      <child link="${child}"/>
      <xacro:insert_block name="origin"/>
      <xacro:insert_block name="axis"/>
      <limit lower="${-pi/2}" upper="${pi/2}" effort="10" velocity="2"/>
    </joint>
  </xacro:macro>

  <link name="base"/>
  <xacro:body name="l1">
    <inertial_extra>
      <xacro:insert_block name="inertia_block"/>
    </inertial_extra>
  </xacro:body>
  <xacro:property name="colour" value="blue"/>
  <xacro:body name="l2" length="0.25" mass="${mass * 2}">
    <inertial_extra>
      <inertia ixx="${0.1 / 4}" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="${1e-3}"/>
    </inertial_extra>
  </xacro:body>
  <xacro:joint name="j1" parent="base" child="l1">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </xacro:joint>
  <xacro:joint name="j2" parent="l1" child="l2">
    <origin xyz="0 0 0.3" rpy="${pi/2} 0 0"/>
    <axis xyz="0 1 0"/>
  </xacro:joint>
</robot>
