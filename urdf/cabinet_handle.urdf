<?xml version="1.0"?>
<!-- Cabinet with a floor rail in front (it keeps the box from being pushed away from the door), a door on a revolute hinge (z up, door normal +x, opening angle positive) and a rotary handle: the lever turns about the door normal; pushing it down turns it negative (open). -->
<robot name="cabinet_handle">
  <link name="frame">
    <inertial>
      <origin xyz="-0.165737 0 0.283421" rpy="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="0.583627" ixy="0" ixz="0.0714116" iyy="0.585021" iyz="0" izz="0.540988"/>
    </inertial>
    <visual>
      <origin xyz="-0.2 0 0.3" rpy="0 0 0"/>
      <geometry><box size="0.4 0.44 0.6"/></geometry>
      <material name="frame_colour"><color rgba="0.55 0.4 0.25 1"/></material>
    </visual>
    <collision>
      <origin xyz="-0.2 0 0.3" rpy="0 0 0"/>
      <geometry><box size="0.4 0.44 0.6"/></geometry>
    </collision>
    <visual name="rail">
      <origin xyz="0.265 0 0.075" rpy="0 0 0"/>
      <geometry><box size="0.04 1.4 0.15"/></geometry>
      <material name="rail_colour"><color rgba="0.4 0.4 0.4 1"/></material>
    </visual>
    <collision name="rail">
      <origin xyz="0.265 0 0.075" rpy="0 0 0"/>
      <geometry><box size="0.04 1.4 0.15"/></geometry>
    </collision>
  </link>
  <link name="door">
    <inertial>
      <origin xyz="0 0.2 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0683333" ixy="0" ixz="0" iyy="0.0417333" iyz="0" izz="0.0267333"/>
    </inertial>
    <visual>
      <origin xyz="0 0.2 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.4 0.5"/></geometry>
      <material name="door_colour"><color rgba="0.8 0.65 0.45 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0.2 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.4 0.5"/></geometry>
    </collision>
  </link>
  <link name="handle">
    <inertial>
      <origin xyz="0 -0.06 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.000250417" ixy="0" ixz="0" iyy="0.0000170833" iyz="0" izz="0.000246667"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.06 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.12 0.025"/></geometry>
      <material name="handle_colour"><color rgba="0.2 0.2 0.2 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 -0.06 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.12 0.025"/></geometry>
    </collision>
  </link>
  <joint name="door_hinge" type="revolute">
    <parent link="frame"/>
    <child link="door"/>
    <origin xyz="0.015 -0.2 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="1.6" effort="100" velocity="2"/>
    <dynamics damping="1.0" friction="1.0"/>
  </joint>
  <joint name="handle_joint" type="revolute">
    <parent link="door"/>
    <child link="handle"/>
    <origin xyz="0.03 0.34 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.8" upper="0.0" effort="100" velocity="2"/>
    <dynamics damping="0.02" friction="0.25"/>
  </joint>
</robot>
