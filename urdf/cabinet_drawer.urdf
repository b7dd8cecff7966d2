<?xml version="1.0"?>
<!-- A one-drawer cabinet (the "new furniture domain" example of README): a drawer sliding
     out along +x, a knob on its front, and a latch on the front that slides up to unlock. -->
<robot name="cabinet_drawer">
  <link name="frame">
    <inertial>
      <origin xyz="-0.2 0 0.15" rpy="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="0.283333" ixy="0" ixz="0" iyy="0.208333" iyz="0" izz="0.341667"/>
    </inertial>
    <visual>
      <origin xyz="-0.2 0 0.15" rpy="0 0 0"/>
      <geometry><box size="0.4 0.5 0.3"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.2 0 0.15" rpy="0 0 0"/>
      <geometry><box size="0.4 0.5 0.3"/></geometry>
    </collision>
  </link>
  <link name="drawer">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0419333" ixy="0" ixz="0" iyy="0.00673333" iyz="0" izz="0.0353333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.46 0.2"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.46 0.2"/></geometry>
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
      <inertia ixx="0.0000333333" ixy="0" ixz="0" iyy="0.0000333333" iyz="0" izz="0.00000666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.06"/></geometry>
    </collision>
  </link>
  <joint name="drawer_slide" type="prismatic">
    <parent link="frame"/>
    <child link="drawer"/>
    <origin xyz="0.015 0 0.15" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.0" upper="0.3" effort="100" velocity="1"/>
    <dynamics damping="5.0" friction="2.0"/>
  </joint>
  <joint name="knob_joint" type="fixed">
    <parent link="drawer"/>
    <child link="knob"/>
    <origin xyz="0.03 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="latch_joint" type="prismatic">
    <parent link="drawer"/>
    <child link="latch"/>
    <origin xyz="0.02 0.15 0.02" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.05" effort="100" velocity="1"/>
    <dynamics damping="5.0" friction="1.5"/>
  </joint>
</robot>
