<?xml version="1.0"?>
<!-- A right leg as a URDF skeleton, for muscles from an overlay (README.md).
     Link frames follow OpenSim's convention (x forward, y up, z to the right)
     and the joint names, axes and signs are OpenSim's: hip_flexion_r > 0 flexes
     the hip, knee_angle_r < 0 flexes the knee, ankle_angle_r > 0 dorsiflexes.
     The fixed joint from `world` turns y up into URDF's z up. Segment lengths,
     masses and joint centres are rounded from Delp et al. 1990 (models/delp1990). -->
<robot name="urdf_leg">
  <link name="world"/>
  <link name="pelvis">
    <inertial>
      <origin xyz="-0.0707 0 0" rpy="0 0 0"/>
      <mass value="10.75"/>
      <inertia ixx="0.1028" ixy="0" ixz="0" iyy="0.0871" iyz="0" izz="0.0579"/>
    </inertial>
  </link>
  <link name="femur_r">
    <inertial>
      <origin xyz="0 -0.17 0" rpy="0 0 0"/>
      <mass value="8.55"/>
      <inertia ixx="0.1694" ixy="0" ixz="0" iyy="0.0444" iyz="0" izz="0.1694"/>
    </inertial>
  </link>
  <link name="tibia_r">
    <inertial>
      <origin xyz="0 -0.1867 0" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.0504" ixy="0" ixz="0" iyy="0.0051" iyz="0" izz="0.0511"/>
    </inertial>
  </link>
  <link name="foot_r">
    <inertial>
      <origin xyz="0.1 0.03 0" rpy="0 0 0"/>
      <mass value="1.25"/>
      <inertia ixx="0.0014" ixy="0" ixz="0" iyy="0.0039" iyz="0" izz="0.0041"/>
    </inertial>
  </link>
  <joint name="world_pelvis" type="fixed">
    <parent link="world"/>
    <child link="pelvis"/>
    <origin xyz="0 0 0.93" rpy="1.5707963267948966 0 0"/>
  </joint>
  <joint name="hip_flexion_r" type="revolute">
    <parent link="pelvis"/>
    <child link="femur_r"/>
    <origin xyz="-0.0707 -0.0661 0.0835" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5235987755982988" upper="2.0943951023931953" effort="300" velocity="10"/>
  </joint>
  <joint name="knee_angle_r" type="revolute">
    <parent link="femur_r"/>
    <child link="tibia_r"/>
    <origin xyz="0 -0.396 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951023931953" upper="0.17453292519943295" effort="300" velocity="10"/>
  </joint>
  <joint name="ankle_angle_r" type="revolute">
    <parent link="tibia_r"/>
    <child link="foot_r"/>
    <origin xyz="0 -0.43 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6981317007977318" upper="0.5235987755982988" effort="300" velocity="10"/>
  </joint>
</robot>
