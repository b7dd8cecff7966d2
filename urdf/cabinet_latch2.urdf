<?xml version="1.0"?>
<!-- Cabinet with a door, a knob and a type-2 latch: a bolt sliding along the door normal turned 35 degrees toward -y; it opens (q up to 0.05 m) when pushed along that axis. -->
<robot name="cabinet_latch2">
  <link name="frame">
    <inertial>
      <origin xyz="-0.2 0 0.3" rpy="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="0.461333" ixy="0" ixz="0" iyy="0.433333" iyz="0" izz="0.294667"/>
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
  <link name="knob">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0000266667" ixy="0" ixz="0" iyy="0.0000266667" iyz="0" izz="0.0000266667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.04"/></geometry>
      <material name="knob_colour"><color rgba="0.2 0.2 0.2 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.04"/></geometry>
    </collision>
  </link>
  <link name="latch">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0000154406" ixy="0.0000125296" ixz="0" iyy="0.0000245594" iyz="0" izz="0.0000333333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 -0.6109"/>
      <geometry><box size="0.06 0.02 0.02"/></geometry>
      <material name="latch_colour"><color rgba="0.75 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 -0.6109"/>
      <geometry><box size="0.06 0.02 0.02"/></geometry>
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
  <joint name="knob_joint" type="fixed">
    <parent link="door"/>
    <child link="knob"/>
    <origin xyz="0.035 0.34 0" rpy="0 0 0"/>
  </joint>
  <joint name="latch_joint" type="prismatic">
    <parent link="door"/>
    <child link="latch"/>
    <origin xyz="0.03 0.3 0.15" rpy="0 0 0"/>
    <axis xyz="0.8192 -0.5736 0"/>
    <limit lower="0.0" upper="0.05" effort="100" velocity="2"/>
    <dynamics damping="5.0" friction="0.5"/>
  </joint>
</robot>
