<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="length" value="0.35"/>
  <xacro:property name="offset" value="${length / 7}"/>
  <xacro:macro name="segment" params="name parent">
    <link name="${name}"/>
    <xacro:hinge name="${name}_joint" parent="${parent}" child="${name}"/>
  </xacro:macro>
  <xacro:macro name="hinge" params="name parent child">
    <joint name="${name}" type="revolute">
      <parent link="${parent}"/>
      <child link="${child}"/>
      <origin xyz="0 ${offset} ${length}"/>
      <axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/>
    </joint>
  </xacro:macro>
</robot>
