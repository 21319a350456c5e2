<?xml version="1.0"?>
<!-- Written by arkad. The arkad:* elements are arkad extensions (motor-side drives, tool, payload, end effector); other URDF tools ignore them. -->
<robot name="puma560" xmlns:arkad="urn:arkad:urdf">
  <link name="world"/>
  <link name="base"/>
  <joint name="base_fixed_joint" type="fixed">
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <parent link="world"/>
    <child link="base"/>
  </joint>
  <link name="body1">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.0"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="1.3122898098291254e-33" iyz="2.143131898507868e-17" izz="0.35"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <origin xyz="0.0 0.0 0.6718299999999999" rpy="0.0 0.0 0.0"/>
    <parent link="world"/>
    <child link="body1"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927"/>
    <dynamics damping="5.8018217679508" friction="25.983606500000004"/>
    <arkad:drive motor_inertia="0.0002" gear_ratio="-62.6111" viscous="0.00148" coulomb_pos="0.395" coulomb_neg="-0.435"/>
    <arkad:joint_frame link="link1"/>
  </joint>
  <link name="link1"/>
  <joint name="link1_fixed_joint" type="fixed">
    <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 0.0 0.0"/>
    <parent link="body1"/>
    <child link="link1"/>
  </joint>
  <link name="body2">
    <inertial>
      <origin xyz="0.068 0.006 0.2275" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.13" ixy="0.0" ixz="0.0" iyy="0.524" iyz="0.0" izz="0.539"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 0.0 0.0"/>
    <parent link="body1"/>
    <child link="body2"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.7853981633974483" upper="3.9269908169872414"/>
    <dynamics damping="9.496868641825001" friction="10.6197775"/>
    <arkad:drive motor_inertia="0.0002" gear_ratio="107.815" viscous="0.000817" coulomb_pos="0.126" coulomb_neg="-0.071"/>
    <arkad:joint_frame link="link2"/>
  </joint>
  <link name="link2"/>
  <joint name="link2_fixed_joint" type="fixed">
    <origin xyz="0.4318 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <parent link="body2"/>
    <child link="link2"/>
  </joint>
  <link name="body3">
    <inertial>
      <origin xyz="0.0 0.07 0.014100000000000003" rpy="0 0 0"/>
      <mass value="4.8"/>
      <inertia ixx="0.066" ixy="0.0" ixz="0.0" iyy="0.0125" iyz="-4.500576986866523e-18" izz="0.086"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <origin xyz="0.4318 0.0 0.15005" rpy="0.0 0.0 0.0"/>
    <parent link="body2"/>
    <child link="body3"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-3.9269908169872414" upper="0.7853981633974483"/>
    <dynamics damping="3.9804259903721997" friction="6.36419655"/>
    <arkad:drive motor_inertia="0.0002" gear_ratio="-53.7063" viscous="0.00138" coulomb_pos="0.132" coulomb_neg="-0.105"/>
    <arkad:joint_frame link="link3"/>
  </joint>
  <link name="link3"/>
  <joint name="link3_fixed_joint" type="fixed">
    <origin xyz="0.0203 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/>
    <parent link="body3"/>
    <child link="link3"/>
  </joint>
  <link name="body4">
    <inertial>
      <origin xyz="0.0 1.1634144591899855e-18 0.019" rpy="0 0 0"/>
      <mass value="0.82"/>
      <inertia ixx="0.0018" ixy="0.0" ixz="0.0" iyy="0.0018" iyz="-3.061616997868382e-20" izz="0.0013"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <origin xyz="0.0203 0.4318 2.6440124393591356e-17" rpy="-1.5707963267948966 0.0 0.0"/>
    <parent link="body3"/>
    <child link="body4"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-1.9198621771937625" upper="2.9670597283903604"/>
    <dynamics damping="0.41164522969715195" friction="1.06831142"/>
    <arkad:drive motor_inertia="3.3e-5" gear_ratio="76.0364" viscous="7.12e-5" coulomb_pos="0.0112" coulomb_neg="-0.0169"/>
    <arkad:joint_frame link="link4"/>
  </joint>
  <link name="link4"/>
  <joint name="link4_fixed_joint" type="fixed">
    <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 0.0 0.0"/>
    <parent link="body4"/>
    <child link="link4"/>
  </joint>
  <link name="body5">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.34"/>
      <inertia ixx="0.0003" ixy="0.0" ixz="0.0" iyy="0.0003" iyz="-6.123233995736769e-21" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 0.0 0.0"/>
    <parent link="body4"/>
    <child link="body5"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-1.7453292519943295" upper="1.7453292519943295"/>
    <dynamics damping="0.42728302093540005" friction="0.85444524"/>
    <arkad:drive motor_inertia="3.3e-5" gear_ratio="71.923" viscous="8.26e-5" coulomb_pos="0.00926" coulomb_neg="-0.0145"/>
    <arkad:joint_frame link="link5"/>
  </joint>
  <link name="link5"/>
  <joint name="link5_fixed_joint" type="fixed">
    <origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/>
    <parent link="body5"/>
    <child link="link5"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0.0 0.0 0.032" rpy="0 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="0.00015" ixy="0.0" ixz="0.0" iyy="0.00015" iyz="0.0" izz="4e-5"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <parent link="link5"/>
    <child link="link6"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-4.642575810304916" upper="4.642575810304916"/>
    <dynamics damping="0.2158232532732" friction="0.55443978"/>
    <arkad:drive motor_inertia="3.3e-5" gear_ratio="76.686" viscous="3.67e-5" coulomb_pos="0.00396" coulomb_neg="-0.0105"/>
  </joint>
  <arkad:end_effector link="link6"/>
</robot>
