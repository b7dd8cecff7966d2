<?xml version="1.0"?>
<!-- A free box, 0.2 x 0.2 x 0.18 m, 2 kg, its origin at its centre. -->
<robot name="box">
  <link name="box">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0120667" ixy="0" ixz="0" iyy="0.0120667" iyz="0" izz="0.0133333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.2 0.18"/></geometry>
      <material name="box_colour"><color rgba="0.3 0.5 0.8 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.2 0.18"/></geometry>
    </collision>
  </link>
</robot>
