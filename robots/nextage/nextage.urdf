<?xml version="1.0"?>
<!--
  Kawada Nextage Open, torso, head and right arm, as lfoc uses it.

  Written for lfoc from the published joint table of rtmros_nextage (NextageOpen.urdf): every
  joint origin, axis and position limit of WAIST -> RARM_JOINT5_Link is the upstream number, so
  forward kinematics is identical to the upstream URDF (tests/robot.rs checks it). The left arm
  is not modelled yet (see docs/targets.md, "Known gaps").

  Velocity limits: the upstream URDF's 0.5 rad/s is a placeholder. Here each joint carries the
  hardware limit from the OpenHRP model main.wrl (uvlimit); the manifest then tightens the arm to
  the vendor's MoveIt configuration (1.0 rad/s) and says why.

  WAIST is 0.97 m above the floor (OpenHRP model). Collision geometry is primitive shapes sized
  from the mesh bounds in the project's research notes, no meshes. A <collision name="capsule">
  whose geometry is a cylinder is read by lfoc as a capsule (segment = cylinder length).
-->
<robot name="nextage">
  <link name="WAIST">
    <!-- Waist with its stand, down to the floor at z = -0.97. -->
    <collision>
      <origin xyz="-0.183 0 -0.37" rpy="0 0 0"/>
      <geometry><box size="0.59 0.59 1.2"/></geometry>
    </collision>
  </link>

  <joint name="CHEST_JOINT0" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="WAIST"/>
    <child link="CHEST_JOINT0_Link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.84489" upper="2.84489" effort="100" velocity="1.9199"/>
  </joint>
  <link name="CHEST_JOINT0_Link">
    <collision>
      <origin xyz="-0.051 0 0.392" rpy="0 0 0"/>
      <geometry><box size="0.27 0.44 0.32"/></geometry>
    </collision>
  </link>

  <joint name="HEAD_JOINT0" type="revolute">
    <origin xyz="0 0 0.5695" rpy="0 0 0"/>
    <parent link="CHEST_JOINT0_Link"/>
    <child link="HEAD_JOINT0_Link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.22173" upper="1.22173" effort="100" velocity="2.618"/>
  </joint>
  <link name="HEAD_JOINT0_Link"/>

  <joint name="HEAD_JOINT1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="HEAD_JOINT0_Link"/>
    <child link="HEAD_JOINT1_Link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.349066" upper="1.22173" effort="100" velocity="4.3633"/>
  </joint>
  <link name="HEAD_JOINT1_Link">
    <collision>
      <origin xyz="-0.0354 0 0.084" rpy="0 0 0"/>
      <geometry><box size="0.24 0.22 0.21"/></geometry>
    </collision>
  </link>

  <joint name="RARM_JOINT0" type="revolute">
    <!-- The shoulder frame is rolled 15 degrees about x. -->
    <origin xyz="0 -0.145 0.370296" rpy="0.261799 0 0"/>
    <parent link="CHEST_JOINT0_Link"/>
    <child link="RARM_JOINT0_Link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.53589" upper="1.53589" effort="150" velocity="3.002"/>
  </joint>
  <link name="RARM_JOINT0_Link">
    <collision name="capsule">
      <origin xyz="-0.0014 -0.0074 0.026" rpy="0 0 0"/>
      <geometry><cylinder radius="0.064" length="0.0812"/></geometry>
    </collision>
  </link>

  <joint name="RARM_JOINT1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="RARM_JOINT0_Link"/>
    <child link="RARM_JOINT1_Link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.44346" upper="1.0472" effort="200" velocity="2.3213"/>
  </joint>
  <link name="RARM_JOINT1_Link">
    <!-- Upper arm: its mesh bounds as a box (tighter than the fitted capsule). -->
    <collision>
      <origin xyz="-0.02235 -0.11475 -0.1245" rpy="0 0 0"/>
      <geometry><box size="0.1173 0.1495 0.321"/></geometry>
    </collision>
  </link>

  <joint name="RARM_JOINT2" type="revolute">
    <origin xyz="0 -0.095 -0.25" rpy="0 0 0"/>
    <parent link="RARM_JOINT1_Link"/>
    <child link="RARM_JOINT2_Link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.75762" upper="0" effort="100" velocity="3.7525"/>
  </joint>
  <link name="RARM_JOINT2_Link">
    <collision name="capsule">
      <origin xyz="-0.017 -0.0214 -0.04725" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0812" length="0.0925"/></geometry>
    </collision>
  </link>

  <joint name="RARM_JOINT3" type="revolute">
    <origin xyz="-0.03 0 0" rpy="0 0 0"/>
    <parent link="RARM_JOINT2_Link"/>
    <child link="RARM_JOINT3_Link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.87979" upper="1.8326" effort="100" velocity="4.6077"/>
  </joint>
  <link name="RARM_JOINT3_Link">
    <collision name="capsule">
      <origin xyz="0 -0.0133 -0.1997" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0546" length="0.0718"/></geometry>
    </collision>
  </link>

  <joint name="RARM_JOINT4" type="revolute">
    <origin xyz="0 0 -0.235" rpy="0 0 0"/>
    <parent link="RARM_JOINT3_Link"/>
    <child link="RARM_JOINT4_Link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.74533" upper="1.74533" effort="100" velocity="3.9095"/>
  </joint>
  <link name="RARM_JOINT4_Link">
    <collision name="capsule">
      <origin xyz="-0.0038 -0.0224 -0.0485" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0584" length="0.084"/></geometry>
    </collision>
  </link>

  <joint name="RARM_JOINT5" type="revolute">
    <origin xyz="-0.047 0 -0.09" rpy="0 0 0"/>
    <parent link="RARM_JOINT4_Link"/>
    <child link="RARM_JOINT5_Link"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.84489" upper="2.84489" effort="100" velocity="5.236"/>
  </joint>
  <link name="RARM_JOINT5_Link">
    <!-- Wrist roll part (x 0 ... 0.038) and the tool changer (x -0.065 ... 0); the stock
         chuck hand is replaced by the hand the manifest mounts. -->
    <collision>
      <origin xyz="0.019 0 -0.02955" rpy="0 0 0"/>
      <geometry><box size="0.038 0.11 0.1289"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.0325 0.0035 -0.032" rpy="0 0 0"/>
      <geometry><box size="0.065 0.067 0.124"/></geometry>
    </collision>
  </link>
</robot>
