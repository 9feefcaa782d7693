<?xml version="1.0"?>
<!--
  Derived from the project's own hand file, stdlib/hands/parallel_gripper.toml (lfoc's own design
  values, no upstream source: it is project data like the hand file, not a copy of a vendor file).
  Its jaws, articulated for the physics replay only (tests/replay/README.md); the compiler never
  reads this file. The hand file places each finger box at its open position (y = +-0.05 in the
  mount frame, jaw opening 0.045 from the centre line): here each box rides its jaw joint,
  y = +-(0.005 + q), with the hand file's joint names and limits. The root is the hand's mount frame.
-->
<robot name="parallel_gripper_jaws">
  <link name="mount"/>
  <joint name="gripper_left_jaw" type="prismatic">
    <origin xyz="0 0.005 0.11" rpy="0 0 0"/><parent link="mount"/><child link="left_jaw"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.045" effort="60" velocity="0.1"/>
  </joint>
  <link name="left_jaw">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.02 0.01 0.06"/></geometry></collision>
  </link>
  <joint name="gripper_right_jaw" type="prismatic">
    <origin xyz="0 -0.005 0.11" rpy="0 0 0"/><parent link="mount"/><child link="right_jaw"/>
    <axis xyz="0 -1 0"/><limit lower="0" upper="0.045" effort="60" velocity="0.1"/>
  </joint>
  <link name="right_jaw">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.02 0.01 0.06"/></geometry></collision>
  </link>
</robot>
