<?xml version="1.0"?>
<!-- xacro:if / xacro:unless, and the expression language: arithmetic, comparisons,
     boolean logic, conditional expressions, math functions, string concatenation -->
<robot name="conditionals" xmlns:xacro="http://wiki.ros.org/xacro">
  <xacro:property name="n" value="3"/>
  <xacro:property name="kind" value="arm"/>
  <xacro:property name="use_wrist" value="true"/>
  <xacro:property name="reach" value="${0.4 + 0.1 * n}"/>
  <xacro:property name="name_prefix" value="${'c' + 'x' * 2 + '_'}"/>

  <link name="${name_prefix}base"/>
  <link name="${name_prefix}l1">
    <inertial>
      <mass value="${2 ** 3 / 4}"/>
      <origin xyz="${7 // 2 / 10} ${-7 % 3 / 10} ${round(2.675, 2)}"/>
      <inertia ixx="${max(0.01, 0.02)}" ixy="0" ixz="0" iyy="${python.abs(-0.03)}" iyz="0" izz="${sqrt(0.0016)}"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="${name_prefix}base"/>
    <child link="${name_prefix}l1"/>
    <origin xyz="0 0 ${reach}" rpy="${radians(90)} ${math.atan2(1, 1)} ${degrees(0.5) / 100}"/>
    <axis xyz="0 0 1"/>
    <limit lower="${-pi if kind == 'arm' else 0}" upper="${pi}" effort="${float('12.5')}" velocity="${int(3.9)}"/>
  </joint>
  <xacro:if value="${n > 2 and kind == 'arm'}">
    <link name="${name_prefix}l2"/>
    <joint name="j2" type="revolute">
      <parent link="${name_prefix}l1"/>
      <child link="${name_prefix}l2"/>
      <origin xyz="0 0 ${cos(0) * 0.2}"/>
      <axis xyz="0 1 0"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/>
    </joint>
  </xacro:if>
  <xacro:unless value="${n > 2}">
    <link name="never"/>
  </xacro:unless>
  <xacro:if value="${use_wrist}">
    <xacro:if value="1">
      <link name="${name_prefix}wrist"/>
    </xacro:if>
    <xacro:unless value="${not (n == 3 or n &lt; 0)}">
      <joint name="j3" type="${'continuous' if n % 2 == 1 else 'revolute'}">
        <parent link="${name_prefix}l2"/>
        <child link="${name_prefix}wrist"/>
        <origin xyz="${1 if 2 &lt;= n &lt; 5 else 0} 0 ${0.1 * (n - 1) ** 2}"/>
        <axis xyz="1 0 0"/>
      </joint>
    </xacro:unless>
  </xacro:if>
  <xacro:if value="false"><link name="never2"/></xacro:if>
  <xacro:unless value="0"><link name="${name_prefix}marker_${n}${kind}"/></xacro:unless>
  <joint name="marker_joint" type="fixed">
    <parent link="${name_prefix}wrist"/>
    <child link="${name_prefix}marker_${n}${kind}"/>
    <origin xyz="${len('abc') / 10} ${str(n) + '0'} 0"/>
  </joint>
</robot>
