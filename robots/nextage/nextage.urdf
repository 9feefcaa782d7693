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
    <!-- Waist with its stand, down to the floor at z = -0.97. The mesh bounds (x -0.4766 ... 0.1108,
         y +-0.2939, z -0.97 ... 0.2296) are the stand's; one box of them contains the right upper
         arm hanging at goInitial, where the real robot rests, so the waist is two boxes:
         - the stand below z = -0.25 (0.10 m below the table top of the bundled placement): the
           full mesh bounds, conservative;
         - the waist column from z = -0.25 up to the chest (z 0.2296), in the chest's x range
           (-0.1868 ... 0.0849) and y +-0.09: at goInitial the upper arm's inner face comes down to
           y = -0.11 and the elbow to y = -0.11, so the real column is narrower than that; 0.09 is
           the widest half-width that keeps 1 cm from the hanging arm (tests/robot.rs measures it). -->
    <collision>
      <origin xyz="-0.1829 0 -0.61" rpy="0 0 0"/>
      <geometry><box size="0.5874 0.5878 0.72"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.05095 0 -0.0102" rpy="0 0 0"/>
      <geometry><box size="0.2717 0.18 0.4796"/></geometry>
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
    <!-- Chest. Its mesh bounds (x -0.1868 ... 0.0849, y +-0.2217, z 0.2296 ... 0.5539) reach out
         over the shoulders (RARM_JOINT0 at y -0.145): one box of them contains the top of the
         upper arm at every configuration. Two boxes instead:
         - the trunk, y +-0.105 (the inner edge of the shoulder-joint mesh, y -0.1047), the full
           x and z bounds;
         - the shoulder band on top, y +-0.18, z 0.48 ... 0.5539: above the shoulder-joint mesh
           (top at z 0.465) and inside the inner face of the upper arm (y -0.19 at the shoulder),
           which no arm motion crosses. -->
    <collision>
      <origin xyz="-0.05095 0 0.39175" rpy="0 0 0"/>
      <geometry><box size="0.2717 0.21 0.3243"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.05095 0 0.51695" rpy="0 0 0"/>
      <geometry><box size="0.2717 0.36 0.0739"/></geometry>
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
    <!-- Forearm: its mesh bounds as a box (x +-0.036, y -0.063 ... 0.0365, z -0.2582 ... -0.14),
         cut at z -0.2106, 0.0244 above the wrist-pitch axis (J4 at z -0.235): below that the mesh
         is the fork around the pitch housing, whose mesh (RARM_JOINT4_Link, up to 0.0244 above
         its axis) covers it; every point of the cut-off part is within 0.043 of the pitch axis,
         inside the RARM_JOINT4_Link capsule's cap at any pitch. The fitted capsule's lower cap
         reached z -0.290, into the wrist roll part whenever the wrist pitched. -->
    <collision>
      <origin xyz="0 -0.01325 -0.1753" rpy="0 0 0"/>
      <geometry><box size="0.0719 0.0995 0.0706"/></geometry>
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
