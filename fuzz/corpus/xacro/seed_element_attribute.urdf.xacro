<?xml version="1.0"?>
<!-- xacro:element and xacro:attribute, names computed by expressions -->
<robot name="element_attribute" xmlns:xacro="http://ros.org/wiki/xacro">
  <xacro:property name="tag" value="link"/>
  <xacro:property name="jtype" value="prismatic"/>
  <xacro:element xacro:name="${tag}" name="base"/>
  <xacro:element xacro:name="link">
    <xacro:attribute name="name" value="slider"/>
    <inertial>
      <mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </xacro:element>
  <joint name="j1">
    <xacro:attribute name="type" value="${jtype}"/>
    <parent link="base"/>
    <child link="slider"/>
    <xacro:element xacro:name="${'ax' + 'is'}" xyz="0 0 1"/>
    <limit effort="5" velocity="1">
      <xacro:attribute name="lower" value="-0.25"/>
      <xacro:attribute name="upper" value="${str(0.5 * 1.5)}"/>
    </limit>
  </joint>
</robot>
