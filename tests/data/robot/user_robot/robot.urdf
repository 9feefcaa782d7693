<?xml version="1.0"?>
<!-- A toy 4-DOF arm standing in for "any user's URDF": a mesh through package://, a capsule hint,
     a fixed joint in the chain, and a link off the chain. -->
<robot name="toy">
  <link name="base">
    <collision>
      <geometry><mesh filename="package://toy_description/meshes/base.stl" scale="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>
  <joint name="yaw" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="turret"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="2"/>
  </joint>
  <link name="turret"/>
  <joint name="shoulder" type="revolute">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <parent link="turret"/>
    <child link="upper"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="2"/>
  </joint>
  <link name="upper">
    <collision name="capsule">
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="elbow" type="revolute">
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <parent link="upper"/>
    <child link="lower"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="0.5" effort="10" velocity="2"/>
  </joint>
  <link name="lower"/>
  <joint name="wrist_mount" type="fixed">
    <origin xyz="0.25 0 0" rpy="0 0 0"/>
    <parent link="lower"/>
    <child link="wrist"/>
  </joint>
  <link name="wrist"/>
  <joint name="roll" type="continuous">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="wrist"/>
    <child link="flange"/>
    <axis xyz="1 0 0"/>
    <limit effort="5" velocity="3"/>
  </joint>
  <link name="flange"/>
  <joint name="lamp_joint" type="fixed">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <parent link="turret"/>
    <child link="lamp"/>
  </joint>
  <link name="lamp">
    <collision><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
</robot>
