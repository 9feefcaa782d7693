<?xml version="1.0"?>
<!--
  The fingers of the Shadow Dexterous Hand Lite (right, hand_g, G1M5), for the physics replay only
  (tests/replay/README.md). The compiler never reads this file.

  Kinematics and collision primitives: sr_description (noetic-devel), the expanded
  sr_hand_lite_G1M5_right.urdf as stored in the project's research notes
  (../shared/reference/robots/shadow_hand_lite/, research notes section 3); joint names, origins,
  axes and limits are the upstream numbers. Copyright (c) 2022 Shadow Robot Company Ltd, BSD-3-Clause
  (see that folder's LICENSE).

  Changes from upstream, all in collision geometry:
  - the root is rh_palm, attached by the replay to the hand file's frame of the same name
    (stdlib/hands/shadow_lite.toml); the palm's own shapes come from the hand file, not from here;
  - the distal phalanges' meshes are replaced by capsules that contain the meshes' bounds
    (research notes: FF/MF/RF distal x +-0.0086, y -0.0073..0.0070, z 0.0047..0.032 -> capsule
    r 0.009, z 0.006..0.025; thumb distal x +-0.0106, y -0.0088..0.0090, z 0.0033..0.035 -> capsule
    r 0.011, z 0.007..0.027). A <collision name="capsule"> with a cylinder is a capsule whose
    segment is the cylinder's length (the convention of docs/targets.md).
-->
<robot name="shadow_lite_fingers">
  <link name="rh_palm"/>

  <!-- first finger -->
  <joint name="rh_FFJ4" type="revolute">
    <origin xyz="0.033 0 0.095" rpy="0 0 0"/><parent link="rh_palm"/><child link="rh_ffknuckle"/>
    <axis xyz="0 -1 0"/><limit lower="-0.3490658503988659" upper="0.3490658503988659" effort="2" velocity="2.0"/>
  </joint>
  <link name="rh_ffknuckle">
    <collision><origin xyz="0 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.007" length="0.014"/></geometry></collision>
  </link>
  <joint name="rh_FFJ3" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/><parent link="rh_ffknuckle"/><child link="rh_ffproximal"/>
    <axis xyz="1 0 0"/><limit lower="-0.2617993877991494" upper="1.5707963267948966" effort="2" velocity="2.0"/>
  </joint>
  <link name="rh_ffproximal">
    <collision><origin xyz="0 0 0.025" rpy="0 0 0"/><geometry><cylinder radius="0.007" length="0.040"/></geometry></collision>
  </link>
  <joint name="rh_FFJ2" type="revolute">
    <origin xyz="0 0 0.045" rpy="0 0 0"/><parent link="rh_ffproximal"/><child link="rh_ffmiddle"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="1.5707963267948966" effort="2" velocity="2.0"/>
  </joint>
  <link name="rh_ffmiddle">
    <collision name="capsule"><origin xyz="0 0 0.0125" rpy="0 0 0"/><geometry><cylinder radius="0.007" length="0.025"/></geometry></collision>
  </link>
  <joint name="rh_FFJ1" type="revolute">
    <origin xyz="0 0 0.025" rpy="0 0 0"/><parent link="rh_ffmiddle"/><child link="rh_ffdistal"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="1.5707963267948966" effort="2" velocity="2.0"/>
  </joint>
  <link name="rh_ffdistal">
    <collision name="capsule"><origin xyz="0 0 0.0155" rpy="0 0 0"/><geometry><cylinder radius="0.009" length="0.019"/></geometry></collision>
  </link>

  <!-- middle finger -->
  <joint name="rh_MFJ4" type="revolute">
    <origin xyz="0.011 0 0.099" rpy="0 0 0"/><parent link="rh_palm"/><child link="rh_mfknuckle"/>
    <axis xyz="0 -1 0"/><limit lower="-0.3490658503988659" upper="0.3490658503988659" effort="2" velocity="2.0"/>
  </joint>
  <link name="rh_mfknuckle">
    <collision><origin xyz="0 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.007" length="0.014"/></geometry></collision>
  </link>
  <joint name="rh_MFJ3" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/><parent link="rh_mfknuckle"/><child link="rh_mfproximal"/>
    <axis xyz="1 0 0"/><limit lower="-0.2617993877991494" upper="1.5707963267948966" effort="2" velocity="2.0"/>
  </joint>
  <link name="rh_mfproximal">
    <collision><origin xyz="0 0 0.025" rpy="0 0 0"/><geometry><cylinder radius="0.007" length="0.040"/></geometry></collision>
  </link>
  <joint name="rh_MFJ2" type="revolute">
    <origin xyz="0 0 0.045" rpy="0 0 0"/><parent link="rh_mfproximal"/><child link="rh_mfmiddle"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="1.5707963267948966" effort="2" velocity="2.0"/>
  </joint>
  <link name="rh_mfmiddle">
    <collision name="capsule"><origin xyz="0 0 0.0125" rpy="0 0 0"/><geometry><cylinder radius="0.007" length="0.025"/></geometry></collision>
  </link>
  <joint name="rh_MFJ1" type="revolute">
    <origin xyz="0 0 0.025" rpy="0 0 0"/><parent link="rh_mfmiddle"/><child link="rh_mfdistal"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="1.5707963267948966" effort="2" velocity="2.0"/>
  </joint>
  <link name="rh_mfdistal">
    <collision name="capsule"><origin xyz="0 0 0.0155" rpy="0 0 0"/><geometry><cylinder radius="0.009" length="0.019"/></geometry></collision>
  </link>

  <!-- ring finger -->
  <joint name="rh_RFJ4" type="revolute">
    <origin xyz="-0.011 0 0.095" rpy="0 0 0"/><parent link="rh_palm"/><child link="rh_rfknuckle"/>
    <axis xyz="0 1 0"/><limit lower="-0.3490658503988659" upper="0.3490658503988659" effort="2" velocity="2.0"/>
  </joint>
  <link name="rh_rfknuckle">
    <collision><origin xyz="0 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.007" length="0.014"/></geometry></collision>
  </link>
  <joint name="rh_RFJ3" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/><parent link="rh_rfknuckle"/><child link="rh_rfproximal"/>
    <axis xyz="1 0 0"/><limit lower="-0.2617993877991494" upper="1.5707963267948966" effort="2" velocity="2.0"/>
  </joint>
  <link name="rh_rfproximal">
    <collision><origin xyz="0 0 0.025" rpy="0 0 0"/><geometry><cylinder radius="0.007" length="0.040"/></geometry></collision>
  </link>
  <joint name="rh_RFJ2" type="revolute">
    <origin xyz="0 0 0.045" rpy="0 0 0"/><parent link="rh_rfproximal"/><child link="rh_rfmiddle"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="1.5707963267948966" effort="2" velocity="2.0"/>
  </joint>
  <link name="rh_rfmiddle">
    <collision name="capsule"><origin xyz="0 0 0.0125" rpy="0 0 0"/><geometry><cylinder radius="0.007" length="0.025"/></geometry></collision>
  </link>
  <joint name="rh_RFJ1" type="revolute">
    <origin xyz="0 0 0.025" rpy="0 0 0"/><parent link="rh_rfmiddle"/><child link="rh_rfdistal"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="1.5707963267948966" effort="2" velocity="2.0"/>
  </joint>
  <link name="rh_rfdistal">
    <collision name="capsule"><origin xyz="0 0 0.0155" rpy="0 0 0"/><geometry><cylinder radius="0.009" length="0.019"/></geometry></collision>
  </link>

  <!-- thumb (THJ3 is fixed on the Lite) -->
  <joint name="rh_THJ5" type="revolute">
    <origin xyz="0.034 -0.00858 0.029" rpy="-0.7853981633974483 0 -1.5707963267948966"/><parent link="rh_palm"/><child link="rh_thbase"/>
    <axis xyz="0 0 -1"/><limit lower="-1.0471975511965976" upper="1.0471975511965976" effort="5.0" velocity="4.0"/>
  </joint>
  <link name="rh_thbase">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.011"/></geometry></collision>
  </link>
  <joint name="rh_THJ4" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/><parent link="rh_thbase"/><child link="rh_thproximal"/>
    <axis xyz="0 1 0"/><limit lower="0.0" upper="1.2217304763960306" effort="3" velocity="4.0"/>
  </joint>
  <link name="rh_thproximal">
    <collision><origin xyz="0 0 0.020" rpy="0 0 0"/><geometry><cylinder radius="0.012" length="0.018"/></geometry></collision>
  </link>
  <joint name="rh_THJ3" type="fixed">
    <origin xyz="0 0 0.038" rpy="0 0 0"/><parent link="rh_thproximal"/><child link="rh_thhub"/>
  </joint>
  <link name="rh_thhub">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.010"/></geometry></collision>
  </link>
  <joint name="rh_THJ2" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/><parent link="rh_thhub"/><child link="rh_thmiddle"/>
    <axis xyz="1 0 0"/><limit lower="-0.6981317007977318" upper="0.6981317007977318" effort="2.0" velocity="2.0"/>
  </joint>
  <link name="rh_thmiddle">
    <collision><origin xyz="0 0 0.012" rpy="0 0 0"/><geometry><cylinder radius="0.011" length="0.018"/></geometry></collision>
    <collision><origin xyz="0 0 0.019" rpy="0 0 0"/><geometry><sphere radius="0.011"/></geometry></collision>
    <collision><origin xyz="0 0 0.032" rpy="0 1.5708 0"/><geometry><cylinder radius="0.010" length="0.014"/></geometry></collision>
  </link>
  <joint name="rh_THJ1" type="revolute">
    <origin xyz="0 0 0.032" rpy="0 0 0"/><parent link="rh_thmiddle"/><child link="rh_thdistal"/>
    <axis xyz="1 0 0"/><limit lower="-0.2617993877991494" upper="1.5707963267948966" effort="1.0" velocity="4.0"/>
  </joint>
  <link name="rh_thdistal">
    <collision name="capsule"><origin xyz="0 0 0.017" rpy="0 0 0"/><geometry><cylinder radius="0.011" length="0.020"/></geometry></collision>
  </link>
</robot>
