<?xml version="1.0"?>
<!-- Namespaced includes, $(find PKG), relative includes, property scopes -->
<robot name="namespaces" xmlns:xacro="http://ros.org/wiki/xacro">
  <xacro:include filename="$(find arkad_fixtures)/urdf/parts.xacro" ns="arm"/>
  <xacro:include filename="parts.xacro" ns="wrist"/>
  <xacro:property name="length" value="0.1"/>
  <xacro:macro name="set_scale" params="k">
    <xacro:property name="scale" value="${k * 2}" scope="parent"/>
    <xacro:property name="total" value="${k + arm.length}" scope="global"/>
  </xacro:macro>
  <xacro:set_scale k="0.5"/>
  <link name="base"/>
  <xacro:arm.segment name="upper" parent="base"/>
  <xacro:wrist.segment name="hand" parent="upper"/>
  <link name="tip"/>
  <joint name="tip_joint" type="fixed">
    <parent link="hand"/>
    <child link="tip"/>
    <origin xyz="${length} ${arm.offset * scale} ${total}"/>
  </joint>
</robot>
