<?xml version="1.0"?>
<!--
  The seed 4-DOF SCARA of robotune (../shared/spec/scara-seed.md, sections 1-2), its links
  only: q = [theta1, theta2, d3, theta4], joints 1, 2 and 4 about +z, joint 3 moving the
  end effector down (axis -z), so that pz = d0 - d3 at the toopi]; efforts 100, 60, 700, 10 (N m, N m, N, N m). Velocity limits are not given
  by the spec (0: no limit).

  Motors (kr = 1, 1, 50, 20; Im = 1e-4, 1e-4, 0.01, 0.005; Fm = 1e-4, 1e-4, 0.01, 0.005) and
  friction come from the problem file, not from this file.
-->
<robot name="scara_seed">
  <link name="base_link"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267949" upper="1.5707963267949" effort="100" velocity="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="25"/>
      <inertia ixx="5" ixy="0" ixz="0" iyy="5" iyz="0" izz="5"/>¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267949" upper="0.785398163397448" effort="60" velocity="0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.25 1 0" rpy="0 0 0"/>
      <mass value="25"/>
      <inertia ixx="5" ixy="0" ixz="0" iyy="5" iyz="0" izz="5"/>
    </inertial>
  </link>
  <joint name="joint3" type="prismatic">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.25" upper="1" effort="700" velocity="0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link4"/>
    <child link="link4"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" effort="10" velocity="0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link4"/>
    <child link="tool"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
