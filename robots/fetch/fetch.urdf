<?xml version="1.0"?>
<!--
  Fetch Mobile Manipulator, arm with torso, as lfoc uses it.

  Written for lfoc from the published joint table of fetch_description (fetch_ros 0.8.3):
  every joint origin, axis and limit of the chain base_link -> wrist_roll_link is the upstream
  number, so forward kinematics is identical to the upstream URDF (tests/robot.rs checks it at
  random configurations). Only the links the compiler needs are here: the base, the fixed torso
  column, the lifting torso, the head (a collision body) and the arm. gripper_link (the stock
  gripper frame) is kept as a frame without geometry, because the shared IK target sets use it;
  the hand lfoc mounts replaces that gripper.

  Collision geometry is primitive shapes sized from the mesh bounds in the project's research
  notes, no meshes. A <collision name="capsule"> whose geometry is a cylinder is read by lfoc as a
  capsule: the cylinder's length is the capsule's segment, its radius the capsule's radius (the
  hemispherical caps extend one radius beyond each end). Plain URDF tools see the cylinder.
  Velocity limits are the upstream URDF values; the manifest tightens them.
-->
<robot name="fetch">
  <link name="base_link">
    <!-- Base: cylinder r 0.29, floor (z 0) to 0.36. -->
    <collision>
      <origin xyz="0 0 0.18" rpy="0 0 0"/>
      <geometry><cylinder radius="0.29" length="0.36"/></geometry>
    </collision>
  </link>

  <joint name="torso_fixed_joint" type="fixed">
    <origin xyz="-0.086875 0 0.377425" rpy="-6.12303176911189e-17 0 0"/>
    <parent link="base_link"/>
    <child link="torso_fixed_link"/>
  </joint>
  <link name="torso_fixed_link">
    <!-- The column the torso slides in: its mesh bounds as a box. -->
    <collision>
      <origin xyz="-0.1002 0 0.21235" rpy="0 0 0"/>
      <geometry><box size="0.1362 0.3107 0.4619"/></geometry>
    </collision>
  </link>

  <joint name="torso_lift_joint" type="prismatic">
    <origin xyz="-0.086875 0 0.37743" rpy="-6.123e-17 0 0"/>
    <parent link="base_link"/>
    <child link="torso_lift_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.38615" effort="450.0" velocity="0.1"/>
  </joint>
  <link name="torso_lift_link">
    <!-- Torso. Its mesh bounds (x -0.1852 ... 0.1716, y +-0.1708, z 0.0285 ... 0.603) reach
         past the shoulder-pan axis (x 0.1195), into the circle the shoulder_lift capsule sweeps
         when the shoulder pans (its inner edge 0.117 - 0.06 = 0.057 from the pan axis): one box
         of them is 3.5 mm from that capsule at q = 0 and inside it at any pan. The box here keeps
         the full y and z bounds and ends at x = 0.05 in front, 0.0695 from the pan axis, 12.5 mm
         outside the swept circle. What the bounds have in front of that is not a column: the
         upstream tuck pose (torso 0.05, arm [1.32, 1.40, -0.2, 1.72, 0, 1.66, 0]), where the real
         arm rests, folds the elbow and forearm through x 0.05 ... 0.17 down to the torso's
         bottom, so the front reach of the mesh can only be the shoulder-pan mount, which the
         shoulder_pan_link box (x -0.052 ... 0.1775 about the pan axis) already covers. -->
    <collision>
      <origin xyz="-0.0676 0 0.31575" rpy="0 0 0"/>
      <geometry><box size="0.2352 0.3416 0.5745"/></geometry>
    </collision>
  </link>

  <joint name="head_pan_joint" type="revolute">
    <origin xyz="0.053125 0 0.603001417713939" rpy="0 0 0"/>
    <parent link="torso_lift_link"/>
    <child link="head_pan_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57" upper="1.57" effort="0.32" velocity="1.57"/>
  </joint>
  <link name="head_pan_link">
    <collision>
      <origin xyz="0.0363 0 0.055" rpy="0 0 0"/>
      <geometry><box size="0.3224 0.286 0.116"/></geometry>
    </collision>
  </link>

  <joint name="head_tilt_joint" type="revolute">
    <origin xyz="0.14253 0 0.057999" rpy="0 0 0"/>
    <parent link="head_pan_link"/>
    <child link="head_tilt_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.76" upper="1.45" effort="0.68" velocity="1.57"/>
  </joint>
  <link name="head_tilt_link">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.11 0.21 0.11"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_pan_joint" type="revolute">
    <origin xyz="0.119525 0 0.34858" rpy="0 0 0"/>
    <parent link="torso_lift_link"/>
    <child link="shoulder_pan_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6056" upper="1.6056" effort="33.82" velocity="1.256"/>
  </joint>
  <link name="shoulder_pan_link">
    <!-- The shoulder housing is boxy: its mesh bounds. -->
    <collision>
      <origin xyz="0.06275 -0.01125 0.03625" rpy="0 0 0"/>
      <geometry><box size="0.2295 0.1265 0.1685"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_lift_joint" type="revolute">
    <origin xyz="0.117 0 0.06" rpy="0 0 0"/>
    <parent link="shoulder_pan_link"/>
    <child link="shoulder_lift_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.221" upper="1.518" effort="131.76" velocity="1.454"/>
  </joint>
  <link name="shoulder_lift_link">
    <!-- Arm links: capsules r 0.06 along the link's +x over the fitted segment. -->
    <collision name="capsule">
      <origin xyz="0.058 0.0093 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.116"/></geometry>
    </collision>
  </link>

  <joint name="upperarm_roll_joint" type="continuous">
    <origin xyz="0.219 0 0" rpy="0 0 0"/>
    <parent link="shoulder_lift_link"/>
    <child link="upperarm_roll_link"/>
    <axis xyz="1 0 0"/>
    <limit effort="76.94" velocity="1.571"/>
  </joint>
  <link name="upperarm_roll_link">
    <collision name="capsule">
      <origin xyz="0.0652 -0.0093 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.1356"/></geometry>
    </collision>
  </link>

  <joint name="elbow_flex_joint" type="revolute">
    <origin xyz="0.133 0 0" rpy="0 0 0"/>
    <parent link="upperarm_roll_link"/>
    <child link="elbow_flex_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.251" upper="2.251" effort="66.18" velocity="1.521"/>
  </joint>
  <link name="elbow_flex_link">
    <collision name="capsule">
      <origin xyz="0.05905 0.0093 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.1181"/></geometry>
    </collision>
  </link>

  <joint name="forearm_roll_joint" type="continuous">
    <origin xyz="0.197 0 0" rpy="0 0 0"/>
    <parent link="elbow_flex_link"/>
    <child link="forearm_roll_link"/>
    <axis xyz="1 0 0"/>
    <limit effort="29.35" velocity="1.571"/>
  </joint>
  <link name="forearm_roll_link">
    <collision name="capsule">
      <origin xyz="0.0698 -0.0175 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.1132"/></geometry>
    </collision>
  </link>

  <joint name="wrist_flex_joint" type="revolute">
    <origin xyz="0.1245 0 0" rpy="0 0 0"/>
    <parent link="forearm_roll_link"/>
    <child link="wrist_flex_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.16" upper="2.16" effort="25.7" velocity="2.268"/>
  </joint>
  <link name="wrist_flex_link">
    <collision name="capsule">
      <origin xyz="0.03085 0.0065 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.0617"/></geometry>
    </collision>
  </link>

  <joint name="wrist_roll_joint" type="continuous">
    <origin xyz="0.1385 0 0" rpy="0 0 0"/>
    <parent link="wrist_flex_link"/>
    <child link="wrist_roll_link"/>
    <axis xyz="1 0 0"/>
    <limit effort="7.36" velocity="2.268"/>
  </joint>
  <link name="wrist_roll_link">
    <!-- The wrist roll body up to the flange face at x = +0.0195. -->
    <collision>
      <origin xyz="-0.00175 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.052" length="0.0425"/></geometry>
    </collision>
  </link>

  <joint name="gripper_axis" type="fixed">
    <origin xyz="0.16645 0 0" rpy="0 0 0"/>
    <parent link="wrist_roll_link"/>
    <child link="gripper_link"/>
  </joint>
  <link name="gripper_link"/>
</robot>
